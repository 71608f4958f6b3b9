//! Quality report (the paper's section 7): field modulus errors (Fig. 8), inclination
//! and its spread in each roll group (Fig. 9), dip (24) (Fig. 10), and with table
//! angles the inclination, tool face and azimuth errors.

use super::mean_std;
use super::z_align::RollGroup;
use crate::csv::Samples;
use crate::geometry::{azimuth, dip, inclination, toolface, wrap_deg, Orientation};
use nalgebra::Vector3;
use serde::Serialize;

/// Per-row quality figures (degrees; field units); `None` where not applicable.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    pub line: usize,
    pub group: Option<String>,
    pub g_modulus_error: Option<f64>,
    pub h_modulus_error: Option<f64>,
    /// Before calibration: `|raw|·F/mean|raw| − F` (raw scaled to the field).
    pub g_modulus_error_raw: Option<f64>,
    pub h_modulus_error_raw: Option<f64>,
    pub dip_deg: Option<f64>,
    pub inclination_deg: Option<f64>,
    pub inclination_h_deg: Option<f64>,
    pub inclination_error_deg: Option<f64>,
    pub toolface_error_deg: Option<f64>,
    pub azimuth_error_deg: Option<f64>,
}

/// One roll group's inclination spread (max − min).
#[derive(Debug, Clone, Serialize)]
pub struct GroupSpread {
    pub label: String,
    pub lines: Vec<usize>,
    pub g_inclination_mean_deg: Option<f64>,
    pub g_inclination_spread_deg: Option<f64>,
    pub h_inclination_spread_deg: Option<f64>,
}

/// Summary and rows.
#[derive(Debug, Clone, Serialize)]
pub struct Quality {
    pub dip_mean_deg: Option<f64>,
    pub dip_std_deg: Option<f64>,
    pub g_modulus_error_rms: Option<f64>,
    pub g_modulus_error_max: Option<f64>,
    pub h_modulus_error_rms: Option<f64>,
    pub h_modulus_error_max: Option<f64>,
    pub roll_inclination_spread_deg_max: Option<f64>,
    pub inclination_error_rms_deg: Option<f64>,
    pub toolface_error_rms_deg: Option<f64>,
    pub azimuth_error_rms_deg: Option<f64>,
    pub roll_groups: Vec<GroupSpread>,
    pub rows: Vec<Row>,
}

/// One triad's readings for the report: raw, corrected and the field modulus F.
pub type TriadRows<'a> = (&'a [[f64; 3]], &'a [Vector3<f64>], f64);

/// What the report is made from.
pub struct Inputs<'a> {
    pub samples: &'a Samples,
    pub g: Option<TriadRows<'a>>,
    pub h: Option<TriadRows<'a>>,
    pub orient: Option<&'a [Orientation]>,
    pub dip_deg: Option<f64>,
    pub groups: &'a [RollGroup],
}

fn rms(x: impl Iterator<Item = Option<f64>>) -> Option<f64> {
    let v: Vec<f64> = x.flatten().collect();
    if v.is_empty() { None } else { Some((v.iter().map(|a| a * a).sum::<f64>() / v.len() as f64).sqrt()) }
}

fn maxabs(x: impl Iterator<Item = Option<f64>>) -> Option<f64> {
    x.flatten().map(f64::abs).fold(None, |a: Option<f64>, b| Some(a.map_or(b, |a| a.max(b))))
}

fn modulus_errors(t: Option<TriadRows>, n: usize) -> (Vec<Option<f64>>, Vec<Option<f64>>) {
    match t {
        None => (vec![None; n], vec![None; n]),
        Some((raw, c, f)) => {
            let mean = raw.iter().map(|r| Vector3::from(*r).norm()).sum::<f64>() / n as f64;
            (
                c.iter().map(|v| Some(v.norm() - f)).collect(),
                raw.iter().map(|r| Some(Vector3::from(*r).norm() * f / mean - f)).collect(),
            )
        }
    }
}

impl Quality {
    pub fn new(q: Inputs) -> Self {
        let s = q.samples;
        let n = s.len();
        let (g_err, g_raw) = modulus_errors(q.g, n);
        let (h_err, h_raw) = modulus_errors(q.h, n);
        let mut rows = Vec::with_capacity(n);
        for i in 0..n {
            let g = q.g.map(|t| t.1[i]);
            let h = q.h.map(|t| t.1[i]);
            let o = q.orient.map(|o| o[i]);
            let inc = g.map(|g| inclination(&g).to_degrees());
            let (mut inc_e, mut tf_e, mut az_e) = (None, None, None);
            if let (Some(o), Some(g)) = (o, g) {
                let ge = o.gravity();
                inc_e = Some(inclination(&g).to_degrees() - inclination(&ge).to_degrees());
                if ge.x.hypot(ge.y) > 0.1 {
                    tf_e = Some(wrap_deg((toolface(&g) - toolface(&ge)).to_degrees(), 360.0));
                }
                if let (Some(h), Some(d)) = (h, q.dip_deg) {
                    let he = o.field(d);
                    let ie = inclination(&ge).to_degrees();
                    if (1.0..179.0).contains(&ie) {
                        if let (Some(a), Some(b)) = (azimuth(&g, &h), azimuth(&ge, &he)) {
                            az_e = Some(wrap_deg((a - b).to_degrees(), 360.0));
                        }
                    }
                }
            }
            rows.push(Row {
                line: s.lines[i],
                group: s.group_of(i).map(str::to_string),
                g_modulus_error: g_err[i],
                h_modulus_error: h_err[i],
                g_modulus_error_raw: g_raw[i],
                h_modulus_error_raw: h_raw[i],
                dip_deg: match (g, h) {
                    (Some(g), Some(h)) => Some(dip(&g, &h).to_degrees()),
                    _ => None,
                },
                inclination_deg: inc,
                inclination_h_deg: h.map(|h| inclination(&h).to_degrees()),
                inclination_error_deg: inc_e,
                toolface_error_deg: tf_e,
                azimuth_error_deg: az_e,
            });
        }
        let spread = |f: &dyn Fn(&Row) -> Option<f64>, g: &RollGroup| {
            let v: Vec<f64> = g.rows.iter().filter_map(|&i| f(&rows[i])).collect();
            if v.is_empty() {
                None
            } else {
                Some(v.iter().cloned().fold(f64::MIN, f64::max) - v.iter().cloned().fold(f64::MAX, f64::min))
            }
        };
        let roll_groups: Vec<GroupSpread> = q
            .groups
            .iter()
            .map(|g| GroupSpread {
                label: g.label.clone(),
                lines: g.rows.iter().map(|&i| s.lines[i]).collect(),
                g_inclination_mean_deg: {
                    let v: Vec<f64> = g.rows.iter().filter_map(|&i| rows[i].inclination_deg).collect();
                    if v.is_empty() { None } else { Some(mean_std(&v).0) }
                },
                g_inclination_spread_deg: spread(&|r| r.inclination_deg, g),
                h_inclination_spread_deg: spread(&|r| r.inclination_h_deg, g),
            })
            .collect();
        let d: Vec<f64> = rows.iter().filter_map(|r| r.dip_deg).collect();
        let (dm, ds) = mean_std(&d);
        Quality {
            dip_mean_deg: if d.is_empty() { None } else { Some(dm) },
            dip_std_deg: if d.is_empty() { None } else { Some(ds) },
            g_modulus_error_rms: rms(rows.iter().map(|r| r.g_modulus_error)),
            g_modulus_error_max: maxabs(rows.iter().map(|r| r.g_modulus_error)),
            h_modulus_error_rms: rms(rows.iter().map(|r| r.h_modulus_error)),
            h_modulus_error_max: maxabs(rows.iter().map(|r| r.h_modulus_error)),
            roll_inclination_spread_deg_max: roll_groups.iter().filter_map(|g| g.g_inclination_spread_deg).fold(None, |a: Option<f64>, b| Some(a.map_or(b, |a| a.max(b)))),
            inclination_error_rms_deg: rms(rows.iter().map(|r| r.inclination_error_deg)),
            toolface_error_rms_deg: rms(rows.iter().map(|r| r.toolface_error_deg)),
            azimuth_error_rms_deg: rms(rows.iter().map(|r| r.azimuth_error_deg)),
            roll_groups,
            rows,
        }
    }
}

/// The input rows with corrected triads (`gx_c …`, `hx_c …`) appended, as CSV.
pub fn corrected_csv(s: &Samples, g: Option<&[Vector3<f64>]>, h: Option<&[Vector3<f64>]>) -> String {
    let mut out = String::with_capacity(s.len() * 96);
    out.push_str("line");
    if s.angles.is_some() {
        out.push_str(",ai,am,ao");
    }
    if g.is_some() {
        out.push_str(",gx,gy,gz");
    }
    if h.is_some() {
        out.push_str(",hx,hy,hz");
    }
    if s.group.is_some() {
        out.push_str(",group");
    }
    out.push('\n');
    use std::fmt::Write;
    for i in 0..s.len() {
        let _ = write!(out, "{}", s.lines[i]);
        if let Some(a) = &s.angles {
            let _ = write!(out, ",{},{},{}", a[i][0], a[i][1], a[i][2]);
        }
        for v in [g, h].into_iter().flatten() {
            let _ = write!(out, ",{:.9},{:.9},{:.9}", v[i].x, v[i].y, v[i].z);
        }
        if s.group.is_some() {
            let _ = write!(out, ",{}", s.group_of(i).unwrap_or(""));
        }
        out.push('\n');
    }
    out
}
