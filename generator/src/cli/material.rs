//! `--material NAME`: a measured preset answered per colour channel in the preset's unit (mm).

use serde::Serialize;
use std::io::Write;

use super::CliError;
use super::answer::{Answerer, Query};
use super::args::{check_radius, check_u};
use bssrdf_runtime::{PRESET_UNIT, PRESETS, Preset};

/// The f64 nearest the decimal an f32 constant was written as (0.772f32 → 0.772, not
/// 0.77200001…): presets are f32 in the runtime, but their CSV values are decimals.
pub fn decimal(x: f32) -> f64 {
    x.to_string().parse().unwrap_or(f64::from(x))
}

/// Looks a preset up by name; the error lists the known names.
pub fn preset(name: &str) -> Result<&'static Preset, CliError> {
    Preset::by_name(name).ok_or_else(|| {
        let names: Vec<_> = PRESETS.iter().map(|p| p.name).collect();
        CliError::Usage(format!(
            "unknown material {name:?} (expected one of {})",
            names.join(", ")
        ))
    })
}

/// Per-channel answers (R, G, B) in physical units: lengths in [`PRESET_UNIT`], the profile
/// per unit area (mm⁻²), the pdf per unit length (mm⁻¹).
#[derive(Clone, Debug, Serialize)]
pub struct MaterialAnswer {
    /// Preset name.
    pub material: &'static str,
    /// Length unit of every radius and coefficient.
    pub unit: &'static str,
    /// η of the model that answered (the preset's, `--eta`, or the table's).
    pub eta: f64,
    /// Reduced extinction σ't = σa + σ's per channel (per unit).
    pub sigma_t_prime: [f64; 3],
    /// Reduced albedo α' = σ's/σ't per channel.
    pub albedo: [f64; 3],
    /// Effective albedo per channel.
    pub rho_eff: [f64; 3],
    /// Radius holding 0.999 of the energy per channel (unit).
    pub r_max: [f64; 3],
    /// Radius asked about (unit).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// σ't² R(r σ't) per channel.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub profile: Option<[f64; 3]>,
    /// σ't pdf(r σ't) per channel.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pdf: Option<[f64; 3]>,
    /// cdf(r σ't) per channel.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cdf: Option<[f64; 3]>,
    /// Random number asked about.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub u: Option<f64>,
    /// sample(u)/σ't per channel (unit).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sample: Option<[f64; 3]>,
}

impl MaterialAnswer {
    /// `key r g b` lines.
    pub fn text(&self) -> String {
        let mut s = format!(
            "material {}\nunit {}\neta {}\n",
            self.material, self.unit, self.eta
        );
        let mut line = |k: &str, v: Option<[f64; 3]>| {
            if let Some([r, g, b]) = v {
                s.push_str(&format!("{k} {r} {g} {b}\n"));
            }
        };
        line("sigma_t_prime", Some(self.sigma_t_prime));
        line("albedo", Some(self.albedo));
        line("rho_eff", Some(self.rho_eff));
        line("r_max", Some(self.r_max));
        line("profile", self.profile);
        line("pdf", self.pdf);
        line("cdf", self.cdf);
        line("sample", self.sample);
        s
    }
}

/// Answers for `preset` through the optical-unit answerer `a` (exact model or table), scaling
/// each channel by its σ't. `radius` is physical.
pub fn answer(
    preset: &'static Preset,
    eta: f64,
    a: &mut dyn Answerer,
    radius: Option<f64>,
    u: Option<f64>,
) -> Result<MaterialAnswer, CliError> {
    if let Some(r) = radius {
        check_radius(r)?;
    }
    if let Some(u) = u {
        check_u(u)?;
    }
    let st: [f64; 3] =
        std::array::from_fn(|c| decimal(preset.sigma_a[c]) + decimal(preset.sigma_s_prime[c]));
    let albedo: [f64; 3] = std::array::from_fn(|c| decimal(preset.sigma_s_prime[c]) / st[c]);
    let answers: Vec<_> = (0..3)
        .map(|c| {
            a.answer(&Query {
                albedo: albedo[c],
                radius: radius.map(|r| r * st[c]),
                u,
                rho_eff: None,
            })
        })
        .collect();
    let per =
        |f: &dyn Fn(usize) -> Option<f64>| -> Option<[f64; 3]> { Some([f(0)?, f(1)?, f(2)?]) };
    Ok(MaterialAnswer {
        material: preset.name,
        unit: PRESET_UNIT,
        eta,
        sigma_t_prime: st,
        albedo,
        rho_eff: std::array::from_fn(|c| answers[c].rho_eff),
        r_max: std::array::from_fn(|c| answers[c].r_max / st[c]),
        radius,
        profile: per(&|c| answers[c].profile.map(|p| p * st[c] * st[c])),
        pdf: per(&|c| answers[c].pdf.map(|p| p * st[c])),
        cdf: per(&|c| answers[c].cdf),
        u,
        sample: per(&|c| answers[c].sample.map(|r| r / st[c])),
    })
}

impl MaterialAnswer {
    /// The first value that is NaN or infinite: key, channel, value.
    pub fn first_non_finite(&self) -> Option<(&'static str, usize, f64)> {
        [
            ("sigma_t_prime", Some(self.sigma_t_prime)),
            ("albedo", Some(self.albedo)),
            ("rho_eff", Some(self.rho_eff)),
            ("r_max", Some(self.r_max)),
            ("profile", self.profile),
            ("pdf", self.pdf),
            ("cdf", self.cdf),
            ("sample", self.sample),
        ]
        .into_iter()
        .find_map(|(k, v)| {
            let v = v?;
            (0..3).find(|&c| !v[c].is_finite()).map(|c| (k, c, v[c]))
        })
    }
}

/// Prints `ans` as text or one JSON object; a non-finite value then makes it an error.
pub fn print(ans: &MaterialAnswer, json: bool) -> Result<(), CliError> {
    let text = if json {
        serde_json::to_string(ans).unwrap_or_default() + "\n"
    } else {
        ans.text()
    };
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(CliError::io)?;
    match ans.first_non_finite() {
        Some((k, c, v)) => Err(CliError::NotFinite(format!(
            "{k} of {} channel {} is {v} (not a finite answer; printed as null/inf)",
            ans.material,
            ["R", "G", "B"][c]
        ))),
        None => Ok(()),
    }
}
