//! Fresnel terms of the separable BSSRDF S = (1 − F(θo)) · Sp(r) · Sw(ωi).
//!
//! Light crosses a smooth dielectric boundary twice: it is transmitted into the medium at the
//! entry point and out of it at the exit point. [`transmittance`] gives the fraction crossing
//! for one direction (from outside; by reciprocity the same for the refracted direction from
//! inside), and [`Directional`] is the exit lobe Sw(ω) = (1 − F(cos θ)) / (c π), normalised so
//! that ∫ Sw cos θ dω = 1 over the outside hemisphere, with c = 1 − 2·[`first_moment`].
//!
//! Every η here is the table convention: η = n_inside / n_outside.

use crate::math::{clamp_or, sqrt};

/// Sanitised relative index: NaN, ≤ 0 or infinite η becomes 1 (no interface); the rest is
/// clamped into [1/64, 64].
#[inline]
fn sane_eta(eta: f32) -> f32 {
    if eta.is_finite() && eta > 0.0 {
        eta.clamp(1.0 / 64.0, 64.0)
    } else {
        1.0
    }
}

/// Fresnel reflectance of unpolarised light reaching the boundary from outside at
/// `cos_theta` to the normal (its absolute value is used; NaN counts as normal incidence),
/// into a medium of relative index `eta` (NaN, ≤ 0 or infinite: 1, i.e. no reflection).
/// Total internal reflection (possible for η < 1) gives 1.
///
/// ```
/// use bssrdf_runtime::fresnel::reflectance;
/// let r0 = ((1.5f32 - 1.0) / (1.5 + 1.0)).powi(2);
/// assert!((reflectance(1.0, 1.5) - r0).abs() < 1e-6);
/// assert_eq!(reflectance(0.0, 1.5), 1.0); // grazing
/// ```
pub fn reflectance(cos_theta: f32, eta: f32) -> f32 {
    let eta = sane_eta(eta);
    if eta == 1.0 {
        return 0.0; // no interface (the formula below is 0/0 at grazing incidence)
    }
    let ci = clamp_or(cos_theta.abs(), 0.0, 1.0, 1.0);
    // cos²θt = 1 − (1 − cos²θi)/η², written as ((η − 1)(η + 1) + cos²θi)/η² so that near the
    // critical angle (where F has infinite slope) no 1 − x cancellation amplifies rounding.
    let ct2 = ((eta - 1.0) * (eta + 1.0) + ci * ci) / (eta * eta);
    if !(ct2 > 0.0) {
        return 1.0;
    }
    let ct = sqrt(ct2.min(1.0));
    // Both denominators are > 0 here: ct > 0.
    let rs = (ci - eta * ct) / (ci + eta * ct);
    let rp = (eta * ci - ct) / (eta * ci + ct);
    (0.5 * (rs * rs + rp * rp)).clamp(0.0, 1.0)
}

/// 1 − [`reflectance`]: the fraction transmitted across the boundary.
pub fn transmittance(cos_theta: f32, eta: f32) -> f32 {
    1.0 - reflectance(cos_theta, eta)
}

/// 16-point Gauss–Legendre nodes and weights on [0, 1].
const GAUSS16: [(f32, f32); 16] = [
    (5.299_532_5e-3, 1.357_623e-2),
    (2.771_248_8e-2, 3.112_676_2e-2),
    (6.718_44e-2, 4.757_925_6e-2),
    (1.222_978e-1, 6.231_448_6e-2),
    (1.910_618_8e-1, 7.479_799_4e-2),
    (2.709_916e-1, 8.457_826e-2),
    (3.591_982e-1, 9.130_171e-2),
    (4.524_937_5e-1, 9.472_531e-2),
    (5.475_063e-1, 9.472_531e-2),
    (6.408_018e-1, 9.130_171e-2),
    (7.290_084e-1, 8.457_826e-2),
    (8.089_381e-1, 7.479_799_4e-2),
    (8.777_022e-1, 6.231_448_6e-2),
    (9.328_156e-1, 4.757_925_6e-2),
    (9.722_875e-1, 3.112_676_2e-2),
    (9.947_005e-1, 1.357_623e-2),
];

/// First Fresnel moment ∫₀¹ F(μ, η) μ dμ of [`reflectance`] (from outside, relative index η).
///
/// Computed, not fitted: 16-point Gauss–Legendre in v with μ = μc + (1 − μc) v², where μc is
/// the total-internal-reflection cosine (0 for η ≥ 1); the substitution removes the square-root
/// behaviour at μc and near grazing, leaving an error below 1e-7 for η ∈ [1/64, 64]. About 50
/// flops per node; call it once per material, not per sample.
///
/// ```
/// // Reference: adaptive quadrature in f64 gives 0.0305659 at η = 1.3.
/// let m = bssrdf_runtime::fresnel::first_moment(1.3);
/// assert!((m - 0.030_565_9).abs() < 1e-6);
/// ```
pub fn first_moment(eta: f32) -> f32 {
    let eta = sane_eta(eta);
    let mu_c = if eta < 1.0 {
        sqrt(1.0 - eta * eta)
    } else {
        0.0
    };
    // F = 1 on [0, μc]: ∫ μ dμ there is μc²/2.
    let mut sum = 0.5 * mu_c * mu_c;
    for &(v, w) in &GAUSS16 {
        let mu = mu_c + (1.0 - mu_c) * v * v;
        sum += w * 2.0 * (1.0 - mu_c) * v * reflectance(mu, eta) * mu;
    }
    sum.clamp(0.0, 0.5)
}

/// The normalised exit lobe Sw(ω) = (1 − F(cos θ, η)) / (c π), c = 1 − 2·first_moment(η).
///
/// Build it once per material ([`Directional::new`] integrates the moment); [`eval`] is then
/// one Fresnel evaluation.
///
/// [`eval`]: Directional::eval
///
/// ```
/// let sw = bssrdf_runtime::fresnel::Directional::new(1.3);
/// // A Lambertian-like lobe: at normal exit slightly above 1/π.
/// assert!(sw.eval(1.0) > 1.0 / core::f32::consts::PI);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Directional {
    eta: f32,
    inv_c_pi: f32,
}

impl Directional {
    /// The lobe for relative index `eta` (sanitised as in [`reflectance`]).
    pub fn new(eta: f32) -> Directional {
        let eta = sane_eta(eta);
        // c ≥ 1 − 2·½ = 0 in principle; with TIR at tiny η the moment approaches ½, so keep
        // c away from 0 (the lobe then tends to 0 anyway, 1 − F → 0).
        let c = (1.0 - 2.0 * first_moment(eta)).max(1e-6);
        Directional {
            eta,
            inv_c_pi: 1.0 / (c * core::f32::consts::PI),
        }
    }

    /// The (sanitised) relative index.
    pub fn eta(&self) -> f32 {
        self.eta
    }

    /// Sw at a direction with cosine `cos_theta` to the surface normal (absolute value used;
    /// NaN counts as normal). Finite, ≥ 0.
    pub fn eval(&self, cos_theta: f32) -> f32 {
        transmittance(cos_theta, self.eta) * self.inv_c_pi
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_incidence_is_the_closed_form() {
        for eta in [0.5f32, 1.0, 1.3, 1.5, 2.0] {
            let r0 = ((eta - 1.0) / (eta + 1.0)).powi(2);
            assert!((reflectance(1.0, eta) - r0).abs() < 1e-6, "{eta}");
        }
    }

    #[test]
    fn total_internal_reflection_below_the_critical_cosine() {
        let eta = 1.0 / 1.5;
        let mu_c = sqrt(1.0 - eta * eta);
        assert_eq!(reflectance(mu_c * 0.99, eta), 1.0);
        assert!(reflectance(mu_c * 1.01, eta) < 1.0);
    }

    #[test]
    fn lobe_integrates_to_one() {
        // ∫ Sw cos dω = 2π ∫₀¹ Sw(μ) μ dμ, by a fine midpoint rule in μ = v² (independent of
        // the Gauss rule inside first_moment).
        for eta in [0.7f32, 1.0, 1.3, 1.5, 2.0] {
            let sw = Directional::new(eta);
            let n = 200_000;
            let mut s = 0.0f64;
            for i in 0..n {
                let v = (i as f64 + 0.5) / n as f64;
                let mu = v * v;
                s += f64::from(sw.eval(mu as f32)) * mu * 2.0 * v / n as f64;
            }
            let total = 2.0 * core::f64::consts::PI * s;
            assert!((total - 1.0).abs() < 2e-5, "eta {eta}: {total}");
        }
    }

    #[test]
    fn garbage_in_is_finite_out() {
        for x in [f32::NAN, f32::INFINITY, -f32::INFINITY, -0.0, 1e30, -1e-30] {
            for eta in [f32::NAN, 0.0, -1.0, f32::INFINITY, 1e-30, 1.3] {
                let r = reflectance(x, eta);
                assert!((0.0..=1.0).contains(&r), "{x} {eta}: {r}");
                assert!(Directional::new(eta).eval(x).is_finite());
                assert!(first_moment(eta).is_finite());
            }
        }
    }
}
