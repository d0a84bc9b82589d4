//! The three per-row grid encodings, each beside its inverse: what the baker stores for a
//! profile, CDF and inverse-CDF node, and how [`Table`](crate::Table) turns the interpolated
//! value back. `FORMAT.md` states them; this module is the one place both directions live.
//!
//! - **Profile** (radial density): the pdf times (r + r₁)/(r + r₀) · ((r + r₀)/r)^m, times
//!   w_end / (dw/dr) — the density per unit of the radius warp w, with the origin factor that
//!   makes it smooth at r = 0 for origin order m ([`encode_profile`], [`decode_profile`]).
//! - **Forward** (CDF): T = −ln(1 − cdf), capped at [`FORWARD_CAP`] ([`encode_forward`],
//!   [`decode_forward`]).
//! - **Inverse** (inverse CDF): [`INVERSE_SCALE`] · (r/r_end)², over ν² for origin order 0
//!   ([`encode_inverse`], [`decode_inverse`]).
//!
//! The encoders are f64 and need `std` (the baker's maths, bit for bit what it always computed);
//! the decoders are the f32 arithmetic of the queries.

use crate::math::{exp_m1, sqrt};
use crate::table::INVERSE_SCALE;

/// Cap on T = −ln(1 − cdf) (the row's t_end and the forward grid): a tabulated (Monte Carlo)
/// distribution can hold all of its mass inside r_end, and the format wants finite values
/// (e^−80 is zero at any precision that matters).
pub const FORWARD_CAP: f64 = 80.0;

/// Below this radius the origin-order-1 encoder evaluates the pdf here instead (its pdf/r has a
/// finite limit at r = 0, which 0/0 would not give).
#[cfg(feature = "std")]
const ORDER_ONE_MIN_RADIUS: f64 = 1e-12;

/// The profile grid's value at radius `r`: `pdf` (the radial density function), the radius
/// warp's origin `r0`, the header's origin scale `r1`, the origin order (1: cdf ∝ r² at the
/// origin, the dipoles; 0: cdf ∝ r, the 1/r models), the row's total warp `w_end` and the warp's
/// derivative `dw_dr` at `r`.
#[cfg(feature = "std")]
pub fn encode_profile(
    pdf: impl Fn(f64) -> f64,
    r: f64,
    r0: f64,
    r1: f64,
    origin_order: u8,
    w_end: f64,
    dw_dr: f64,
) -> f64 {
    if origin_order == 1 {
        // (r + r₁)/r × density, its limit at r = 0 from the (exactly linear) pdf there.
        let rr = r.max(ORDER_ONE_MIN_RADIUS);
        pdf(rr) / rr * (r + r1) * w_end / dw_dr
    } else {
        pdf(r) * (r + r1) / (r + r0) * w_end / dw_dr
    }
}

/// The pdf at `r` from the interpolated profile value `stored` ([`encode_profile`]'s inverse):
/// `dw` is the normalised warp derivative (dw/dr)/w_end at `r`.
#[inline(always)]
pub fn decode_profile(stored: f32, r: f32, r0: f32, r1: f32, origin_order: u8, dw: f32) -> f32 {
    // The grid stores the density times (r + r₁)/(r + r₀) · ((r + r₀)/r)^m.
    let num = if origin_order == 1 { r } else { r + r0 };
    // max: dŵ/dr from row constants blended across rows (1/w_end) may overshoot below 0
    // when neighbouring rows differ wildly; a density is never negative.
    (stored * num / (r + r1) * dw).max(0.0)
}

/// The forward grid's value T = −ln(1 − cdf) from `cdf` and the complementary `ccdf` (asked
/// only when cdf ≥ 0.5, where 1 − cdf would lose digits), capped at [`FORWARD_CAP`].
#[cfg(feature = "std")]
pub fn encode_forward(cdf: f64, ccdf: impl FnOnce() -> f64) -> f64 {
    if cdf < 0.5 {
        -(-cdf).ln_1p()
    } else {
        -ccdf().ln()
    }
    .min(FORWARD_CAP)
}

/// T = −ln(ccdf) for a row's end, capped at [`FORWARD_CAP`] (the row record's t_end).
#[cfg(feature = "std")]
pub fn encode_t_end(ccdf: f64) -> f64 {
    (-ccdf.ln()).min(FORWARD_CAP)
}

/// The cdf from an interpolated T ([`encode_forward`]'s inverse).
#[inline(always)]
pub fn decode_forward(t: f32) -> f32 {
    -exp_m1(-t)
}

/// The inverse grid's value at column ν ∈ [0, 1] for the sampled radius as a fraction
/// `rho` = r/r_end of the row's end, for origin order 1 (stored as is) or 0 (over ν², 0 at
/// ν = 0).
#[cfg(feature = "std")]
pub fn encode_inverse(rho: f64, nu: f64, origin_order: u8) -> f64 {
    let y = rho * rho * f64::from(INVERSE_SCALE);
    if origin_order == 1 {
        y
    } else if nu == 0.0 {
        0.0
    } else {
        // 1/r models: (r/r_end)² ∝ ν⁴ at the origin; stored over ν² it starts like ν²,
        // as the dipoles' does, which Catmull-Rom reproduces.
        y / (nu * nu)
    }
}

/// The radius from the interpolated inverse value `stored` at ν² ([`encode_inverse`]'s
/// inverse), for a row ending at `r_end`.
///
/// The grid holds 2¹⁵ (r/r_end)²: f16 rounding is relative, so on the square it costs half
/// the relative error in r (sampling accuracy was bounded by exactly that); the scale keeps
/// the square of radii down to ~5e-5 r_end in f16's normal range. Origin order 1
/// (cdf ∝ r²) stores Y = 2¹⁵ (r/r_end)², which starts like ν²; order 0 (cdf ∝ r, where
/// Y ∝ ν⁴) stores Y/ν², which starts like ν² too. Catmull-Rom reproduces quadratics; a ν⁴
/// start cost 5 % relative error in u below u ≈ 0.01.
#[inline(always)]
pub fn decode_inverse(stored: f32, nu2: f32, origin_order: u8, r_end: f32) -> f32 {
    let y = if origin_order == 1 {
        stored
    } else {
        stored * nu2
    };
    sqrt(y.clamp(0.0, INVERSE_SCALE) / INVERSE_SCALE) * r_end
}
