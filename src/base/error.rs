//! One error type for the whole crate. Every variant says where (line, column,
//! parameter) and what was expected, as data and in `Display`.

use std::fmt;

/// Everything that can go wrong between text in and results out.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// A CSV problem at a 1-based line (and, where it applies, column).
    Csv { line: usize, column: Option<usize>, column_name: Option<String>, message: String },
    /// A bad value for a named parameter or option (`--dip`, `--g-axes`, …).
    Input { parameter: String, message: String },
    /// The data cannot determine some parameters of a triad.
    Unobservable { sensor: String, parameters: Vec<String>, reason: String },
    /// The input exceeds a documented limit.
    TooLarge { what: String, limit: String, found: String },
}

/// Crate-wide result alias.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    pub(crate) fn input(parameter: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Input { parameter: parameter.into(), message: message.into() }
    }
    pub(crate) fn csv(line: usize, column: Option<usize>, name: Option<&str>, message: impl Into<String>) -> Self {
        Error::Csv { line, column, column_name: name.map(str::to_string), message: message.into() }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Csv { line, column, column_name, message } => {
                write!(f, "line {line}")?;
                match (column, column_name) {
                    (Some(c), Some(n)) => write!(f, ", column {c} ({n})")?,
                    (Some(c), None) => write!(f, ", column {c}")?,
                    _ => {}
                }
                write!(f, ": {message}")
            }
            Error::Input { parameter, message } => write!(f, "{parameter}: {message}"),
            Error::Unobservable { sensor, parameters, reason } => {
                write!(f, "{sensor}: not observable: {} — {reason}", parameters.join(", "))
            }
            Error::TooLarge { what, limit, found } => {
                write!(f, "{what} is too large: {found} (limit {limit})")
            }
        }
    }
}

impl std::error::Error for Error {}
