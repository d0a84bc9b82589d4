//! A material's radial pdfs and inverse CDFs resampled onto intervals indexed by the bits of a
//! float: the material's hot path for `pdf`, `profile`, `sample` and the RGB step.
//!
//! [`Channel::pdf`](crate::Channel::pdf) maps r to the table's warp ŵ (a pseudo-logarithm, the
//! warp's derivative, the origin factor) before its lookup, and
//! [`Channel::sample`](crate::Channel::sample) maps u to ν = √(τ(u)/τ_top): each about a hundred
//! instructions on one dependency chain. Here the index comes straight from a float's bits:
//! its exponent picks an octave, its mantissa a position in it; octave e is cut into 2^Kₑ
//! equal sub-intervals (Kₑ chosen per octave at construction: enough for the source's own node
//! spacing and for a decaying tail), so the interval is the mantissa's top Kₑ bits and the
//! fraction t in it the bits below; each interval holds the cubic through four equally spaced
//! values of the physical quantity, as a cubic in u = 1 + t (the float whose mantissa is those
//! bits, so not even a subtraction forms it). A lookup is a few integer bit operations on one
//! packed per-octave word (the first interval's byte offset, biased by the slot, and Kₑ), one
//! table read, four coefficients and three multiply-adds: no float scale, offset or float →
//! integer conversion on the chain.
//!
//! - [`RadialLut`]: the three channels' physical pdfs over octaves of x = r/r₀ + 2⁻²⁴ (r₀ the
//!   smallest channel's physical warp scale; the offset keeps the relative precision of radii
//!   down to 2⁻²⁴ r₀ with no special first octave), four lanes per interval. Negative radii,
//!   NaN and radii beyond r_end land in an all-zero interval; each lane is also masked beyond
//!   its own channel's r_end. The profiles R on intervals of their own, over octaves of r
//!   itself: R is read at r ≥ the channel's
//!   [`MIN_PROFILE_RADIUS`](crate::MIN_PROFILE_RADIUS)/σ't > 0, where it is smooth even for
//!   the 1/r models (so no division by r), and no offset is needed there, so the lookup reads
//!   the radius's own bits (no multiply and add before the index: `Material::profile` 8 %
//!   faster than on the pdf's intervals).
//! - [`SampleLut`]: the physical radius over octaves of u below ½ (2⁻²⁴ … ½) and of 1 − u
//!   above (½ … the table's last quantile), both exact in f32, so the lookup needs no τ
//!   polynomial; u below 2⁻²⁴ reads the first node, u beyond the last quantile the last.
//!   On the same intervals, the one-sample MIS density (the mean of the three channels'
//!   pdfs) at the radius the table returns there, so the RGB step's radius and pdf are one
//!   lookup (`Material::sample_radius_pdf`).
//!
//! Both are fits of the channel's own functions, so they agree with them to the resampling
//! error, measured in the engine tests (`tests/tests/engine.rs`: pdf and profile ≤ 5e-5
//! relative where the pdf is ≥ 1e-3 of its peak, sample ≤ 2e-5).

use crate::axis::UAxis;
use crate::math::{max_or_b, min_or_b, select};
use glam::Vec4;

/// Intervals a [`SampleLut`] holds (the last is the zero interval): a power of two, so an
/// index is kept in the table by a mask.
pub const LUT_INTERVALS: usize = 512;
/// Most intervals a [`SampleLut`] fits (its construction time is per interval; 447 is what
/// a 448-interval table held, and measured ≤ 2e-5 from the channel).
const SAMPLE_BUDGET: usize = 447;
/// Intervals a [`RadialLut`] holds: three channels whose length scales may differ by orders
/// of magnitude share them, so each octave gets the finest of the three channels' needs.
pub const RGB_LUT_INTERVALS: usize = 1024;
/// Octaves covered.
const OCTAVES: usize = 64;
/// Most sub-intervals per octave, as a power of two.
const K_MAX: u32 = 8;
/// Most change of ln pdf one interval may span (e-folds): keeps the cubic's relative error
/// near 1e-5 on an exponential tail.
const EFOLDS_PER_INTERVAL: f32 = 0.15;
/// [`EFOLDS_PER_INTERVAL`] for the profiles' own intervals: they start at r_min/2, not at
/// 2⁻²⁴ r₀, so the budget has room for finer tails (worst profile error in the engine tests
/// 5.1e-5 with 0.15, 3.1e-5 with this).
const PROFILE_EFOLDS_PER_INTERVAL: f32 = 0.12;
/// Intervals per interval of the source's own grid (its cubics are only C¹ at its nodes).
const PER_SOURCE_INTERVAL: f32 = 3.0;

/// Cubics on bit-indexed sub-intervals of octaves (see the module docs), `L` functions (lanes)
/// on the same intervals: interval i holds coefficient k of lane l at `coef[i][k][l]`, so a
/// lookup of all lanes is four L-wide loads and three L-wide multiply-adds. Octave e is cut
/// into 2^Kₑ equal parts of its mantissa, so the interval and the fraction in it are the
/// mantissa's top Kₑ bits and the bits below them: integer operations on one packed
/// per-octave word, no float scale or offset and no float → integer conversion on the chain.
#[derive(Clone, Copy, Debug)]
struct Intervals<const L: usize, const N: usize> {
    coef: [[[f32; L]; 4]; N],
    /// Per value of a float's top nine bits (sign and biased exponent, [`SLOTS`]): its
    /// octave's word — the first interval's byte offset less the slot's bits times
    /// 2^(Kₑ + [`SHIFT`](Self::SHIFT)) (bits 0–15, mod 2¹⁶), Kₑ (16–19), 23 − Kₑ − SHIFT
    /// (24–28); see [`slots`](Self::slots). Slots that hold no octave hold the zero interval with Kₑ = 0.
    /// Indexed by the bits themselves, so a lookup needs no subtraction and no clamp of the
    /// exponent.
    octave: [u32; SLOTS],
}

/// Power-basis cubic in t (f64, lowest order first) through `v` at t = t₀ + τ·{0, ⅓, ⅔, 1}.
fn cubic_through(v: [f64; 4], t0: f64, tau: f64) -> [f64; 4] {
    // In s = (t − t₀)/τ: the cubic through s = 0, ⅓, ⅔, 1.
    let p = crate::interp::cubic_through_thirds_f64(v);
    // Horner over polynomials in t: q ← q·(t − t₀)/τ + p_k.
    let mut q = [0.0f64; 4];
    for &pk in p.iter().rev() {
        let mut next = [0.0f64; 4];
        for i in 0..4 {
            next[i] -= q[i] * t0 / tau;
            if i + 1 < 4 {
                next[i + 1] += q[i] / tau;
            }
        }
        next[0] += pk;
        q = next;
    }
    q
}

impl<const L: usize, const N: usize> Intervals<L, N> {
    /// The all-zero interval (the last).
    const ZERO: usize = N - 1;

    /// Fits `f(e, m)` (octave e < `octaves`, fraction m ∈ [0, 1]) on the intervals of
    /// [`layout`](Self::layout): [`fill`](Self::fill) of that layout.
    fn fit(
        budget: usize,
        octaves: usize,
        range: impl Fn(usize) -> (f64, f64),
        need: impl Fn(usize) -> f32,
        floor: impl Fn(usize) -> u32,
        f: impl Fn(usize, f64) -> [f64; L],
        slot: impl Fn(usize) -> usize,
    ) -> Option<Intervals<L, N>> {
        let octave = Self::layout(budget, octaves, &range, need, floor)?;
        Self::fill(octave, octaves, range, f, slot)
    }

    /// The per-octave words for 2^Kₑ intervals per octave, Kₑ = ⌈log₂ need(e)⌉ clamped into
    /// [floor(e), K_MAX] and lowered (finest first) until the total is at most `budget` (and
    /// below N: the last interval is the zero one); `None` when it cannot. Only m ∈ `range(e)`
    /// of octave e is ever read, and `need(e)` counts the intervals that part wants.
    fn layout(
        budget: usize,
        octaves: usize,
        range: &impl Fn(usize) -> (f64, f64),
        need: impl Fn(usize) -> f32,
        floor: impl Fn(usize) -> u32,
    ) -> Option<[u32; OCTAVES]> {
        if octaves > OCTAVES {
            return None;
        }
        let mut k = [0u32; OCTAVES];
        for (e, ke) in k.iter_mut().enumerate().take(octaves) {
            let (lo, hi) = range(e);
            // The used part's need, spread over the whole octave the bits index (a part that
            // needs one interval at most is one used piece of one interval).
            let used = need(e);
            let n = if used <= 1.0 {
                1.0
            } else {
                used / ((hi - lo) as f32).max(1e-6)
            };
            *ke = (libm::ceilf(libm::log2f(n)) as u32).clamp(floor(e).min(K_MAX), K_MAX);
        }
        let total =
            |k: &[u32; OCTAVES]| -> usize { k[..octaves].iter().map(|&x| 1usize << x).sum() };
        while total(&k) > budget.min(Self::ZERO) {
            let i = (0..octaves).max_by_key(|&i| k[i])?;
            if k[i] == 0 {
                return None;
            }
            k[i] -= 1;
        }
        let mut octave = [word(Self::ZERO as u32, 0); OCTAVES];
        let mut next = 0u32;
        for (e, &ke) in k.iter().enumerate().take(octaves) {
            octave[e] = word(next, ke);
            next += 1 << ke;
        }
        Some(octave)
    }

    /// Fits `f(e, m)` on the intervals of `octave` (from [`layout`](Self::layout) with the
    /// same `octaves` and `range`), as [`fill_pieces`]; `None` when an interval's cubic could
    /// leave f32 ([`all_finite`]).
    fn fill(
        octave: [u32; OCTAVES],
        octaves: usize,
        range: impl Fn(usize) -> (f64, f64),
        f: impl Fn(usize, f64) -> [f64; L],
        slot: impl Fn(usize) -> usize,
    ) -> Option<Intervals<L, N>> {
        let mut out = Intervals {
            coef: [[[0.0; L]; 4]; N],
            octave: Self::slots(&octave, octaves, slot),
        };
        fill_pieces(octave, octaves, range, f, |i, c| {
            if let Some(slot) = out.coef.get_mut(i) {
                *slot = c.map(|ck| ck.map(|x| x as f32));
            }
        });
        all_finite(&out.coef).then_some(out)
    }

    /// log₂ of an interval's bytes (16·L): `locate` forms the interval's byte offset, which
    /// the address needs, rather than its number.
    const SHIFT: u32 = 4 + L.trailing_zeros();

    /// The interval whose byte offset (mod 2¹⁶) is `x` plus bits below [`SHIFT`](Self::SHIFT):
    /// a mask, which also keeps it in the table (the compiler sees no bounds check, and the
    /// shifts back and forth fold into the address).
    #[inline(always)]
    fn index(x: u32) -> usize {
        const { assert!(L.is_power_of_two() && N.is_power_of_two() && (N << Self::SHIFT) <= 1 << 16) };
        ((x & ((N as u32 - 1) << Self::SHIFT)) >> Self::SHIFT) as usize
    }

    /// The slot table of `octave`'s first `octaves` words, octave e at `slot(e)` (every other
    /// slot the zero interval; a slot out of range is dropped, which leaves its octave
    /// unread), in the form [`locate`](Self::locate) reads: at slot s, the first interval's
    /// byte offset less s·2^(Kₑ + SHIFT) (mod 2¹⁶; `locate`'s bits shifted down by
    /// 23 − Kₑ − SHIFT, bits 24–28, add it back), and Kₑ (bits 16–19).
    fn slots(
        octave: &[u32; OCTAVES],
        octaves: usize,
        slot: impl Fn(usize) -> usize,
    ) -> [u32; SLOTS] {
        let mut out = [word(Self::ZERO as u32, 0); SLOTS];
        for (e, &w) in octave.iter().enumerate().take(octaves) {
            if let Some(s) = out.get_mut(slot(e)) {
                *s = w;
            }
        }
        let shift = Self::SHIFT;
        for (s, w) in out.iter_mut().enumerate() {
            let k = (*w >> 16) & 15;
            let first = ((*w & 0xffff) << shift).wrapping_sub((s as u32) << (k + shift)) & 0xffff;
            *w = first | (k << 16) | ((23 - k - shift) << 24);
        }
        out
    }

    /// For float bits `b` and their octave's `word`: j = b >> (23 − Kₑ − SHIFT), the slot's
    /// bits times 2^(Kₑ + SHIFT) plus the mantissa's top Kₑ bits times 2^SHIFT plus lower bits
    /// (the word holds the octave's first byte offset less the first term, [`slots`], so the
    /// wrapping sum, masked, is the interval's byte offset: no mask of the mantissa, no
    /// multiply by the interval's size); and b shifted up by Kₑ, whose low 23 bits are the
    /// fraction's. Both shifts wrap (at 64 or 32), which takes the word's Kₑ field alone.
    ///
    /// [`slots`]: Self::slots
    #[inline(always)]
    fn interval_bits(b: u32, word: u32) -> (u32, u32) {
        // Where 64-bit shifts are single instructions one variable shift serves both: b·2^Kₑ
        // in 64 bits loses no bit, and shifted down by the constant 23 − SHIFT it is j
        // (`Material`'s pdf, profile and sample 2–4 % faster on x86-64, its RGB step 7 %,
        // than with the two variable shifts below, each count moved into `cl`).
        #[cfg(target_pointer_width = "64")]
        {
            let shifted = u64::from(b).wrapping_shl(word >> 16);
            ((shifted >> (23 - Self::SHIFT)) as u32, shifted as u32)
        }
        #[cfg(not(target_pointer_width = "64"))]
        {
            two_shifts(b, word)
        }
    }

    /// Interval and position u ∈ [1, 2) in it (the coefficients are cubics in u) of float bits
    /// `b`: its top nine bits pick the slot (a float's sign and biased exponent, or a slot
    /// number put there), the rest are the mantissa.
    #[inline(always)]
    fn locate(&self, b: u32) -> (usize, f32) {
        let word = self.octave[(b >> 23) as usize & (SLOTS - 1)];
        let (j, t_bits) = Self::interval_bits(b, word);
        // The bits below the top Kₑ as the mantissa of u = 1 + t, t ∈ [0, 1) the fraction in
        // the interval: exact, and no subtraction (the cubics are stored in u).
        let u = f32::from_bits((t_bits & MANTISSA) | ONE_BITS);
        (Self::index(word.wrapping_add(j)), u)
    }

    /// Lane `l` (clamped) alone at float bits `b` (as [`locate`](Self::locate)): four scalar
    /// loads, no work on the other lanes.
    #[inline(always)]
    fn at_lane(&self, b: u32, l: usize) -> f32 {
        let (i, u) = self.locate(b);
        let l = l.min(L - 1);
        let [a, b, c, d] = &self.coef[i];
        (a[l] + u * b[l]) + (u * u) * (c[l] + u * d[l])
    }

    /// The lanes' cubics at float bits `b` (as [`locate`](Self::locate)).
    #[inline(always)]
    fn at(&self, b: u32) -> [f32; L] {
        let (i, u) = self.locate(b);
        let [a, b, c, d] = &self.coef[i];
        let u2 = u * u;
        // Estrin's scheme, lane by lane (one SIMD register for L = 4).
        core::array::from_fn(|l| (a[l] + u * b[l]) + u2 * (c[l] + u * d[l]))
    }
}

/// Calls `store(i, c)` with the coefficients `c` (per power of t, per lane) of every interval
/// i of `octave`'s first `octaves` octaves, fitted to `f(e, m)`: an interval that `range(e)`
/// cuts is fitted on its used piece alone (a cubic there, a line or a constant on a sliver), so
/// no cubic spans the end of the domain.
fn fill_pieces<const F: usize>(
    octave: [u32; OCTAVES],
    octaves: usize,
    range: impl Fn(usize) -> (f64, f64),
    f: impl Fn(usize, f64) -> [f64; F],
    mut store: impl FnMut(usize, [[f64; F]; 4]),
) {
    for (e, &word) in octave.iter().enumerate().take(octaves.min(OCTAVES)) {
        let n = 1usize << ((word >> 16) & 15);
        let first = (word & 0xffff) as usize;
        let (lo, hi) = range(e);
        for j in 0..n {
            // The interval's used piece, in its own fraction t ∈ [0, 1].
            let m0 = j as f64 / n as f64;
            let t0 = ((lo - m0) * n as f64).clamp(0.0, 1.0);
            let t1 = ((hi - m0) * n as f64).clamp(0.0, 1.0);
            let tau = t1 - t0;
            let at = |t: f64| f(e, (m0 + t / n as f64).clamp(lo, hi));
            // A cubic on the used piece; on a sliver that starts inside the interval (t₀ > 0)
            // a line, since the cubic's shift to t = 0 would cancel away its digits; a
            // constant on a single point.
            let c: [[f64; F]; 4] = if tau >= 0.125 || (t0 == 0.0 && tau >= 1e-6) {
                let v = [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0].map(|s| at(t0 + s * tau));
                let per_lane: [[f64; 4]; F] =
                    core::array::from_fn(|l| cubic_through(v.map(|x| x[l]), t0, tau));
                core::array::from_fn(|k| core::array::from_fn(|l| per_lane[l][k]))
            } else if tau >= 1e-6 {
                let (a, b) = (at(t0), at(t1));
                let slope: [f64; F] = core::array::from_fn(|l| (b[l] - a[l]) / tau);
                [
                    core::array::from_fn(|l| a[l] - slope[l] * t0),
                    slope,
                    [0.0; F],
                    [0.0; F],
                ]
            } else {
                [at(t0), [0.0; F], [0.0; F], [0.0; F]]
            };
            store(first + j, in_u(c));
        }
    }
}

/// Whether every interval's cubic stays finite: per lane Σₖ |cₖ| ≤ f32::MAX / 2, which bounds
/// the cubic and every partial sum of its evaluation for t ∈ [0, 1] (a source with extreme
/// values — a hostile but legal table at an extreme σ't — can give coefficients beyond f32, or
/// finite ones whose sum is not: no LUT then, the caller keeps the exact path).
fn all_finite<const L: usize>(coef: &[[[f32; L]; 4]]) -> bool {
    coef.iter().all(|c| {
        (0..L).all(|l| {
            // Every partial sum of the evaluation at u ∈ [1, 2) is at most Σ |c_k| 2^k.
            let sum: f64 = (0..4)
                .map(|k| f64::from(c[k][l]).abs() * f64::from(1u8 << k))
                .sum();
            sum <= f64::from(f32::MAX) / 2.0
        })
    })
}

/// Coefficients of p(t), t ∈ [0, 1] (per power, per lane), as those of q(u) = p(u − 1),
/// u ∈ [1, 2): `Intervals::locate` gives u = 1 + t as the float whose mantissa is t's bits,
/// so no subtraction is on the lookup's chain. Each interval's function keeps its sign and
/// varies little across it, so the shifted basis costs a few ulps; only where a pdf falls to
/// 0 at r = 0 (origin order 1, the first interval) does its relative error grow, as ulp/t,
/// which stays below that interval's own quantisation of r (2⁻²⁴ r₀): worst 2.0 % over
/// r ∈ [1e-14, 1e-6] on a dipole material, against 1.99 % with cubics in t; the engine tests'
/// errors are unchanged.
fn in_u<const F: usize>([a, b, c, d]: [[f64; F]; 4]) -> [[f64; F]; 4] {
    [
        core::array::from_fn(|l| ((a[l] - b[l]) + c[l]) - d[l]),
        core::array::from_fn(|l| (b[l] - 2.0 * c[l]) + 3.0 * d[l]),
        core::array::from_fn(|l| c[l] - 3.0 * d[l]),
        d,
    ]
}

/// Slots of an octave table: every value of a float's sign and exponent bits.
const SLOTS: usize = 512;

/// An octave's word in a layout: its first interval (bits 0–15) and Kₑ (16–19).
const fn word(first: u32, k: u32) -> u32 {
    first | (k << 16)
}

/// [`Intervals::interval_bits`] by two 32-bit variable shifts, the right shift's count from the
/// word's top field (bits 24–28): the 32-bit targets' form, and `at_lanes`' on every target
/// (there the 64-bit form's constant shift let LLVM vectorise the index arithmetic and take the
/// indices out lane by lane, slower).
#[inline(always)]
fn two_shifts(b: u32, word: u32) -> (u32, u32) {
    (b >> ((word >> 24) & 31), b.wrapping_shl(word >> 16))
}

/// The mantissa bits of an f32.
const MANTISSA: u32 = 0x007f_ffff;
/// The bits of 1.0.
const ONE_BITS: u32 = 0x3f80_0000;

/// [`Intervals::at_lane`] of lane `l` at `W` independent points, point k read from
/// `lut(k)`, step by step across the points (structure of arrays), so the compiler can run
/// each step as SIMD; the table reads stay per point. Point for point the same operations as
/// `at_lane`, so the same bits.
#[inline(always)]
fn at_lanes<'l, const L: usize, const N: usize, const W: usize>(
    lut: impl Fn(usize) -> &'l Intervals<L, N>,
    b: [u32; W],
    l: usize,
) -> [f32; W] {
    let l = l.min(L - 1);
    let (i, u) = locate_lanes(&lut, b);
    let c: [[f32; 4]; W] = core::array::from_fn(|k| {
        let [a, b, c, d] = &lut(k).coef[i[k]];
        [a[l], b[l], c[l], d[l]]
    });
    cubic_lanes(c, u)
}

/// [`Intervals::locate`] at `W` independent points, point k in `lut(k)`, step by step across
/// the points: the same integers and the same u.
#[inline(always)]
fn locate_lanes<'l, const L: usize, const N: usize, const W: usize>(
    lut: &impl Fn(usize) -> &'l Intervals<L, N>,
    b: [u32; W],
) -> ([usize; W], [f32; W]) {
    let word: [u32; W] =
        core::array::from_fn(|k| lut(k).octave[(b[k] >> 23) as usize & (SLOTS - 1)]);
    let bits: [(u32, u32); W] = core::array::from_fn(|k| two_shifts(b[k], word[k]));
    let j: [u32; W] = core::array::from_fn(|k| bits[k].0);
    let u: [f32; W] = core::array::from_fn(|k| f32::from_bits((bits[k].1 & MANTISSA) | ONE_BITS));
    let i: [usize; W] =
        core::array::from_fn(|k| Intervals::<L, N>::index(word[k].wrapping_add(j[k])));
    (i, u)
}

/// Cubic k of `c` at `u[k]`, for every k (Estrin's scheme, as [`Intervals::at`]).
#[inline(always)]
fn cubic_lanes<const W: usize>(c: [[f32; 4]; W], u: [f32; W]) -> [f32; W] {
    core::array::from_fn(|k| {
        let [a, b, cc, d] = c[k];
        (a + u[k] * b) + (u[k] * u[k]) * (cc + u[k] * d)
    })
}

/// Ln-change of a positive function over probes (zeros and non-finite values skipped).
fn efolds(values: impl Iterator<Item = f32>) -> f32 {
    let mut prev: Option<f32> = None;
    let mut sum = 0.0;
    for p in values {
        if p > 0.0 && p.is_finite() {
            let l = libm::logf(p);
            if let Some(q) = prev {
                sum += (l - q).abs();
            }
            prev = Some(l);
        }
    }
    sum
}

/// The three channels' physical pdfs on shared bit-indexed intervals of x = r/r₀ + 2⁻²⁴
/// (module docs), r₀ the smallest of the channels' physical warp scales: one index
/// computation and one 4-wide cubic answer all three pdfs (the RGB step's three-channel pdf in
/// one lookup); and their profiles on intervals of r's own bits.
#[derive(Clone, Copy, Debug)]
pub struct RadialLut {
    lut: Intervals<4, RGB_LUT_INTERVALS>,
    /// The channels' profiles R(r) on octaves of r itself, from half the smallest channel's
    /// r_min (read at r ≥ the channel's r_min, where they are smooth: the 1/r models' R
    /// diverges only at 0) to the largest r_end.
    profile: Intervals<4, RGB_LUT_INTERVALS>,
    /// 1/r₀: physical radius → x − 2^−X_LOW.
    x_per_r: f32,
    /// Each channel's physical r_end (its pdf is 0 from there on); lane 3 unused (−1).
    r_end: [f32; 4],
    /// Each channel's smallest profile radius (smaller r reads there); lane 3 unused.
    r_min: [f32; 4],
}

impl RadialLut {
    /// Fits `pdf(c, r)` (channel c's physical density on [0, r_end[c]), 0 beyond) with warp
    /// scale `r0` (physical, at most every channel's own). `nodes(c, r)` is r's position on
    /// channel c's source grid in node units. `None` when the radii need more octaves or
    /// intervals than the type holds (the caller keeps the exact path).
    ///
    /// Channel c's profile is R = `profile_scale[c]` · pdf(c, r)/r (ρ_eff/(2π) for a material),
    /// read by [`profile`](Self::profile) at r ≥ `r_min[c]` only (fitted down to half of it,
    /// held below).
    pub(crate) fn fit(
        pdf: impl Fn(usize, f32) -> f32,
        profile_scale: [f32; 3],
        nodes: impl Fn(usize, f32) -> f32,
        r0: f32,
        r_end: [f32; 3],
        r_min: [f32; 3],
    ) -> Option<RadialLut> {
        let ok = |x: f32| x > 0.0 && x.is_finite();
        if !(ok(r0) && r_end.iter().all(|&r| ok(r)) && r_min.iter().all(|&r| ok(r))) {
            return None;
        }
        let r_max = r_end.iter().fold(0.0f32, |a, &b| a.max(b));
        // x = r/r₀ + 2^−X_LOW; octave e holds x ∈ [2^(e − X_LOW), 2^(e + 1 − X_LOW)).
        let x_low = libm::exp2(-f64::from(X_LOW));
        let x_end = f64::from(r_max) / f64::from(r0) + x_low;
        let octaves = (libm::floor(libm::log2(x_end)) + f64::from(X_LOW)) as usize + 1;
        // Each channel is fitted up to just inside its r_end and held constant beyond (the
        // lookup masks it to 0 there), so its cubics stay smooth.
        let end = r_end.map(|r| f64::from(r) * (1.0 - 1e-6));
        let r_of = |e: usize, m: f64| {
            f64::from(r0) * (libm::exp2(e as f64 - f64::from(X_LOW)) * (1.0 + m) - x_low)
        };
        let at = |c: usize, e: usize, m: f64| r_of(e, m).min(end[c]).max(0.0) as f32;
        let m_end = x_end / libm::exp2(((octaves - 1) as f64) - f64::from(X_LOW)) - 1.0;
        let range = |e: usize| {
            if e + 1 == octaves {
                (0.0, m_end.clamp(0.0, 1.0))
            } else {
                (0.0, 1.0)
            }
        };
        let lut = fit_channels(octaves, range, at, &pdf, &nodes, EFOLDS_PER_INTERVAL, |e| {
            RADIAL_FIRST_SLOT + e
        })?;
        let profile = profile_intervals(&pdf, profile_scale, &nodes, r_end, r_min)?;
        Some(RadialLut {
            lut,
            profile,
            x_per_r: 1.0 / r0,
            r_end: [r_end[0], r_end[1], r_end[2], -1.0],
            r_min: [r_min[0], r_min[1], r_min[2], 0.0],
        })
    }

    /// The three physical pdfs (lanes 0–2; lane 3 is 0) at physical radius `r`: 0 for r < 0,
    /// r ≥ the channel's r_end and NaN. In glam's `Vec4` (one SIMD register where the target
    /// has one): the same operations per lane as [`pdf`](Self::pdf), so the same bits.
    #[inline(always)]
    pub(crate) fn pdf3(&self, r: f32) -> Vec4 {
        let (i, u) = self.lut.locate(self.position(r));
        let [a, b, c, d] = self.lut.coef[i].map(Vec4::from_array);
        let u2 = u * u;
        let v = (a + u * b) + u2 * (c + u * d);
        let rv = Vec4::splat(r);
        // max_or_b(v, 0) as a compare and select: a cubic between wildly different nodes of a
        // hostile table may dip below 0.
        let v = Vec4::select(v.cmpgt(Vec4::ZERO), v, Vec4::ZERO);
        let inside = rv.cmpge(Vec4::ZERO) & rv.cmplt(Vec4::from_array(self.r_end));
        Vec4::select(inside, v, Vec4::ZERO)
    }

    /// Channel `c`'s (clamped into 0..=2) physical pdf at physical radius `r`, reading that
    /// channel's coefficients only.
    #[inline(always)]
    pub(crate) fn pdf(&self, c: usize, r: f32) -> f32 {
        let c = c.min(2);
        let v = self.lut.at_lane(self.position(r), c);
        select((r >= 0.0) & (r < self.r_end[c]), max_or_b(v, 0.0), 0.0)
    }

    /// Channel `c`'s (clamped into 0..=2) profile R at physical radius `r` raised to the
    /// channel's r_min (NaN reads there): 0 from its r_end on.
    #[inline(always)]
    pub(crate) fn profile(&self, c: usize, r: f32) -> f32 {
        let c = c.min(2);
        // r ≥ r_min > 0 (NaN → r_min): its own bits index the profile's octaves.
        let r = max_or_b(r, self.r_min[c]);
        let (i, u) = self.profile.locate(r.to_bits());
        let [a, b, cc, d] = &self.profile.coef[i];
        let v = (a[c] + u * b[c]) + (u * u) * (cc[c] + u * d[c]);
        // Finite already (the fit bounds every interval's weighted coefficient sum,
        // `all_finite`); the min to f32::MAX measured faster than none (8.7 → 7.9 ns: LLVM
        // schedules it better).
        select(r < self.r_end[c], min_or_b(max_or_b(v, 0.0), f32::MAX), 0.0)
    }

    /// The bits [`Intervals::locate`] reads at physical radius `r`.
    #[inline(always)]
    fn position(&self, r: f32) -> u32 {
        // x = r/r₀ + 2^−X_LOW keeps the relative precision of tiny radii down to 2^−X_LOW r₀
        // and needs no case for the first octave. r < 0, NaN and ∞ give octaves past the end
        // (a negative x's sign bit lands in the exponent), which hold the zero interval.
        (r * self.x_per_r + X_LOW_VALUE).to_bits()
    }
}

/// The profiles R_c = `profile_scale[c]` · pdf(c, r)/r on octaves of r itself (see
/// [`RadialLut::profile`]): from the octave of half the smallest r_min (each channel held
/// constant below half its own r_min, as it is read at r ≥ r_min) to the largest r_end (each
/// held constant beyond just inside its own, where the lookup masks it); `None` when the
/// radii span more octaves or intervals than the table holds, or leave the normal floats.
fn profile_intervals(
    pdf: &impl Fn(usize, f32) -> f32,
    profile_scale: [f32; 3],
    nodes: &impl Fn(usize, f32) -> f32,
    r_end: [f32; 3],
    r_min: [f32; 3],
) -> Option<Intervals<4, RGB_LUT_INTERVALS>> {
    let held = r_min.map(|r| 0.5 * r);
    let r_lo = held.iter().fold(f32::INFINITY, |a, &b| a.min(b));
    let r_max = r_end.iter().fold(0.0f32, |a, &b| a.max(b));
    if !(r_lo >= f32::MIN_POSITIVE && r_max.is_finite() && r_max > r_lo) {
        return None;
    }
    // Octave e holds r ∈ [2^(E₀ + e), 2^(E₀ + e + 1)), E₀ the exponent of r_lo; its slot is
    // that octave's biased exponent.
    let biased = |r: f32| (r.to_bits() >> 23) as usize;
    let first = biased(r_lo);
    let octaves = biased(r_max) - first + 1;
    let base = libm::exp2(first as f64 - 127.0);
    let end = r_end.map(|r| f64::from(r) * (1.0 - 1e-6));
    let r_of = |e: usize, m: f64| base * libm::exp2(e as f64) * (1.0 + m);
    let at = |c: usize, e: usize, m: f64| r_of(e, m).min(end[c]).max(f64::from(held[c])) as f32;
    let m_end = f64::from(r_max) / r_of(octaves - 1, 0.0) - 1.0;
    let range = |e: usize| {
        if e + 1 == octaves {
            (0.0, m_end.clamp(0.0, 1.0))
        } else {
            (0.0, 1.0)
        }
    };
    // R = scale · pdf/r in f32, as the material's own definition.
    let value = |c: usize, r: f32| profile_scale[c] * pdf(c, r) / r;
    fit_channels(
        octaves,
        range,
        at,
        value,
        nodes,
        PROFILE_EFOLDS_PER_INTERVAL,
        |e| first + e,
    )
}

/// Three channels' `value(c, r)` (lanes 0–2; lane 3 is 0) on `octaves` octaves, octave e at
/// slot `slot(e)`, its fraction m ∈ `range(e)` at channel c's radius `at(c, e, m)`: 2^Kₑ
/// intervals per octave for the finest of the channels' needs, each the more of its tail's
/// (`efolds_per_interval` e-folds of `value` per interval, over 16 probes) and its source
/// grid's ([`PER_SOURCE_INTERVAL`] per interval of `nodes(c, r)`, r's position there in node
/// units), at least 2^[`ORIGIN_K`] (the origin's structure — the factor r/(r + r₀) of origin
/// order 1, the 1/r models' r ln r — is smooth in ln r, which the octaves follow: eight
/// intervals per octave everywhere keep a cubic's error there far below the source's).
fn fit_channels(
    octaves: usize,
    range: impl Fn(usize) -> (f64, f64),
    at: impl Fn(usize, usize, f64) -> f32,
    value: impl Fn(usize, f32) -> f32,
    nodes: impl Fn(usize, f32) -> f32,
    efolds_per_interval: f32,
    slot: impl Fn(usize) -> usize,
) -> Option<Intervals<4, RGB_LUT_INTERVALS>> {
    let need = |e: usize| {
        let (lo, hi) = range(e);
        (0..3)
            .map(|c| {
                let m = |j: u32| lo + (hi - lo) * f64::from(j) / 16.0;
                let tail = efolds((0..=16).map(|j| value(c, at(c, e, m(j)))));
                let source = (nodes(c, at(c, e, hi)) - nodes(c, at(c, e, lo))).abs();
                (tail / efolds_per_interval).max(PER_SOURCE_INTERVAL * source)
            })
            .fold(0.0f32, f32::max)
    };
    let lanes = |e: usize, m: f64| -> [f64; 4] {
        core::array::from_fn(|c| {
            if c < 3 {
                f64::from(value(c, at(c, e, m)))
            } else {
                0.0
            }
        })
    };
    Intervals::fit(
        RGB_LUT_INTERVALS,
        octaves,
        &range,
        need,
        |_| ORIGIN_K,
        lanes,
        slot,
    )
}

/// The radial octaves start at x = 2^−X_LOW (r = 0).
const X_LOW: u32 = 24;
/// The slot of the first radial octave (the biased exponent of 2^−X_LOW).
const RADIAL_FIRST_SLOT: usize = 127 - X_LOW as usize;
/// 2^−X_LOW.
const X_LOW_VALUE: f32 = 1.0 / 16_777_216.0;
/// Fewest sub-intervals per radial octave (power of two).
const ORIGIN_K: u32 = 3;

/// One channel's physical inverse CDF on bit-indexed intervals of u (module docs): octaves of
/// u below ½ (2⁻²⁴ … ½) and of 1 − u above (the table's last quantile … ½), so a lookup needs
/// no τ polynomial at all.
#[derive(Clone, Copy, Debug)]
pub struct SampleLut {
    lut: Intervals<1, LUT_INTERVALS>,
    /// On the same intervals, the density of the one-sample MIS over channels at the radius
    /// this table returns (`Material::sample_radius_pdf`): the RGB step's radius and pdf from
    /// one lookup, rather than a second lookup in the pdf table at the radius the first gave.
    mixture: [[[f32; 1]; 4]; LUT_INTERVALS],
    /// The smallest argument per side: [2⁻²⁴ (u ≤ ½), 1 − u at the table's last quantile
    /// (u > ½; smaller 1 − u reads there)], read by the side as an index (as a select of
    /// `w_top`, LLVM branched on the side to skip its load: 13.5 against 6.9 ns per call with
    /// the channel varying per call).
    floor: [f32; 2],
}

/// Octaves of u on the low side: u ∈ [2⁻²⁴, ½).
const LOW_OCTAVES: usize = 24;
/// 2⁻²⁴: the low side's first octave starts here (smaller u reads the first node).
const LOW_END: f32 = 1.0 / 16_777_216.0;

impl SampleLut {
    /// Fits `radius(ν)` (physical radius at ν = √(τ/τ_top), ν ∈ [0, 1]) over u; `nodes(ν)` is
    /// ν's position on the source's grid in node units; `mixture(r)` is the density of the
    /// one-sample MIS over channels at physical radius r, fitted on the same intervals at the
    /// radius the fitted table returns (so the pair answers as one).
    pub(crate) fn fit(
        radius: impl Fn(f32) -> f32,
        nodes: impl Fn(f32) -> f32,
        tau_top: f32,
        mixture: impl Fn(f32) -> f32,
    ) -> Option<SampleLut> {
        if !(tau_top > 0.0 && tau_top.is_finite()) {
            return None;
        }
        let top = f64::from(tau_top);
        // 1 − u where the table's u axis ends, rounded to f32 (what the lookup clamps to).
        let w_top = (1.0 - UAxis::u_of_tau_f64(top)) as f32;
        if !(w_top > 0.0 && w_top < 0.5) {
            return None;
        }
        let e_top = libm::floor(libm::log2(f64::from(w_top))) as i32; // ≤ −2
        let high_octaves = (-1 - e_top) as usize;
        let octaves = LOW_OCTAVES + high_octaves;
        // Octave o → (its exponent e, whether it is the 1 − u side).
        let side = |o: usize| -> (i32, bool) {
            if o < LOW_OCTAVES {
                (o as i32 - LOW_OCTAVES as i32, false)
            } else {
                (-2 - (o - LOW_OCTAVES) as i32, true)
            }
        };
        let u_of = |o: usize, m: f64| -> f64 {
            let (e, high) = side(o);
            let w = libm::exp2(f64::from(e)) * (1.0 + m);
            if high { 1.0 - w } else { w }
        };
        let nu_of =
            |o: usize, m: f64| libm::sqrt((UAxis::tau_f64(u_of(o, m)) / top).min(1.0)) as f32;
        let range = |o: usize| -> (f64, f64) {
            let (e, high) = side(o);
            if o + 1 == LOW_OCTAVES {
                // u ∈ [½, 1) on the low side is only ever u = ½ exactly (m = 0).
                (0.0, 0.0)
            } else if high && e == e_top {
                (f64::from(w_top) / libm::exp2(f64::from(e)) - 1.0, 1.0)
            } else {
                (0.0, 1.0)
            }
        };
        let need = |o: usize| {
            let (lo, hi) = range(o);
            PER_SOURCE_INTERVAL * (nodes(nu_of(o, hi)) - nodes(nu_of(o, lo))).abs()
        };
        // Octave o's slot: w's biased exponent, plus 256 on the 1 − u side.
        let slot = |o: usize| {
            let (e, high) = side(o);
            (127 + e) as usize + if high { 256 } else { 0 }
        };
        // Eight intervals per octave at least: the source's first interval (a power law in
        // ν) meets its cubics with a kink in the second derivative at ν = 1/(N_u − 1).
        let layout =
            Intervals::<1, LUT_INTERVALS>::layout(SAMPLE_BUDGET, octaves, &range, need, |o| {
                if o + 1 == LOW_OCTAVES { 0 } else { 3 }
            })?;
        let lut = Intervals::fill(
            layout,
            octaves,
            range,
            |o, m| [f64::from(radius(nu_of(o, m)))],
            slot,
        )?;
        let mut out = SampleLut {
            lut,
            mixture: [[[0.0; 1]; 4]; LUT_INTERVALS],
            floor: [LOW_END, w_top],
        };
        // The mixture density at the radius the table returns at (o, m): read on the bits of
        // w = u or 1 − u as the lookup forms them (w in f32 keeps its relative precision,
        // where u = 1 − w near 1 would round to a sixteenth of an interval).
        let at_w = |o: usize, m: f64| {
            let (e, high) = side(o);
            // At m = 1 the octave's top, as the float below it: 2^(e+1) itself is the next
            // octave's, which on the 1 − u side above ¼ is no octave of this table.
            let top = f32::from_bits(((127 + e + 1) as u32) << 23);
            let w = ((libm::exp2(f64::from(e)) * (1.0 + m)) as f32).min(top.next_down());
            let r = out.radius_at(w.to_bits() | (u32::from(high) << 31));
            [f64::from(mixture(r))]
        };
        out.mixture = Intervals::<1, LUT_INTERVALS>::fill(layout, octaves, range, at_w, slot)?.coef;
        Some(out)
    }

    /// The physical radius for random number `u` (clamped into [0, 1], NaN → 0; u beyond the
    /// table's last quantile reads the last node).
    #[inline(always)]
    pub(crate) fn sample(&self, u: f32) -> f32 {
        // NaN → 0, then into [0, 1], one maxss and one minss.
        self.sample_unit(min_or_b(max_or_b(u, 0.0), 1.0))
    }

    /// [`sample`](Self::sample) of a `u` already in [0, 1] (the RGB step's rescaled number),
    /// without the clamp's two operations on its dependency chain: the same bits there.
    #[inline(always)]
    pub(crate) fn sample_unit(&self, u: f32) -> f32 {
        self.radius_at(self.bits(u))
    }

    /// [`sample_unit`](Self::sample_unit) (the same bits) and the mixture density there, from
    /// the same interval: one lookup for the RGB step's radius and pdf.
    #[inline(always)]
    pub(crate) fn sample_unit_with_pdf(&self, u: f32) -> (f32, f32) {
        let (i, x) = self.lut.locate(self.bits(u));
        let cubic = |[[a], [b], [c], [d]]: [[f32; 1]; 4]| (a + x * b) + (x * x) * (c + x * d);
        (
            max_or_b(cubic(self.lut.coef[i]), 0.0),
            max_or_b(cubic(self.mixture[i]), 0.0),
        )
    }

    /// The bits the table is read at for a `u` in [0, 1]: w = min(u, 1 − u) raised to its
    /// side's floor, the side in the sign bit.
    #[inline(always)]
    fn bits(&self, u: f32) -> u32 {
        let high = u > 0.5;
        // Both sides exact in f32: u itself (raised to 2⁻²⁴, where the first node is read:
        // octave 0 at m = 0), and 1 − u for u > ½ (Sterbenz); the smaller of the two is the
        // side's, with no select to become a branch.
        let w = max_or_b(min_or_b(u, 1.0 - u), self.floor[usize::from(high)]);
        // w's exponent is the slot, the side adds 256 in w's sign bit (w > 0, so it is free):
        // no branch on `high`, a coin flip for random u whose mispredicts cost more than this
        // whole lookup. (An earlier form zeroed m below 2⁻²⁴ with a select, which LLVM made a
        // branch on `high` again; raising u to 2⁻²⁴ gives the same answer with no select.)
        w.to_bits() | (u32::from(high) << 31)
    }

    /// The radius at table bits `b` (as [`bits`](Self::bits) forms them).
    #[inline(always)]
    fn radius_at(&self, b: u32) -> f32 {
        // max: a cubic between wildly different nodes of a hostile table may dip below 0.
        max_or_b(self.lut.at(b)[0], 0.0)
    }

    /// [`sample`](Self::sample) of `W` random numbers at once, bit for bit (the same
    /// operations, lane by lane, arranged so that each step can run as SIMD).
    #[inline(always)]
    pub(crate) fn sample_lanes<const W: usize>(&self, u: &[f32; W]) -> [f32; W] {
        sample_lanes_of(|_| self, u)
    }
}

/// [`SampleLut::sample`] of `W` random numbers, number k from `lut(k)` (the RGB step's lanes
/// each sample their own channel), bit for bit, each step across the numbers.
#[inline(always)]
pub(crate) fn sample_lanes_of<'l, const W: usize>(
    lut: impl Fn(usize) -> &'l SampleLut,
    u: &[f32; W],
) -> [f32; W] {
    let b = sample_bits_lanes(&lut, u);
    let v = at_lanes(|k| &lut(k).lut, b, 0);
    core::array::from_fn(|k| max_or_b(v[k], 0.0))
}

/// [`SampleLut::sample_unit_with_pdf`] of `W` random numbers (clamped into [0, 1] first, as
/// [`sample_lanes_of`]), number k from `lut(k)`, bit for bit: the radii and the mixture
/// densities from one locate per number.
#[inline(always)]
pub(crate) fn sample_with_pdf_lanes_of<'l, const W: usize>(
    lut: impl Fn(usize) -> &'l SampleLut,
    u: &[f32; W],
) -> ([f32; W], [f32; W]) {
    let b = sample_bits_lanes(&lut, u);
    let (i, x) = locate_lanes(&|k| &lut(k).lut, b);
    let coef = |c: &[[f32; 1]; 4]| c.map(|[v]| v);
    let r = cubic_lanes(core::array::from_fn(|k| coef(&lut(k).lut.coef[i[k]])), x);
    let p = cubic_lanes(core::array::from_fn(|k| coef(&lut(k).mixture[i[k]])), x);
    (
        core::array::from_fn(|k| max_or_b(r[k], 0.0)),
        core::array::from_fn(|k| max_or_b(p[k], 0.0)),
    )
}

/// The bits [`SampleLut::sample`] reads for `W` random numbers, number k with `lut(k)`'s floor:
/// u clamped into [0, 1], w = min(u, 1 − u) raised to the side's floor, the side in the sign.
#[inline(always)]
fn sample_bits_lanes<'l, const W: usize>(
    lut: &impl Fn(usize) -> &'l SampleLut,
    u: &[f32; W],
) -> [u32; W] {
    let u: [f32; W] = core::array::from_fn(|k| min_or_b(max_or_b(u[k], 0.0), 1.0));
    let high: [bool; W] = core::array::from_fn(|k| u[k] > 0.5);
    let w: [f32; W] = core::array::from_fn(|k| {
        max_or_b(
            min_or_b(u[k], 1.0 - u[k]),
            lut(k).floor[usize::from(high[k])],
        )
    });
    core::array::from_fn(|k| w[k].to_bits() | (u32::from(high[k]) << 31))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A constant pdf `v` on [0, 10) for all three channels (r₀ = 1, r_min = 1e-6).
    fn constant(v: f32) -> Option<RadialLut> {
        RadialLut::fit(|_, _| v, [1.0; 3], |_, r| r, 1.0, [10.0; 3], [1e-6; 3])
    }

    #[test]
    fn reads_back_what_it_fits() {
        let l = constant(2.5).expect("a plain source fits");
        for r in [0.0, 1e-7, 3e-3, 0.7, 1.0, 4.2, 9.99] {
            assert_eq!(l.pdf3(r).to_array(), [2.5, 2.5, 2.5, 0.0], "r = {r}");
            assert_eq!(l.pdf(1, r), 2.5);
            // R = scale · pdf / r, read at r ≥ r_min.
            let want = 2.5 / r.max(1e-6);
            assert!((l.profile(2, r) / want - 1.0).abs() < 1e-5, "r = {r}");
        }
        for r in [-1e-30, -1.0, 10.0, 1e30, f32::INFINITY, f32::NAN] {
            assert_eq!(l.pdf3(r).to_array(), [0.0; 4], "r = {r}");
        }
    }

    #[test]
    fn values_whose_cubic_could_overflow_keep_the_exact_path() {
        // Every coefficient finite, but one interval's sum beyond f32::MAX / 2.
        assert!(constant(1e30).is_some());
        assert!(constant(3e38).is_none());
        assert!(constant(f32::INFINITY).is_none());
    }
}
