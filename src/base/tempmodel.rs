//! A triad's sensor-frame parameters as polynomials in temperature (docs/MODEL.md §6),
//! as a calibration file carries them: `p(T) = Σ_j p_j (T − T_ref)^j`, the angles constant.

/// Sensor-frame parameters as polynomials in temperature.
#[derive(Debug, Clone, PartialEq)]
pub struct TemperatureModel {
    /// T_ref (°C).
    pub ref_c: f64,
    pub order: usize,
    /// Temperatures the model was fitted over (°C).
    pub range_c: [f64; 2],
    /// Per sensor-frame parameter ([`SF_NAMES`](crate::base::params::SF_NAMES) order): p_0, p_1, … (per °C^j).
    pub coefficients: [Vec<f64>; 9],
    /// Standard errors of the coefficients, same shape; `None` where not given.
    pub std_err: [Vec<Option<f64>>; 9],
}

impl TemperatureModel {
    /// The nine sensor-frame parameters at `t_c` (Horner).
    pub fn sf_at(&self, t_c: f64) -> [f64; 9] {
        let dt = t_c - self.ref_c;
        std::array::from_fn(|k| self.coefficients[k].iter().rev().fold(0.0, |acc, p| acc * dt + p))
    }
    /// Whether `t_c` is inside the fitted range.
    pub fn contains(&self, t_c: f64) -> bool {
        (self.range_c[0]..=self.range_c[1]).contains(&t_c)
    }
}
