//! A smooth function of x ∈ [0, 1] tabulated on intervals indexed by x's own bits: the grid
//! positions of [`PreparedTable`](crate::PreparedTable) without square roots or logarithms.
//!
//! A table query first maps its inputs to grid positions: the albedo row from
//! W(α') = λ(1 + d√(1 − α')) + k√(1 − α') − λ(1 + bα') (a square root and two pseudo-logarithms),
//! the inverse-CDF column from ν = √(τ(u)/τ_top) (a polynomial or a pseudo-logarithm, then a
//! square root). On the dependency chain of every call that is over a third of its latency.
//! Both are smooth functions of a float whose relative precision matters (1 − α' down to
//! 1e-12, u near 0 and 1 − u near 0), so they are tabulated here on the float's own octaves:
//! the exponent bits of x pick the octave, the top [`SUB_BITS`] mantissa bits one of its
//! equal sub-intervals, the remaining bits the fraction t in it, and each sub-interval holds
//! the cubic through the exact (f64) function at t = 0, ⅓, ⅔, 1. A lookup is three integer
//! operations, one 16-byte load and three multiply-adds.
//!
//! Subnormal x (and 0) use octave 0, whose intervals span [0, 2⁻¹²⁶) linearly; x = 1 reads
//! octave 127, fitted as the constant f(1). 8 intervals per octave: the cubic's error on a
//! power law x^p over one is ≈ 1e-8 relative (measured in the tests of `PreparedTable`).

use crate::prepared::Cubic;

/// Mantissa bits that select the sub-interval of an octave.
pub(crate) const SUB_BITS: u32 = 3;
/// Intervals of one warp: octaves 0 … 127 (x < 2), 2^SUB_BITS each.
pub(crate) const WARP_LEN: usize = 128 << SUB_BITS;

/// The x of octave `o` (biased exponent), interval `j`, fraction `t` (f64, for fitting).
pub(crate) fn x_of(o: usize, j: usize, t: f64) -> f64 {
    x_of_in::<SUB_BITS>(o, j, t)
}

/// [`x_of`] on a warp of 2^S intervals per octave.
pub(crate) fn x_of_in<const S: u32>(o: usize, j: usize, t: f64) -> f64 {
    let m = (j as f64 + t) / f64::from(1u32 << S);
    if o == 0 {
        m * libm::exp2(-126.0)
    } else {
        libm::exp2(o as f64 - 127.0) * (1.0 + m)
    }
}

/// Fills `out` (WARP_LEN cubics) with the fit of `f` (x ∈ [0, 2); values of x that are
/// never looked up may be fitted with any finite f).
pub(crate) fn fit(f: impl Fn(f64) -> f64, out: &mut [Cubic]) {
    let per = 1usize << SUB_BITS;
    for (k, c) in out.iter_mut().enumerate().take(WARP_LEN) {
        let (o, j) = (k / per, k % per);
        let v = [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0].map(|t| f(x_of(o, j, t)));
        *c = crate::interp::cubic_through_thirds(v);
    }
}

/// f(x) for x ∈ [0, 1] (not NaN: callers sanitise), from the fitted `lut`.
#[cfg(test)]
pub(crate) fn eval(lut: &[Cubic], x: f32) -> f32 {
    let b = x.to_bits();
    at_bits(lut[(b >> (23 - SUB_BITS)) as usize], b)
}

/// f(x) for x ∈ [0, 1] (not NaN: callers sanitise), from the fit that starts at cubic
/// `first` of `lut` (an index offset rather than a sub-slice, so a two-sided lookup picks its
/// side with integer arithmetic).
#[inline(always)]
pub(crate) fn eval_at(lut: &[Cubic; 2 * WARP_LEN], first: usize, x: f32) -> f32 {
    let b = x.to_bits();
    at_bits(lut[index(first, b)], b)
}

/// The cubic of [`eval_at`] for the bits `b` of x: its octave and sub-interval are the top
/// bits, exponent (8) and SUB_BITS of mantissa; the mask keeps the index in a two-sided
/// table (it changes nothing for x ∈ [0, 1] and first ≤ WARP_LEN) without a bounds check.
#[inline(always)]
pub(crate) fn index(first: usize, b: u32) -> usize {
    index_in::<SUB_BITS>(first, b)
}

/// [`index`] in a two-sided table of 2^S intervals per octave (2 · 128 · 2^S entries).
#[inline(always)]
pub(crate) fn index_in<const S: u32>(first: usize, b: u32) -> usize {
    (first + (b >> (23 - S)) as usize) & ((256usize << S) - 1)
}

/// The interval cubic `c` at the fraction the low mantissa bits of `b` give.
#[inline(always)]
pub(crate) fn at_bits([p, q, r, u]: Cubic, b: u32) -> f32 {
    let t = fraction(b);
    (p + t * q) + (t * t) * (r + t * u)
}

/// The mantissa bits of `b` below the sub-interval's, as a fraction t ∈ [0, 1).
#[inline(always)]
pub(crate) fn fraction(b: u32) -> f32 {
    fraction_in::<SUB_BITS>(b)
}

/// [`fraction`] below 2^S intervals per octave.
#[inline(always)]
pub(crate) fn fraction_in<const S: u32>(b: u32) -> f32 {
    f32::from_bits(((b << S) & 0x007f_ffff) | 0x3f80_0000) - 1.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::axis::{AlbedoAxis, UAxis};

    /// Worst |fit − f| (in f32 ulps of max(f, 1)) over x log-spaced from 1e-38 to 1 and uniform in [0, 1].
    fn worst(lut: &[Cubic], f: impl Fn(f64) -> f64, hi: f64) -> (f64, f64) {
        let mut w = (0.0, 0.0);
        let n = 200_000;
        for k in 0..=n {
            let x = if k % 2 == 0 {
                libm::pow(10.0, -38.0 * k as f64 / n as f64)
            } else {
                k as f64 / n as f64
            };
            let x = (x.min(hi) as f32).max(0.0);
            // In units of the f32 resolution of the position (the table's own f32 position
            // computation rounds at that scale too), plus 1e-7 node near 0.
            let want = f(f64::from(x));
            let ulp = f64::from(f32::EPSILON) * want.abs().max(1.0);
            let d = (f64::from(eval(lut, x)) - want).abs() / ulp;
            if d > w.0 {
                w = (d, f64::from(x));
            }
        }
        w
    }

    #[test]
    fn albedo_positions_fit_the_exact_axis() {
        // The default tables' axes (dipoles/Burley, PBD/MC), in node units of 62 rows.
        for axis in [
            AlbedoAxis {
                d: 3e4,
                k: 4.0,
                b: 0.0,
            },
            AlbedoAxis {
                d: 3e4,
                k: 2.0,
                b: 300.0,
            },
        ] {
            // Octaves of 1 − α' up to ½, of α' above (as PreparedTable fits them).
            let low = |a: f64| axis.coord_f64(a.min(0.75)) * 61.0;
            let high = |x: f64| axis.coord_f64(1.0 - x.min(0.75)) * 61.0;
            for (side, f) in [("1 − α'", &low as &dyn Fn(f64) -> f64), ("α'", &high)] {
                let mut lut = [[0.0f32; 4]; WARP_LEN];
                fit(f, &mut lut);
                let (d, at) = worst(&lut, f, 0.5);
                assert!(d < 4.0, "{axis:?}: {d} ulps at {side} = {at:e}");
            }
        }
    }

    #[test]
    fn u_positions_fit_the_exact_axis() {
        let tau_top = 11.5f64;
        let f = |u: f64| libm::sqrt(UAxis::tau_f64(u.min(0.75)) / tau_top) * 71.0;
        let mut lut = [[0.0f32; 4]; WARP_LEN];
        fit(f, &mut lut);
        let (d, at) = worst(&lut, f, 0.5);
        assert!(d < 4.0, "{d} ulps at u = {at:e}");
    }
}
