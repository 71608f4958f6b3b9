#!/usr/bin/env python3
"""BASELINE ONLY, not product code: the sensor-frame step (docs/MODEL.md §3.1) of one triad
fitted with NumPy / SciPy, to compare drillcal's speed and residuals against.

Model (as drillcal's): residual_i = |M (r_i - b)| - F, M upper triangular
[[m_xx, m_xy, m_xz], [0, m_yy, m_yz], [0, 0, m_zz]], b = (b_x, b_y, b_z): 9 parameters;
F = 1 (the field of `drillcal simulate`'s default). Solver: scipy.optimize.least_squares,
method "lm" (MINPACK Levenberg-Marquardt, the fastest of its methods here), analytic
Jacobian, ftol = xtol = gtol = 1e-12. Two starts, both timed as part of the fit:
  ellipsoid - the algebraic ellipsoid fit drillcal also starts from (quadric by linear
              least squares on centred, scaled data: smallest eigenvector of D^T D; then
              the Cholesky factor of the shape matrix as M);
  identity  - M = I, b = 0.
Parsing (numpy.loadtxt of the same CSV) is timed separately.

    bench/.venv/bin/python bench/scipy_baseline.py FILE.csv [FILE.csv ...] [--triad g|h]
        [--repeat N] [--start ellipsoid|identity|both] [--field F]

Prints one JSON object per file and start on stdout.
"""
import argparse
import json
import statistics
import sys
import time

import numpy as np
from scipy.optimize import least_squares


def read_csv(path):
    with open(path) as f:
        for line in f:
            if line.strip() and not line.lstrip().startswith("#"):
                names = [n.strip().lower() for n in line.split(",")]
                break
    # loadtxt skips '#' lines; the header is the first non-comment line
    data = np.loadtxt(path, delimiter=",", comments="#", ndmin=2, dtype=np.float64, skiprows=_header_line(path))
    return names, data


def _header_line(path):
    """Lines to skip so that loadtxt starts after the header (comments before it included)."""
    with open(path) as f:
        for i, line in enumerate(f):
            if line.strip() and not line.lstrip().startswith("#"):
                return i + 1
    raise SystemExit(f"{path}: no header")


def residuals(p, r, field):
    u = r - p[6:9]
    y0 = p[0] * u[:, 0] + p[1] * u[:, 1] + p[2] * u[:, 2]
    y1 = p[3] * u[:, 1] + p[4] * u[:, 2]
    y2 = p[5] * u[:, 2]
    return np.sqrt(y0 * y0 + y1 * y1 + y2 * y2) - field


def jacobian(p, r, field):
    u = r - p[6:9]
    y0 = p[0] * u[:, 0] + p[1] * u[:, 1] + p[2] * u[:, 2]
    y1 = p[3] * u[:, 1] + p[4] * u[:, 2]
    y2 = p[5] * u[:, 2]
    nrm = np.sqrt(y0 * y0 + y1 * y1 + y2 * y2)
    n0, n1, n2 = y0 / nrm, y1 / nrm, y2 / nrm
    j = np.empty((r.shape[0], 9))
    j[:, 0] = n0 * u[:, 0]
    j[:, 1] = n0 * u[:, 1]
    j[:, 2] = n0 * u[:, 2]
    j[:, 3] = n1 * u[:, 1]
    j[:, 4] = n1 * u[:, 2]
    j[:, 5] = n2 * u[:, 2]
    # d/db = -M^T n
    j[:, 6] = -p[0] * n0
    j[:, 7] = -(p[1] * n0 + p[3] * n1)
    j[:, 8] = -(p[2] * n0 + p[4] * n1 + p[5] * n2)
    return j


def ellipsoid_start(r, field):
    c0 = r.mean(axis=0)
    s0 = np.sqrt(((r - c0) ** 2).sum(axis=1).mean())
    v = (r - c0) / s0
    x, y, z = v[:, 0], v[:, 1], v[:, 2]
    d = np.column_stack([x * x, y * y, z * z, 2 * x * y, 2 * x * z, 2 * y * z, 2 * x, 2 * y, 2 * z, np.ones_like(x)])
    w, vec = np.linalg.eigh(d.T @ d)
    q = vec[:, 0]
    qm = np.array([[q[0], q[3], q[4]], [q[3], q[1], q[5]], [q[4], q[5], q[2]]])
    center = -np.linalg.solve(qm, q[6:9])
    t = center @ qm @ center - q[9]
    shape = qm / t * (field * field / (s0 * s0))
    m = np.linalg.cholesky(shape).T  # upper triangular, shape = M^T M
    b = c0 + center * s0
    return np.array([m[0, 0], m[0, 1], m[0, 2], m[1, 1], m[1, 2], m[2, 2], *b])


def fit(r, field, start):
    p0 = ellipsoid_start(r, field) if start == "ellipsoid" else np.array([1.0, 0, 0, 1.0, 0, 1.0, 0, 0, 0])
    return least_squares(residuals, p0, jac=jacobian, args=(r, field), method="lm", ftol=1e-12, xtol=1e-12, gtol=1e-12)


def blas_info():
    try:
        from threadpoolctl import threadpool_info
        return [{k: i.get(k) for k in ("internal_api", "version", "architecture", "num_threads")} for i in threadpool_info()]
    except ImportError:
        return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("files", nargs="+")
    ap.add_argument("--triad", choices=["g", "h"], default="g")
    ap.add_argument("--field", type=float, default=1.0)
    ap.add_argument("--repeat", type=int, default=0, help="fits per file (default: 200 for < 1000 rows, else 3)")
    ap.add_argument("--start", choices=["ellipsoid", "identity", "both"], default="both")
    a = ap.parse_args()
    starts = ["ellipsoid", "identity"] if a.start == "both" else [a.start]
    for path in a.files:
        t0 = time.perf_counter()
        names, data = read_csv(path)
        parse_s = time.perf_counter() - t0
        cols = [names.index(a.triad + c) for c in "xyz"]
        r = np.ascontiguousarray(data[:, cols])
        n = r.shape[0]
        reps = a.repeat or (200 if n < 1000 else 3)
        for start in starts:
            times, res = [], None
            for _ in range(reps):
                t0 = time.perf_counter()
                res = fit(r, a.field, start)
                times.append(time.perf_counter() - t0)
            e = residuals(res.x, r, a.field)
            print(json.dumps({
                "file": path, "rows": n, "triad": a.triad, "start": start, "method": "lm",
                "parse_s": parse_s, "fit_s_median": statistics.median(times), "fit_s_min": min(times), "repeats": reps,
                "nfev": int(res.nfev), "status": int(res.status), "success": bool(res.success),
                "residual_rms": float(np.sqrt(np.mean(e * e))), "residual_max": float(np.abs(e).max()),
                "params": dict(zip(["m_xx", "m_xy", "m_xz", "m_yy", "m_yz", "m_zz", "b_x", "b_y", "b_z"], map(float, res.x))),
                "numpy": np.__version__, "scipy": __import__("scipy").__version__, "blas": blas_info(),
            }))
            sys.stdout.flush()


if __name__ == "__main__":
    main()
