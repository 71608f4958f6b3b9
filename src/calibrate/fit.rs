//! The working state of one calibration and its first three steps, in the order they
//! run (docs/MODEL.md §3): sensor frames, Z-axis alignment, X-axis alignment.

use super::expected::Expected;
use super::relative::Relative;
use super::sensor_frame::{self, SfFit};
use super::z_align::{self, RollGroup};
use super::{x_align, Options};
use crate::axes::AxisMap;
use crate::error::{Error, Result};
use crate::geometry::{dip, toolface};
use crate::model::{ortho, x_align as rot_z, z_align as rot_zy, TriadCal};
use crate::params::{Sensor, Step};
use crate::samples::Samples;
use crate::stats::Welford;
use crate::warning::Warning;
use nalgebra::Vector3;

/// One triad through the steps.
pub struct Triad {
    pub sensor: Sensor,
    /// Raw readings with the axis mapping applied.
    pub raw: Vec<[f64; 3]>,
    pub field: f64,
    pub axes: AxisMap,
    pub sf: SfFit,
    pub cal: TriadCal,
    /// Sensor-frame output `M(r − b)` per row.
    pub ortho: Vec<Vector3<f64>>,
    pub za_ok: bool,
    /// Rows used by step 3 and the expected tool face of every row.
    pub xa: Option<(Vec<usize>, Vec<f64>)>,
    pub unobservable: Vec<String>,
}

impl Triad {
    /// The readings corrected by the calibration as it stands.
    pub fn corrected(&self) -> Vec<Vector3<f64>> {
        let f = self.cal.corrector();
        self.raw.iter().map(|r| f(&Vector3::from(*r))).collect()
    }
}

/// Where the dip used by step 3 came from.
pub const DIP_FROM_USER: &str = "user";
pub const DIP_FROM_ROWS: &str = "mean of (24) over the rows";

/// A calibration in progress.
pub struct Fit<'a> {
    pub samples: &'a Samples,
    pub options: &'a Options,
    /// The triads in the file, accelerometer first.
    pub triads: Vec<Triad>,
    pub groups: Vec<RollGroup>,
    pub expected: Option<Expected>,
    pub dip_used: Option<f64>,
    pub dip_source: &'static str,
    pub steps: Vec<Step>,
    pub warnings: Vec<Warning>,
    pub relative: Option<Relative>,
}

fn mapped(raw: Option<&[[f64; 3]]>, axes: &Option<String>, what: &str) -> Result<Option<(Vec<[f64; 3]>, AxisMap)>> {
    let map = match axes {
        Some(t) if !t.trim().is_empty() => AxisMap::parse(t, what)?,
        _ => AxisMap::IDENTITY,
    };
    Ok(raw.map(|r| (r.iter().map(|x| map.apply(x)).collect(), map)))
}

/// Mean and standard deviation of the dip (24) over the rows (every `stride`-th).
pub fn dip_stats(g: &[Vector3<f64>], h: &[Vector3<f64>], stride: usize) -> (f64, f64) {
    let mut w = Welford::default();
    for i in (0..g.len().min(h.len())).step_by(stride.max(1)) {
        w.add(dip(&g[i], &h[i]).to_degrees());
    }
    if w.n == 0.0 {
        (f64::NAN, f64::NAN)
    } else {
        (w.mean, w.std())
    }
}

/// Applies (φ, θ, ψ) to sensor-frame outputs.
pub fn rotate(c: &[Vector3<f64>], phi: f64, theta: f64, psi: f64) -> Vec<Vector3<f64>> {
    c.iter().map(|v| Vector3::from(rot_z(psi, &rot_zy(phi, theta, &[v.x, v.y, v.z])))).collect()
}

impl<'a> Fit<'a> {
    /// Step 1 for every triad in the file; then the roll groups, the dip used by step 3
    /// and the fields the table angles say each row should see.
    pub fn sensor_frames(s: &'a Samples, o: &'a Options) -> Result<Self> {
        let inputs = [
            (Sensor::Accelerometer, mapped(s.triad(Sensor::Accelerometer), &o.g_axes, "g-axes")?, o.g),
            (Sensor::Magnetometer, mapped(s.triad(Sensor::Magnetometer), &o.h_axes, "h-axes")?, o.h),
        ];
        let mut triads = Vec::new();
        for (sensor, input, field) in inputs {
            let Some((raw, axes)) = input else { continue };
            let sf = sensor_frame::fit(&raw, field, sensor.name())?;
            let ortho = raw.iter().map(|r| Vector3::from(ortho(&sf.p, r))).collect();
            let cal = TriadCal::from_sf(&sf.p);
            triads.push(Triad { sensor, raw, field, axes, sf, cal, ortho, za_ok: false, xa: None, unobservable: vec![] });
        }
        let groups = z_align::roll_groups(s)?;
        let (mut dip_used, mut dip_source) = (o.dip_deg, DIP_FROM_USER);
        if dip_used.is_none() && triads.len() == 2 {
            dip_used = Some(dip_stats(&triads[0].ortho, &triads[1].ortho, 1).0);
            dip_source = DIP_FROM_ROWS;
        }
        let expected = s.angles.as_ref().map(|a| Expected::new(a, dip_used));
        Ok(Fit {
            samples: s,
            options: o,
            triads,
            groups,
            expected,
            dip_used,
            dip_source,
            steps: vec![Step::Sf],
            warnings: vec![],
            relative: None,
        })
    }

    /// Step 2: φ, θ of each triad from the roll groups, where there are any.
    pub fn align_z(&mut self) -> Result<()> {
        if self.groups.is_empty() {
            return Ok(());
        }
        let n = self.samples.len();
        for t in &mut self.triads {
            let expected_z: Option<Vec<f64>> =
                self.expected.as_ref().and_then(|x| (0..n).map(|i| x.of(t.sensor, i).map(|v| v.z)).collect());
            match z_align::solve(&t.ortho, &self.groups, expected_z.as_deref(), t.sensor.name()) {
                Ok((phi, theta, u)) => {
                    (t.cal.phi, t.cal.theta, t.za_ok) = (phi, theta, true);
                    let tilt_deg = u.z.clamp(-1.0, 1.0).acos().to_degrees();
                    if tilt_deg > 30.0 {
                        self.warnings.push(Warning::RollAxisTilted { sensor: t.sensor, tilt_deg });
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
        for t in &mut self.triads {
            let tf: Vec<f64> = match t.sensor {
                Sensor::Accelerometer => (0..n).map(|i| toolface(&x.g(i))).collect(),
                Sensor::Magnetometer if self.dip_used.is_some() => (0..n).map(|i| x.h(i).map_or(0.0, |h| toolface(&h))).collect(),
                Sensor::Magnetometer => {
                    self.warnings.push(Warning::XAlignNeedsDip { sensor: t.sensor });
                    t.unobservable.push("psi".into());
                    continue;
                }
            };
            let cz = rotate(&t.ortho, t.cal.phi, t.cal.theta, 0.0);
            match x_align::solve(&cz, &tf) {
                Some((psi, used)) => {
                    t.cal.psi = psi;
                    t.xa = Some((used, tf));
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
    pub fn triad(&self, sensor: Sensor) -> Option<&Triad> {
        self.triads.iter().find(|t| t.sensor == sensor)
    }
}
