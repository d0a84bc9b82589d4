//! The few transcendental functions the queries need, from `libm` so that `no_std` builds and
//! every platform computes the same bits.

/// ln(1 + x) for the hot path (the radial warp and t = −ln(1 − u)), inlined: Goldberg's
/// log1p(x) = ln(v)·x/(v − 1), v = 1 + x, keeps the relative accuracy of tiny x, and ln is
/// reduced to a mantissa in [√½, √2) and 2·atanh(s), s = (m − 1)/(m + 1), by an odd series to
/// s⁹ (truncation 2e-9). Within 4 ulp of the correctly rounded value for x ∈ (−1, 1e30]
/// (tested); −1 and below give −∞ / NaN like log1p, NaN gives NaN.
#[inline(always)]
pub(crate) fn ln_1p(x: f32) -> f32 {
    let v = 1.0 + x;
    if v == 1.0 {
        return x; // also keeps −0.0 and tiny x exact
    }
    if !(v > 0.0 && v < f32::INFINITY) {
        return libm::log1pf(x); // −1, below, ±∞ and NaN: the slow path's conventions
    }
    ln_positive(v) * (x / (v - 1.0))
}

/// ln v for normal, finite v > 0.
#[inline(always)]
fn ln_positive(v: f32) -> f32 {
    const SQRT_2: f32 = core::f32::consts::SQRT_2;
    const LN2_HI: f32 = 0.693_145_75;
    const LN2_LO: f32 = 1.428_606_8e-6;
    let bits = v.to_bits();
    let mut e = ((bits >> 23) & 0xff) as i32 - 127;
    let mut m = f32::from_bits((bits & 0x007f_ffff) | 0x3f80_0000); // [1, 2)
    if m > SQRT_2 {
        m *= 0.5;
        e += 1;
    }
    let s = (m - 1.0) / (m + 1.0);
    let z = s * s;
    let series = 2.0 * s * (1.0 + z * (1.0 / 3.0 + z * (0.2 + z * (1.0 / 7.0 + z * (1.0 / 9.0)))));
    let ef = e as f32;
    ef * LN2_HI + (series + ef * LN2_LO)
}
#[inline(always)]
pub(crate) fn exp_m1(x: f32) -> f32 {
    libm::expm1f(x)
}
/// e^x for the hot path, inlined and branch-free (libm's expf is a call with special-case
/// branches, and was a fifth of `sample`'s time). Cody–Waite reduction x = n ln 2 + r,
/// |r| ≤ ln 2 / 2, then a degree-6 polynomial (4e-9 relative before rounding) and 2ⁿ from the
/// exponent bits. x is clamped into [−87, 88] (the result stays normal); within 2 ulp of the
/// correctly rounded value (tested). NaN gives NaN.
#[inline(always)]
pub(crate) fn exp(x: f32) -> f32 {
    const LOG2_E: f32 = core::f32::consts::LOG2_E;
    const LN2_HI: f32 = 0.693_145_75; // ln 2 with its low 12 bits clear: n·LN2_HI is exact
    const LN2_LO: f32 = 1.428_606_8e-6;
    // Adding and removing 1.5·2²³ rounds to the nearest integer (|x·log2 e| < 2²²).
    const ROUND: f32 = 12_582_912.0;
    let x = x.clamp(-87.0, 88.0);
    let n = (x * LOG2_E + ROUND) - ROUND;
    let r = (x - n * LN2_HI) - n * LN2_LO;
    let p = 1.0
        + r * (1.0
            + r * (0.5
                + r * (0.166_665_16
                    + r * (0.041_666_26 + r * (0.008_369_152 + r * 0.001_394_644_7)))));
    let scale = f32::from_bits(((n as i32 + 127) as u32) << 23);
    p * scale
}

#[inline(always)]
pub(crate) fn sqrt(x: f32) -> f32 {
    libm::sqrtf(x)
}
#[inline(always)]
pub(crate) fn powf(x: f32, y: f32) -> f32 {
    libm::powf(x, y)
}

/// Maps NaN to `nan_to`, then clamps into `[lo, hi]`.
#[inline(always)]
pub(crate) fn clamp_or(x: f32, lo: f32, hi: f32, nan_to: f32) -> f32 {
    if x.is_nan() { nan_to } else { x.clamp(lo, hi) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_ln_1p_is_within_four_ulp() {
        let mut worst = 0.0f64;
        let mut check = |x: f32| {
            let got = f64::from(ln_1p(x));
            let want = libm::log1p(f64::from(x));
            let rel = if want == 0.0 {
                got.abs()
            } else {
                (got - want).abs() / want.abs()
            };
            worst = worst.max(rel);
        };
        let n = 1_000_000;
        for i in 1..n {
            check(-1.0 + i as f32 / n as f32); // (−1, 0)
            check(i as f32 / n as f32 * 4.0); // (0, 4)
            check(1e-12 * (1.0 + i as f32)); // tiny
            check(10f32.powf(-6.0 + 36.0 * i as f32 / n as f32)); // 1e-6 … 1e30
        }
        assert!(worst < 4.0 * 1.19e-7, "worst relative error {worst:e}");
        assert_eq!(ln_1p(-1.0), f32::NEG_INFINITY);
        assert!(ln_1p(f32::NAN).is_nan() && ln_1p(-2.0).is_nan());
        assert_eq!(ln_1p(0.0), 0.0);
    }

    #[test]
    fn fast_exp_is_within_two_ulp() {
        let mut worst = 0.0f64;
        let n = 2_000_000;
        for i in 0..=n {
            let x = -87.0 + 175.0 * (i as f32 / n as f32);
            let got = f64::from(exp(x));
            let want = libm::exp(f64::from(x));
            // One f32 ulp relative is 2^-23 ≈ 1.19e-7 at worst.
            worst = worst.max((got - want).abs() / want);
        }
        assert!(worst < 2.0 * 1.19e-7, "worst relative error {worst:e}");
        assert!(exp(f32::NAN).is_nan());
        assert_eq!(exp(0.0), 1.0);
    }
}
