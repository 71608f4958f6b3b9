//! One error type for the whole crate. Every variant says where (line, column,
//! parameter) and what was expected, as data and in `Display`; serialized (docs/FORMATS.md,
//! "Errors as data") with its `kind`, that data and the `message` it displays, so the CLI
//! and the page phrase it without reading the message.

pub use crate::base::parameter::Parameter;
use crate::base::params::Sensor;
use std::fmt;

/// Everything that can go wrong between text in and results out.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// A CSV problem at a 1-based line (and, where it applies, column).
    Csv { line: usize, column: Option<usize>, column_name: Option<String>, reason: String },
    /// A bad value for a named parameter or option (`--dip`, `--g-axes`, …).
    Input { parameter: Parameter, reason: String },
    /// The data cannot determine some parameters of a triad.
    Unobservable { sensor: Sensor, parameters: Vec<String>, reason: String },
    /// The input exceeds a documented limit: `found` (none: more than the limit, not
    /// counted further) against `limit`, both in `unit`; `line` where it was passed.
    TooLarge { what: Oversized, line: Option<usize>, limit: f64, found: Option<f64>, unit: SizeUnit },
}

/// What is too large.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Oversized {
    /// The CSV file (its bytes or its rows).
    File,
    /// One line of it.
    Line,
    /// Its header (its columns).
    Header,
}

/// The unit of a size limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum SizeUnit {
    #[serde(rename = "MiB")]
    Mib,
    #[serde(rename = "bytes")]
    Bytes,
    #[serde(rename = "rows")]
    Rows,
    #[serde(rename = "columns")]
    Columns,
}

impl SizeUnit {
    fn word(self) -> &'static str {
        match self {
            SizeUnit::Mib => "MiB",
            SizeUnit::Bytes => "bytes",
            SizeUnit::Rows => "rows",
            SizeUnit::Columns => "columns",
        }
    }
}

/// Crate-wide result alias.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    pub(crate) fn input(parameter: Parameter, reason: impl Into<String>) -> Self {
        Error::Input { parameter, reason: reason.into() }
    }
    pub(crate) fn csv(line: usize, column: Option<usize>, name: Option<&str>, reason: impl Into<String>) -> Self {
        Error::Csv { line, column, column_name: name.map(str::to_string), reason: reason.into() }
    }
    /// A file of `bytes` bytes (none: more than the limit) over the limit of `max_bytes`.
    pub fn file_too_large(bytes: Option<f64>, max_bytes: usize) -> Self {
        Error::TooLarge {
            what: Oversized::File,
            line: None,
            limit: (max_bytes >> 20) as f64,
            found: bytes.map(|b| b / 1048576.0),
            unit: SizeUnit::Mib,
        }
    }
    /// The parameter an input error names.
    pub fn parameter(&self) -> Option<&Parameter> {
        match self {
            Error::Input { parameter, .. } => Some(parameter),
            _ => None,
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Csv { line, column, column_name, reason } => {
                write!(f, "line {line}")?;
                match (column, column_name) {
                    (Some(c), Some(n)) => write!(f, ", column {c} ({n})")?,
                    (Some(c), None) => write!(f, ", column {c}")?,
                    _ => {}
                }
                write!(f, ": {reason}")
            }
            Error::Input { parameter, reason } => write!(f, "{parameter}: {reason}"),
            Error::Unobservable { sensor, parameters, reason } => {
                write!(f, "{sensor}: not observable: {} — {reason}", parameters.join(", "))
            }
            Error::TooLarge { what, line, limit, found, unit } => {
                match (what, line) {
                    (Oversized::File, _) => f.write_str("the CSV file")?,
                    (Oversized::Line, Some(n)) => write!(f, "line {n}")?,
                    (Oversized::Line, None) => f.write_str("a line")?,
                    (Oversized::Header, Some(n)) => write!(f, "the header (line {n})")?,
                    (Oversized::Header, None) => f.write_str("the header")?,
                }
                f.write_str(" is too large: ")?;
                let u = unit.word();
                match (found, unit, line) {
                    (Some(x), SizeUnit::Mib, _) => write!(f, "{x:.1} {u}")?,
                    (Some(x), _, _) => write!(f, "{x} {u}")?,
                    (None, SizeUnit::Rows, Some(n)) => write!(f, "more rows (line {n})")?,
                    (None, SizeUnit::Rows, None) => f.write_str("more rows")?,
                    (None, _, _) => write!(f, "more than {limit} {u}")?,
                }
                write!(f, " (limit {limit} {u})")
            }
        }
    }
}

impl std::error::Error for Error {}

/// An error as data: `kind`, the variant's fields (an input error's `term` where its
/// parameter is an error model term) and `message`, the text it displays.
impl serde::Serialize for Error {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        #[derive(serde::Serialize)]
        #[serde(tag = "kind", rename_all = "snake_case")]
        enum Data<'a> {
            Csv {
                line: usize,
                column: Option<usize>,
                column_name: Option<&'a str>,
                reason: &'a str,
                message: String,
            },
            Input {
                parameter: &'a Parameter,
                #[serde(skip_serializing_if = "Option::is_none")]
                term: Option<&'a str>,
                #[serde(skip_serializing_if = "Option::is_none")]
                line: Option<usize>,
                #[serde(skip_serializing_if = "Option::is_none")]
                field: Option<&'a str>,
                reason: &'a str,
                message: String,
            },
            Unobservable {
                sensor: Sensor,
                parameters: &'a [String],
                reason: &'a str,
                message: String,
            },
            TooLarge {
                what: Oversized,
                line: Option<usize>,
                limit: f64,
                found: Option<f64>,
                unit: SizeUnit,
                message: String,
            },
        }
        let message = self.to_string();
        match self {
            Error::Csv { line, column, column_name, reason } => {
                Data::Csv { line: *line, column: *column, column_name: column_name.as_deref(), reason, message }
            }
            Error::Input { parameter, reason } => {
                let term = match parameter {
                    Parameter::ErrorModelTerm(code) => Some(code.as_str()),
                    _ => None,
                };
                let (line, field) = match parameter {
                    Parameter::IpmRow { line, field } => (Some(*line), Some(*field)),
                    _ => (None, None),
                };
                Data::Input { parameter, term, line, field, reason, message }
            }
            Error::Unobservable { sensor, parameters, reason } => Data::Unobservable { sensor: *sensor, parameters, reason, message },
            Error::TooLarge { what, line, limit, found, unit } => {
                Data::TooLarge { what: *what, line: *line, limit: *limit, found: *found, unit: *unit, message }
            }
        }
        .serialize(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_display_as_before() {
        let line = Error::TooLarge { what: Oversized::Line, line: Some(7), limit: 1048576.0, found: None, unit: SizeUnit::Bytes };
        assert_eq!(line.to_string(), "line 7 is too large: more than 1048576 bytes (limit 1048576 bytes)");
        let rows = Error::TooLarge { what: Oversized::File, line: Some(9), limit: 2000000.0, found: None, unit: SizeUnit::Rows };
        assert_eq!(rows.to_string(), "the CSV file is too large: more rows (line 9) (limit 2000000 rows)");
        let header = Error::TooLarge { what: Oversized::Header, line: Some(1), limit: 256.0, found: Some(300.0), unit: SizeUnit::Columns };
        assert_eq!(header.to_string(), "the header (line 1) is too large: 300 columns (limit 256 columns)");
        assert_eq!(
            Error::file_too_large(Some(3.0 * 1048576.0 + 1e5), 1 << 21).to_string(),
            "the CSV file is too large: 3.1 MiB (limit 2 MiB)"
        );
        assert_eq!(Error::file_too_large(None, 1 << 21).to_string(), "the CSV file is too large: more than 2 MiB (limit 2 MiB)");
    }

    #[test]
    fn errors_serialize_as_data_with_their_message() -> std::result::Result<(), serde_json::Error> {
        let e = Error::input(Parameter::LimitsB, "no reference field");
        let v = serde_json::to_value(&e)?;
        assert_eq!(
            v,
            serde_json::json!({"kind": "input", "parameter": "limits_b", "reason": "no reference field", "message": "limits b: no reference field"})
        );
        let v = serde_json::to_value(Error::input(Parameter::ErrorModelTerm("MBX1".into()), "bad"))?;
        assert_eq!((v["parameter"].as_str(), v["term"].as_str()), (Some("error_model_term"), Some("MBX1")));
        let v = serde_json::to_value(Error::csv(4, Some(2), Some("gx"), "not a number"))?;
        assert_eq!(v["message"], "line 4, column 2 (gx): not a number");
        assert_eq!((v["kind"].as_str(), v["line"].as_u64(), v["column_name"].as_str()), (Some("csv"), Some(4), Some("gx")));
        let v = serde_json::to_value(Error::file_too_large(None, 1 << 21))?;
        assert_eq!(
            (v["kind"].as_str(), v["unit"].as_str(), v["limit"].as_f64(), v["what"].as_str()),
            (Some("too_large"), Some("MiB"), Some(2.0), Some("file"))
        );
        let v = serde_json::to_value(Error::Unobservable {
            sensor: Sensor::Magnetometer,
            parameters: vec!["phi".into()],
            reason: "flat".into(),
        })?;
        assert_eq!(v["message"], "magnetometer: not observable: phi — flat");
        assert_eq!(v["sensor"], "magnetometer");
        Ok(())
    }
}
