//! The errors that end a command, and the one exit-code rule.
//!
//! - **2**: anything the user gave wrong — a bad option or value, a value outside a model's
//!   range, a missing, unreadable or invalid input file, an output path that cannot be written
//!   (missing or read-only directory, a directory, `.` or `/`), outputs that alias an input or
//!   each other, a table or query whose answer is not finite.
//! - **1**: an I/O failure the user could not foresee (a write or rename failing mid-way, a
//!   disk full), or the outputs being locked by another running bake.
//! - **0**: every output is complete and every answer is finite.
//! - **130 / 143**: stopped by SIGINT / SIGTERM (temporaries removed, nothing replaced).

use std::path::{Path, PathBuf};

/// A value an option or a query field cannot take, shown as `{option} {value} {why}`
/// (`--target-stderr -1 must be finite and > 0`, `albedo 1.5 is outside [0, 1]`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BadValue {
    /// The option (`--target-stderr`), or the query field (`albedo`, `radius`, `u`,
    /// `rho_eff`: the same check answers `--albedo` and a `--stdin` line's `"albedo"`).
    pub option: &'static str,
    /// The value as given (for numbers, their shortest decimal).
    pub value: String,
    /// Why it is refused (`is outside [0, 1]`, `needs 2^40 photons, more than the cap 2^34`).
    pub why: String,
}

impl BadValue {
    /// The refusal of `value` for `option`.
    pub fn new(option: &'static str, value: impl Into<String>, why: impl Into<String>) -> BadValue {
        BadValue {
            option,
            value: value.into(),
            why: why.into(),
        }
    }
}

impl std::fmt::Display for BadValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} {} {}", self.option, self.value, self.why)
    }
}

impl std::error::Error for BadValue {}

/// Errors that end a command.
#[derive(Debug)]
pub enum CliError {
    /// One option's value is refused (exit 2).
    BadValue(BadValue),
    /// η or g outside the model's range, or photon beam diffusion gaining energy (exit 2).
    Range(crate::models::RangeError),
    /// Any other bad command line (options that need or exclude each other, a bad line of a
    /// batch, an unknown name); the message names what was given.
    Usage(String),
    /// An input file the user named cannot be used.
    Input {
        /// The path as given.
        path: PathBuf,
        /// Why.
        reason: String,
    },
    /// An output path the user named cannot be written, or aliases another path.
    Output {
        /// The path as given.
        path: PathBuf,
        /// Why.
        reason: String,
    },
    /// An answer is NaN or infinite.
    NotFinite(String),
    /// Another bake holds the lock on an output.
    Locked {
        /// The output.
        path: PathBuf,
        /// The process holding it.
        pid: u32,
    },
    /// Reading or writing failed after the checks passed.
    Io(String),
}

impl CliError {
    /// Wraps an I/O error.
    pub fn io(e: std::io::Error) -> CliError {
        CliError::Io(e.to_string())
    }

    /// An I/O error on `path`.
    pub fn io_at(path: &Path, e: std::io::Error) -> CliError {
        CliError::Io(format!("{}: {e}", path.display()))
    }

    /// An unusable input file.
    pub fn input(path: &Path, reason: impl Into<String>) -> CliError {
        CliError::Input {
            path: path.to_path_buf(),
            reason: reason.into(),
        }
    }

    /// An unusable output path.
    pub fn output(path: &Path, reason: impl Into<String>) -> CliError {
        CliError::Output {
            path: path.to_path_buf(),
            reason: reason.into(),
        }
    }

    /// The process exit code for this error (see the module docs).
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::BadValue(_)
            | CliError::Range(_)
            | CliError::Usage(_)
            | CliError::Input { .. }
            | CliError::Output { .. }
            | CliError::NotFinite(_) => 2,
            CliError::Locked { .. } | CliError::Io(_) => 1,
        }
    }
}

impl std::fmt::Display for CliError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CliError::BadValue(e) => e.fmt(f),
            CliError::Range(e) => e.fmt(f),
            CliError::Usage(m) | CliError::Io(m) | CliError::NotFinite(m) => f.write_str(m),
            CliError::Input { path, reason } => write!(f, "input {}: {reason}", path.display()),
            CliError::Output { path, reason } => {
                write!(f, "output {}: {reason}", path.display())
            }
            CliError::Locked { path, pid } => write!(
                f,
                "output {} is being written by another bssrdf-bake (pid {pid}); try again when it ends",
                path.display()
            ),
        }
    }
}

impl std::error::Error for CliError {}

impl From<BadValue> for CliError {
    fn from(e: BadValue) -> CliError {
        CliError::BadValue(e)
    }
}

impl From<crate::models::RangeError> for CliError {
    fn from(e: crate::models::RangeError) -> CliError {
        CliError::Range(e)
    }
}

/// A report's bad input (the table) is exit 2, a failure to draw or write it exit 1.
impl From<crate::report::ReportError> for CliError {
    fn from(e: crate::report::ReportError) -> CliError {
        if e.is_bad_input() {
            CliError::Usage(e.to_string())
        } else {
            CliError::Io(e.to_string())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::args::{check_albedo, check_radius, check_rho_eff};

    #[test]
    fn bad_values_are_typed_and_keep_their_one_line_message() {
        let e = check_albedo(1.5).unwrap_err();
        assert_eq!(e, BadValue::new("albedo", "1.5", "is outside [0, 1]"));
        assert_eq!(e.to_string(), "albedo 1.5 is outside [0, 1]");
        let e = check_radius(-1e-300).unwrap_err();
        assert_eq!((e.option, e.value.as_str()), ("radius", "-1e-300"));
        assert_eq!(check_rho_eff(f64::NAN).unwrap_err().option, "rho_eff");
        // Through CliError: the same text, exit 2.
        let c = CliError::from(check_albedo(-0.5).unwrap_err());
        assert!(matches!(&c, CliError::BadValue(b) if b.option == "albedo"));
        assert_eq!(c.to_string(), "albedo -0.5 is outside [0, 1]");
        assert_eq!(c.exit_code(), 2);
    }

    #[test]
    fn range_errors_are_kept_typed() {
        let spec = crate::models::ModelSpec {
            eta: 100.0,
            ..crate::models::ModelSpec::new(crate::models::ModelKind::Dipole)
        };
        let c = CliError::from(spec.check_range().unwrap_err());
        assert!(matches!(
            c,
            CliError::Range(crate::models::RangeError::Eta { .. })
        ));
        assert!(c.to_string().starts_with("--eta 100 is outside"), "{c}");
        assert_eq!(c.exit_code(), 2);
    }
}
