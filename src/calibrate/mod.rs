//! The three-step body-frame calibration (SPEC 3) and its quality report.
//!
//! 1. [`sensor_frame`]: scale factors, misalignments and biases from the field modulus;
//! 2. [`z_align`]: φ, θ from roll groups;
//! 3. [`x_align`]: ψ from tool faces (needs table angles).
//!
//! Without table angles only step 1 runs, plus step 2 where a `group` column marks
//! rolls, plus, with both triads, a relative alignment of the magnetometer to the
//! accelerometer that makes the dip (24) as constant as possible.

pub mod quality;
pub mod sensor_frame;
pub mod uncertainty;
pub mod x_align;
pub mod z_align;

use crate::csv::{AxisMap, Samples};
use crate::error::{Error, Result};
use crate::geometry::{dip, toolface, zyx_angles, Orientation};
use crate::model::{gradient, x_align as rot_z, z_align as rot_zy, TriadCal, SF_NAMES};
use nalgebra::{Matrix3, SMatrix, Vector3};
use serde::Serialize;
use std::collections::BTreeMap;
use z_align::RollGroup;

/// Calibration options (SPEC 5 `drillcal calibrate`).
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(default)]
pub struct Options {
    /// The user's dip (degrees); if none, the mean of (24) over the rows.
    pub dip_deg: Option<f64>,
    /// Field moduli F (1 = normalized).
    pub g: f64,
    pub h: f64,
    pub g_axes: Option<String>,
    pub h_axes: Option<String>,
    /// Include the corrected CSV in the result.
    pub corrected_csv: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options { dip_deg: None, g: 1.0, h: 1.0, g_axes: None, h_axes: None, corrected_csv: false }
    }
}

/// One triad's calibration (SPEC 5 JSON keys).
#[derive(Debug, Clone, Serialize)]
pub struct TriadReport {
    pub bias: [f64; 3],
    pub m: BTreeMap<&'static str, f64>,
    pub phi_deg: f64,
    pub theta_deg: f64,
    pub psi_deg: f64,
    /// A = R·M, row-major.
    pub matrix: [[f64; 3]; 3],
    /// Standard errors (field units; angles in degrees as `phi_deg` …); null where not estimated.
    pub std_err: BTreeMap<&'static str, Option<f64>>,
    pub residual_rms: f64,
    pub residual_max: f64,
    /// Residual RMS in the raw units of the readings (field units × mean |raw − b| / F).
    pub residual_rms_raw: f64,
    /// Condition number of JᵀJ (SPEC 3; depends on the units of the readings).
    pub condition_number: f64,
    /// Condition number of JᵀJ with unit-diagonal scaling (unit-free).
    pub condition_number_scaled: f64,
    pub unobservable: Vec<String>,
    pub field: f64,
    /// Reading noise per component implied by the residuals (raw units).
    pub noise_estimate: f64,
    /// Degrees of freedom of the noise estimate (residuals of all steps that ran).
    pub noise_dof: f64,
    pub iterations: usize,
    pub termination: sensor_frame::Termination,
    /// Axis mapping applied to the raw columns.
    pub axes: String,
    #[serde(skip)]
    pub cal: TriadCal,
    #[serde(skip)]
    pub covariance: Option<uncertainty::Mat12>,
    /// Covariance for unit reading noise (raw units), the Fisher-information part.
    #[serde(skip)]
    pub unit_covariance: Option<uncertainty::Mat12>,
}

/// Relative alignment of the magnetometer to the accelerometer (no table angles).
#[derive(Debug, Clone, Serialize)]
pub struct Relative {
    /// (φ, θ, ψ) of the extra rotation applied to the magnetometer, degrees.
    pub rotation_deg: [f64; 3],
    pub dip_std_before_deg: f64,
    pub dip_std_after_deg: f64,
}

/// The result of `drillcal calibrate`.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    pub accelerometer: Option<TriadReport>,
    pub magnetometer: Option<TriadReport>,
    pub steps_run: Vec<&'static str>,
    pub warnings: Vec<String>,
    pub dip_used_deg: Option<f64>,
    pub dip_source: &'static str,
    pub has_angles: bool,
    pub rows: usize,
    pub relative_alignment: Option<Relative>,
    pub quality: quality::Quality,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub corrected_csv: Option<String>,
}

/// Expected unit body fields per row from the table angles, computed once per distinct
/// orientation (a run repeats few orientations; rows index into the distinct list).
pub struct Expected {
    index: Vec<u32>,
    g: Vec<Vector3<f64>>,
    h: Vec<Option<Vector3<f64>>>,
}

impl Expected {
    fn new(angles: &[[f64; 3]], dip_deg: Option<f64>) -> Self {
        let mut map: std::collections::HashMap<[u64; 3], u32> = std::collections::HashMap::new();
        let mut e = Expected { index: Vec::with_capacity(angles.len()), g: vec![], h: vec![] };
        for a in angles {
            let key = a.map(f64::to_bits);
            let k = *map.entry(key).or_insert_with(|| {
                let o = Orientation::new(a[0], a[1], a[2]);
                e.g.push(o.gravity());
                e.h.push(dip_deg.map(|d| o.field(d)));
                (e.g.len() - 1) as u32
            });
            e.index.push(k);
        }
        e
    }
    /// Expected unit gravity at row `i`.
    pub fn g(&self, i: usize) -> Vector3<f64> {
        self.g[self.index[i] as usize]
    }
    /// Expected unit Earth field at row `i` (needs the dip).
    pub fn h(&self, i: usize) -> Option<Vector3<f64>> {
        self.h[self.index[i] as usize]
    }
    fn of(&self, sensor: &str, i: usize) -> Option<Vector3<f64>> {
        if sensor == "accelerometer" { Some(self.g(i)) } else { self.h(i) }
    }
}

struct Triad {
    name: &'static str,
    raw: Vec<[f64; 3]>,
    field: f64,
    axes: AxisMap,
    sf: sensor_frame::SfFit,
    cal: TriadCal,
    za_ok: bool,
    xa: Option<(Vec<usize>, Vec<f64>)>,
    unobservable: Vec<String>,
}

fn mapped(raw: &Option<Vec<[f64; 3]>>, axes: &Option<String>, what: &str) -> Result<Option<(Vec<[f64; 3]>, AxisMap)>> {
    let map = match axes {
        Some(t) if !t.trim().is_empty() => AxisMap::parse(t, what)?,
        _ => AxisMap::IDENTITY,
    };
    Ok(raw.as_ref().map(|r| (r.iter().map(|x| map.apply(x)).collect(), map)))
}

fn check_field(f: f64, what: &str) -> Result<()> {
    if !(f.is_finite() && f > 0.0) {
        return Err(Error::input(what, format!("the field modulus must be a finite number > 0, got {f}")));
    }
    Ok(())
}

/// Parses CSV text and calibrates it.
pub fn calibrate_csv(text: &str, o: &Options) -> Result<Report> {
    calibrate(&crate::csv::parse(text)?, o)
}

fn ortho_all(t: &Triad) -> Vec<Vector3<f64>> {
    t.raw.iter().map(|r| Vector3::from(crate::model::ortho(&t.sf.p, r))).collect()
}

fn rotate(c: &[Vector3<f64>], phi: f64, theta: f64, psi: f64) -> Vec<Vector3<f64>> {
    c.iter().map(|v| Vector3::from(rot_z(psi, &rot_zy(phi, theta, &[v.x, v.y, v.z])))).collect()
}


/// Streaming mean and sample standard deviation (Welford: no cancellation).
#[derive(Default, Clone, Copy)]
pub(crate) struct Welford {
    pub n: f64,
    pub mean: f64,
    m2: f64,
}

impl Welford {
    pub fn add(&mut self, x: f64) {
        self.n += 1.0;
        let d = x - self.mean;
        self.mean += d / self.n;
        self.m2 += d * (x - self.mean);
    }
    pub fn std(&self) -> f64 {
        if self.n > 1.0 { (self.m2.max(0.0) / (self.n - 1.0)).sqrt() } else { 0.0 }
    }
}

/// Mean and standard deviation of the dip (24) over the rows (every `stride`-th if given).
fn dip_stats(g: &[Vector3<f64>], h: &[Vector3<f64>], stride: Option<usize>) -> (f64, f64) {
    let mut w = Welford::default();
    for i in (0..g.len().min(h.len())).step_by(stride.unwrap_or(1).max(1)) {
        w.add(dip(&g[i], &h[i]).to_degrees());
    }
    if w.n == 0.0 { (f64::NAN, f64::NAN) } else { (w.mean, w.std()) }
}

/// Mean and standard deviation.
pub fn mean_std(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    if x.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let m = x.iter().sum::<f64>() / n;
    let v = if x.len() > 1 { x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1.0) } else { 0.0 };
    (m, v.sqrt())
}

/// The signed axis permutation of the magnetometer (relative to the accelerometer's
/// axes) that makes the dip most constant; the sign of the dip is taken from the
/// user's dip if given, else the mapping keeps the magnetometer's handedness.
fn best_relative_mapping(g: &[Vector3<f64>], h: &[Vector3<f64>], user_dip: Option<f64>) -> (AxisMap, f64, f64) {
    let mut best = (AxisMap::IDENTITY, f64::INFINITY, 0.0);
    let stride = g.len().div_ceil(4096).max(1); // a spread needs no more than ~4096 rows
    for m in AxisMap::all() {
        let p = m.matrix();
        let want_det = 1.0;
        if user_dip.is_none() && (p.determinant() - want_det).abs() > 0.5 {
            continue;
        }
        let hh: Vec<Vector3<f64>> = h.iter().step_by(stride).map(|v| p * v).collect();
        let gg: Vec<Vector3<f64>> = g.iter().step_by(stride).copied().collect();
        let (mean, std) = dip_stats(&gg, &hh, None);
        if let Some(d) = user_dip {
            if d != 0.0 && mean.signum() != d.signum() {
                continue;
            }
        }
        if std < best.1 {
            best = (m, std, mean);
        }
    }
    best
}

/// Calibrates parsed samples.
pub fn calibrate(s: &Samples, o: &Options) -> Result<Report> {
    check_field(o.g, "g")?;
    check_field(o.h, "h")?;
    if let Some(d) = o.dip_deg {
        crate::profile::check_dip(d)?;
    }
    let mut warnings: Vec<String> = Vec::new();
    let mut steps: Vec<&'static str> = Vec::new();
    let n = s.len();
    let mut triads: Vec<Triad> = Vec::new();
    let inputs = [
        ("accelerometer", mapped(&s.g, &o.g_axes, "g-axes")?, o.g),
        ("magnetometer", mapped(&s.h, &o.h_axes, "h-axes")?, o.h),
    ];
    for (name, input, field) in inputs {
        let Some((raw, axes)) = input else { continue };
        let sf = sensor_frame::fit(&raw, field, name)?;
        let cal = TriadCal::from_sf(&sf.p);
        triads.push(Triad { name, raw, field, axes, sf, cal, za_ok: false, xa: None, unobservable: vec![] });
    }
    steps.push("sf");
    let groups: Vec<RollGroup> = z_align::roll_groups(s)?;
    let angles = s.angles.as_ref();
    let ortho: Vec<Vec<Vector3<f64>>> = triads.iter().map(ortho_all).collect();
    let both = triads.len() == 2;
    // dip: the user's, else the mean of (24) on the ortho-normalized readings
    let mut dip_source = "user";
    let mut dip_used = o.dip_deg;
    if dip_used.is_none() && both {
        dip_used = Some(dip_stats(&ortho[0], &ortho[1], None).0);
        dip_source = "mean of (24) over the rows";
    }
    let expected: Option<Expected> = angles.map(|a| Expected::new(a, dip_used));
    // step 2
    if !groups.is_empty() {
        for (t, c) in triads.iter_mut().zip(&ortho) {
            let expected: Option<Vec<f64>> = expected.as_ref().and_then(|x| (0..n).map(|i| x.of(t.name, i).map(|v| v.z)).collect());
            match z_align::solve(c, &groups, expected.as_deref(), t.name) {
                Ok((phi, theta, u)) => {
                    t.cal.phi = phi;
                    t.cal.theta = theta;
                    t.za_ok = true;
                    let tilt = u.z.clamp(-1.0, 1.0).acos().to_degrees();
                    if tilt > 30.0 {
                        warnings.push(format!(
                            "{}: the roll axis is {tilt:.1}° from the triad's z axis; the roll (tool) axis must be body z — check the axis mapping (--{}-axes)",
                            t.name,
                            &t.name[..1].replace('a', "g").replace('m', "h")
                        ));
                    }
                }
                Err(Error::Unobservable { parameters, reason, .. }) => {
                    warnings.push(format!("{}: Z-axis alignment skipped: {reason}", t.name));
                    t.unobservable.extend(parameters);
                }
                Err(e) => return Err(e),
            }
        }
        if triads.iter().any(|t| t.za_ok) {
            steps.push("za");
        }
    }
    // step 3 (table angles)
    if let Some(x) = &expected {
        for (t, c) in triads.iter_mut().zip(&ortho) {
            let tf: Vec<f64> = match t.name {
                "accelerometer" => (0..n).map(|i| toolface(&x.g(i))).collect(),
                _ => match dip_used {
                    Some(_) => (0..n).map(|i| x.h(i).map_or(0.0, |h| toolface(&h))).collect(),
                    None => {
                        warnings.push("magnetometer: X-axis alignment needs the dip: give --dip".into());
                        t.unobservable.push("psi".into());
                        continue;
                    }
                },
            };
            let cz = rotate(c, t.cal.phi, t.cal.theta, 0.0);
            match x_align::solve(&cz, &tf) {
                Some((psi, used)) => {
                    t.cal.psi = psi;
                    t.xa = Some((used, tf));
                }
                None => {
                    warnings.push(format!("{}: X-axis alignment skipped: fewer than 2 rows with the field off the roll axis", t.name));
                    t.unobservable.push("psi".into());
                }
            }
        }
        if triads.iter().any(|t| t.xa.is_some()) {
            steps.push("xa");
        }
    }
    let mut relative = None;
    let corrected_now = |t: &Triad| -> Vec<Vector3<f64>> {
        let f = t.cal.corrector();
        t.raw.iter().map(|r| f(&Vector3::from(*r))).collect()
    };
    if both {
        let (cg, ch) = (corrected_now(&triads[0]), corrected_now(&triads[1]));
        let (mean, std) = dip_stats(&cg, &ch, None);
        let reversed = o.dip_deg.is_some_and(|d| d != 0.0 && mean.signum() != d.signum() && std <= 5.0);
        if std > 5.0 || reversed {
            // the mapping search works on the sensor-frame output, before any rotation
            let (map, std_best, mean_best) = best_relative_mapping(&ortho[0], &ortho[1], o.dip_deg);
            if std > 5.0 && std_best < 0.5 * std {
                warnings.push(format!(
                    "the dip spread is {std:.1}° (std over {n} rows, mean {mean:.1}°): the two triads do not share axes. Mapping the magnetometer by {map} relative to the accelerometer's axes (as given) makes the dip {mean_best:.2}° ± {std_best:.2}°; set --h-axes (and --g-axes so the roll axis is z) accordingly"
                ));
            }
            if reversed {
                warnings.push(format!(
                    "the mean dip {mean:.2}° has the opposite sign of the given dip {}°: one triad is reversed (left-handed or mirrored). Mapping the magnetometer by {map} gives {mean_best:.2}°",
                    o.dip_deg.unwrap_or(0.0)
                ));
            }
        }
        if expected.is_none() && std <= 5.0 {
            let rel = relative_alignment(&cg, &ch, triads[0].za_ok && triads[1].za_ok);
            if rel.dip_std_after_deg < rel.dip_std_before_deg {
                let r = [rel.rotation_deg[0].to_radians(), rel.rotation_deg[1].to_radians(), rel.rotation_deg[2].to_radians()];
                let rm = crate::geometry::rz(r[2]) * crate::geometry::ry(r[1]) * crate::geometry::rx(r[0]);
                let total = rm * triads[1].cal.r_matrix();
                let (phi, theta, psi) = zyx_angles(&total);
                triads[1].cal.phi = phi;
                triads[1].cal.theta = theta;
                triads[1].cal.psi = psi;
                steps.push("relative");
                relative = Some(rel);
            }
        }
    }
    // handedness / axis check against the table (SPEC 5)
    if let Some(x) = &expected {
        for (t, c) in triads.iter().zip(&ortho) {
            if x.of(t.name, 0).is_some() {
                if let Some(w) = axis_check(t.name, c, |i| x.of(t.name, i).unwrap_or_else(Vector3::zeros), &t.axes) {
                    warnings.push(w);
                }
            }
        }
    }
    // uncertainty and reports
    let mut reports: Vec<TriadReport> = Vec::new();
    for t in &triads {
        let st = uncertainty::Steps {
            raw: &t.raw,
            field: t.field,
            p: t.sf.p,
            jtj_inv: t.sf.jtj_inv,
            za: if t.za_ok { Some((&groups, t.cal.phi, t.cal.theta)) } else { None },
            xa: t.xa.as_ref().map(|(u, tf)| (u.as_slice(), tf.as_slice(), t.cal.psi)),
        };
        let an = uncertainty::analyze(&st);
        let (sigma2_raw, noise_dof) = (an.sigma2, an.dof);
        let cov = an.unit_cov * sigma2_raw;
        // SPEC 3: σ̂²(JᵀJ)⁻¹, with σ̂² in field units from the pooled reading noise
        let sigma2_field = sigma2_raw * t.sf.d2_mean;
        let sf_err: [f64; 9] = std::array::from_fn(|k| (sigma2_field * t.sf.jtj_inv[(k, k)]).sqrt());
        let mut std_err = BTreeMap::new();
        for k in 0..9 {
            std_err.insert(SF_NAMES[k], finite(sf_err[k]));
        }
        let ang = |k: usize, on: bool| if on { finite(cov[(k, k)].sqrt().to_degrees()) } else { None };
        std_err.insert("phi_deg", ang(9, t.za_ok));
        std_err.insert("theta_deg", ang(10, t.za_ok));
        std_err.insert("psi_deg", ang(11, t.xa.is_some()));
        let a = t.cal.a_matrix();
        reports.push(TriadReport {
            bias: t.cal.b,
            m: ["m_xx", "m_xy", "m_xz", "m_yy", "m_yz", "m_zz"].into_iter().zip(t.cal.m).collect(),
            phi_deg: t.cal.phi.to_degrees(),
            theta_deg: t.cal.theta.to_degrees(),
            psi_deg: t.cal.psi.to_degrees(),
            matrix: std::array::from_fn(|i| std::array::from_fn(|j| a[(i, j)])),
            std_err,
            residual_rms: t.sf.residual_rms,
            residual_max: t.sf.residual_max,
            residual_rms_raw: t.sf.residual_rms * t.raw.iter().map(|r| (Vector3::from(*r) - Vector3::from(t.cal.b)).norm()).sum::<f64>() / (n as f64 * t.field),
            condition_number: t.sf.condition_number,
            condition_number_scaled: t.sf.condition_number_scaled,
            unobservable: t.unobservable.clone(),
            field: t.field,
            noise_estimate: sigma2_raw.sqrt(),
            noise_dof,
            iterations: t.sf.iterations,
            termination: t.sf.termination,
            axes: t.axes.to_string(),
            cal: t.cal,
            covariance: Some(cov),
            unit_covariance: Some(an.unit_cov),
        });
        if !t.sf.weak.is_empty() {
            warnings.push(format!(
                "{}: nearly unobservable: {} (scaled condition number {:.1e}): the orientations barely separate these parameters; their standard errors are large and the fit may be unreliable",
                t.name,
                t.sf.weak.join(", "),
                t.sf.condition_number_scaled
            ));
        }
        if t.sf.termination == sensor_frame::Termination::MaxIterations {
            warnings.push(format!("{}: the sensor-frame solver stopped at its iteration limit", t.name));
        }
        if n == 9 {
            warnings.push(format!("{}: 9 rows for 9 parameters: no degrees of freedom, standard errors unavailable", t.name));
        }
    }
    let find = |name: &str| triads.iter().position(|t| t.name == name);
    let (gi, hi) = (find("accelerometer"), find("magnetometer"));
    let q = quality::Quality::new(quality::Inputs {
        samples: s,
        g: gi.map(|i| (&triads[i].raw[..], &reports[i].cal, triads[i].field)),
        h: hi.map(|i| (&triads[i].raw[..], &reports[i].cal, triads[i].field)),
        expected: expected.as_ref(),
        dip_deg: dip_used,
        groups: &groups,
    });
    let corrected_csv = if o.corrected_csv {
        let tr = |k: Option<usize>| k.map(|i| (&triads[i].raw[..], &reports[i].cal, triads[i].field));
        Some(quality::corrected_csv(s, tr(gi), tr(hi)))
    } else {
        None
    };
    if q.rows_stride > 1 {
        warnings.push(format!("{n} rows: the per-row quality figures list every {}-th row; the summary uses all rows", q.rows_stride));
    }
    if dip_source != "user" && expected.is_none() {
        dip_used = q.dip_mean_deg; // nothing used the estimate: report the final mean of (24)
    }
    let mut it = reports.into_iter();
    let (acc, mag) = match (gi, hi) {
        (Some(_), Some(_)) => (it.next(), it.next()),
        (Some(_), None) => (it.next(), None),
        _ => (None, it.next()),
    };
    if !s.ignored_columns.is_empty() {
        warnings.push(format!("columns kept and ignored: {}", s.ignored_columns.join(", ")));
    }
    Ok(Report {
        accelerometer: acc,
        magnetometer: mag,
        steps_run: steps,
        warnings,
        dip_used_deg: dip_used,
        dip_source: if dip_used.is_some() { dip_source } else { "none" },
        has_angles: s.angles.is_some(),
        rows: n,
        relative_alignment: relative,
        quality: q,
        corrected_csv,
    })
}

fn finite(x: f64) -> Option<f64> {
    if x.is_finite() { Some(x) } else { None }
}

/// Best orthogonal map (proper or not) from ortho-normalized readings to the expected
/// body-frame fields; a mirrored triad, or one far from the body axes, is reported with
/// the mapping that fixes it.
fn axis_check(name: &str, c: &[Vector3<f64>], expected: impl Fn(usize) -> Vector3<f64>, axes: &AxisMap) -> Option<String> {
    let mut w = Matrix3::zeros();
    for (i, ci) in c.iter().enumerate() {
        w += expected(i) * ci.normalize().transpose();
    }
    let svd = w.svd(true, true);
    let (u, vt) = (svd.u?, svd.v_t?);
    let q = u * vt;
    let flag = if name == "accelerometer" { "g-axes" } else { "h-axes" };
    let fix = AxisMap::nearest(&(q * axes.matrix()));
    if q.determinant() < 0.0 {
        return Some(format!(
            "{name}: the triad is mirrored (left-handed) relative to the table: the model cannot represent it (det A > 0). Use --{flag}={fix} (mapping of the raw columns)"
        ));
    }
    let angle = ((q.trace() - 1.0) / 2.0).clamp(-1.0, 1.0).acos().to_degrees();
    if angle > 30.0 {
        return Some(format!("{name}: the triad's axes are {angle:.0}° from the body frame; --{flag}={fix} would put them on the body axes"));
    }
    None
}

/// Rotation of the magnetometer (φ, θ, ψ; only ψ when both triads are z-aligned) that
/// makes `ĝ·R·ĥ` most constant: Gauss–Newton with dual-number Jacobians.
fn relative_alignment(g: &[Vector3<f64>], h: &[Vector3<f64>], z_only: bool) -> Relative {
    let gu: Vec<[f64; 3]> = g.iter().map(|v| v.normalize().into()).collect();
    let hu: Vec<[f64; 3]> = h.iter().map(|v| v.normalize().into()).collect();
    let resid = |x: &[crate::model::Dual<4>; 4], i: usize| {
        let hh = hu[i].map(crate::model::Dual::<4>::from);
        let r = rot_z(x[2], &rot_zy(x[0], x[1], &hh));
        let gg = gu[i];
        r[0] * gg[0].into() + r[1] * gg[1].into() + r[2] * gg[2].into() - x[3]
    };
    let s0 = gu.iter().zip(&hu).map(|(a, b)| a[0] * b[0] + a[1] * b[1] + a[2] * b[2]).sum::<f64>() / gu.len() as f64;
    let mut x = [0.0, 0.0, 0.0, s0];
    let free = if z_only { [false, false, true, true] } else { [true; 4] };
    for _ in 0..20 {
        let mut jtj = SMatrix::<f64, 4, 4>::zeros();
        let mut jte = SMatrix::<f64, 4, 1>::zeros();
        for i in 0..gu.len() {
            let (e, j) = gradient(&x, |v| resid(v, i));
            let j = SMatrix::<f64, 4, 1>::from_fn(|k, _| if free[k] { j[k] } else { 0.0 });
            jtj += j * j.transpose();
            jte += j * e;
        }
        let scale = (0..4).map(|k| jtj[(k, k)]).fold(0.0, f64::max).max(1e-300);
        for k in 0..4 {
            jtj[(k, k)] += if free[k] { 1e-9 * scale } else { 1.0 };
        }
        let Some(step) = jtj.cholesky().map(|c| c.solve(&(-jte))) else { break };
        for k in 0..4 {
            x[k] += step[k];
        }
        if step.norm() < 1e-13 {
            break;
        }
    }
    let after: Vec<Vector3<f64>> = h.iter().map(|v| Vector3::from(rot_z(x[2], &rot_zy(x[0], x[1], &[v.x, v.y, v.z])))).collect();
    Relative {
        rotation_deg: [x[0].to_degrees(), x[1].to_degrees(), x[2].to_degrees()],
        dip_std_before_deg: dip_stats(g, h, None).1,
        dip_std_after_deg: dip_stats(g, &after, None).1,
    }
}
