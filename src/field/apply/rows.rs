//! The rows of `apply`: per row the corrected readings, survey angles, totals, their QC
//! against the reference and limits, the errors against table angles and the predicted
//! errors; with the calibration's temperature models, each row's temperature.

use super::{predict, Basis, FailedBy, Row, TableErrors, Triads, Used};
use crate::base::geometry::{dip, inclination, toolface, wrap_deg, Orientation};
use crate::base::limits::Check;
use crate::base::samples::Samples;
use crate::base::stats::RmsMax;
use crate::base::warning::Warning;
use crate::field::calfile::TemperatureModel;
use nalgebra::Vector3;

/// The calibration's temperature models of the triads used, and the file's temperatures.
pub(super) struct Temperatures<'a> {
    models: Vec<&'a TemperatureModel>,
    temps: Option<&'a [f64]>,
}

/// The temperature models and the column they read; a note when the file has none.
pub(super) fn temperatures<'a>(t: &Triads<'a>, s: &'a Samples, notes: &mut Vec<Warning>) -> Temperatures<'a> {
    let temps = s.temp.as_deref();
    let models: Vec<&TemperatureModel> = t.g.iter().chain(t.h.iter()).filter_map(|t| t.1.temperature.as_ref()).collect();
    if !models.is_empty() && temps.is_none() {
        let unread =
            s.ignored_columns.iter().find(|c| matches!(c.to_ascii_lowercase().as_str(), "temp" | "temperature" | "temp_c" | "t_c"));
        notes.push(Warning::TemperatureNotRead { column: unread.cloned(), ref_c: models.iter().map(|m| m.ref_c).collect() });
    }
    Temperatures { models, temps }
}

impl Temperatures<'_> {
    /// Rows (indices `outside`) beyond the range every model covers, as one warning.
    pub(super) fn out_of_range(&self, s: &Samples, outside: &[usize]) -> Option<Warning> {
        if outside.is_empty() {
            return None;
        }
        let lo = self.models.iter().map(|m| m.range_c[0]).fold(f64::MIN, f64::max);
        let hi = self.models.iter().map(|m| m.range_c[1]).fold(f64::MAX, f64::min);
        Some(Warning::TemperatureOutOfRange {
            range_c: [lo, hi],
            rows: outside.len(),
            lines: outside.iter().take(100).map(|&i| s.line(i)).collect(),
        })
    }
}

/// The rows checked.
pub(super) struct Checked {
    pub rows: Vec<Row>,
    pub failed_by: FailedBy,
    /// With table angles: RMS and largest errors against them.
    pub table_errors: Option<TableErrors>,
    /// Indices of rows outside a temperature model's range.
    pub outside: Vec<usize>,
}

/// Row `i` of a triad for the prediction.
fn side<'a>(x: Option<Used<'a>>, i: usize, t_c: Option<f64>, noise: Option<f64>) -> Option<predict::Side<'a>> {
    x.map(|(raw, t)| predict::Side {
        cal: t.cal_at(t_c),
        cov: t.covariance.as_ref(),
        noise,
        raw: Vector3::from(t.mapped(&raw[i])),
        tilt_estimated: t.se("phi_deg").is_some() && t.se("theta_deg").is_some(),
        psi_estimated: t.se("psi_deg").is_some(),
    })
}

/// The errors of one row against its table angles: inclination, azimuth, gravity tool face.
#[derive(Default)]
struct TableRow {
    inclination: Option<f64>,
    azimuth: Option<f64>,
    toolface: Option<f64>,
}

/// The row's angles against the table's (`a`: the table angles; `dip_deg` the table's field).
fn against_table(a: [f64; 3], dip_deg: f64, inc: Option<f64>, az: Option<f64>, gtf: Option<f64>) -> TableRow {
    let at = Orientation::new(a[0], a[1], a[2]);
    let (gx, hx) = (at.gravity(), at.field(dip_deg));
    let inc0 = inclination(&gx).to_degrees();
    let mut e = TableRow { inclination: inc.map(|x| x - inc0), ..TableRow::default() };
    if gx.x.hypot(gx.y) > 0.1 {
        e.toolface = gtf.map(|x| wrap_deg(x - toolface(&gx).to_degrees(), 360.0));
    }
    if (1.0..179.0).contains(&inc0) {
        e.azimuth = az.zip(crate::base::geometry::azimuth(&gx, &hx)).map(|(x, w)| wrap_deg(x - w.to_degrees(), 360.0));
    }
    e
}

/// Every row corrected and checked (`predict`: with the predicted errors).
pub(super) fn check(s: &Samples, t: &Triads, b: &Basis, temps: &Temperatures, predict: bool) -> Checked {
    let (mut ie, mut ae, mut te) = (RmsMax::default(), RmsMax::default(), RmsMax::default());
    let mut outside: Vec<usize> = Vec::new();
    let mut failed_by = FailedBy::default();
    let mut rows = Vec::with_capacity(s.len());
    for i in 0..s.len() {
        let t_c = temps.temps.map(|t| t[i]);
        if t_c.is_some_and(|x| temps.models.iter().any(|m| !m.contains(x))) {
            outside.push(i);
        }
        let r = row(s, i, t_c, t, b, predict);
        for c in &r.failed {
            match c {
                Check::GTotal => failed_by.g_total += 1,
                Check::BTotal => failed_by.b_total += 1,
                Check::Dip => failed_by.dip += 1,
                Check::NotCorrected => {} // a corrected shot's, never a row's
            }
        }
        if s.angles.is_some() {
            ie.add(r.inclination_error_deg);
            ae.add(r.azimuth_error_deg);
            te.add(r.toolface_error_deg);
        }
        rows.push(r);
    }
    let table_errors = s.angles.is_some().then(|| TableErrors {
        inclination_rms_deg: ie.rms(),
        inclination_max_deg: ie.max(),
        azimuth_rms_deg: ae.rms(),
        azimuth_max_deg: ae.max(),
        toolface_rms_deg: te.rms(),
        toolface_max_deg: te.max(),
    });
    Checked { rows, failed_by, table_errors, outside }
}

/// Row `i` (at temperature `t_c`) corrected, its angles and totals, checked against the
/// reference and limits, and against its table angles where the file has them.
fn row(s: &Samples, i: usize, t_c: Option<f64>, t: &Triads, b: &Basis, predict: bool) -> Row {
    let (reference, limits) = (&b.reference, &b.limits);
    let (sg, sh) = (side(t.g, i, t_c, t.noise_g), side(t.h, i, t_c, t.noise_h));
    let cg = sg.as_ref().map(|x| x.cal.apply(&x.raw));
    let ch = sh.as_ref().map(|x| x.cal.apply(&x.raw) * b.h_scale);
    let [inc, az, gtf, mtf] = predict::angles(cg.as_ref(), ch.as_ref());
    let std = if predict { predict::std_devs(sg.as_ref(), sh.as_ref()) } else { [None; 4] };
    let g_total = cg.map(|v| v.norm());
    let b_total = ch.map(|v| v.norm());
    let dip_deg = cg.zip(ch).map(|(a, b)| dip(&a, &b).to_degrees());
    let g_diff = g_total.zip(reference.g).map(|(x, r)| x - r);
    let b_diff = b_total.zip(reference.field).map(|(x, r)| x - r);
    let dip_diff = dip_deg.zip(reference.dip_deg).map(|(x, r)| x - r);
    let ok = |d: Option<f64>, l: Option<f64>| d.zip(l).map(|(d, l)| d.abs() <= l);
    let (g_ok, b_ok, dip_ok) = (ok(g_diff, limits.g), ok(b_diff, limits.b), ok(dip_diff, limits.dip_deg));
    let failed: Vec<Check> = [(g_ok, Check::GTotal), (b_ok, Check::BTotal), (dip_ok, Check::Dip)]
        .into_iter()
        .filter(|(f, _)| *f == Some(false))
        .map(|(_, c)| c)
        .collect();
    let table_dip = reference.dip_deg.unwrap_or(60.0);
    let e = s.angles.as_ref().map_or_else(TableRow::default, |a| against_table(a[i], table_dip, inc, az, gtf));
    Row {
        line: s.line(i),
        temp_c: t_c,
        g: cg.map(Into::into),
        h: ch.map(Into::into),
        inclination_deg: inc,
        azimuth_deg: az,
        toolface_gravity_deg: gtf,
        toolface_magnetic_deg: mtf,
        g_total,
        b_total,
        dip_deg,
        g_total_diff: g_diff,
        b_total_diff: b_diff,
        dip_diff_deg: dip_diff,
        g_ok,
        b_ok,
        dip_ok,
        pass: failed.is_empty(),
        failed,
        inclination_error_deg: e.inclination,
        azimuth_error_deg: e.azimuth,
        toolface_error_deg: e.toolface,
        inclination_std_deg: std[0],
        azimuth_std_deg: std[1],
        toolface_gravity_std_deg: std[2],
        toolface_magnetic_std_deg: std[3],
        md_m: s.md.as_ref().map(|m| m[i]),
        run: s.run_of(i).map(str::to_string),
        azimuth_true_deg: None,
        corrected: None,
    }
}
