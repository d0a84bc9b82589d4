//! Why a report could not be made: bad input (the table) or a failure of the tool itself.

use bssrdf_runtime::FormatError;
use std::path::PathBuf;

use crate::models::RangeError;

/// Why a report could not be made. [`is_bad_input`](Self::is_bad_input) separates what the user
/// gave wrong (a table that does not validate, is outside its model's range or answers non-finite
/// values) from failures of drawing or writing; the CLI maps the two to exit codes 2 and 1.
#[derive(Debug)]
pub enum ReportError {
    /// The table does not parse or validate.
    Table {
        /// The table's name in the report.
        name: String,
        /// Why.
        source: FormatError,
    },
    /// The header's η or g is outside its model's range.
    Range {
        /// The table's name in the report.
        name: String,
        /// Which parameter, and the range.
        source: RangeError,
    },
    /// The table (or an error measured against it) is not finite.
    NotFinite {
        /// The table's name in the report.
        name: String,
        /// What is not finite, and where.
        what: String,
    },
    /// Drawing a plot or encoding its PNG failed.
    Plot(String),
    /// Writing a report file failed.
    Io {
        /// The file or folder.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
}

impl ReportError {
    /// Whether the input (the table) is at fault rather than the tool or the file system.
    pub fn is_bad_input(&self) -> bool {
        matches!(
            self,
            ReportError::Table { .. } | ReportError::Range { .. } | ReportError::NotFinite { .. }
        )
    }
}

impl std::fmt::Display for ReportError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ReportError::Table { name, source } => write!(f, "{name}: {source}"),
            ReportError::Range { name, source } => write!(f, "{name}: the table's {source}"),
            ReportError::NotFinite { name, what } => write!(f, "{name}: {what}"),
            ReportError::Plot(m) => f.write_str(m),
            ReportError::Io { path, source } => write!(f, "{}: {source}", path.display()),
        }
    }
}

impl std::error::Error for ReportError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            ReportError::Table { source, .. } => Some(source),
            ReportError::Range { source, .. } => Some(source),
            ReportError::Io { source, .. } => Some(source),
            ReportError::NotFinite { .. } | ReportError::Plot(_) => None,
        }
    }
}
