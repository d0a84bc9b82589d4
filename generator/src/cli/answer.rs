//! The query/answer protocol shared by `exact` and `query`: one set of keys, text or JSON
//! output, and the JSON Lines batch interface.

use serde::{Deserialize, Serialize};
use std::io::{BufRead, Write};

use super::CliError;
use super::args::{check_albedo, check_radius, check_rho_eff, check_u};
use super::error::BadValue;
use super::input::{LineError, read_line_capped};
use super::limits::MAX_LINE_BYTES;

/// One question: an albedo and optionally a radius, a random number and an effective albedo.
#[derive(Clone, Copy, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Query {
    /// Reduced albedo α'.
    pub albedo: f64,
    /// Optical radius for profile / pdf / cdf.
    #[serde(default)]
    pub radius: Option<f64>,
    /// Random number for sample.
    #[serde(default)]
    pub u: Option<f64>,
    /// Effective albedo to invert.
    #[serde(default)]
    pub rho_eff: Option<f64>,
}

impl Query {
    /// Checks every field, naming the offending one.
    pub fn validate(&self) -> Result<(), BadValue> {
        check_albedo(self.albedo)?;
        if let Some(r) = self.radius {
            check_radius(r)?;
        }
        if let Some(u) = self.u {
            check_u(u)?;
        }
        if let Some(x) = self.rho_eff {
            check_rho_eff(x)?;
        }
        Ok(())
    }
}

/// The answer; absent fields were not asked for. Non-finite values (the profile of a 1/r model
/// at r = 0, the sample at u = 1) print as `inf` in text and `null` in JSON, and make the
/// command exit 2 (see [`non_finite`]).
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct Answer {
    /// The albedo asked about.
    pub albedo: f64,
    /// Effective albedo ρ_eff(α').
    pub rho_eff: f64,
    /// Radius holding 0.999 of the energy.
    pub r_max: f64,
    /// R_d(radius).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub profile: Option<f64>,
    /// Radial pdf at radius.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pdf: Option<f64>,
    /// CDF at radius.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cdf: Option<f64>,
    /// Inverse CDF at u.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sample: Option<f64>,
    /// Albedo whose ρ_eff is the given value.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub albedo_from_rho_eff: Option<f64>,
}

impl Answer {
    /// `key value` lines.
    pub fn text(&self) -> String {
        let mut s = String::new();
        let mut line = |k: &str, v: Option<f64>| {
            if let Some(v) = v {
                s.push_str(&format!("{k} {v}\n"));
            }
        };
        line("albedo", Some(self.albedo));
        line("rho_eff", Some(self.rho_eff));
        line("r_max", Some(self.r_max));
        line("profile", self.profile);
        line("pdf", self.pdf);
        line("cdf", self.cdf);
        line("sample", self.sample);
        line("albedo_from_rho_eff", self.albedo_from_rho_eff);
        s
    }

    /// The first value that is NaN or infinite, by key.
    pub fn first_non_finite(&self) -> Option<(&'static str, f64)> {
        [
            ("rho_eff", Some(self.rho_eff)),
            ("r_max", Some(self.r_max)),
            ("profile", self.profile),
            ("pdf", self.pdf),
            ("cdf", self.cdf),
            ("sample", self.sample),
            ("albedo_from_rho_eff", self.albedo_from_rho_eff),
        ]
        .into_iter()
        .find_map(|(k, v)| v.filter(|x| !x.is_finite()).map(|x| (k, x)))
    }

    /// One JSON object (full f64 precision; shortest round-trip representation).
    pub fn json(&self) -> String {
        serde_json::to_string(self).unwrap_or_default()
    }
}

/// Something that answers queries: the exact model or a baked table.
pub trait Answerer {
    /// Answers a validated query.
    fn answer(&mut self, q: &Query) -> Answer;
}

/// The error for a non-finite answer to `q` (`line` for a batch), naming the key and value.
pub fn non_finite(q: &Query, line: Option<usize>, key: &str, v: f64) -> CliError {
    let at = match line {
        Some(n) => format!("line {n}: "),
        None => String::new(),
    };
    let mut asked = format!("albedo {}", q.albedo);
    if let Some(r) = q.radius {
        asked.push_str(&format!(", radius {}", crate::models::show_number(r)));
    }
    if let Some(u) = q.u {
        asked.push_str(&format!(", u {u}"));
    }
    if let Some(x) = q.rho_eff {
        asked.push_str(&format!(", rho_eff {x}"));
    }
    CliError::NotFinite(format!(
        "{at}{key} is {v} at {asked} (not a finite answer; printed as null/inf)"
    ))
}

/// Answers one query from the command line.
pub fn single(
    a: &mut dyn Answerer,
    q: &Query,
    json: bool,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    q.validate()?;
    let ans = a.answer(q);
    let text = if json { ans.json() + "\n" } else { ans.text() };
    out.write_all(text.as_bytes()).map_err(CliError::io)?;
    match ans.first_non_finite() {
        Some((k, v)) => Err(non_finite(q, None, k, v)),
        None => Ok(()),
    }
}

/// JSON Lines in, JSON Lines out; blank lines are skipped, lines are at most
/// [`MAX_LINE_BYTES`]. Every other line gets exactly one output line, so answers stay aligned
/// with questions: its answer, or for a bad line (malformed, an unknown key, a value out of
/// range) `{"line": N, "error": "..."}`, also reported on stderr. The batch goes on and ends
/// with an error counting the failed lines and naming the first (non-finite answers count as
/// failed too: they are written, as `null`); with `fail_fast` it stops at the first bad line
/// instead (answers already written stay written). A read error, or a line longer than the
/// cap (after which the next line's start is unknown), stops the batch.
pub fn batch(
    a: &mut dyn Answerer,
    input: &mut dyn BufRead,
    out: &mut dyn Write,
    fail_fast: bool,
) -> Result<(), CliError> {
    let mut first_bad: Option<CliError> = None;
    let (mut failed, mut lines) = (0usize, 0usize);
    let mut n = 0;
    loop {
        n += 1;
        let line = match read_line_capped(input, MAX_LINE_BYTES) {
            Ok(Some(l)) => Ok(l),
            Ok(None) => break,
            Err(LineError::Io(e)) => return Err(CliError::Io(format!("stdin line {n}: {e}"))),
            // Where the next line starts is unknown once one is cut at the cap: stop.
            Err(e @ LineError::TooLong(_)) => {
                return Err(CliError::Usage(format!("line {n}: {e}")));
            }
            Err(e) => Err(format!("line {n}: {e}")),
        };
        if matches!(&line, Ok(l) if l.trim().is_empty()) {
            continue;
        }
        lines += 1;
        let asked = line.and_then(|l| {
            let q: Query =
                serde_json::from_str(&l).map_err(|e| format!("line {n}: malformed query: {e}"))?;
            q.validate().map_err(|e| format!("line {n}: {e}"))?;
            Ok(q)
        });
        let q = match asked {
            Ok(q) => q,
            Err(message) => {
                if fail_fast {
                    return Err(CliError::Usage(message));
                }
                eprintln!("error: {message}");
                let record = serde_json::json!({ "line": n, "error": message });
                out.write_all(format!("{record}\n").as_bytes())
                    .map_err(CliError::io)?;
                failed += 1;
                first_bad.get_or_insert(CliError::Usage(message));
                continue;
            }
        };
        let ans = a.answer(&q);
        out.write_all((ans.json() + "\n").as_bytes())
            .map_err(CliError::io)?;
        if let Some((k, v)) = ans.first_non_finite() {
            failed += 1;
            first_bad.get_or_insert(non_finite(&q, Some(n), k, v));
        }
    }
    out.flush().map_err(CliError::io)?;
    match first_bad {
        None => Ok(()),
        Some(e) if failed == 1 => Err(e),
        Some(CliError::NotFinite(m)) => Err(CliError::NotFinite(format!(
            "{failed} of {lines} lines failed; first: {m}"
        ))),
        Some(e) => Err(CliError::Usage(format!(
            "{failed} of {lines} lines failed; first: {e}"
        ))),
    }
}
