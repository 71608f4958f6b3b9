# Writes tests/data/cal-temperature.json: a hand-made calibration file with a temperature
# model per triad (order 2 accelerometer, order 1 magnetometer in nT), matrix = R·M of
# its m and angles. Run from the repository root: python3 tests/data/cal-temperature.py
import json, math

def rx(a): c, s = math.cos(a), math.sin(a); return [[1, 0, 0], [0, c, -s], [0, s, c]]
def ry(a): c, s = math.cos(a), math.sin(a); return [[c, 0, s], [0, 1, 0], [-s, 0, c]]
def rz(a): c, s = math.cos(a), math.sin(a); return [[c, -s, 0], [s, c, 0], [0, 0, 1]]
def mm(a, b): return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]

names = ["m_xx", "m_xy", "m_xz", "m_yy", "m_yz", "m_zz", "b_x", "b_y", "b_z"]

def triad(m, b, ang, field, order, coef1, coef2, se0):
    phi, theta, psi = [math.radians(x) for x in ang]
    M = [[m[0], m[1], m[2]], [0, m[3], m[4]], [0, 0, m[5]]]
    A = mm(mm(mm(rz(psi), ry(theta)), rx(phi)), M)
    p0 = list(m) + list(b)
    coefs, ses = {}, {}
    for k, n in enumerate(names):
        c = [p0[k], coef1[k]] + ([coef2[k]] if order == 2 else [])
        coefs[n] = c
        ses[n] = [se0[k]] + [abs(x) * 0.05 + 1e-9 for x in c[1:]]
    return {
        "bias": b, "m": dict(zip(names[:6], m)),
        "phi_deg": ang[0], "theta_deg": ang[1], "psi_deg": ang[2],
        "matrix": A,
        "std_err": {**{n: se0[k] for k, n in enumerate(names)}, "phi_deg": 0.01, "theta_deg": 0.01, "psi_deg": 0.02},
        "covariance": None,
        "axes": "+X+Y+Z", "field": field, "noise_estimate": se0[6] * 3,
        "residual_rms": se0[6], "residual_max": se0[6] * 3, "condition_number_scaled": 12.5, "unobservable": [],
        "temperature": {"ref_c": 25.0, "order": order, "range_c": [20.0, 150.0], "coefficients": coefs, "std_err": ses},
    }

acc = triad([1.01, 0.002, -0.003, 0.995, 0.001, 1.004], [0.012, -0.008, 0.005], [0.3, -0.2, 0.5], 1.0, 2,
            [1.2e-4, 1e-6, -2e-6, -8e-5, 0.0, 5e-5, 2e-5, -1.5e-5, 3e-5], [-3e-7, 0, 0, 2e-7, 0, 0, 1e-8, 0, -2e-8],
            [2e-4, 1e-4, 1e-4, 2e-4, 1e-4, 2e-4, 1e-4, 1e-4, 1e-4])
mag = triad([0.98, -0.004, 0.002, 1.015, 0.003, 0.99], [310.0, -145.0, 80.0], [-0.4, 0.25, 1.2], 50000.0, 1,
            [6e-5, 0, 0, -4e-5, 0, 3e-5, 0.8, -0.5, 0.3], None,
            [3e-4, 2e-4, 2e-4, 3e-4, 2e-4, 3e-4, 15.0, 15.0, 15.0])
doc = {"schema": "drillcal.calibration/1", "meta": {"module": "TEMP-1", "operator": "hand-made test fixture", "h_units": "nT"},
       "accelerometer": acc, "magnetometer": mag, "steps_run": ["sf", "za", "xa"], "warnings": [], "dip_used_deg": 60.0,
       "dip_source": "user", "has_angles": True, "rows": 120, "quality": {"dip_mean_deg": 60.01, "dip_std_deg": 0.05}}
open("tests/data/cal-temperature.json", "w").write(json.dumps(doc, indent=1) + "\n")
