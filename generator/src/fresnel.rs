//! Exact dielectric Fresnel reflectance and its angular moments (f64).

use crate::quad::integrate;

/// Unpolarised Fresnel reflectance of a smooth dielectric interface.
///
/// `cos_i` is the cosine of the incidence angle (its absolute value is used) and `eta` the
/// ratio n_transmitted / n_incident. Returns 1 under total internal reflection.
///
/// ```
/// # use bssrdf_generator::fresnel::dielectric;
/// // Normal incidence from air into glass: ((n−1)/(n+1))².
/// assert!((dielectric(1.0, 1.5) - 0.04).abs() < 1e-12);
/// ```
pub fn dielectric(cos_i: f64, eta: f64) -> f64 {
    if eta == 1.0 {
        return 0.0; // no interface (the general formula is 0/0 at grazing incidence)
    }
    let ci = cos_i.abs().min(1.0);
    let sin_t2 = (1.0 - ci * ci) / (eta * eta);
    if sin_t2 >= 1.0 {
        return 1.0;
    }
    let ct = (1.0 - sin_t2).sqrt();
    let rs = (ci - eta * ct) / (ci + eta * ct);
    let rp = (eta * ci - ct) / (eta * ci + ct);
    0.5 * (rs * rs + rp * rp)
}

/// Reflectance seen by light *inside* a medium of relative index `eta` = n_inside/n_outside
/// reaching its boundary at cosine `cos_i` (total internal reflection when `eta > 1`).
pub fn internal(cos_i: f64, eta: f64) -> f64 {
    dielectric(cos_i, 1.0 / eta)
}

/// Moment ρₙ = ∫₀¹ F_int(μ) μⁿ dμ of the internal reflectance, integrated exactly
/// (to ~1e-14, split at the critical angle where F has a kink).
///
/// With this convention 2ρ₁ is the diffuse Fresnel reflectance F_dr; at η = 1.3,
/// ρ₁ = 0.222228 and ρ₂ = 0.100089.
pub fn internal_moment(n: i32, eta: f64) -> f64 {
    let f = |mu: f64| internal(mu, eta) * mu.powi(n);
    if eta > 1.0 {
        // Below the critical cosine F = 1 exactly: ∫₀^μc μⁿ dμ.
        let mu_c = (1.0 - 1.0 / (eta * eta)).sqrt();
        mu_c.powi(n + 1) / f64::from(n + 1) + integrate(f, mu_c, 1.0, 1e-15, 0.0)
    } else {
        integrate(f, 0.0, 1.0, 1e-15, 0.0)
    }
}

/// The polynomial fit of the diffuse Fresnel reflectance F_dr(η) used by the classical
/// dipole (Jensen et al. 2001; Egan & Hilgeman for η < 1).
pub fn fdr_polynomial(eta: f64) -> f64 {
    if eta >= 1.0 {
        -1.440 / (eta * eta) + 0.710 / eta + 0.668 + 0.0636 * eta
    } else {
        -0.4399 + 0.7099 / eta - 0.3319 / (eta * eta) + 0.0636 / (eta * eta * eta)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reference_moments_at_1_3() {
        assert!((internal_moment(1, 1.3) - 0.222_228_350_638_451_4).abs() < 1e-13);
        assert!((internal_moment(2, 1.3) - 0.100_088_986_455_971_4).abs() < 1e-13);
        assert!((fdr_polynomial(1.3) - 0.44476).abs() < 1e-5);
    }

    #[test]
    fn matched_index_reflects_nothing() {
        for mu in [0.0, 0.3, 1.0] {
            assert_eq!(dielectric(mu, 1.0), 0.0);
        }
        assert!(internal_moment(1, 1.0).abs() < 1e-15);
    }

    #[test]
    fn total_internal_reflection_and_reciprocity() {
        let eta: f64 = 1.5;
        let mu_c = (1.0 - 1.0 / (eta * eta)).sqrt();
        assert_eq!(internal(mu_c * 0.999, eta), 1.0);
        assert!(internal(mu_c * 1.001, eta) < 1.0);
        // Stokes: reflectance is the same from both sides along a refracted pair of directions.
        let ci: f64 = 0.7;
        let st = (1.0 - ci * ci).sqrt() / eta;
        let ct = (1.0 - st * st).sqrt();
        assert!((dielectric(ci, eta) - internal(ct, eta)).abs() < 1e-15);
    }
}
