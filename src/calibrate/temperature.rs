//! Sensor-frame parameters as polynomials in temperature (docs/MODEL.md §6): the
//! well-conditioned coordinate the fit works in, the choice of the order, the set-points,
//! and the coefficients in the reported form `p(T) = Σ_j p_j (T − T_ref)^j`.

use super::sensor_frame::{self, SfFit};
use crate::base::error::{Error, Parameter, Result};
use crate::base::information::Poly;
use crate::base::params::Sensor;
use crate::base::params::SF_NAMES;
use crate::base::tempmodel::TemperatureModel;
use nalgebra::DMatrix;
use serde::Serialize;

/// Temperatures closer than this (°C) are one set-point.
pub const SETPOINT_WIDTH_C: f64 = 2.0;
/// Below this span (°C) of temperatures, no temperature terms are fitted.
pub const MIN_SPAN_C: f64 = 10.0;
/// Highest order fitted.
pub const MAX_ORDER: usize = 3;

/// The coordinate the fit works in, `x = (T − centre)/half-span` ∈ [−1, 1]: its powers
/// stay well conditioned where those of T − T_ref (up to 150³) would not.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Basis {
    pub centre: f64,
    pub half_span: f64,
}

impl Basis {
    /// From the temperatures of the rows.
    pub fn of(temps: &[f64]) -> Self {
        let (lo, hi) = range(temps);
        Basis { centre: 0.5 * (lo + hi), half_span: (0.5 * (hi - lo)).max(1e-9) }
    }
    pub fn x(&self, t: f64) -> f64 {
        (t - self.centre) / self.half_span
    }
    /// The matrix B with `p_j(ΔT basis) = Σ_l B[j][l]·c_l(x basis)`, ΔT = T − `ref_c`:
    /// `x = (ΔT + ref_c − centre)/h`, expanded binomially.
    pub fn to_delta_t(&self, ref_c: f64, order: usize) -> DMatrix<f64> {
        let (a, h) = (ref_c - self.centre, self.half_span);
        DMatrix::from_fn(order + 1, order + 1, |j, l| if l < j { 0.0 } else { binomial(l, j) * a.powi((l - j) as i32) / h.powi(l as i32) })
    }
}

fn binomial(n: usize, k: usize) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

/// Lowest and highest temperature.
pub fn range(temps: &[f64]) -> (f64, f64) {
    temps.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &t| (lo.min(t), hi.max(t)))
}

/// Set-points: rows whose temperatures lie within [`SETPOINT_WIDTH_C`] of the coldest
/// temperature of their set-point, coldest first; each with its mean temperature.
pub fn setpoints(temps: &[f64]) -> Vec<(f64, Vec<usize>)> {
    let mut order: Vec<usize> = (0..temps.len()).collect();
    order.sort_by(|&a, &b| temps[a].total_cmp(&temps[b]));
    let mut out: Vec<(f64, Vec<usize>)> = Vec::new();
    let mut first = f64::NEG_INFINITY;
    for i in order {
        if temps[i] - first > SETPOINT_WIDTH_C || out.is_empty() {
            first = temps[i];
            out.push((0.0, vec![]));
        }
        if let Some(last) = out.last_mut() {
            last.1.push(i);
        }
    }
    for (mean, rows) in &mut out {
        rows.sort_unstable();
        *mean = rows.iter().map(|&i| temps[i]).sum::<f64>() / rows.len() as f64;
    }
    out
}

/// The order fitted and why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OrderChoice {
    pub order: usize,
    pub reason: String,
}

/// z-scores of the highest-order coefficients of a fit (x basis; the highest coefficient
/// maps to the ΔT basis by a pure scale, so its z is the same there).
fn top_z(fit: &SfFit) -> Vec<(f64, &'static str)> {
    let w = fit.order + 1;
    let sigma2 = fit.ssr / fit.dof().max(1.0);
    (0..9)
        .map(|a| (fit.theta[a * w + fit.order] / (sigma2 * fit.jtj_inv[(a * w + fit.order, a * w + fit.order)]).sqrt(), SF_NAMES[a]))
        .collect()
}

fn describe(z: &[(f64, &str)], limit: f64, above: bool) -> String {
    let mut v: Vec<&(f64, &str)> = z.iter().filter(|(x, _)| (x.abs() > limit) == above).collect();
    v.sort_by(|a, b| b.0.abs().total_cmp(&a.0.abs()));
    v.iter().take(if above { 4 } else { 1 }).map(|(x, n)| format!("{n} ({:.1} σ)", x.abs())).collect::<Vec<_>>().join(", ")
}

fn power(j: usize) -> &'static str {
    ["ΔT⁰", "ΔT", "ΔT²", "ΔT³"].get(j).copied().unwrap_or("ΔT^k")
}

/// What the order choice looks at.
pub struct OrderInputs<'a> {
    /// The rows' temperature coordinates.
    pub x: &'a [f64],
    /// The user's order, or `None` for automatic.
    pub requested: Option<usize>,
    /// Number of set-points (temperatures [`SETPOINT_WIDTH_C`] apart).
    pub setpoints: usize,
    /// Highest minus lowest temperature (°C).
    pub span_c: f64,
}

/// Fits the sensor frame with temperature polynomials: the user's order, or automatically
/// — raise the order while some new coefficient exceeds 3 standard errors and the order
/// is below min(3, set-points − 1). Starts from the order-0 fit `fit0`.
pub fn fit_order(r: &[[f64; 3]], field: f64, sensor: Sensor, fit0: SfFit, o: &OrderInputs) -> Result<(SfFit, OrderChoice)> {
    let OrderInputs { x, requested, setpoints, span_c } = *o;
    let most = MAX_ORDER.min(setpoints.saturating_sub(1));
    let refit = |order: usize, from: &SfFit| {
        let w_from = from.order + 1;
        let start: Vec<f64> = (0..9 * (order + 1))
            .map(|i| {
                let (a, j) = (i / (order + 1), i % (order + 1));
                if j < w_from {
                    from.theta[a * w_from + j]
                } else {
                    0.0
                }
            })
            .collect();
        sensor_frame::fit(r, Poly { order, x: Some(x) }, field, sensor, Some(&start))
    };
    if let Some(k) = requested {
        if k > MAX_ORDER {
            return Err(Error::input(Parameter::TemperatureOrder, format!("must be 0 to {MAX_ORDER}, got {k}")));
        }
        if k > 0 && k > most.max(setpoints.saturating_sub(1)) {
            return Err(Error::input(
                Parameter::TemperatureOrder,
                format!("order {k} needs at least {} distinct temperatures ({SETPOINT_WIDTH_C} °C apart); the file has {setpoints}", k + 1),
            ));
        }
        let fit = if k == 0 { fit0 } else { refit(k, &fit0)? };
        return Ok((fit, OrderChoice { order: k, reason: format!("order {k} as requested") }));
    }
    if span_c < MIN_SPAN_C {
        let reason = format!("the temperatures span {span_c:.1} °C (less than {MIN_SPAN_C} °C): order 0, no temperature terms");
        return Ok((fit0, OrderChoice { order: 0, reason }));
    }
    let mut best = fit0;
    let mut why: Vec<String> = Vec::new();
    while best.order < most {
        let next = refit(best.order + 1, &best)?;
        let z = top_z(&next);
        let k = next.order;
        if z.iter().any(|(v, _)| v.abs() > 3.0) {
            why.push(format!("the {} coefficients of {} exceed 3 standard errors", power(k), describe(&z, 3.0, true)));
            best = next;
        } else {
            why.push(format!("no {} coefficient does (largest {})", power(k), describe(&z, 3.0, false)));
            break;
        }
    }
    if best.order == most && most < MAX_ORDER {
        why.push(format!("{setpoints} set-points allow order {most} at most"));
    }
    let reason = if why.is_empty() {
        format!("order 0: {setpoints} set-point(s) allow no temperature terms")
    } else {
        format!("order {}: {}", best.order, why.join("; "))
    };
    let order = best.order;
    Ok((best, OrderChoice { order, reason }))
}

/// A triad's temperature model in the reported form (docs/FORMATS.md).
#[derive(Debug, Clone, Serialize, serde::Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct TemperatureReport {
    pub ref_c: f64,
    pub order: usize,
    #[serde(default)]
    pub order_reason: String,
    pub range_c: [f64; 2],
    /// `{m_xx: [p_0, p_1, …], …, b_z: […]}`, per °C^j.
    pub coefficients: std::collections::BTreeMap<String, Vec<f64>>,
    #[serde(default)]
    pub std_err: std::collections::BTreeMap<String, Vec<Option<f64>>>,
    /// Set-points with orientations enough for their own sensor-frame fit.
    #[serde(default)]
    pub setpoints: Vec<Setpoint>,
    /// Each parameter over the calibrated range with its standard error, for the plots.
    #[serde(default)]
    pub curves: Vec<Curve>,
}

/// One parameter's polynomial over the calibrated range.
#[derive(Debug, Clone, Serialize, serde::Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Curve {
    pub name: String,
    pub temp_c: Vec<f64>,
    pub value: Vec<f64>,
    /// Standard error of the value at each temperature (from the coefficients' covariance).
    pub std_err: Vec<f64>,
}

/// Points per curve.
const CURVE_POINTS: usize = 41;

/// The nine parameters' polynomials over `range_c`, with `√(πᵀ·Σ·π)` as their standard
/// error, π the powers of ΔT; `coef` and `cov` in the reported (ΔT) basis.
pub fn curves(coef: &nalgebra::DVector<f64>, cov: &DMatrix<f64>, ref_c: f64, range_c: [f64; 2], order: usize) -> Vec<Curve> {
    let w = order + 1;
    let temps: Vec<f64> =
        (0..CURVE_POINTS).map(|i| range_c[0] + (range_c[1] - range_c[0]) * i as f64 / (CURVE_POINTS - 1) as f64).collect();
    SF_NAMES
        .iter()
        .enumerate()
        .map(|(a, name)| {
            let at = |t: f64| -> (f64, f64) {
                let pw: Vec<f64> = (0..w).map(|j| (t - ref_c).powi(j as i32)).collect();
                let v = (0..w).map(|j| coef[a * w + j] * pw[j]).sum();
                let var: f64 =
                    (0..w).flat_map(|j| (0..w).map(move |l| (j, l))).map(|(j, l)| pw[j] * cov[(a * w + j, a * w + l)] * pw[l]).sum();
                (v, var.max(0.0).sqrt())
            };
            let (value, std_err) = temps.iter().map(|&t| at(t)).unzip();
            Curve { name: name.to_string(), temp_c: temps.clone(), value, std_err }
        })
        .collect()
}

impl TemperatureReport {
    /// The model as a calibration file carries it (what `apply` corrects with).
    pub fn model(&self) -> TemperatureModel {
        let get = |a: usize| self.coefficients.get(SF_NAMES[a]).cloned().unwrap_or_default();
        TemperatureModel {
            ref_c: self.ref_c,
            order: self.order,
            range_c: self.range_c,
            coefficients: std::array::from_fn(get),
            std_err: std::array::from_fn(|a| self.std_err.get(SF_NAMES[a]).cloned().unwrap_or_default()),
        }
    }
}

/// One set-point fitted alone: the points the polynomials should pass through.
#[derive(Debug, Clone, Serialize, serde::Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Setpoint {
    pub temp_c: f64,
    pub rows: usize,
    pub m: std::collections::BTreeMap<String, f64>,
    pub bias: [f64; 3],
    pub std_err: std::collections::BTreeMap<String, Option<f64>>,
}

/// The linear map from the fit's coefficients (x basis, [`Poly`] order) to the reported
/// ones (ΔT basis, same order): block diagonal, one B per parameter.
pub fn coefficient_map(basis: &Basis, ref_c: f64, order: usize) -> DMatrix<f64> {
    let b = basis.to_delta_t(ref_c, order);
    let w = order + 1;
    let mut t = DMatrix::zeros(9 * w, 9 * w);
    for a in 0..9 {
        t.view_mut((a * w, a * w), (w, w)).copy_from(&b);
    }
    t
}

/// Each set-point fitted alone (order 0), where its orientations allow it; standard errors
/// from the whole calibration's pooled noise `sigma2_field` (field units). At most 50.
pub fn setpoint_fits(raw: &[[f64; 3]], setpoints: &[(f64, Vec<usize>)], field: f64, sensor: Sensor, sigma2_field: f64) -> Vec<Setpoint> {
    let mut out = Vec::new();
    for (temp_c, rows) in setpoints.iter().take(50) {
        let r: Vec<[f64; 3]> = rows.iter().map(|&i| raw[i]).collect();
        let Ok(fit) = sensor_frame::fit(&r, Poly { order: 0, x: None }, field, sensor, None) else { continue };
        let se = |k: usize| Some((sigma2_field * fit.jtj_inv[(k, k)]).sqrt()).filter(|v| v.is_finite());
        out.push(Setpoint {
            temp_c: *temp_c,
            rows: rows.len(),
            m: crate::base::params::M_NAMES.iter().enumerate().map(|(k, n)| (n.to_string(), fit.theta[k])).collect(),
            bias: [fit.theta[6], fit.theta[7], fit.theta[8]],
            std_err: SF_NAMES.iter().enumerate().map(|(k, n)| (n.to_string(), se(k))).collect(),
        });
    }
    out
}
