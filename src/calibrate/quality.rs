//! Quality report (docs/MODEL.md §3.7): field modulus errors (Fig. 8), inclination
//! and its spread in each roll group (Fig. 9), dip (24) (Fig. 10), and with table
//! angles the inclination, tool face and azimuth errors.

use super::expected::Expected;
use super::rolls::RollGroup;
use super::triad::Corrector;
use crate::base::geometry::{azimuth, dip, inclination, toolface, wrap_deg};
use crate::base::samples::Samples;
use crate::base::stats::{Range, RmsMax, Welford};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Per-row quality figures (degrees; field units); `None` where not applicable.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable, rename = "QualityRow"))]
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
    /// Left out of the fit as a suspected gross error.
    pub excluded: bool,
    /// The row's largest residual in robust σ (the gross-error test; its limit: `gross_error_limit_sigma`).
    pub residual_sigma: Option<f64>,
    /// The share of the row's own reading the fit absorbs (above 0.9 it cannot be tested).
    pub leverage: Option<f64>,
    /// Inclination from gravity (from the field) minus its roll group's mean: the roll test.
    pub roll_inclination_dev_deg: Option<f64>,
    pub roll_inclination_h_dev_deg: Option<f64>,
}

/// One roll group's inclination spread (max − min).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct GroupSpread {
    pub label: String,
    pub lines: Vec<usize>,
    pub g_inclination_mean_deg: Option<f64>,
    pub g_inclination_spread_deg: Option<f64>,
    pub h_inclination_spread_deg: Option<f64>,
}

/// Summary and rows.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
#[serde(default)]
pub struct Quality {
    pub dip_mean_deg: Option<f64>,
    pub dip_std_deg: Option<f64>,
    pub g_modulus_error_rms: Option<f64>,
    pub g_modulus_error_max: Option<f64>,
    pub h_modulus_error_rms: Option<f64>,
    pub h_modulus_error_max: Option<f64>,
    /// RMS of the modulus error before calibration (raw scaled to the field).
    pub g_modulus_error_raw_rms: Option<f64>,
    pub h_modulus_error_raw_rms: Option<f64>,
    pub roll_inclination_spread_deg_max: Option<f64>,
    pub inclination_error_rms_deg: Option<f64>,
    pub toolface_error_rms_deg: Option<f64>,
    pub azimuth_error_rms_deg: Option<f64>,
    pub roll_groups: Vec<GroupSpread>,
    /// Per-row figures; above [`MAX_ROWS_REPORTED`] rows every `rows_stride`-th row only
    /// and every row left out (the summary figures use every row the fit used).
    pub rows: Vec<Row>,
    pub rows_stride: usize,
}

/// Most rows listed in [`Quality::rows`].
pub const MAX_ROWS_REPORTED: usize = 20_000;

/// One triad for the report: raw readings, its calibration and the field modulus F.
pub type TriadRows<'a> = &'a Corrector<'a>;

/// What the report is made from.
pub struct Inputs<'a> {
    pub samples: &'a Samples,
    pub g: Option<TriadRows<'a>>,
    pub h: Option<TriadRows<'a>>,
    pub expected: Option<&'a Expected>,
    pub dip_deg: Option<f64>,
    pub groups: &'a [RollGroup],
    /// Rows the fit left out (empty: none): listed, marked, kept out of the summary.
    pub excluded: &'a [bool],
    /// Each row's gross-error test.
    pub tested: &'a super::outliers::Tested,
}

fn mean_modulus(t: Option<TriadRows>) -> f64 {
    t.map_or(1.0, |c| (0..c.len()).map(|i| Vector3::from(c.raw(i)).norm()).sum::<f64>() / c.len().max(1) as f64)
}

/// The sums over a block of rows, and the rows listed from it.
struct Sums {
    ge: RmsMax,
    he: RmsMax,
    ge_raw: RmsMax,
    he_raw: RmsMax,
    ie: RmsMax,
    te: RmsMax,
    ae: RmsMax,
    dips: Welford,
    /// Per roll group: inclination from gravity and from the field.
    spreads: Vec<(Range, Range)>,
    rows: Vec<Row>,
    row_index: Vec<usize>,
}

impl Sums {
    fn new(groups: usize) -> Self {
        let z = RmsMax::default();
        Sums {
            ge: z,
            he: z,
            ge_raw: z,
            he_raw: z,
            ie: z,
            te: z,
            ae: z,
            dips: Welford::default(),
            spreads: vec![(Range::EMPTY, Range::EMPTY); groups],
            rows: Vec::new(),
            row_index: Vec::new(),
        }
    }
    fn merge(&mut self, o: Sums) {
        for (a, b) in [(&mut self.ge, o.ge), (&mut self.he, o.he), (&mut self.ge_raw, o.ge_raw), (&mut self.he_raw, o.he_raw)] {
            a.merge(b);
        }
        for (a, b) in [(&mut self.ie, o.ie), (&mut self.te, o.te), (&mut self.ae, o.ae)] {
            a.merge(b);
        }
        self.dips.merge(o.dips);
        for (a, b) in self.spreads.iter_mut().zip(o.spreads) {
            a.0.merge(b.0);
            a.1.merge(b.1);
        }
        self.rows.extend(o.rows);
        self.row_index.extend(o.row_index);
    }
}

/// What a perfect module shows at one orientation: inclination (degrees), tool face and
/// azimuth (radians; `None` where undefined), computed once per distinct orientation.
type Reference = (f64, Option<f64>, Option<f64>);

fn reference(x: &Expected, i: usize) -> Reference {
    let gx = x.g(i);
    let inc = inclination(&gx).to_degrees();
    let tf = (gx.x.hypot(gx.y) > 0.1).then(|| toolface(&gx));
    let az = x.h(i).filter(|_| (1.0..179.0).contains(&inc)).and_then(|hx| azimuth(&gx, &hx));
    (inc, tf, az)
}

/// Each row's roll group (index into the groups; `u32::MAX`: none), empty without groups.
fn group_of(groups: &[RollGroup], n: usize) -> Vec<u32> {
    let mut out = vec![u32::MAX; if groups.is_empty() { 0 } else { n }];
    for (k, g) in groups.iter().enumerate() {
        for i in g.iter() {
            out[i] = k as u32;
        }
    }
    out
}

/// One row's figures (degrees; field units), as [`Row`] lists them.
struct Figures {
    g_err: Option<f64>,
    h_err: Option<f64>,
    g_raw: Option<f64>,
    h_raw: Option<f64>,
    inc: Option<f64>,
    inc_h: Option<f64>,
    dip_deg: Option<f64>,
    inc_e: Option<f64>,
    tf_e: Option<f64>,
    az_e: Option<f64>,
}

/// What the pass over the rows needs besides the inputs.
struct Pass<'a> {
    q: &'a Inputs<'a>,
    /// Mean raw modulus of each triad (1 without it).
    mg: f64,
    mh: f64,
    /// Per distinct orientation of the table angles.
    references: Vec<Reference>,
    group_of: Vec<u32>,
    stride: usize,
}

impl Pass<'_> {
    fn figures(&self, i: usize) -> Figures {
        let q = self.q;
        let (g, h) = (q.g.map(|c| c.at(i)), q.h.map(|c| c.at(i)));
        let raw_err = |t: Option<TriadRows>, mean: f64| t.map(|c| Vector3::from(c.raw(i)).norm() * c.field / mean - c.field);
        let inc = g.map(|g| inclination(&g).to_degrees());
        let (mut inc_e, mut tf_e, mut az_e) = (None, None, None);
        if let (Some(x), Some(g)) = (q.expected, g) {
            let (ie0, tf0, az0) = self.references[x.index(i)];
            inc_e = inc.map(|a| a - ie0);
            tf_e = tf0.map(|t| wrap_deg((toolface(&g) - t).to_degrees(), 360.0));
            if let (Some(h), Some(b)) = (h, az0) {
                az_e = azimuth(&g, &h).map(|a| wrap_deg((a - b).to_degrees(), 360.0));
            }
        }
        Figures {
            g_err: g.zip(q.g).map(|(v, t)| v.norm() - t.field),
            h_err: h.zip(q.h).map(|(v, t)| v.norm() - t.field),
            g_raw: raw_err(q.g, self.mg),
            h_raw: raw_err(q.h, self.mh),
            inc,
            inc_h: h.map(|h| inclination(&h).to_degrees()),
            dip_deg: g.zip(h).map(|(g, h)| dip(&g, &h).to_degrees()),
            inc_e,
            tf_e,
            az_e,
        }
    }
    /// Row `i` as listed (its roll-test deviations come once the groups' means are known).
    fn row(&self, i: usize, f: &Figures, excluded: bool) -> Row {
        let (s, tested) = (self.q.samples, self.q.tested);
        Row {
            line: s.line(i),
            group: s.group_of(i).map(str::to_string),
            g_modulus_error: f.g_err,
            h_modulus_error: f.h_err,
            g_modulus_error_raw: f.g_raw,
            h_modulus_error_raw: f.h_raw,
            dip_deg: f.dip_deg,
            inclination_deg: f.inc,
            inclination_h_deg: f.inc_h,
            inclination_error_deg: f.inc_e,
            toolface_error_deg: f.tf_e,
            azimuth_error_deg: f.az_e,
            excluded,
            residual_sigma: tested.stats.get(i).copied().flatten().map(|t| t.sigma as f64),
            leverage: tested.leverage.get(i).map(|&h| h as f64),
            roll_inclination_dev_deg: None,
            roll_inclination_h_dev_deg: None,
        }
    }
    /// The sums over some rows, and the rows listed from them (every `stride`-th and every
    /// one left out; those are listed, not summarized).
    fn block(&self, range: std::ops::Range<usize>) -> Sums {
        let mut b = Sums::new(self.q.groups.len());
        for i in range {
            let f = self.figures(i);
            let out = self.q.excluded.get(i).copied().unwrap_or(false);
            if i % self.stride == 0 || out {
                b.rows.push(self.row(i, &f, out));
                b.row_index.push(i);
            }
            if out {
                continue;
            }
            b.add(&f, self.group_of.get(i).copied());
        }
        b
    }
    /// Every row's sums, merged in block order, the rows listed reserved at once (20,000
    /// of them are 6 MB).
    fn sums(&self, n: usize) -> Sums {
        let parts = crate::base::blocks::results(n, |rows| self.block(rows));
        let listed: usize = parts.iter().map(|p| p.rows.len()).sum();
        let mut parts = parts.into_iter();
        let mut sums = parts.next().unwrap_or_else(|| Sums::new(self.q.groups.len()));
        sums.rows.reserve_exact(listed - sums.rows.len());
        sums.row_index.reserve_exact(listed - sums.row_index.len());
        parts.for_each(|p| sums.merge(p));
        sums
    }
}

impl Sums {
    /// A row's figures, `group` its roll group (`u32::MAX`: none).
    fn add(&mut self, f: &Figures, group: Option<u32>) {
        self.ge.add(f.g_err);
        self.he.add(f.h_err);
        self.ge_raw.add(f.g_raw);
        self.he_raw.add(f.h_raw);
        self.ie.add(f.inc_e);
        self.te.add(f.tf_e);
        self.ae.add(f.az_e);
        if let Some(d) = f.dip_deg {
            self.dips.add(d);
        }
        if let Some(k) = group.filter(|&k| k != u32::MAX) {
            self.spreads[k as usize].0.add(f.inc);
            self.spreads[k as usize].1.add(f.inc_h);
        }
    }
}

/// The roll test: each listed row's inclination minus its roll group's mean.
fn roll_deviations(rows: &mut [Row], row_index: &[usize], group_of: &[u32], spreads: &[(Range, Range)]) {
    for (row, &i) in rows.iter_mut().zip(row_index) {
        if let Some(&k) = group_of.get(i).filter(|&&k| k != u32::MAX) {
            let (rg, rh) = &spreads[k as usize];
            row.roll_inclination_dev_deg = row.inclination_deg.zip(rg.mean()).map(|(a, m)| a - m);
            row.roll_inclination_h_dev_deg = row.inclination_h_deg.zip(rh.mean()).map(|(a, m)| a - m);
        }
    }
}

/// Each roll group's inclination spread.
fn group_spreads(groups: &[RollGroup], spreads: &[(Range, Range)], s: &Samples) -> Vec<GroupSpread> {
    groups
        .iter()
        .zip(spreads)
        .map(|(g, (rg, rh))| GroupSpread {
            label: g.label.clone(),
            lines: g.iter().take(1000).map(|i| s.line(i)).collect(),
            g_inclination_mean_deg: rg.mean(),
            g_inclination_spread_deg: rg.spread(),
            h_inclination_spread_deg: rh.spread(),
        })
        .collect()
}

impl Quality {
    /// The figures of every row: one pass over the rows (in blocks), the roll test against
    /// the groups' means, the groups' spreads, the summary.
    pub fn new(q: Inputs) -> Self {
        let n = q.samples.len();
        let stride = n.div_ceil(MAX_ROWS_REPORTED).max(1);
        let references: Vec<Reference> =
            q.expected.map_or_else(Vec::new, |x| (0..x.distinct()).map(|k| reference(x, x.first_row(k))).collect());
        let pass = Pass { q: &q, mg: mean_modulus(q.g), mh: mean_modulus(q.h), references, group_of: group_of(q.groups, n), stride };
        let Sums { ge, he, ge_raw, he_raw, ie, te, ae, dips, spreads, mut rows, row_index } = pass.sums(n);
        roll_deviations(&mut rows, &row_index, &pass.group_of, &spreads);
        let roll_groups = group_spreads(q.groups, &spreads, q.samples);
        let (dm, dsd) = if dips.n > 0.0 { (Some(dips.mean), Some(dips.std())) } else { (None, None) };
        Quality {
            dip_mean_deg: dm,
            dip_std_deg: dsd,
            g_modulus_error_rms: ge.rms(),
            g_modulus_error_max: ge.max(),
            h_modulus_error_rms: he.rms(),
            h_modulus_error_max: he.max(),
            g_modulus_error_raw_rms: ge_raw.rms(),
            h_modulus_error_raw_rms: he_raw.rms(),
            roll_inclination_spread_deg_max: roll_groups
                .iter()
                .filter_map(|g| g.g_inclination_spread_deg)
                .fold(None, |a: Option<f64>, b| Some(a.map_or(b, |a| a.max(b)))),
            inclination_error_rms_deg: ie.rms(),
            toolface_error_rms_deg: te.rms(),
            azimuth_error_rms_deg: ae.rms(),
            roll_groups,
            rows,
            rows_stride: stride,
        }
    }
}
