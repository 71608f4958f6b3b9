//! What a result says besides its numbers (reading a file, calibrating, applying,
//! correcting a survey). Each warning is data (a `code` and the figures behind it) with a
//! neutral message; the CLI and the page add their own words for what the user should
//! change (a flag, a field). A survey correction's warnings write only `code`, `run`,
//! `lines`, `terms` and `message`: their other figures are `#[serde(skip)]`.

use crate::base::axes::AxisMap;
use crate::base::line_list::{line_list, LineStyle};
use crate::base::params::Sensor;
use serde::{Deserialize, Serialize, Serializer};

/// One warning of a report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
#[serde(tag = "code", rename_all = "snake_case")]
pub enum Warning {
    /// The roll groups turn the field about an axis far from the triad's z axis; `mapping`
    /// (of the raw columns) puts that axis on body z.
    RollAxisTilted { sensor: Sensor, tilt_deg: f64, mapping: AxisMap },
    /// Step 2 could not run for this triad.
    ZAlignSkipped { sensor: Sensor, reason: String },
    /// Step 3 of the magnetometer needs the dip, and none was given.
    XAlignNeedsDip { sensor: Sensor },
    /// Step 3 could not run: too few rows with the field off the roll axis.
    XAlignSkipped { sensor: Sensor },
    /// The dip (24) varies so much that the triads cannot share axes; `mapping` is the
    /// magnetometer mapping (of its raw columns) that makes the dip most constant.
    AxesNotShared {
        sensor: Sensor,
        dip_std_deg: f64,
        dip_mean_deg: f64,
        rows: usize,
        mapping: AxisMap,
        mapped_dip_mean_deg: f64,
        mapped_dip_std_deg: f64,
    },
    /// The mean dip has the opposite sign of the given dip: one triad is reversed.
    ReversedTriad { sensor: Sensor, dip_mean_deg: f64, given_dip_deg: f64, mapping: AxisMap, mapped_dip_mean_deg: f64 },
    /// The triad is left-handed relative to the table; `mapping` fixes it.
    Mirrored { sensor: Sensor, mapping: AxisMap },
    /// The triad's axes are far from the body axes; `mapping` puts them there.
    AxesOffBody { sensor: Sensor, angle_deg: f64, mapping: AxisMap },
    /// The orientations barely separate some parameters (fitted, but weak).
    NearlyUnobservable { sensor: Sensor, parameters: Vec<String>, condition_number_scaled: f64 },
    /// The sensor-frame solver stopped at its iteration limit.
    IterationLimit { sensor: Sensor },
    /// The sensor-frame solver's damped normal equations could not be factored even at
    /// its largest damping: it stopped where it was.
    SolverSingular { sensor: Sensor },
    /// As many rows as parameters: no residual, no standard errors.
    NoDegreesOfFreedom { sensor: Sensor, rows: usize },
    /// Only every `stride`-th row is listed in the per-row quality figures.
    RowsDecimated { rows: usize, stride: usize },
    /// A row left out of the fit as a suspected gross error.
    GrossError { line: usize, triad: String, residual_sigma: f64, limit_sigma: f64 },
    /// More rows left out than are listed one by one (see `excluded_rows`).
    MoreGrossErrors { count: usize },
    /// Suspected gross errors the user kept in the fit.
    GrossErrorsKept { lines: Vec<usize>, limit_sigma: f64 },
    /// So many rows are beyond the limit that the readings were not at rest.
    NotStatic { rows_beyond: usize, rows: usize, limit_sigma: f64 },
    /// Rows the fit rests on alone: a gross error there would be absorbed, not seen.
    Untestable { lines: Vec<usize>, max_leverage: f64 },
    /// Leaving the suspects out would make the fit impossible: they were kept.
    ExclusionFailed { lines: Vec<usize>, reason: String },
    /// Columns the file has that the calibration does not use.
    IgnoredColumns { columns: Vec<String> },
    /// Rows (`lines`: the first 100 of `rows`) whose temperature is outside the range the
    /// calibration's temperature model was fitted over; they are corrected by extrapolation.
    TemperatureOutOfRange { range_c: [f64; 2], rows: usize, lines: Vec<usize> },
    /// The median total field (or gravity) of the rows is far from the reference.
    FarFromReference { sensor: Sensor, median: f64, reference: f64, units: String },
    /// The temperature column was read, but its span (`low_c`…`high_c`) is below the
    /// `min_span_c` a temperature model needs: the calibration has none.
    TemperatureConstant { low_c: f64, high_c: f64, min_span_c: f64 },
    /// Lines above the header that are neither column names nor readings (an instrument's
    /// preamble), skipped.
    Preamble { lines: Vec<usize> },
    /// A triad's columns have other names than `gx…`/`hx…` (`Bx`, `ax`, `mag_x` …) and were
    /// read as that triad.
    ColumnsReadAs { sensor: Sensor, line: usize, columns: Vec<String> },
    /// Rows directly under a header whose cells are all non-numeric (units), skipped.
    UnitsRow { lines: Vec<usize> },
    /// Numbers written with a decimal comma, read as decimals; `line` is the first.
    DecimalComma { separator: String, line: usize },
    /// Lines that repeat the header (files joined one after the other), skipped.
    RepeatedHeader { lines: Vec<usize> },
    /// The last line has fewer fields than the header and no line end (logging stopped
    /// mid-line), dropped.
    TruncatedLastLine { line: usize, fields: usize, columns: usize },
    /// Applying: the file has this triad's columns, the calibration has no such triad.
    ColumnsUnused { sensor: Sensor },
    /// Applying: the calibration has this triad, the file has none of its columns.
    TriadUnused { sensor: Sensor },
    /// Applying: how a triad's unit was found where nobody gave it (inferred from its
    /// field, or unknown: then Btotal is checked in field units).
    UnitAssumed { sensor: Sensor, unit: String, known: bool, note: String },
    /// Applying: the dip is not checked: the calibration used none and no reference dip
    /// was given.
    DipNotChecked,
    /// Applying: the reference field and dip are the calibration's own (right for a check
    /// in the same lab, not for a survey elsewhere).
    ReferenceIsCalibration,
    /// Applying: what the World Magnetic Model says of its own result (e.g. near a pole).
    ModelNote { text: String },
    /// Applying: the calibration has a temperature model and the file no temperature
    /// column read (`column`: one the intake did not take as temperature); corrected at T_ref.
    TemperatureNotRead { column: Option<String>, ref_c: Vec<f64> },
    /// Applying: too many rows for the per-row predicted errors.
    PredictionSkipped { rows: usize, limit: usize },
    /// Applying: no predicted errors (no covariance, or the alignment angles were not estimated).
    NoPrediction,
    /// Applying: predicted errors without the shots' own reading noise.
    PredictionWithoutNoise,
    /// Correcting: shots (`lines`) whose best axial component still misses the reference
    /// total field and dip by more than `limit_sigma` σ.
    AxialMisfit {
        lines: Vec<usize>,
        #[serde(skip)]
        limit_sigma: f64,
    },
    /// Correcting: shots kept as measured (marked failed), the `reason`, and the reference
    /// (`field` in field units, `dip_deg`) they were corrected against.
    NotCorrected {
        lines: Vec<usize>,
        #[serde(skip)]
        reason: String,
        #[serde(skip)]
        field: f64,
        #[serde(skip)]
        dip_deg: f64,
    },
    /// Correcting: MSA of a run stopped after `iterations` without converging.
    MsaNotConverged {
        run: String,
        lines: Vec<usize>,
        #[serde(skip)]
        iterations: usize,
    },
    /// Correcting: all shots of a run within `span_deg` of one tool face (`toolface_deg`).
    OneToolface {
        run: String,
        lines: Vec<usize>,
        #[serde(skip)]
        span_deg: f64,
        #[serde(skip)]
        toolface_deg: f64,
    },
    /// Correcting: MSA terms a run's shots do not resolve (posterior σ above half the
    /// prior's), with the run's attitudes and per term why.
    MsaUnresolved {
        run: String,
        lines: Vec<usize>,
        terms: Vec<String>,
        #[serde(skip)]
        why: Box<Unresolved>,
    },
    /// Correcting: shots corrected with an azimuth σ above `limit_deg`.
    WeakAzimuth {
        lines: Vec<usize>,
        #[serde(skip)]
        limit_deg: f64,
    },
    /// Correcting, a note: what the axial correction keeps and what it fits.
    AxialKeepsTransverse,
    /// Correcting, a note: MSA's b_z takes the run's axial interference.
    MsaBzAbsorbsAxial,
    /// Correcting, a note: the corrected azimuths' σ leaves the shots' noise out.
    CorrectionWithoutNoise,
    /// A warning a calibration file carries that this version does not know (written by
    /// a newer drillcal), kept with its code and message.
    Other { original_code: String, text: String },
}

impl Warning {
    /// The triad whose axis mapping would change, and the mapping, where the warning
    /// suggests one.
    pub fn suggested_mapping(&self) -> Option<(Sensor, AxisMap)> {
        match self {
            Warning::RollAxisTilted { sensor, mapping, .. }
            | Warning::AxesNotShared { sensor, mapping, .. }
            | Warning::ReversedTriad { sensor, mapping, .. }
            | Warning::Mirrored { sensor, mapping }
            | Warning::AxesOffBody { sensor, mapping, .. } => Some((*sensor, *mapping)),
            _ => None,
        }
    }
    /// The same, to be rewritten (the verdict's joint mapping replaces each triad's own);
    /// the variants are those of [`Warning::suggested_mapping`].
    pub fn suggested_mapping_mut(&mut self) -> Option<(Sensor, &mut AxisMap)> {
        match self {
            Warning::RollAxisTilted { sensor, mapping, .. }
            | Warning::AxesNotShared { sensor, mapping, .. }
            | Warning::ReversedTriad { sensor, mapping, .. }
            | Warning::Mirrored { sensor, mapping }
            | Warning::AxesOffBody { sensor, mapping, .. } => Some((*sensor, mapping)),
            _ => None,
        }
    }
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Warning::RollAxisTilted { sensor, tilt_deg, .. } => write!(
                f,
                "{sensor}: the roll axis is {tilt_deg:.1}° from the triad's z axis; the roll (tool) axis must be body z — check the axis mapping"
            ),
            Warning::ZAlignSkipped { sensor, reason } => write!(f, "{sensor}: Z-axis alignment skipped: {reason}"),
            Warning::XAlignNeedsDip { sensor } => write!(f, "{sensor}: X-axis alignment needs the dip"),
            Warning::XAlignSkipped { sensor } => {
                write!(f, "{sensor}: X-axis alignment skipped: fewer than 2 rows with the field off the roll axis")
            }
            Warning::AxesNotShared { dip_std_deg, dip_mean_deg, rows, mapping, mapped_dip_mean_deg, mapped_dip_std_deg, .. } => write!(
                f,
                "the dip spread is {dip_std_deg:.1}° (std over {rows} rows, mean {dip_mean_deg:.1}°): the two triads do not share axes. Mapping the magnetometer by {mapping} (with the accelerometer's roll axis on z) makes the dip {mapped_dip_mean_deg:.2}° ± {mapped_dip_std_deg:.2}°"
            ),
            Warning::ReversedTriad { dip_mean_deg, given_dip_deg, mapping, mapped_dip_mean_deg, .. } => write!(
                f,
                "the mean dip {dip_mean_deg:.2}° has the opposite sign of the given dip {given_dip_deg}°: one triad is reversed (left-handed or mirrored). Mapping the magnetometer by {mapping} gives {mapped_dip_mean_deg:.2}°"
            ),
            Warning::Mirrored { sensor, mapping } => write!(
                f,
                "{sensor}: the triad is mirrored (left-handed) relative to the table: the model cannot represent it (det A > 0). The axis mapping {mapping} of the raw columns fixes it"
            ),
            Warning::AxesOffBody { sensor, angle_deg, mapping } => {
                write!(f, "{sensor}: the triad's axes are {angle_deg:.0}° from the body frame; the axis mapping {mapping} would put them on the body axes")
            }
            Warning::NearlyUnobservable { sensor, parameters, condition_number_scaled } => write!(
                f,
                "{sensor}: nearly unobservable: {} (scaled condition number {condition_number_scaled:.1e}): the orientations barely separate these parameters; their standard errors are large and the fit may be unreliable",
                parameters.join(", ")
            ),
            Warning::IterationLimit { sensor } => write!(f, "{sensor}: the sensor-frame solver stopped at its iteration limit"),
            Warning::SolverSingular { sensor } => write!(
                f,
                "{sensor}: the sensor-frame solver stopped: its normal equations could not be solved even at the largest damping (a non-finite or broken column?)"
            ),
            Warning::NoDegreesOfFreedom { sensor, rows } => {
                write!(f, "{sensor}: {rows} rows for 9 parameters: no degrees of freedom, standard errors unavailable")
            }
            Warning::RowsDecimated { rows, stride } => {
                write!(f, "{rows} rows: the per-row quality figures list every {stride}-th row; the summary uses all rows")
            }
            Warning::GrossError { line, triad, residual_sigma, limit_sigma } => write!(
                f,
                "line {line}: left out as a suspected gross error (a bumped or disturbed reading): its {triad} residual is {residual_sigma:.1} robust σ (limit {limit_sigma:.1})"
            ),
            Warning::MoreGrossErrors { count } => write!(f, "{count} more rows left out as suspected gross errors (listed in excluded_rows)"),
            Warning::GrossErrorsKept { lines, limit_sigma } => write!(
                f,
                "suspected gross errors kept in the fit (residuals beyond {limit_sigma:.1} robust σ) at {}",
                line_list(lines, LineStyle::Ranges)
            ),
            Warning::NotStatic { rows_beyond, rows, limit_sigma } => write!(
                f,
                "the readings are not static: {rows_beyond} of {rows} rows ({:.0} %) lie beyond {limit_sigma} robust σ of the fit — the module was moving or vibrating; calibration needs readings at rest (nothing was left out)",
                100.0 * *rows_beyond as f64 / (*rows).max(1) as f64
            ),
            Warning::Untestable { lines, max_leverage } => write!(
                f,
                "{}: cannot be checked for gross errors — the fit rests on these readings alone (leverage above {max_leverage}), so an error there is absorbed instead of showing; more orientations or repeated readings give the check redundancy",
                line_list(lines, LineStyle::Ranges)
            ),
            Warning::ExclusionFailed { lines, reason } => {
                write!(f, "leaving out the suspected gross error at {} would leave no usable fit ({reason}): kept", line_list(lines, LineStyle::Ranges))
            }
            Warning::IgnoredColumns { columns } => write!(f, "columns kept and ignored: {}", columns.join(", ")),
            Warning::TemperatureOutOfRange { range_c, rows, lines } => write!(
                f,
                "{rows} rows outside the calibration's temperature range {}–{} °C, corrected by extrapolating its model: {}",
                range_c[0],
                range_c[1],
                line_list(lines, LineStyle::Ranges)
            ),
            Warning::FarFromReference { sensor, median, reference, units } => write!(
                f,
                "{sensor}: the rows' median total {} is {} the reference {} ({units}): the units of the calibration and the reference differ, or the reference is for another place",
                significant(*median),
                how_far(median / reference),
                significant(*reference)
            ),
            Warning::Preamble { lines } => {
                write!(f, "{} above the header skipped: neither column names nor readings", line_list(lines, LineStyle::Ranges))
            }
            Warning::ColumnsReadAs { sensor, line, columns } => {
                let l = sensor.letter();
                write!(f, "line {line}: {} read as the {sensor} ({l}x, {l}y, {l}z)", columns.join(", "))
            }
            Warning::UnitsRow { lines } => write!(f, "{} under the header skipped: every cell non-numeric (units)", line_list(lines, LineStyle::Ranges)),
            Warning::DecimalComma { separator, line } => {
                let sep = if separator == "\t" { "tabs".to_string() } else { format!("'{separator}'") };
                write!(f, "numbers with a decimal comma read as decimals (columns separated by {sep}), from line {line}")
            }
            Warning::RepeatedHeader { lines } => write!(f, "{} repeating the header skipped", line_list(lines, LineStyle::Ranges)),
            Warning::TemperatureConstant { low_c, high_c, min_span_c } => {
                if low_c == high_c {
                    write!(f, "temperature {low_c:.1} °C throughout: no temperature model")
                } else {
                    write!(
                        f,
                        "temperatures {low_c:.1}–{high_c:.1} °C, a span under the {min_span_c} °C a temperature model needs: no temperature model"
                    )
                }
            }
            Warning::TruncatedLastLine { line, fields, columns } => write!(
                f,
                "line {line}, the last, dropped: {fields} of {columns} fields and no line end (logging stopped mid-line)"
            ),
            Warning::ColumnsUnused { sensor } => {
                let l = sensor.letter();
                write!(f, "the file's {l}x, {l}y, {l}z are not used: the calibration has no {sensor}")
            }
            Warning::TriadUnused { sensor } => {
                let l = sensor.letter();
                write!(f, "the calibration's {sensor} is not used: the file has no {l}x, {l}y, {l}z")
            }
            Warning::UnitAssumed { note, .. } => f.write_str(note),
            Warning::DipNotChecked => {
                f.write_str("dip not checked: the calibration used no dip; give a reference dip, or the place and date for the World Magnetic Model")
            }
            Warning::ReferenceIsCalibration => f.write_str(
                "reference: the calibration's own field and dip (a check in the same lab); for a survey elsewhere give the reference field and dip, or the place and date",
            ),
            Warning::ModelNote { text } => write!(f, "World Magnetic Model: {text}"),
            Warning::TemperatureNotRead { column, ref_c } => {
                let refs: Vec<String> = ref_c.iter().map(|t| format!("{t} °C")).collect();
                match column {
                    Some(c) => write!(f, "the file's {c:?} column was not read as temperatures: corrected at the temperature model's reference {}", refs.join(" / ")),
                    None => write!(f, "the file has no temperature column: corrected at the temperature model's reference {}", refs.join(" / ")),
                }
            }
            Warning::PredictionSkipped { rows, limit } => write!(f, "{rows} rows: predicted errors skipped above {limit} rows"),
            Warning::NoPrediction => {
                f.write_str("no predicted errors: the calibration file has no covariance, or did not estimate the alignment angles")
            }
            Warning::PredictionWithoutNoise => {
                f.write_str("predicted errors without the shots' reading noise: the calibration has no noise estimate")
            }
            Warning::AxialMisfit { lines, limit_sigma } => write!(
                f,
                "line(s) {}: even the best axial component misses the reference total field and dip by more than {limit_sigma}σ: interference across the tool, or a wrong reference; the QC after correction says which",
                line_list(lines, LineStyle::Numbers)
            ),
            Warning::NotCorrected { lines, reason, field, dip_deg } => write!(
                f,
                "line(s) {} not corrected (kept as measured, marked failed): {reason}; reference {field} field units, dip {dip_deg}°",
                line_list(lines, LineStyle::Numbers)
            ),
            Warning::MsaNotConverged { run, iterations, .. } => write!(
                f,
                "run {run}: MSA stopped after {iterations} iterations without converging: its terms and corrected shots are the last iterate"
            ),
            Warning::OneToolface { run, lines, span_deg, toolface_deg } => write!(
                f,
                "run {run} (lines {}): all {} shots within {span_deg:.1}° of tool face {toolface_deg:.1}°: a transverse bias or scale factor cannot be told from the Earth field's transverse component without turning the tool",
                line_list(lines, LineStyle::Numbers),
                lines.len()
            ),
            Warning::MsaUnresolved { run, lines, terms, why } => write!(
                f,
                "run {run}: {} not resolved by its {} shots (inclination {:.1}–{:.1}°, azimuth within {:.1}° of {:.1}°); kept near the calibration's values by the prior — {}",
                terms.join(", "),
                lines.len(),
                why.inclination_deg[0],
                why.inclination_deg[1],
                why.azimuth_span_deg,
                why.azimuth_mid_deg,
                why.reasons.join("; ")
            ),
            Warning::WeakAzimuth { lines, limit_deg } => write!(
                f,
                "{} shot(s) corrected with an azimuth σ above {limit_deg}° (lines {}): weak, not to be trusted as corrected",
                lines.len(),
                line_list(lines, LineStyle::Numbers)
            ),
            Warning::AxialKeepsTransverse => f.write_str(
                "axial correction: per shot, gravity and the transverse field are kept and the axial component is the one that best fits the reference total field and dip",
            ),
            Warning::MsaBzAbsorbsAxial => f.write_str(
                "MSA: b_z absorbs the run's axial interference (the drill string's field along the tool is a constant Bz bias along a run), so its estimate is the sensor's residual b_z plus that field and its prior σ includes the axial allowance",
            ),
            Warning::CorrectionWithoutNoise => {
                f.write_str("the calibration has no reading-noise estimate: the corrected azimuths' σ leaves the shots' own noise out")
            }
            Warning::Other { text, .. } => f.write_str(text),
        }
    }
}

/// `x` to 6 significant digits, without trailing zeros (`51000`, `4.99385e9`).
fn significant(x: f64) -> String {
    let a = x.abs();
    if a != 0.0 && !(1e-4..1e7).contains(&a) {
        let s = format!("{x:.5e}");
        return match s.split_once('e') {
            Some((m, e)) if m.contains('.') => format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.')),
            _ => s,
        };
    }
    let digits = (5 - a.log10().floor() as i32).clamp(0, 10) as usize;
    let s = format!("{x:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// A ratio as words: `12 % from`, or a factor once it is more than double or less than half
/// (`97 900 times`, `1/50 of`).
fn how_far(ratio: f64) -> String {
    if !ratio.is_finite() || ratio <= 0.0 {
        return "not comparable with".into();
    }
    if ratio >= 2.0 {
        format!("{} times", significant(float_round(ratio, 3)))
    } else if ratio <= 0.5 {
        format!("1/{} of", significant(float_round(1.0 / ratio, 3)))
    } else {
        let pct = 100.0 * (ratio - 1.0).abs();
        let d = if pct < 10.0 { 1 } else { 0 };
        format!("{pct:.d$} % from")
    }
}

/// `x` rounded to `n` significant digits.
fn float_round(x: f64, n: i32) -> f64 {
    let p = 10f64.powi(n - 1 - x.abs().log10().floor() as i32);
    (x * p).round() / p
}

/// Why MSA terms are not resolved: the run's attitudes, and per term the reason.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Unresolved {
    /// The run's lowest and highest inclination, and the arc its azimuths span and its middle.
    pub inclination_deg: [f64; 2],
    pub azimuth_span_deg: f64,
    pub azimuth_mid_deg: f64,
    /// Per unresolved term: `b_x (posterior σ 0.93 × prior): the shots are at one tool face`.
    pub reasons: Vec<String>,
}

/// Serializes warnings as objects: `code`, the warning's figures, and `message`.
pub fn serialize_all<S: Serializer>(warnings: &[Warning], s: S) -> Result<S::Ok, S::Error> {
    #[derive(Serialize)]
    struct WithMessage<'a> {
        #[serde(flatten)]
        warning: &'a Warning,
        message: String,
    }
    s.collect_seq(warnings.iter().map(|w| WithMessage { warning: w, message: w.to_string() }))
}

/// Serializes notes as their messages alone (a list of strings).
pub fn serialize_messages<S: Serializer>(notes: &[Warning], s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(notes.iter().map(ToString::to_string))
}

/// A warning as [`serialize_all`] writes it, for the page's TypeScript declarations.
#[cfg(feature = "ts")]
#[derive(ts_rs::TS)]
#[ts(export, optional_fields = nullable)]
pub struct WarningWithMessage {
    #[ts(flatten)]
    pub warning: Warning,
    pub message: String,
}

/// Reads `warnings[]` back: each entry by its `code` (its `message` is derived and not
/// read). An entry this version does not know (a newer file) is kept as [`Warning::Other`]
/// with its message, not dropped.
pub fn deserialize_all<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<Warning>, D::Error> {
    let entries = Vec::<serde_json::Value>::deserialize(d)?;
    Ok(entries
        .into_iter()
        .map(|v| {
            Warning::deserialize(&v).unwrap_or_else(|_| {
                let text = |k: &str| v.get(k).and_then(serde_json::Value::as_str).map(str::to_string);
                Warning::Other {
                    original_code: text("code").unwrap_or_default(),
                    text: text("message").or_else(|| v.as_str().map(str::to_string)).unwrap_or_else(|| v.to_string()),
                }
            })
        })
        .collect())
}
