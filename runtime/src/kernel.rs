//! Kernel taps for screen-space subsurface scattering.
//!
//! A screen-space pass blurs irradiance E with each channel's normalised radial profile:
//! L_c(p) = ρ_eff,c ∫ p_c(r) Ē(p, r) dr, where Ē(p, r) is E averaged over the circle of radius r
//! around p. [`Material::kernel_taps`] turns that integral into n fixed taps (r_i, w_i):
//! L_c ≈ ρ_eff,c Σ_i w_i,c E(p + r_i · dir_i), with the directions dir_i chosen by the caller
//! (e.g. rotated by the golden angle per tap, re-randomised per pixel).
//!
//! Taps are stratified per channel (tap i belongs to channel i mod 3 and sits at the midpoint of
//! its stratum of that channel's CDF, truncated at r_max) and weighted for all three channels
//! with the multi-sample balance heuristic, w_i,c = p_c(r_i) / Σ_k n_k p_k(r_i); the weights of
//! each channel are then normalised to sum to 1, so a constant E comes back unchanged.

use crate::material::{Material, component};
use glam::Vec3;

/// One kernel tap: a radius (length units of the material) and per-channel weights.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct KernelTap {
    /// Distance from the shaded point.
    pub radius: f32,
    /// Weight per channel; each channel's weights sum to 1 over the taps.
    pub weight: Vec3,
}

impl Material<'_> {
    /// Fills `taps` (any length; nothing happens for an empty slice) with stratified radii and
    /// balance-heuristic weights, sorted by channel stride (tap i is channel i mod 3's stratum
    /// ⌊i/3⌋). No allocation; 4 table queries per tap.
    ///
    /// ```
    /// # static BYTES: &[u8] = include_bytes!("../data/pbd-eta1.3.bssrdf");
    /// # let t = bssrdf_runtime::Table::from_bytes(BYTES).unwrap();
    /// use bssrdf_runtime::{KernelTap, Material, Preset, glam::Vec3};
    /// let m = Material::from_preset(t, Preset::by_name("skin1").unwrap());
    /// let mut taps = [KernelTap::default(); 24];
    /// m.kernel_taps(&mut taps);
    /// let total: Vec3 = taps.iter().map(|t| t.weight).sum();
    /// assert!((total - Vec3::ONE).abs().max_element() < 1e-4);
    /// ```
    pub fn kernel_taps(&self, taps: &mut [KernelTap]) {
        let n = taps.len();
        if n == 0 {
            return;
        }
        let count = |c: usize| ((n + 2 - c) / 3) as f32;
        let counts = Vec3::new(count(0), count(1), count(2));
        let mut total = Vec3::ZERO;
        for (i, tap) in taps.iter_mut().enumerate() {
            let c = i % 3;
            let u = ((i / 3) as f32 + 0.5) / component(counts, c);
            let r = self.sample_truncated(c, u);
            let p = self.pdf_truncated(r);
            let mix = counts.dot(p);
            let w = if mix > 0.0 && mix.is_finite() {
                p / mix
            } else {
                Vec3::ZERO
            };
            *tap = KernelTap {
                radius: r,
                weight: w,
            };
            total += w;
        }
        // Normalise per channel; a channel no tap can see (weight sum 0) keeps all weight on
        // the innermost tap so a constant irradiance is still preserved.
        let inner = taps
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.radius.total_cmp(&b.1.radius))
            .map_or(0, |(i, _)| i);
        for c in 0..3 {
            let t = component(total, c);
            for (i, tap) in taps.iter_mut().enumerate() {
                let w = if t > 0.0 && t.is_finite() {
                    component(tap.weight, c) / t
                } else if i == inner {
                    1.0
                } else {
                    0.0
                };
                match c {
                    0 => tap.weight.x = w,
                    1 => tap.weight.y = w,
                    _ => tap.weight.z = w,
                }
            }
        }
    }
}
