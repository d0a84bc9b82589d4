//! Argument checks shared by every subcommand: each names the bad value (a [`BadValue`]:
//! the option or query field, the value, why).

use super::error::BadValue;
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

fn in_unit(name: &'static str, v: f64) -> Result<f64, BadValue> {
    if v.is_finite() && (0.0..=1.0).contains(&v) {
        Ok(v)
    } else {
        Err(BadValue::new(name, show_number(v), "is outside [0, 1]"))
    }
}

/// Reduced albedo α' ∈ [0, 1].
pub fn check_albedo(v: f64) -> Result<f64, BadValue> {
    in_unit("albedo", v)
}

/// Random number u ∈ [0, 1].
pub fn check_u(v: f64) -> Result<f64, BadValue> {
    in_unit("u", v)
}

/// Effective albedo ∈ [0, 4].
///
/// Not capped at 1: photon beam diffusion's ρ_eff(α' = 1) is 1.033 at η = 1.33. Any ρ_eff up to
/// 4 (the largest ρ_max a table may hold) is accepted; at or above the model's (or table's)
/// ρ_eff(α' = 1) the albedo that answers it is 1, and below ρ_eff(0) = 0 it is 0.
pub fn check_rho_eff(v: f64) -> Result<f64, BadValue> {
    if v.is_finite() && (0.0..=4.0).contains(&v) {
        Ok(v)
    } else {
        Err(BadValue::new(
            "rho_eff",
            show_number(v),
            "must be finite and in [0, 4] (albedo 1 answers any rho_eff at or above the model's rho_eff(1))",
        ))
    }
}

/// Radius ≥ 0, finite.
pub fn check_radius(v: f64) -> Result<f64, BadValue> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(BadValue::new(
            "radius",
            show_number(v),
            "must be finite and ≥ 0",
        ))
    }
}
