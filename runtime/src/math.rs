//! The few transcendental functions the queries need, from `libm` so that `no_std` builds and
//! every platform computes the same bits.

#[inline]
pub(crate) fn ln_1p(x: f32) -> f32 {
    libm::log1pf(x)
}
#[inline]
pub(crate) fn exp_m1(x: f32) -> f32 {
    libm::expm1f(x)
}
#[inline]
pub(crate) fn exp(x: f32) -> f32 {
    libm::expf(x)
}
#[inline]
pub(crate) fn sqrt(x: f32) -> f32 {
    libm::sqrtf(x)
}
#[inline]
pub(crate) fn powf(x: f32, y: f32) -> f32 {
    libm::powf(x, y)
}

/// Maps NaN to `nan_to`, then clamps into `[lo, hi]`.
#[inline]
pub(crate) fn clamp_or(x: f32, lo: f32, hi: f32, nan_to: f32) -> f32 {
    if x.is_nan() { nan_to } else { x.clamp(lo, hi) }
}
