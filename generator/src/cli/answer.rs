//! The query/answer protocol shared by `exact` and `query`: one set of keys, text or JSON
//! output, and the JSON Lines batch interface.

use serde::{Deserialize, Serialize};
use std::io::{BufRead, Write};

use super::CliError;
use super::args::{check_albedo, check_radius, check_rho_eff, check_u};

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
    pub fn validate(&self) -> Result<(), String> {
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
/// at r = 0, the sample at u = 1) print as `inf` in text and `null` in JSON.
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

/// Answers one query from the command line.
pub fn single(
    a: &mut dyn Answerer,
    q: &Query,
    json: bool,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    q.validate().map_err(CliError::Usage)?;
    let ans = a.answer(q);
    let text = if json { ans.json() + "\n" } else { ans.text() };
    out.write_all(text.as_bytes()).map_err(CliError::io)
}

/// JSON Lines in, JSON Lines out; blank lines are skipped. The first bad line stops the batch
/// with an error naming its line number (answers already written stay written).
pub fn batch(
    a: &mut dyn Answerer,
    input: &mut dyn BufRead,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    for (i, line) in input.lines().enumerate() {
        let n = i + 1;
        let line = line.map_err(|e| CliError::Usage(format!("line {n}: {e}")))?;
        if line.trim().is_empty() {
            continue;
        }
        let q: Query = serde_json::from_str(&line)
            .map_err(|e| CliError::Usage(format!("line {n}: malformed query: {e}")))?;
        q.validate()
            .map_err(|e| CliError::Usage(format!("line {n}: {e}")))?;
        let text = a.answer(&q).json() + "\n";
        out.write_all(text.as_bytes()).map_err(CliError::io)?;
    }
    out.flush().map_err(CliError::io)
}
