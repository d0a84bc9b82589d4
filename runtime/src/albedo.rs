//! The reduced albedo α' as the queries take it: α' together with its absorption fraction
//! 1 − α', each in full f32 precision.
//!
//! An f32 α' cannot be closer to 1 than 2⁻²⁴ ≈ 6e-8 without becoming exactly 1, yet the
//! profile of a medium with σa/σ't = 1e-9 is far from that of a non-absorbing one (its tail,
//! r_max, ρ_eff). [`Albedo`] carries both numbers, so an absorption fraction given directly
//! ([`Albedo::from_absorption`], [`Albedo::from_coefficients`]) keeps its relative precision all
//! the way to 0, while a plain `f32` (or `f64`) α' still works wherever an albedo is asked for.

use crate::math::unit;

/// A reduced albedo α' ∈ [0, 1] with its absorption fraction 1 − α' (= σa/σ't) held apart.
///
/// Every [`Table`](crate::Table) query takes `impl Into<Albedo>`: pass an `f32` or `f64` α', or
/// build one from the absorption side.
///
/// ```
/// use bssrdf_runtime::Albedo;
/// let cream_red = Albedo::from_coefficients(0.0002, 7.38); // σa, σ's per mm
/// assert!((cream_red.absorption() - 0.0002 / 7.3802).abs() < 1e-10);
/// assert_eq!(cream_red.albedo(), 1.0 - cream_red.absorption());
/// // 1e-9 survives as an absorption fraction; as an f32 α' it would round to 1.
/// assert_eq!(Albedo::from_absorption(1e-9).absorption(), 1e-9);
/// assert_eq!(Albedo::new(1.0 - 1e-9).absorption(), 0.0);
/// // NaN and out-of-range inputs clamp (NaN → α' = 0).
/// assert_eq!(Albedo::new(f32::NAN), Albedo::ZERO);
/// assert_eq!(Albedo::new(7.0), Albedo::ONE);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Albedo {
    albedo: f32,
    absorption: f32,
}

impl Albedo {
    /// α' = 0 (pure absorber).
    pub const ZERO: Albedo = Albedo {
        albedo: 0.0,
        absorption: 1.0,
    };
    /// α' = 1 (no absorption).
    pub const ONE: Albedo = Albedo {
        albedo: 1.0,
        absorption: 0.0,
    };

    /// From α', clamped into [0, 1] (NaN → 0). The absorption is 1 − α' (exact for α' ≥ ½).
    #[inline(always)]
    pub fn new(albedo: f32) -> Albedo {
        let albedo = unit(albedo);
        Albedo {
            albedo,
            absorption: 1.0 - albedo,
        }
    }

    /// From the absorption fraction 1 − α' = σa/σ't, clamped into [0, 1] (NaN → 0, i.e. α' = 1).
    #[inline(always)]
    pub fn from_absorption(absorption: f32) -> Albedo {
        let absorption = unit(absorption);
        Albedo {
            albedo: 1.0 - absorption,
            absorption,
        }
    }

    /// From absorption and reduced scattering coefficients (any common unit): the absorption
    /// fraction σa/(σa + σ's), computed directly so a tiny σa keeps its precision. Negative or
    /// NaN coefficients count as 0; both 0 gives α' = 0.
    #[inline(always)]
    pub fn from_coefficients(sigma_a: f32, sigma_s_prime: f32) -> Albedo {
        let (a, s) = (sigma_a.max(0.0), sigma_s_prime.max(0.0));
        let t = a + s;
        if !(t > 0.0) || !t.is_finite() {
            // Both zero: nothing scatters. Overflowing sums: fall back to the ratio of halves.
            return if t > 0.0 {
                Albedo::from_coefficients(a * 0.5, s * 0.5)
            } else {
                Albedo::ZERO
            };
        }
        // Each ratio is accurate on its own; take the smaller one as the primary.
        let (fa, fs) = (a / t, s / t);
        if fa <= fs {
            Albedo::from_absorption(fa)
        } else {
            Albedo::new(fs)
        }
    }

    /// α'.
    #[inline(always)]
    pub fn albedo(self) -> f32 {
        self.albedo
    }

    /// 1 − α' (σa/σ't).
    #[inline(always)]
    pub fn absorption(self) -> f32 {
        self.absorption
    }
}

impl From<f32> for Albedo {
    #[inline(always)]
    fn from(albedo: f32) -> Albedo {
        Albedo::new(albedo)
    }
}

impl From<f64> for Albedo {
    /// An f64 α' keeps its distance from 1 (1 − 1e-12 is not rounded to a non-absorbing medium).
    #[inline(always)]
    fn from(albedo: f64) -> Albedo {
        if albedo.is_nan() {
            return Albedo::ZERO;
        }
        let a = albedo.clamp(0.0, 1.0);
        if a >= 0.5 {
            Albedo::from_absorption((1.0 - a) as f32)
        } else {
            Albedo::new(a as f32)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_halves_are_precise_and_consistent() {
        for &(sa, ss) in &[(1e-12f32, 1.0f32), (0.3, 0.7), (1.0, 1e-12), (2e-4, 7.38)] {
            let a = Albedo::from_coefficients(sa, ss);
            let (fa, fs) = (
                f64::from(sa) / f64::from(sa + ss),
                f64::from(ss) / f64::from(sa + ss),
            );
            assert!(
                (f64::from(a.absorption()) - fa).abs() <= 1e-7 * fa + 1e-30,
                "{sa} {ss}"
            );
            assert!(
                (f64::from(a.albedo()) - fs).abs() <= 1e-7 * fs + 1e-30,
                "{sa} {ss}"
            );
        }
        assert_eq!(Albedo::from_coefficients(0.0, 0.0), Albedo::ZERO);
        assert_eq!(Albedo::from_coefficients(f32::NAN, 1.0), Albedo::ONE);
        assert_eq!(Albedo::from_coefficients(f32::MAX, f32::MAX).albedo(), 0.5);
        // 1 − 1e-12 in f64 is within 1.2e-16 of the true value.
        let x = Albedo::from(1.0 - 1e-12f64);
        assert!((f64::from(x.absorption()) - 1e-12).abs() < 2e-16);
        assert_eq!(Albedo::from(f64::NAN), Albedo::ZERO);
        assert_eq!(Albedo::from_absorption(-1.0), Albedo::ONE);
    }
}
