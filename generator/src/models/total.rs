//! Total profiles: every model's answers for any f64 argument, NaN and ±∞ included.
//!
//! The models' own formulas assume a radius in [0, ∞) and u in [0, 1]; a value read from a bad
//! table (a NaN or infinite sample) used to reach them and panic in an index computation (issue
//! 14, `PbdProfile::panel(NaN)`). [`Total`] answers the arguments outside the formulas' domain
//! itself — NaN → NaN, r < 0 → the r = 0 limit of cdf/ccdf and 0 density, r = +∞ → the tail
//! limits (also past [`FAR`]), 0 < r < [`NEAR`] as r = `NEAR`, u outside [0, 1] clamped — and hands the rest to the model.

use super::{Model, Profile};

/// Beyond this optical radius every profile is its r → ∞ limit to within 1e-26 absolute (the
/// slowest tail, α' = 1, has ccdf ≈ 2.6e3/r), while the models misbehave further out (the
/// dipole's r² overflows near 1e154 into NaN; adaptive PBD at α' = 1 does not finish at
/// r = 1e99): [`Total`] answers the limits there.
pub(crate) const FAR: f64 = 1e30;

/// Below this optical radius (but above 0) [`Total`] answers at `NEAR` itself: cdf, ccdf and
/// pdf are then within 1e-100 absolute of their r → 0 limits, and the profile of a 1/r model
/// is that at 1e-100 (≈ 1e100) instead of overflowing the models' integrands (α' r·MS(r)
/// at α' = 0 gave 0·∞ = NaN at r = 2.2e-308).
pub(crate) const NEAR: f64 = 1e-100;

/// `r` moved up to [`NEAR`] when it is in (0, NEAR); 0 and everything else unchanged.
fn near(r: f64) -> f64 {
    if r > 0.0 && r < NEAR {
        NEAR
    } else {
        r.max(0.0)
    }
}

/// A profile that is total in its argument.
pub struct Total<'a>(pub Box<dyn Profile + Send + 'a>);

impl std::fmt::Debug for Total<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Total")
            .field("albedo", &self.0.albedo())
            .finish_non_exhaustive()
    }
}

impl Profile for Total<'_> {
    fn albedo(&self) -> f64 {
        self.0.albedo()
    }
    fn profile(&self, r: f64) -> f64 {
        if r.is_nan() {
            f64::NAN
        } else if r > FAR || self.0.albedo() == 0.0 {
            // R ∝ α' (every model): identically 0 at α' = 0, also at r = 0 where a 1/r
            // model's formula gives 0·∞.
            0.0
        } else {
            self.0.profile(near(r))
        }
    }
    fn rho_eff_per_albedo(&self) -> f64 {
        self.0.rho_eff_per_albedo()
    }
    fn rho_eff(&self) -> f64 {
        self.0.rho_eff()
    }
    fn pdf(&self, r: f64) -> f64 {
        if r.is_nan() {
            f64::NAN
        } else if !(0.0..=FAR).contains(&r) {
            0.0
        } else {
            self.0.pdf(near(r))
        }
    }
    fn cdf(&self, r: f64) -> f64 {
        if r.is_nan() {
            f64::NAN
        } else if r <= 0.0 {
            0.0
        } else if r > FAR {
            1.0
        } else {
            self.0.cdf(near(r))
        }
    }
    fn ccdf(&self, r: f64) -> f64 {
        if r.is_nan() {
            f64::NAN
        } else if r <= 0.0 {
            1.0
        } else if r > FAR {
            0.0
        } else {
            self.0.ccdf(near(r))
        }
    }
    fn length_scale(&self) -> f64 {
        self.0.length_scale()
    }
    fn sample(&self, u: f64) -> f64 {
        if u.is_nan() {
            f64::NAN
        } else {
            // Rounding can put a closed-form inverse a hair below 0 (Burley at u = 2.2e-308:
            // −2.5e-32); radii are ≥ 0.
            self.0.sample(u.clamp(0.0, 1.0)).max(0.0)
        }
    }
    fn r_max(&self, q: f64) -> f64 {
        if q.is_nan() {
            f64::NAN
        } else {
            self.0.r_max(q.clamp(0.0, 1.0)).max(0.0)
        }
    }
}

/// A model whose profiles are [`Total`].
pub struct TotalModel(pub Box<dyn Model>);

impl std::fmt::Debug for TotalModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TotalModel").finish_non_exhaustive()
    }
}

impl Model for TotalModel {
    fn at(&self, albedo: f64) -> Box<dyn Profile + Send + '_> {
        Box::new(Total(self.0.at(albedo)))
    }
    fn rho_eff(&self, albedo: f64) -> f64 {
        self.0.rho_eff(albedo)
    }
    fn albedo_from_rho_eff(&self, rho: f64) -> f64 {
        if rho.is_nan() {
            f64::NAN
        } else {
            self.0.albedo_from_rho_eff(rho)
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::models::{ModelKind, ModelSpec};

    /// Every model, exact and bake variants, answers hostile arguments without panicking:
    /// NaN in gives NaN out, anything else a value in the documented range.
    #[test]
    fn hostile_arguments_never_panic() {
        let hostile = [
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            -1.0,
            -0.0,
            0.0,
            f64::MIN_POSITIVE,
            1e-300,
            1e10,
            1e29,
            1e300,
            f64::MAX,
        ];
        let mut specs: Vec<ModelSpec> = ModelKind::ALL.iter().map(|&k| ModelSpec::new(k)).collect();
        for s in &mut specs {
            s.mc_photons_log2 = 12;
        }
        for spec in specs {
            for model in [spec.build(), spec.build_for_bake()] {
                for a in [f64::NAN, -1.0, 0.0, 0.5, 1.0, 2.0] {
                    let p = model.at(a);
                    assert!(p.rho_eff().is_finite(), "{spec:?} α'={a}");
                    for &x in &hostile {
                        let (pr, pd, c, cc) = (p.profile(x), p.pdf(x), p.cdf(x), p.ccdf(x));
                        if x.is_nan() {
                            assert!(pr.is_nan() && pd.is_nan() && c.is_nan() && cc.is_nan());
                            continue;
                        }
                        assert!(pr >= 0.0 && pd >= 0.0, "{spec:?} α'={a} r={x}: {pr} {pd}");
                        assert!((0.0..=1.0).contains(&c), "{spec:?} α'={a} r={x}: cdf {c}");
                        assert!(
                            (0.0..=1.0).contains(&cc),
                            "{spec:?} α'={a} r={x}: ccdf {cc}"
                        );
                        let s = p.sample(x);
                        assert!(s >= 0.0, "{spec:?} α'={a} u={x}: sample {s}");
                    }
                    assert!(p.sample(f64::NAN).is_nan());
                }
                assert!(model.albedo_from_rho_eff(f64::NAN).is_nan());
            }
        }
    }
}
