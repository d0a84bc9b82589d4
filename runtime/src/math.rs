//! The few transcendental functions the queries need, from `libm` so that `no_std` builds and
//! every platform computes the same bits.

use glam::Vec4;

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
    // Horner, in this order: the WGSL shader (runtime/shaders/bssrdf.wgsl) repeats this
    // arithmetic operation for operation, so the GPU's r_end is the CPU's to the bit (Estrin's
    // scheme measured no faster here).
    let p = 1.0
        + r * (1.0
            + r * (0.5
                + r * (0.166_665_16
                    + r * (0.041_666_26 + r * (0.008_369_152 + r * 0.001_394_644_7)))));
    let scale = f32::from_bits(((n as i32 + 127) as u32) << 23);
    p * scale
}

/// √x, correctly rounded on every target (IEEE 754 requires it, so both forms give the same
/// bits). With `std` it is the compiler's intrinsic, which LLVM can run four lanes at a time
/// (`sqrtps` in the slice calls); libm's is an opaque instruction it cannot vectorise.
#[cfg(feature = "std")]
#[inline(always)]
pub(crate) fn sqrt(x: f32) -> f32 {
    x.sqrt()
}

/// √x, correctly rounded (libm's, one instruction where the target has it).
#[cfg(not(feature = "std"))]
#[inline(always)]
pub(crate) fn sqrt(x: f32) -> f32 {
    libm::sqrtf(x)
}

/// `if c { a } else { b }` without a branch (a random-input branch mispredicts half the time;
/// LLVM does not always turn the `if` into a select).
#[inline(always)]
pub(crate) fn select(c: bool, a: f32, b: f32) -> f32 {
    // The hint asks for a conditional move (LLVM had turned the former mask arithmetic back
    // into a branch); on the bits, since x86 has no conditional move for SSE registers.
    f32::from_bits(core::hint::select_unpredictable(
        c,
        a.to_bits(),
        b.to_bits(),
    ))
}

/// Marks the branch that calls it as unlikely (the form of `core::hint::cold_path` that
/// builds at the crate's MSRV: a call to a `#[cold]` function, inlined away). For the
/// out-of-range arms of lookups that validation or construction rules out: without it LLVM
/// laid out `PreparedTable`'s queries for the zero patch, shuffling a dozen registers across
/// the branch on every call (`prepared_sample` 6.05–6.1× → 6.6–6.7× the peer).
#[cold]
#[inline(always)]
pub(crate) fn cold_path() {}

/// ⌊s⌋ (or ⌊s⌋ − 1 at an exact integer, equally valid for interpolation) for s ∈ [0, 2²¹),
/// from the bits of s − ½ + 1.5·2²³ (in [2²³, 2²⁴), where the ulp is 1, so the addition rounds
/// to an integer): no saturating float → int conversion. Ties round to even, so s = 0 gives 0.
#[inline(always)]
pub(crate) fn floor_index(s: f32) -> usize {
    (((s - 0.5 + 12_582_912.0).to_bits() & 0x007f_ffff).wrapping_sub(0x0040_0000)) as usize
}

/// The interval of position `s` ∈ [0, 2²¹) and the fraction in it: j = [`floor_index`]`(s)`
/// clamped to the last interval `last_f` and s − j, the fraction computed in floats beside
/// the integer index, so no integer → float conversion sits on the chain. The clamp is a
/// float min before the rounding (s − ½ beyond the last interval's start rounds to that start
/// or past it), not an integer min after it: no compare on the index. For s < −½ the index
/// is out of any row (callers clamp s, or mask the index, or read out of range as zeros).
#[inline(always)]
pub(crate) fn split_interval(s: f32, last_f: f32) -> (usize, f32) {
    const ROUND: f32 = 12_582_912.0;
    // min_or_b: NaN reads the last interval.
    let y = min_or_b(s - 0.5, last_f) + ROUND;
    let j = (y.to_bits() & 0x007f_ffff).wrapping_sub(0x0040_0000) as usize;
    // y − ROUND is the integer floor_index gives (clamped), exactly.
    (j, s - (y - ROUND))
}

/// [`split_interval`] of four positions s ∈ [0, last_f + 1] (callers clamp) in SIMD
/// registers, the same index and fraction lane for lane: s − ½ beyond the last interval's
/// start rounds to that start or one past it, so clamping before the rounding replaces the
/// index's integer min.
#[inline(always)]
pub(crate) fn split_interval4(s: Vec4, last_f: f32) -> ([usize; 4], Vec4) {
    const ROUND: f32 = 12_582_912.0;
    let y = (s - Vec4::splat(0.5)).min(Vec4::splat(last_f)) + Vec4::splat(ROUND);
    let j = y
        .to_array()
        .map(|y| (y.to_bits() & 0x007f_ffff).wrapping_sub(0x0040_0000) as usize);
    (j, s - (y - Vec4::splat(ROUND)))
}

/// Four cubics as their four coefficient vectors (so that a 4-lane cubic is one register per
/// coefficient).
#[inline(always)]
pub(crate) fn transpose(c: [[f32; 4]; 4]) -> [Vec4; 4] {
    let m = glam::Mat4::from_cols_array_2d(&c).transpose();
    [m.x_axis, m.y_axis, m.z_axis, m.w_axis]
}

/// `out[i] = one(x[i])` for i below the shorter length, eight numbers per step as two
/// independent sets of `four` (each set's dependent reads overlap the other's: the slice
/// calls' loops measured 1.2–2× faster than one set per step), the rest one at a time.
/// `four` must be `one` lane for lane.
#[inline(always)]
pub(crate) fn by_two_fours(
    x: &[f32],
    out: &mut [f32],
    four: impl Fn(Vec4) -> Vec4,
    one: impl Fn(f32) -> f32,
) {
    let n = x.len().min(out.len());
    let (xs, x_rest) = x[..n].as_chunks::<8>();
    let (os, o_rest) = out[..n].as_chunks_mut::<8>();
    for (o, x) in os.iter_mut().zip(xs) {
        let lo = four(Vec4::new(x[0], x[1], x[2], x[3]));
        let hi = four(Vec4::new(x[4], x[5], x[6], x[7]));
        o[..4].copy_from_slice(&lo.to_array());
        o[4..].copy_from_slice(&hi.to_array());
    }
    for (o, &x) in o_rest.iter_mut().zip(x_rest) {
        *o = one(x);
    }
}

/// x clamped into [0, 1] with NaN → 0, branch-free: `f32::max(NaN, 0)` is 0 (minss/maxss),
/// where `clamp` would return NaN and `clamp_or` tests for it.
#[inline(always)]
#[allow(clippy::manual_clamp)]
pub(crate) fn unit(x: f32) -> f32 {
    x.max(0.0).min(1.0)
}

/// max(a, b) as one `maxss`: `b` when either is NaN (so NaN `a` gives `b`). Rust's `f32::max`
/// must return the non-NaN operand whichever it is, which costs three more instructions.
#[inline(always)]
pub(crate) fn max_or_b(a: f32, b: f32) -> f32 {
    if a > b { a } else { b }
}

/// min(a, b) as one `minss`: `b` when either is NaN.
#[inline(always)]
pub(crate) fn min_or_b(a: f32, b: f32) -> f32 {
    if a < b { a } else { b }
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
    fn floor_index_is_an_interval_index() {
        for k in 0..200_000u32 {
            let s = k as f32 * 0.013;
            let i = floor_index(s);
            let t = s - i as f32;
            assert!((0.0..=1.0).contains(&t), "{s}: {i}");
        }
        assert_eq!(floor_index(0.0), 0);
        assert_eq!(floor_index(0.49), 0);
        assert_eq!(floor_index(1.5), 1);
    }

    #[test]
    fn split_interval_is_floor_index_clamped() {
        for k in 0..200_000u32 {
            let s = k as f32 * 0.000_731;
            let (j, t) = split_interval(s, 100.0);
            let i = floor_index(s).min(100);
            assert_eq!(j, i, "{s}");
            assert_eq!(t.to_bits(), (s - i as f32).to_bits(), "{s}");
        }
        // Far beyond the last interval (where s − ½ + 1.5·2²³ alone would no longer round to
        // an integer index) and NaN: the last interval.
        for s in [1.0e5f32, 2.0e6, 3.0e7, f32::MAX, f32::INFINITY] {
            let (j, t) = split_interval(s, 100.0);
            assert_eq!((j, t.to_bits()), (100, (s - 100.0).to_bits()), "{s}");
        }
        let (j, t) = split_interval(f32::NAN, 100.0);
        assert_eq!(j, 100);
        assert!(t.is_nan());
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
