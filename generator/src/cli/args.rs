//! Argument checks shared by every subcommand: each names the bad value.

use crate::models::show_number;

/// Parses a finite float (clap value parser).
pub fn finite(s: &str) -> Result<f64, String> {
    let v: f64 = s.trim().parse().map_err(|_| "not a number".to_string())?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err("not a finite number".to_string())
    }
}

fn in_unit(name: &str, v: f64) -> Result<f64, String> {
    if v.is_finite() && (0.0..=1.0).contains(&v) {
        Ok(v)
    } else {
        Err(format!("{name} {} is outside [0, 1]", show_number(v)))
    }
}

/// Reduced albedo α' ∈ [0, 1].
pub fn check_albedo(v: f64) -> Result<f64, String> {
    in_unit("albedo", v)
}

/// Random number u ∈ [0, 1].
pub fn check_u(v: f64) -> Result<f64, String> {
    in_unit("u", v)
}

/// Effective albedo ∈ [0, 1].
pub fn check_rho_eff(v: f64) -> Result<f64, String> {
    in_unit("rho_eff", v)
}

/// Radius ≥ 0, finite.
pub fn check_radius(v: f64) -> Result<f64, String> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(format!("radius {} must be finite and ≥ 0", show_number(v)))
    }
}

/// Relative index η > 0, finite.
pub fn check_eta(v: f64) -> Result<f64, String> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(format!("eta {} must be finite and > 0", show_number(v)))
    }
}

/// Anisotropy g ∈ (−1, 1).
pub fn check_g(v: f64) -> Result<f64, String> {
    if v.is_finite() && v > -1.0 && v < 1.0 {
        Ok(v)
    } else {
        Err(format!("g {} is outside (-1, 1)", show_number(v)))
    }
}
