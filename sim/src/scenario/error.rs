//! The scenario error: which file, which key (full dotted path), where in the
//! file, and what is wrong including the allowed range or values.

use std::fmt;
use std::path::PathBuf;

/// A scenario error naming the file, the key and the allowed range or values.
///
/// Displayed as `FILE:LINE:COLUMN: key `KEY`: WHAT (allowed: RANGE)`; the line
/// and column are left out when unknown and the key when the error is not about
/// one key (unreadable file, TOML syntax).
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioError {
    /// File the error is about (as given by the caller).
    pub file: PathBuf,
    /// Full dotted key path, e.g. `environment.gusts[1].speed_mps`, or a
    /// command-line option such as `--dt`; empty when not about one key.
    pub key: String,
    /// 1-based line in the file, when known.
    pub line: Option<u32>,
    /// 1-based column (in characters) in the file, when known.
    pub column: Option<u32>,
    /// What is wrong.
    pub kind: ScenarioErrorKind,
}

impl std::error::Error for ScenarioError {}

/// The text of the file at `path`, or a [`ScenarioErrorKind::Read`] error
/// naming it (scenario and campaign files alike).
pub(crate) fn read_input_file(path: &std::path::Path) -> Result<String, ScenarioError> {
    std::fs::read_to_string(path).map_err(|err| ScenarioError {
        file: path.to_path_buf(),
        key: String::new(),
        line: None,
        column: None,
        kind: ScenarioErrorKind::Read {
            reason: err.to_string(),
        },
    })
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
            if let Some(column) = self.column {
                write!(f, ":{column}")?;
            }
        }
        if !self.key.is_empty() {
            write!(f, ": key `{}`", self.key)?;
        }
        write!(f, ": {}", self.kind)
    }
}

/// The kinds of scenario errors; each message states what is allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioErrorKind {
    /// The file could not be read.
    #[error("cannot read the scenario file: {reason}")]
    Read {
        /// Operating-system reason.
        reason: String,
    },
    /// The text is not valid TOML.
    #[error("TOML syntax error: {reason}")]
    Syntax {
        /// Parser message.
        reason: String,
    },
    /// Unknown key, wrong type or bad enum string (message from the
    /// deserializer, which lists the expected keys, type or values).
    #[error("{reason}")]
    Schema {
        /// Deserializer message, e.g. "unknown field `x`, expected one of ...".
        reason: String,
    },
    /// A required key or table is absent.
    #[error("required key is missing (allowed: {allowed})")]
    Missing {
        /// What the key accepts.
        allowed: String,
    },
    /// A number is outside its allowed range.
    #[error("value {value} is out of range (allowed: {allowed})")]
    OutOfRange {
        /// The offending value as written (in file units).
        value: String,
        /// The allowed range (in file units).
        allowed: String,
    },
    /// A number is NaN or infinite.
    #[error("value {value} is not a finite number (allowed: {allowed})")]
    NotFinite {
        /// The offending value.
        value: String,
        /// The allowed range (in file units).
        allowed: String,
    },
    /// Two mutually exclusive keys were both given.
    #[error("cannot be given together with `{other}` (allowed: exactly one of the two)")]
    BothGiven {
        /// Full dotted path of the other key.
        other: String,
    },
    /// Neither of two mutually exclusive keys was given.
    #[error("neither this key nor `{other}` is given (allowed: exactly one of the two)")]
    NeitherGiven {
        /// Full dotted path of the other key.
        other: String,
    },
    /// A name is not one of the allowed names.
    #[error("unknown name \"{value}\" (allowed values: {allowed})")]
    UnknownName {
        /// The name as written.
        value: String,
        /// The allowed names, comma separated.
        allowed: String,
    },
    /// The polar file does not exist.
    #[error(
        "polar file {} does not exist (allowed: an existing file; a relative path is resolved against the scenario's folder)",
        resolved.display()
    )]
    PolarFileMissing {
        /// The path after resolving against the scenario's folder.
        resolved: PathBuf,
    },
    /// The polar file exists but is not a regular file (a folder, a device).
    #[error(
        "polar file {} is {what}, not a regular file (allowed: a CSV file `alpha_deg,cl,cd[,re]`; a relative path is resolved against the scenario's folder)",
        resolved.display()
    )]
    PolarFileNotRegular {
        /// The path after resolving against the scenario's folder.
        resolved: PathBuf,
        /// What it is instead ("a folder", "a device or special file").
        what: &'static str,
    },
    /// A string that must be a safe file name is not one.
    #[error("{value:?} is not an allowed name (allowed: {allowed})")]
    InvalidName {
        /// The name as written (or as derived, e.g. from the file name).
        value: String,
        /// The allowed character set and length.
        allowed: String,
    },
    /// Values that are each valid but do not fit together.
    #[error("{reason} (allowed: {allowed})")]
    Inconsistent {
        /// What does not fit.
        reason: String,
        /// What would be accepted.
        allowed: String,
    },
}
