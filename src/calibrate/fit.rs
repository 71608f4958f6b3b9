//! The working state of one calibration and its first three steps, in the order they
//! run (docs/MODEL.md §3): sensor frames, Z-axis alignment, X-axis alignment.

use super::expected::Expected;
use super::relative::Relative;
use super::sensor_frame::{self, SfFit};
use super::temperature::{self, Basis, OrderChoice};
use super::uncertainty::{self, Analysis};
use super::z_align::{self, RollGroup};
use super::{x_align, Options};
use crate::base::axes::AxisMap;
use crate::base::error::{Error, Result};
use crate::base::geometry::dip;
use crate::base::information::Poly;
use crate::base::model::{ortho, TriadCal};
use crate::base::params::{Sensor, Step};
use crate::base::samples::Samples;
use crate::base::stats::Welford;
use crate::base::warning::Warning;
use nalgebra::{Matrix3, Vector3};
use std::borrow::Cow;
use std::sync::OnceLock;

/// One triad through the steps.
pub struct Triad<'a> {
    pub sensor: Sensor,
    /// Raw readings with the axis mapping applied (the file's own column, borrowed, where
    /// the mapping is the identity).
    pub raw: Cow<'a, [[f64; 3]]>,
    pub field: f64,
    pub axes: AxisMap,
    pub sf: SfFit,
    /// The temperature order and why, where the file has temperatures.
    pub order_choice: Option<OrderChoice>,
    /// The angles, and M and b at the reference temperature (or the only ones).
    pub cal: TriadCal,
    pub za_ok: bool,
    /// Where the roll axis is far from z: the mapping of the current (mapped) axes that
    /// puts it there.
    pub roll_fix: Option<AxisMap>,
    /// Step 3 ran: the rows it used.
    pub xa: Option<Vec<bool>>,
    pub unobservable: Vec<String>,
    /// The propagation of reading noise through the steps (docs/MODEL.md §3.6), once the
    /// steps are done: the gross-error test computes it, the report reuses it.
    pub analysis: OnceLock<Analysis>,
}

impl Triad<'_> {
    /// What the steps estimated on this triad of `fit`, for the uncertainty propagation.
    pub fn steps<'s>(&'s self, fit: &'s Fit) -> uncertainty::Steps<'s> {
        uncertainty::Steps {
            raw: &self.raw,
            field: self.field,
            poly: self.poly(fit.x()),
            theta: &self.sf.theta,
            jtj_inv: &self.sf.jtj_inv,
            za: if self.za_ok { Some((&fit.groups, self.cal.phi, self.cal.theta)) } else { None },
            xa: self.xa.as_deref().zip(fit.expected.as_ref()).map(|(used, x)| uncertainty::XaInputs {
                used,
                toolface: uncertainty::ToolFaces::Table(x, self.sensor),
                psi: self.cal.psi,
            }),
        }
    }
    /// The triad's [`Analysis`] in `fit` (the fit it belongs to), computed once.
    pub fn analysis<'s>(&'s self, fit: &'s Fit) -> &'s Analysis {
        self.analysis.get_or_init(|| uncertainty::analyze(&self.steps(fit)))
    }
    /// The sensor-frame output `M(T_i)(r_i − b(T_i))` of every row (computed when asked,
    /// not stored: it is as long as the file); `x` the rows' temperature coordinates.
    pub fn ortho(&self, x: Option<&[f64]>) -> Vec<Vector3<f64>> {
        let f = self.ortho_at(x);
        (0..self.raw.len()).map(f).collect()
    }
    /// The sensor-frame output of row `i`, as a function of `i`.
    pub fn ortho_at<'c>(&'c self, x: Option<&'c [f64]>) -> impl Fn(usize) -> Vector3<f64> + 'c {
        let poly = self.poly(x);
        let m = TriadCal::from_sf(&poly.at(&self.sf.theta, 0));
        let (a, b, order) = (m.m_matrix(), Vector3::from(m.b), self.sf.order);
        move |i| {
            if order == 0 {
                a * (Vector3::from(self.raw[i]) - b)
            } else {
                Vector3::from(ortho(&poly.at(&self.sf.theta, i), &self.raw[i]))
            }
        }
    }
    /// The readings corrected by the calibration as it stands.
    pub fn corrected(&self, x: Option<&[f64]>) -> Vec<Vector3<f64>> {
        rotate(&self.ortho(x), self.cal.phi, self.cal.theta, self.cal.psi)
    }
    /// The sensor-frame polynomials over the rows' temperature coordinates.
    pub fn poly<'a>(&self, x: Option<&'a [f64]>) -> Poly<'a> {
        Poly { order: self.sf.order, x }
    }
    /// The calibration row by row, for the report.
    pub fn corrector<'c>(&'c self, x: Option<&'c [f64]>) -> Corrector<'c> {
        self.corrector_of(Cow::Borrowed(&self.raw), x.map(Cow::Borrowed))
    }
    /// The calibration applied to other rows: raw file columns (mapped here) and, with a
    /// temperature model, their temperatures.
    pub fn corrector_for<'c>(&'c self, raw: &[[f64; 3]], temp: Option<&[f64]>, temps: Option<&Temps>) -> Corrector<'c> {
        let mapped: Vec<[f64; 3]> = raw.iter().map(|r| self.axes.apply(r)).collect();
        let x = temps.zip(temp).map(|(tp, t)| Cow::Owned(t.iter().map(|&v| tp.basis.x(v)).collect()));
        self.corrector_of(Cow::Owned(mapped), x)
    }
    fn corrector_of<'c>(&'c self, raw: Cow<'c, [[f64; 3]]>, x: Option<Cow<'c, [f64]>>) -> Corrector<'c> {
        let cal = self.cal;
        Corrector {
            raw,
            x,
            order: self.sf.order,
            theta: &self.sf.theta,
            rot: cal.r_matrix(),
            a: cal.a_matrix(),
            b: Vector3::from(cal.b),
            field: self.field,
        }
    }
}

/// A triad's correction at every row, `c_i = R·M(T_i)·(r_i − b(T_i))`; without temperature
/// terms `A = R·M` is formed once.
pub struct Corrector<'a> {
    raw: Cow<'a, [[f64; 3]]>,
    x: Option<Cow<'a, [f64]>>,
    order: usize,
    theta: &'a [f64],
    rot: Matrix3<f64>,
    a: Matrix3<f64>,
    b: Vector3<f64>,
    /// The field modulus F the triad is calibrated to.
    pub field: f64,
}

impl Corrector<'_> {
    /// The corrected reading of row `i`.
    pub fn at(&self, i: usize) -> Vector3<f64> {
        if self.order == 0 {
            return self.a * (Vector3::from(self.raw[i]) - self.b);
        }
        let poly = Poly { order: self.order, x: self.x.as_deref() };
        self.rot * Vector3::from(ortho(&poly.at(self.theta, i), &self.raw[i]))
    }
    /// The (mapped) raw reading of row `i`.
    pub fn raw(&self, i: usize) -> [f64; 3] {
        self.raw[i]
    }
    pub fn len(&self) -> usize {
        self.raw.len()
    }
    pub fn is_empty(&self) -> bool {
        self.raw.is_empty()
    }
}

/// The rows' temperatures as the fit uses them.
pub struct Temps {
    pub basis: Basis,
    /// Coordinate of each row, `x = (T − centre)/half-span`.
    pub x: Vec<f64>,
    pub ref_c: f64,
    pub range_c: [f64; 2],
    /// Set-points: mean temperature and rows.
    pub setpoints: Vec<(f64, Vec<usize>)>,
}

/// A calibration in progress.
pub struct Fit<'a> {
    /// The rows fitted (all of the file's, or those left after excluding gross errors).
    pub samples: Cow<'a, Samples>,
    pub options: &'a Options,
    /// The triads in the file, accelerometer first.
    pub triads: Vec<Triad<'a>>,
    pub groups: Vec<RollGroup>,
    pub expected: Option<Expected>,
    pub temps: Option<Temps>,
    pub dip_used: Option<f64>,
    pub dip_source: super::report::DipSource,
    pub steps: Vec<Step>,
    pub warnings: Vec<Warning>,
    pub relative: Option<Relative>,
}

/// A triad's readings, borrowed from the file or mapped into a copy.
type Readings<'a> = Cow<'a, [[f64; 3]]>;

/// A triad's readings with its axis mapping applied: `borrowed`, the file's own column
/// where the mapping is the identity, else `raw` mapped into a copy.
fn mapped<'a>(
    raw: Option<&[[f64; 3]]>,
    borrowed: Option<&'a [[f64; 3]]>,
    axes: &Option<String>,
    what: &str,
) -> Result<Option<(Readings<'a>, AxisMap)>> {
    let map = match axes {
        Some(t) if !t.trim().is_empty() => AxisMap::parse(t, what)?,
        _ => AxisMap::IDENTITY,
    };
    Ok(raw.map(|r| match borrowed {
        Some(b) if map == AxisMap::IDENTITY => (Cow::Borrowed(b), map),
        _ => (Cow::Owned(r.iter().map(|x| map.apply(x)).collect()), map),
    }))
}

/// Mean and standard deviation of the dip (24) over the rows (every `stride`-th).
pub fn dip_stats(g: &[Vector3<f64>], h: &[Vector3<f64>], stride: usize) -> (f64, f64) {
    dip_stats_of(g.len().min(h.len()), stride, |i| (g[i], h[i]))
}

/// [`dip_stats`] of `n` rows whose pair of readings `pair(i)` gives.
pub fn dip_stats_of(n: usize, stride: usize, pair: impl Fn(usize) -> (Vector3<f64>, Vector3<f64>) + Sync) -> (f64, f64) {
    let stride = stride.max(1);
    let block = |rows: std::ops::Range<usize>| {
        let mut w = Welford::default();
        for i in rows {
            let (g, h) = pair(i * stride);
            w.add(dip(&g, &h).to_degrees());
        }
        w
    };
    let w = crate::base::blocks::fold(n.div_ceil(stride), block, |a, b| a.merge(b)).unwrap_or_default();
    if w.n == 0.0 {
        (f64::NAN, f64::NAN)
    } else {
        (w.mean, w.std())
    }
}

/// Applies (φ, θ, ψ) to sensor-frame outputs: `Rz(ψ)·Ry(θ)·Rx(φ)·c`, the matrix formed once.
pub fn rotate(c: &[Vector3<f64>], phi: f64, theta: f64, psi: f64) -> Vec<Vector3<f64>> {
    let r = TriadCal { phi, theta, psi, ..TriadCal::default() }.r_matrix();
    c.iter().map(|v| r * v).collect()
}

impl<'a> Fit<'a> {
    /// Step 1 for every triad in the file; then the roll groups, the dip used by step 3
    /// and the fields the table angles say each row should see.
    pub fn sensor_frames(samples: Cow<'a, Samples>, o: &'a Options) -> Result<Self> {
        let s: &Samples = &samples;
        let file: Option<&'a Samples> = match &samples {
            Cow::Borrowed(b) => Some(b),
            Cow::Owned(_) => None,
        };
        let column = |sensor| file.and_then(|f| f.triad(sensor));
        let inputs = [
            (Sensor::Accelerometer, mapped(s.triad(Sensor::Accelerometer), column(Sensor::Accelerometer), &o.g_axes, "g-axes")?, o.g),
            (Sensor::Magnetometer, mapped(s.triad(Sensor::Magnetometer), column(Sensor::Magnetometer), &o.h_axes, "h-axes")?, o.h),
        ];
        // a temperature column whose span allows no terms: read, said, and no model
        let mut warnings = vec![];
        let flat = s.temp.as_ref().map(|t| temperature::range(t)).filter(|(lo, hi)| o.temp_order.is_none() && hi - lo < temperature::MIN_SPAN_C);
        if let Some((low_c, high_c)) = flat {
            warnings.push(Warning::TemperatureConstant { low_c, high_c, min_span_c: temperature::MIN_SPAN_C });
        }
        let temps = s.temp.as_ref().filter(|_| flat.is_none()).map(|t| {
            let basis = Basis::of(t);
            let (lo, hi) = temperature::range(t);
            Temps {
                basis,
                x: t.iter().map(|&v| basis.x(v)).collect(),
                ref_c: o.temp_ref_c,
                range_c: [lo, hi],
                setpoints: temperature::setpoints(t),
            }
        });
        let one = |(sensor, input, field): (Sensor, Option<(Readings<'a>, AxisMap)>, f64)| -> Result<Option<Triad<'a>>> {
            let Some((raw, axes)) = input else { return Ok(None) };
            let mut sf = sensor_frame::fit(&raw, Poly { order: 0, x: None }, field, sensor.name(), None)?;
            let mut order_choice = None;
            let mut x_ref = 0.0;
            if let Some(tp) = &temps {
                let span = tp.range_c[1] - tp.range_c[0];
                let inputs = temperature::OrderInputs { x: &tp.x, requested: o.temp_order, setpoints: tp.setpoints.len(), span_c: span };
                let (fit, choice) = temperature::fit_order(&raw, field, sensor.name(), sf, &inputs)?;
                (sf, order_choice, x_ref) = (fit, Some(choice), tp.basis.x(tp.ref_c));
            }
            let at_ref = Poly { order: sf.order, x: Some(std::slice::from_ref(&x_ref)) }.at(&sf.theta, 0);
            let cal = TriadCal::from_sf(&at_ref);
            Ok(Some(Triad {
                sensor,
                raw,
                field,
                axes,
                sf,
                order_choice,
                cal,
                za_ok: false,
                roll_fix: None,
                xa: None,
                unobservable: vec![],
                analysis: OnceLock::new(),
            }))
        };
        // the two triads and the roll groups on their own (natively at the same time)
        let [g, h] = inputs;
        let ((g, h), groups) =
            crate::base::blocks::both(s.len(), || crate::base::blocks::both(s.len(), || one(g), || one(h)), || z_align::roll_groups(s));
        let triads: Vec<Triad<'a>> = [g?, h?].into_iter().flatten().collect();
        let groups = groups?;
        let (mut dip_used, mut dip_source) = (o.dip_deg, super::report::DipSource::Given);
        if dip_used.is_none() && triads.len() == 2 {
            let x = temps.as_ref().map(|t| t.x.as_slice());
            let (g, h) = (triads[0].ortho_at(x), triads[1].ortho_at(x));
            dip_used = Some(dip_stats_of(s.len(), 1, |i| (g(i), h(i))).0);
            dip_source = super::report::DipSource::RowMean;
        }
        let expected = s.angles.as_ref().map(|a| Expected::new(a, dip_used));
        Ok(Fit {
            samples,
            options: o,
            triads,
            groups,
            expected,
            temps,
            dip_used,
            dip_source,
            steps: vec![Step::Sf],
            warnings,
            relative: None,
        })
    }

    /// Step 2: φ, θ of each triad from the roll groups, where there are any.
    pub fn align_z(&mut self) -> Result<()> {
        if self.groups.is_empty() {
            return Ok(());
        }
        let n = self.samples.len();
        let x = self.temps.as_ref().map(|t| t.x.as_slice());
        for t in &mut self.triads {
            let expected_z: Option<Vec<f64>> =
                self.expected.as_ref().and_then(|x| (0..n).map(|i| x.of(t.sensor, i).map(|v| v.z)).collect());
            match z_align::solve(t.ortho_at(x), n, &self.groups, expected_z.as_deref(), t.sensor.name()) {
                Ok((phi, theta, u)) => {
                    (t.cal.phi, t.cal.theta, t.za_ok) = (phi, theta, true);
                    let tilt_deg = u.z.clamp(-1.0, 1.0).acos().to_degrees();
                    if tilt_deg > 30.0 {
                        let fix = AxisMap::with_z_along(&u);
                        t.roll_fix = Some(fix);
                        let mapping = AxisMap::nearest(&(fix.matrix() * t.axes.matrix())).to_string();
                        self.warnings.push(Warning::RollAxisTilted { sensor: t.sensor, tilt_deg, mapping });
                    }
                }
                Err(Error::Unobservable { parameters, reason, .. }) => {
                    self.warnings.push(Warning::ZAlignSkipped { sensor: t.sensor, reason });
                    t.unobservable.extend(parameters);
                }
                Err(e) => return Err(e),
            }
        }
        if self.triads.iter().any(|t| t.za_ok) {
            self.steps.push(Step::Za);
        }
        Ok(())
    }

    /// Step 3: ψ of each triad from the tool faces the table angles give.
    pub fn align_x(&mut self) {
        let Some(x) = &self.expected else { return };
        let n = self.samples.len();
        let temps = self.temps.as_ref().map(|t| t.x.as_slice());
        for t in &mut self.triads {
            if t.sensor == Sensor::Magnetometer && self.dip_used.is_none() {
                self.warnings.push(Warning::XAlignNeedsDip { sensor: t.sensor });
                t.unobservable.push("psi".into());
                continue;
            }
            let at = |i: usize| x.toolface(t.sensor, i).unwrap_or([0.0, 0.0, 1.0]);
            let rz = TriadCal { phi: t.cal.phi, theta: t.cal.theta, psi: 0.0, ..TriadCal::default() }.r_matrix();
            let solved = {
                let ortho = t.ortho_at(temps);
                x_align::solve(
                    n,
                    |i| rz * ortho(i),
                    |i| {
                        let [_, s, c] = at(i);
                        (s, c)
                    },
                )
            };
            match solved {
                Some((psi, used)) => {
                    t.cal.psi = psi;
                    t.xa = Some(used);
                }
                None => {
                    self.warnings.push(Warning::XAlignSkipped { sensor: t.sensor });
                    t.unobservable.push("psi".into());
                }
            }
        }
        if self.triads.iter().any(|t| t.xa.is_some()) {
            self.steps.push(Step::Xa);
        }
    }

    /// The triad of `sensor`, if the file has it.
    pub fn triad(&self, sensor: Sensor) -> Option<&Triad<'a>> {
        self.triads.iter().find(|t| t.sensor == sensor)
    }
    /// The rows' temperature coordinates, if any.
    pub fn x(&self) -> Option<&[f64]> {
        self.temps.as_ref().map(|t| t.x.as_slice())
    }
}
