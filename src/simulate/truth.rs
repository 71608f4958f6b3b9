//! A simulated triad: its forward model, `raw = K·Q_sᵀ·v_B + b + n` (docs/MODEL.md §2),
//! and the calibration that inverts it.

use crate::base::geometry::{rx, ry, rz};
use crate::base::model::TriadCal;
use crate::base::rng::Rng;
use crate::base::tempmodel::TemperatureModel;
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// Sizes (1σ) of the random errors of a simulated triad, in field units / radians.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
pub struct ErrorSizes {
    pub scale: f64,
    pub nonorthogonality: f64,
    pub mounting_rad: f64,
    pub bias: f64,
}

impl Default for ErrorSizes {
    fn default() -> Self {
        ErrorSizes { scale: 0.02, nonorthogonality: 0.01, mounting_rad: 1f64.to_radians(), bias: 0.02 }
    }
}

/// One simulated triad: its forward model and the calibration that inverts it.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct TriadTruth {
    /// `K·Q_sᵀ` (row-major), the forward sensitivity matrix.
    pub forward: [[f64; 3]; 3],
    pub bias: [f64; 3],
    pub noise: f64,
    pub field: f64,
    /// The exact calibration (A = R·M), angles in degrees in `*_deg`.
    pub m: [f64; 6],
    pub phi_deg: f64,
    pub theta_deg: f64,
    pub psi_deg: f64,
    /// How the calibration moves with temperature, if it does.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub temperature: Option<TempTruth>,
    #[serde(skip)]
    pub cal: TriadCal,
}

/// Sizes (1σ) of a simulated triad's temperature coefficients: per °C for the linear term,
/// each higher power `curvature` per °C smaller than the one before (docs/MODEL.md §6).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
#[serde(default)]
pub struct TempCo {
    /// m_xx, m_yy, m_zz (relative, per °C).
    pub scale: f64,
    /// m_xy, m_xz, m_yz (per °C).
    pub misalignment: f64,
    /// Biases, as a fraction of the field per °C.
    pub bias: f64,
    pub order: usize,
    /// Ratio of the coefficient of ΔT^(j+1) to that of ΔT^j (per °C).
    pub curvature: f64,
}

impl Default for TempCo {
    fn default() -> Self {
        TempCo { scale: 1e-4, misalignment: 2e-5, bias: 5e-5, order: 2, curvature: 5e-3 }
    }
}

/// The calibration of a simulated triad as polynomials in ΔT = T − `ref_c`: the nine
/// sensor-frame parameters move, the angles do not.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct TempTruth {
    pub ref_c: f64,
    pub order: usize,
    /// `{m_xx: [p_0, p_1, …], …}` per °C^j, as the calibration report gives them.
    pub coefficients: std::collections::BTreeMap<&'static str, Vec<f64>>,
    #[serde(skip)]
    pub model: TemperatureModel,
}

impl TriadTruth {
    /// A random triad from `rng` (scale, non-orthogonality, mounting, bias).
    pub fn random(rng: &mut Rng, sizes: &ErrorSizes, noise: f64, field: f64) -> Self {
        let mut k = Matrix3::identity();
        for i in 0..3 {
            k[(i, i)] += sizes.scale * rng.normal();
            for j in 0..3 {
                if i != j {
                    k[(i, j)] = sizes.nonorthogonality * rng.normal();
                }
            }
        }
        let q = rz(sizes.mounting_rad * rng.normal()) * ry(sizes.mounting_rad * rng.normal()) * rx(sizes.mounting_rad * rng.normal());
        let b = [0; 3].map(|_| sizes.bias * field * rng.normal());
        Self::new(k * q.transpose(), b, noise, field)
    }
    /// A triad from its forward matrix (`raw = F·v + b + n`).
    pub fn new(forward: Matrix3<f64>, bias: [f64; 3], noise: f64, field: f64) -> Self {
        // c = A(raw − b) with A = F⁻¹·field-scaling: readings of a field of modulus `field`
        let a = forward.try_inverse().unwrap_or_else(Matrix3::identity);
        let cal = TriadCal::from_matrix(&a, bias).unwrap_or_default();
        TriadTruth {
            forward: std::array::from_fn(|i| std::array::from_fn(|j| forward[(i, j)])),
            bias,
            noise,
            field,
            m: cal.m,
            phi_deg: cal.phi.to_degrees(),
            theta_deg: cal.theta.to_degrees(),
            psi_deg: cal.psi.to_degrees(),
            temperature: None,
            cal,
        }
    }
    /// The same triad with random temperature coefficients (its calibration at `ref_c`
    /// unchanged).
    pub fn with_temperature(mut self, rng: &mut Rng, co: &TempCo, ref_c: f64) -> Self {
        let sf = self.cal.sf();
        let order = co.order.min(3);
        let size = |a: usize| match a {
            0 | 3 | 5 => co.scale * sf[a],
            1 | 2 | 4 => co.misalignment,
            _ => co.bias * self.field,
        };
        let coef: [[f64; 4]; 9] = std::array::from_fn(|a| {
            std::array::from_fn(|j| match j {
                0 => sf[a],
                j if j <= order => size(a) * co.curvature.powi(j as i32 - 1) * rng.normal(),
                _ => 0.0,
            })
        });
        let names = crate::base::params::SF_NAMES;
        let coefficients = names.iter().enumerate().map(|(a, n)| (*n, coef[a][..=order].to_vec())).collect();
        let model = TemperatureModel {
            ref_c,
            order,
            range_c: [f64::NEG_INFINITY, f64::INFINITY],
            coefficients: std::array::from_fn(|a| coef[a][..=order].to_vec()),
            std_err: std::array::from_fn(|_| vec![None; order + 1]),
        };
        self.temperature = Some(TempTruth { ref_c, order, coefficients, model });
        self
    }
    /// The calibration at `t` °C (the only one without a temperature model).
    pub fn cal_at(&self, t: Option<f64>) -> TriadCal {
        match (&self.temperature, t) {
            (Some(tt), Some(t)) => TriadCal::from_sf(&tt.model.sf_at(t)).with_angles(&self.cal),
            _ => self.cal,
        }
    }
    /// A raw reading at `t` °C: with a temperature model, `raw = A(T)⁻¹·F·v + b(T) + n`.
    pub fn read_at(&self, v: &Vector3<f64>, t: Option<f64>, rng: &mut Rng) -> [f64; 3] {
        let x = self.read_exact_at(v, t);
        std::array::from_fn(|i| x[i] + self.noise * rng.normal())
    }
    /// The noise-free reading at `t` °C.
    pub fn read_exact_at(&self, v: &Vector3<f64>, t: Option<f64>) -> [f64; 3] {
        if self.temperature.is_none() || t.is_none() {
            return self.read_exact(v);
        }
        let c = self.cal_at(t);
        let a = c.a_matrix().try_inverse().unwrap_or_else(Matrix3::identity);
        let x = a * (v * self.field) + Vector3::from(c.b);
        [x.x, x.y, x.z]
    }
    /// A raw reading of the body-frame unit field `v` (scaled by `field`).
    pub fn read(&self, v: &Vector3<f64>, rng: &mut Rng) -> [f64; 3] {
        let x = self.read_exact(v);
        std::array::from_fn(|i| x[i] + self.noise * rng.normal())
    }
    /// The noise-free reading.
    pub fn read_exact(&self, v: &Vector3<f64>) -> [f64; 3] {
        let f = Matrix3::from_fn(|i, j| self.forward[i][j]);
        let x = f * (v * self.field);
        std::array::from_fn(|i| x[i] + self.bias[i])
    }
}
