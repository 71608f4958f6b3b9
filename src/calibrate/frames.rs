//! Step 1 for every triad of the file (docs/MODEL.md §3.1), with what the later steps
//! take from the file: the roll groups, the rows' temperatures and the dip step 3 uses.

use super::expected::Expected;
use super::rolls::{self, RollGroup};
use super::sensor_frame;
use super::temperature::{self, Basis};
use super::triad::{mapped, Readings, Temps, Triad};
use super::Options;
use crate::base::axes::AxisMap;
use crate::base::error::Result;
use crate::base::geometry::dip_stats_of;
use crate::base::information::Poly;
use crate::base::model::TriadCal;
use crate::base::params::Sensor;
use crate::base::samples::Samples;
use crate::base::warning::Warning;
use serde::{Deserialize, Serialize};
use std::borrow::Cow;

/// Where the dip the calibration used came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
#[serde(rename_all = "snake_case")]
pub enum DipSource {
    /// Typed by the user (`--dip`, the page's dip field).
    #[serde(alias = "user")]
    Given,
    /// The mean over the rows of the dip between gravity and field (docs/MODEL.md §3.5).
    #[serde(alias = "mean of (24) over the rows")]
    RowMean,
    /// No dip: one triad, or nothing needed it.
    #[default]
    None,
}

impl std::fmt::Display for DipSource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            DipSource::Given => "given",
            DipSource::RowMean => "mean of the rows' dips",
            DipSource::None => "none",
        })
    }
}

/// What step 1 gives the later steps.
pub struct Frames<'a> {
    /// The triads in the file, accelerometer first, with their sensor frames.
    pub triads: Vec<Triad<'a>>,
    pub groups: Vec<RollGroup>,
    /// The fields the table angles say each row sees (with table angles).
    pub expected: Option<Expected>,
    pub temps: Option<Temps>,
    /// The dip step 3 uses: the user's, or the mean of the rows' dips.
    pub dip_used: Option<f64>,
    pub dip_source: DipSource,
    pub warnings: Vec<Warning>,
}

/// Step 1 for every triad in the file (on both at once natively), with the roll groups;
/// then the dip used by step 3 and the fields the table angles say each row should see.
pub fn fit<'a>(samples: &Cow<'a, Samples>, o: &Options) -> Result<Frames<'a>> {
    let s: &Samples = samples;
    let file: Option<&'a Samples> = match samples {
        Cow::Borrowed(b) => Some(b),
        Cow::Owned(_) => None,
    };
    let column = |sensor| file.and_then(|f| f.triad(sensor));
    let inputs = [
        (Sensor::Accelerometer, mapped(s.triad(Sensor::Accelerometer), column(Sensor::Accelerometer), o.g_axes), o.g),
        (Sensor::Magnetometer, mapped(s.triad(Sensor::Magnetometer), column(Sensor::Magnetometer), o.h_axes), o.h),
    ];
    // a temperature column whose span allows no terms: read, said, and no model
    let mut warnings = vec![];
    let flat =
        s.temp.as_ref().map(|t| temperature::range(t)).filter(|(lo, hi)| o.temp_order.is_none() && hi - lo < temperature::MIN_SPAN_C);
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
        let mut sf = sensor_frame::fit(&raw, Poly { order: 0, x: None }, field, sensor, None)?;
        let mut order_choice = None;
        let mut x_ref = 0.0;
        if let Some(tp) = &temps {
            let span = tp.range_c[1] - tp.range_c[0];
            let inputs = temperature::OrderInputs { x: &tp.x, requested: o.temp_order, setpoints: tp.setpoints.len(), span_c: span };
            let (fit, choice) = temperature::fit_order(&raw, field, sensor, sf, &inputs)?;
            (sf, order_choice, x_ref) = (fit, Some(choice), tp.basis.x(tp.ref_c));
        }
        let at_ref = Poly { order: sf.order, x: Some(std::slice::from_ref(&x_ref)) }.at(&sf.theta, 0);
        let cal = TriadCal::from_sf(&at_ref);
        Ok(Some(Triad { sensor, raw, field, axes, sf, order_choice, cal, za_ok: false, roll_fix: None, xa: None, unobservable: vec![] }))
    };
    // the two triads and the roll groups on their own (natively at the same time)
    let [g, h] = inputs;
    let ((g, h), groups) =
        crate::base::blocks::both(s.len(), || crate::base::blocks::both(s.len(), || one(g), || one(h)), || rolls::roll_groups(s));
    let triads: Vec<Triad<'a>> = [g?, h?].into_iter().flatten().collect();
    let groups = groups?;
    let (mut dip_used, mut dip_source) = (o.dip_deg, DipSource::Given);
    if dip_used.is_none() && triads.len() == 2 {
        let x = temps.as_ref().map(|t| t.x.as_slice());
        let (g, h) = (triads[0].ortho_at(x), triads[1].ortho_at(x));
        dip_used = Some(dip_stats_of(s.len(), 1, |i| (g(i), h(i))).0);
        dip_source = DipSource::RowMean;
    }
    let expected = s.angles.as_ref().map(|a| Expected::new(a, dip_used));
    Ok(Frames { triads, groups, expected, temps, dip_used, dip_source, warnings })
}
