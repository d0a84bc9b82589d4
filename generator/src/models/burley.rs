//! Normalized diffusion (Christensen & Burley 2015).
//!
//! R(r) = A s (e^{−sr} + e^{−sr/3})/(8πr) with r in mean free paths (1/σ't, the table's optical
//! radius), ρ_eff = A, cdf = 1 − ¼e^{−sr} − ¾e^{−sr/3}, and a closed-form inverse CDF.
//!
//! The model's natural input is the surface albedo A; on the table's α' axis we use van de
//! Hulst's relation A = (1 − s′)(1 − 0.139s′)/(1 + 1.17s′), s′ = √(1 − α'), whose exact
//! inverse is the smaller root of a quadratic in s′ (the rounded constants 4.09712 … in
//! DESIGN.md are this root). s(A) is one of the paper's three fits. With the mean-free-path fit
//! the radius unit is the *diffuse* mean free path rather than 1/σ't; the fit is offered as
//! published and that is the caller's unit to map.

use super::{Model, Profile, clamp_albedo};
use core::f64::consts::PI;

/// Which of Christensen & Burley's fits for the scaling factor s(A) to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum BurleyFit {
    /// Searchlight configuration: s = 1.85 − A + 7|A − 0.8|³.
    Searchlight,
    /// Diffuse transmission: s = 1.9 − A + 3.5(A − 0.8)².
    Transmission,
    /// Diffuse mean free path: s = 3.5 + 100(A − 0.33)⁴.
    Mfp,
}

impl BurleyFit {
    /// The table header's variant byte for this fit (1, 2, 3).
    pub fn variant_byte(self) -> u8 {
        match self {
            BurleyFit::Searchlight => 1,
            BurleyFit::Transmission => 2,
            BurleyFit::Mfp => 3,
        }
    }

    /// The fit a header's variant byte names ([`variant_byte`](Self::variant_byte)'s inverse;
    /// anything else is the default, diffuse transmission).
    pub fn from_variant_byte(b: u8) -> BurleyFit {
        match b {
            1 => BurleyFit::Searchlight,
            3 => BurleyFit::Mfp,
            _ => BurleyFit::Transmission,
        }
    }

    /// Every fit, in CLI order.
    pub const ALL: [BurleyFit; 3] = [
        BurleyFit::Searchlight,
        BurleyFit::Transmission,
        BurleyFit::Mfp,
    ];

    /// s(A).
    pub fn s(self, a: f64) -> f64 {
        match self {
            BurleyFit::Searchlight => 1.85 - a + 7.0 * (a - 0.8).abs().powi(3),
            BurleyFit::Transmission => 1.9 - a + 3.5 * (a - 0.8) * (a - 0.8),
            BurleyFit::Mfp => 3.5 + 100.0 * (a - 0.33).powi(4),
        }
    }

    /// CLI name (`searchlight`, `transmission`, `mfp`).
    pub fn name(self) -> &'static str {
        match self {
            BurleyFit::Searchlight => "searchlight",
            BurleyFit::Transmission => "transmission",
            BurleyFit::Mfp => "mfp",
        }
    }

    /// Parses a CLI name.
    pub fn from_name(s: &str) -> Option<BurleyFit> {
        Self::ALL.into_iter().find(|f| f.name() == s)
    }
}

/// van de Hulst's A(α') divided by α' (finite at α' = 0): (1 − 0.139s′)/((1 + s′)(1 + 1.17s′)),
/// using (1 − s′) = α'/(1 + s′).
pub(crate) fn surface_albedo_per_albedo(albedo: f64) -> f64 {
    let s = (1.0 - albedo).sqrt();
    (1.0 - 0.139 * s) / ((1.0 + s) * (1.0 + 1.17 * s))
}

/// The exact inverse of van de Hulst's relation: α' from the surface albedo A ∈ [0, 1].
pub(crate) fn albedo_from_surface_albedo(a: f64) -> f64 {
    // A(1 + 1.17s) = (1 − s)(1 − 0.139s)  ⇔  0.139s² − (1.139 + 1.17A)s + (1 − A) = 0.
    let b = 1.139 + 1.17 * a;
    let c = 1.0 - a;
    let disc = (b * b - 4.0 * 0.139 * c).max(0.0);
    let s = 2.0 * c / (b + disc.sqrt()); // the smaller root, without cancellation
    (1.0 - s * s).clamp(0.0, 1.0)
}

/// Normalized diffusion with a chosen s(A) fit.
#[derive(Clone, Copy, Debug)]
pub struct Burley {
    fit: BurleyFit,
}

impl Burley {
    /// Normalized diffusion with fit `fit`.
    pub fn new(fit: BurleyFit) -> Burley {
        Burley { fit }
    }
}

/// Normalized diffusion at one albedo.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BurleyProfile {
    albedo: f64,
    a_per_albedo: f64,
    s: f64,
}

impl Model for Burley {
    fn at(&self, albedo: f64) -> Box<dyn Profile + Send + '_> {
        let albedo = clamp_albedo(albedo);
        let a_per_albedo = surface_albedo_per_albedo(albedo);
        let s = self.fit.s(albedo * a_per_albedo);
        Box::new(BurleyProfile {
            albedo,
            a_per_albedo,
            s,
        })
    }
    fn albedo_from_rho_eff(&self, rho: f64) -> f64 {
        if !(rho > 0.0) {
            return 0.0;
        }
        albedo_from_surface_albedo(rho.min(1.0))
    }
}

impl Profile for BurleyProfile {
    fn albedo(&self) -> f64 {
        self.albedo
    }
    fn profile(&self, r: f64) -> f64 {
        let a = self.albedo * self.a_per_albedo;
        let x = self.s * r;
        a * self.s * ((-x).exp() + (-x / 3.0).exp()) / (8.0 * PI * r)
    }
    fn rho_eff_per_albedo(&self) -> f64 {
        self.a_per_albedo
    }
    fn pdf(&self, r: f64) -> f64 {
        if r < 0.0 {
            return 0.0;
        }
        let x = self.s * r;
        0.25 * self.s * ((-x).exp() + (-x / 3.0).exp())
    }
    fn cdf(&self, r: f64) -> f64 {
        if r <= 0.0 {
            return 0.0;
        }
        let x = self.s * r;
        -0.25 * (-x).exp_m1() - 0.75 * (-x / 3.0).exp_m1()
    }
    fn ccdf(&self, r: f64) -> f64 {
        if r <= 0.0 {
            return 1.0;
        }
        let x = self.s * r;
        0.25 * (-x).exp() + 0.75 * (-x / 3.0).exp()
    }
    fn length_scale(&self) -> f64 {
        3.0 / self.s
    }
    /// Closed form: with y = e^{−sr/3}, u = 1 − ¼y³ − ¾y is the depressed cubic
    /// y³ + 3y − 4(1 − u) = 0, whose real root is y = 2 sinh(asinh(2(1 − u))/3). One Newton
    /// step on the cancellation-free CDF restores full relative precision as u → 0.
    fn sample(&self, u: f64) -> f64 {
        if !(u > 0.0) {
            return 0.0;
        }
        if u >= 1.0 {
            return f64::INFINITY;
        }
        let y = 2.0 * ((2.0 * (1.0 - u)).asinh() / 3.0).sinh();
        let r = -3.0 * y.ln() / self.s;
        if u < 0.5 {
            r - (self.cdf(r) - u) / self.pdf(r)
        } else {
            r
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::checks;

    #[test]
    fn published_values() {
        // In units of sr (s = 1): cdf(16) and the quantiles of DESIGN.md.
        let p = BurleyProfile {
            albedo: 1.0,
            a_per_albedo: 1.0,
            s: 1.0,
        };
        assert!((p.cdf(16.0) - 0.996_379_009_370_832_8).abs() < 1e-15);
        for (u, q) in [(0.5, 1.552), (0.9, 6.062), (0.999, 19.860)] {
            assert!((p.sample(u) - q).abs() < 5e-4, "u={u}: {}", p.sample(u));
        }
    }

    #[test]
    fn van_de_hulst_inverse_is_exact() {
        for a in [0.0, 0.1, 0.5, 0.9, 0.99, 0.9999, 1.0] {
            let surface = a * surface_albedo_per_albedo(a);
            assert!(
                (albedo_from_surface_albedo(surface) - a).abs() < 1e-12,
                "{a}"
            );
            // And it agrees with the rounded closed form quoted in DESIGN.md.
            let rounded = 1.0
                - (4.09712 + 4.20863 * surface
                    - (9.59217 + 41.6808 * surface + 17.7126 * surface * surface).sqrt())
                .powi(2);
            assert!((rounded - a).abs() < 1e-4, "{a}: {rounded}");
        }
    }

    #[test]
    fn consistency_and_limits() {
        for fit in BurleyFit::ALL {
            checks::all_checks(&Burley::new(fit), 1e-10);
        }
        assert!((Burley::new(BurleyFit::Mfp).rho_eff(1.0) - 1.0).abs() < 1e-15);
    }
}
