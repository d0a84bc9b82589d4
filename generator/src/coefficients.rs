//! The unreduced single-scattering coefficients of an optical-units medium (the physical ↔
//! optical conversions of a material are the runtime's `Material`).

/// In optical units (σ't = 1): the single-scattering coefficients (σs, σt) for albedo α'
/// and anisotropy g, i.e. σa = 1 − α', σs = α'/(1 − g), σt = σa + σs.
pub(crate) fn unreduced(albedo: f64, g: f64) -> (f64, f64) {
    let sigma_s = albedo / (1.0 - g);
    (sigma_s, (1.0 - albedo) + sigma_s)
}
