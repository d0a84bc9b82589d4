//! A pbrt-style BSSRDF table: the peer baseline every speed figure of the runtime is a ratio
//! against (and whose accuracy `tests/tests/pbrt_style.rs` measures).
//!
//! Written from the published description of pbrt's tabulated BSSRDF (Pharr, Jakob & Humphreys,
//! *Physically Based Rendering*, 3rd ed., §11.4 "BSSRDF tables" and §15.5 "Sampling subsurface
//! reflection", with the Catmull-Rom helpers of its §8/appendix), not from its source:
//!
//! - **Grid.** 100 albedo nodes ρᵢ = (1 − e^{−8i/99})/(1 − e^{−8}) (denser near 1) and 64 radius
//!   nodes r₀ = 0, rᵢ = 2.5·10⁻³ · 1.2^{i−1} (i ≥ 1, so r₆₃ ≈ 203), in optical units (σ't = 1).
//! - **Rows.** Row i holds 2πr·R(r) at the radius nodes for albedo ρᵢ, here from this project's
//!   exact photon beam diffusion model (η = 1.33, g = 0 for [`PbrtStyleTable::pbd`]) rounded to
//!   f32; at r₀ = 0 the node holds the limit lim_{r→0} 2πrR(r) = ρ_eff · pdf(0), which is
//!   finite and non-zero because single scattering grows like 1/r. (pbrt's own fixed-rule
//!   single scattering is finite at r = 0, so its node 0 holds 0; the exact limit only helps
//!   the baseline.) Each row's Catmull-Rom integral ([`integrate_catmull_rom`]) is stored as its
//!   unnormalised CDF, and the integral's total as the row's ρ_eff — the energy beyond r₆₃ is
//!   lost, as in pbrt.
//! - **Evaluation.** Catmull-Rom weights ([`catmull_rom_weights`]) in albedo and radius, found
//!   by a binary search ([`find_interval`]) over the node arrays, one-sided at the end
//!   intervals; a query sums the 4 × 4 products with non-zero weight. Arguments outside the node
//!   range (or NaN) give 0, as in pbrt.
//! - **Sampling** ([`sample_catmull_rom_2d`]) blends the four CDF rows, finds the interval by
//!   binary search over the blended CDF, and inverts the spline's integral on it by
//!   Newton–bisection to 10⁻⁶.
//! - **Albedo inversion** ([`invert_catmull_rom`]) inverts the ρ_eff column by the same
//!   Newton–bisection on its Catmull-Rom spline.
//! - **r_max** is a second sample, at u = 0.999 (how pbrt bounds its probe rays).
//!
//! Everything is f32 (pbrt's `Float`), as the runtime's queries are. The table lives in the
//! `tests` crate, never in the runtime library: it is a yardstick, not a product.

use bssrdf_generator::models::{Model, PhotonBeamDiffusion};
use rayon::prelude::*;
use std::f32::consts::PI;
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// Albedo nodes (pbrt: `nRhoSamples`).
pub const N_ALBEDO: usize = 100;
/// Radius nodes (pbrt: `nRadiusSamples`).
pub const N_RADIUS: usize = 64;

/// A pbrt-style table: 100 albedo × 64 radius f32 nodes of 2πr·R(r), their Catmull-Rom CDFs
/// and ρ_eff per row. Queries take and return f32, in optical units, like
/// [`bssrdf_runtime::Table`]'s.
#[derive(Clone, Debug)]
pub struct PbrtStyleTable {
    albedo_nodes: [f32; N_ALBEDO],
    radius_nodes: [f32; N_RADIUS],
    /// Row-major `N_ALBEDO × N_RADIUS`: 2πr·R(r).
    values: Vec<f32>,
    /// Row-major `N_ALBEDO × N_RADIUS`: ∫₀^{r_j} of the row's Catmull-Rom spline.
    cdf: Vec<f32>,
    /// Per row: the spline's integral over [0, r₆₃].
    rho_eff: [f32; N_ALBEDO],
    build_time: Duration,
}

/// The albedo nodes ρᵢ = (1 − e^{−8i/99})/(1 − e^{−8}).
pub fn albedo_nodes() -> [f32; N_ALBEDO] {
    core::array::from_fn(|i| {
        let x = (1.0 - (-8.0 * i as f64 / (N_ALBEDO - 1) as f64).exp()) / (1.0 - (-8.0f64).exp());
        x as f32
    })
}

/// The radius nodes r₀ = 0, r₁ = 2.5·10⁻³, rᵢ = 1.2·rᵢ₋₁ (computed by repeated f32 products,
/// as pbrt does).
pub fn radius_nodes() -> [f32; N_RADIUS] {
    let mut r = [0.0f32; N_RADIUS];
    r[1] = 2.5e-3;
    for i in 2..N_RADIUS {
        r[i] = r[i - 1] * 1.2;
    }
    r
}

impl PbrtStyleTable {
    /// Tabulates `model` (whose profiles are exact; each albedo row builds one profile, rows in
    /// parallel with rayon) on the pbrt grid.
    pub fn build(model: &dyn Model) -> PbrtStyleTable {
        let start = Instant::now();
        let albedo_nodes = albedo_nodes();
        let radius_nodes = radius_nodes();
        let rows: Vec<[f32; N_RADIUS]> = albedo_nodes
            .par_iter()
            .map(|&a| {
                let p = model.at(f64::from(a));
                let rho = p.rho_eff();
                // 2πr R(r) = ρ_eff · pdf(r), finite at r = 0 (the limit).
                radius_nodes.map(|r| (rho * p.pdf(f64::from(r))) as f32)
            })
            .collect();
        let mut values = Vec::with_capacity(N_ALBEDO * N_RADIUS);
        let mut cdf = vec![0.0f32; N_ALBEDO * N_RADIUS];
        let mut rho_eff = [0.0f32; N_ALBEDO];
        for (i, row) in rows.iter().enumerate() {
            values.extend_from_slice(row);
            rho_eff[i] = integrate_catmull_rom(
                &radius_nodes,
                row,
                &mut cdf[i * N_RADIUS..(i + 1) * N_RADIUS],
            );
        }
        PbrtStyleTable {
            albedo_nodes,
            radius_nodes,
            values,
            cdf,
            rho_eff,
            build_time: start.elapsed(),
        }
    }

    /// The baseline the speed harness compares against: exact photon beam diffusion at η = 1.33,
    /// g = 0 (the model of `tables/pbd-eta1.33.bssrdf`), built once per process.
    pub fn pbd() -> &'static PbrtStyleTable {
        static TABLE: OnceLock<PbrtStyleTable> = OnceLock::new();
        TABLE.get_or_init(|| PbrtStyleTable::build(&PhotonBeamDiffusion::new(1.33, 0.0)))
    }

    /// Wall time [`build`](Self::build) took (profiles from the exact model, then the CDFs).
    pub fn build_time(&self) -> Duration {
        self.build_time
    }

    /// Size of the stored arrays in bytes (nodes, values, CDFs and ρ_eff, all f32).
    pub fn size_bytes(&self) -> usize {
        4 * (N_ALBEDO + N_RADIUS + 2 * N_ALBEDO * N_RADIUS + N_ALBEDO)
    }

    /// The albedo nodes.
    pub fn albedos(&self) -> &[f32; N_ALBEDO] {
        &self.albedo_nodes
    }

    /// The radius nodes.
    pub fn radii(&self) -> &[f32; N_RADIUS] {
        &self.radius_nodes
    }

    /// Row `i`'s stored 2πr·R(r) values.
    pub fn row(&self, i: usize) -> &[f32] {
        &self.values[i * N_RADIUS..(i + 1) * N_RADIUS]
    }

    /// Row `i`'s ρ_eff (the integral of its spline).
    pub fn row_rho_eff(&self, i: usize) -> f32 {
        self.rho_eff[i]
    }

    /// Σ over the 4 × 4 non-zero weights of `values`: the interpolated 2πr·R(r) (pbrt's
    /// `TabulatedBSSRDF::Sr` before its division by 2πr). `None` outside the grid.
    #[inline]
    fn interpolated(&self, albedo: f32, r: f32) -> Option<(f32, [f32; 4], usize)> {
        let (ao, aw) = catmull_rom_weights(&self.albedo_nodes, albedo)?;
        let (ro, rw) = catmull_rom_weights(&self.radius_nodes, r)?;
        let mut sum = 0.0;
        for (i, &wa) in aw.iter().enumerate() {
            if wa == 0.0 {
                continue;
            }
            let row = (ao + i as isize) as usize * N_RADIUS;
            for (j, &wr) in rw.iter().enumerate() {
                if wr != 0.0 {
                    sum += wa * wr * self.values[row + (ro + j as isize) as usize];
                }
            }
        }
        Some((sum, aw, ao as usize))
    }

    /// Diffuse reflectance R(r) per unit area (optical units): the interpolated 2πr·R divided
    /// by 2πr (not divided at r = 0, as in pbrt), clamped at 0. 0 outside the grid (albedo
    /// outside [0, 1], r < 0 or r > r₆₃, NaN).
    pub fn profile(&self, albedo: f32, r: f32) -> f32 {
        match self.interpolated(albedo, r) {
            Some((sr, _, _)) => {
                let sr = if r != 0.0 { sr / (2.0 * PI * r) } else { sr };
                sr.max(0.0)
            }
            None => 0.0,
        }
    }

    /// Radial density 2πr·R(r)/ρ_eff, both interpolated with the same albedo weights (pbrt's
    /// `Pdf_Sr` times 2πr), clamped at 0; 0 outside the grid or where ρ_eff ≤ 0.
    pub fn pdf(&self, albedo: f32, r: f32) -> f32 {
        match self.interpolated(albedo, r) {
            Some((sr, aw, ao)) => {
                let mut rho = 0.0;
                for (i, &w) in aw.iter().enumerate() {
                    if w != 0.0 {
                        // `ao` is the first tap's row, −1 (wrapped) on the first interval,
                        // where that tap's weight is 0 and skipped.
                        rho += w * self.rho_eff[ao.wrapping_add(i)];
                    }
                }
                if rho > 0.0 { (sr / rho).max(0.0) } else { 0.0 }
            }
            None => 0.0,
        }
    }

    /// Effective albedo: the Catmull-Rom blend of the rows' ρ_eff (0 outside [0, 1]).
    pub fn rho_eff(&self, albedo: f32) -> f32 {
        match catmull_rom_weights(&self.albedo_nodes, albedo) {
            Some((o, w)) => {
                let mut rho = 0.0;
                for (i, &w) in w.iter().enumerate() {
                    if w != 0.0 {
                        rho += w * self.rho_eff[(o + i as isize) as usize];
                    }
                }
                rho
            }
            None => 0.0,
        }
    }

    /// The radius with blended CDF fraction `u` (pbrt's `Sample_Sr`), in optical units; 0 for
    /// an albedo outside [0, 1].
    pub fn sample(&self, albedo: f32, u: f32) -> f32 {
        sample_catmull_rom_2d(
            &self.albedo_nodes,
            &self.radius_nodes,
            &self.values,
            &self.cdf,
            albedo,
            u,
        )
    }

    /// The albedo whose interpolated ρ_eff is `rho` (pbrt's `SubsurfaceFromDiffuse`, one
    /// channel): clamped to the first / last node outside the ρ_eff range.
    pub fn albedo_from_rho_eff(&self, rho: f32) -> f32 {
        invert_catmull_rom(&self.albedo_nodes, &self.rho_eff, rho)
    }

    /// The radius holding fraction `q` of the tabulated energy: a second sample, at u = `q`
    /// (pbrt calls `Sample_Sr(ch, 0.999)` for its probe length).
    pub fn r_max(&self, albedo: f32, q: f32) -> f32 {
        self.sample(albedo, q)
    }
}

/// Index i of the interval `[nodes[i], nodes[i+1]]` holding x by binary search on the monotone
/// predicate `pred(i)` (true up to some index, false after it), clamped into [0, n − 2]
/// (pbrt's `FindInterval`).
#[inline]
pub fn find_interval(n: usize, pred: impl Fn(usize) -> bool) -> usize {
    let (mut first, mut len) = (0usize, n);
    while len > 0 {
        let half = len >> 1;
        let middle = first + half;
        if pred(middle) {
            first = middle + 1;
            len -= half + 1;
        } else {
            len = half;
        }
    }
    first.saturating_sub(1).min(n - 2)
}

/// Catmull-Rom weights of the four nodes around `x` (pbrt's `CatmullRomWeights`): the offset
/// of the first (one before the interval, so −1 on the first interval) and the weights; the
/// end intervals use a one-sided derivative, so the missing node's weight is 0. `None` for x
/// outside `[nodes[0], nodes[n−1]]` or NaN.
#[inline]
pub fn catmull_rom_weights(nodes: &[f32], x: f32) -> Option<(isize, [f32; 4])> {
    let n = nodes.len();
    if !(x >= nodes[0] && x <= nodes[n - 1]) {
        return None;
    }
    let idx = find_interval(n, |i| nodes[i] <= x);
    let (x0, x1) = (nodes[idx], nodes[idx + 1]);
    let t = (x - x0) / (x1 - x0);
    let (t2, t3) = (t * t, t * t * t);
    let mut w = [0.0f32; 4];
    w[1] = 2.0 * t3 - 3.0 * t2 + 1.0;
    w[2] = -2.0 * t3 + 3.0 * t2;
    // The derivative at x0: a centred difference, or one-sided on the first interval.
    if idx > 0 {
        let w0 = (t3 - 2.0 * t2 + t) * (x1 - x0) / (x1 - nodes[idx - 1]);
        w[0] = -w0;
        w[2] += w0;
    } else {
        let w0 = t3 - 2.0 * t2 + t;
        w[0] = 0.0;
        w[1] -= w0;
        w[2] += w0;
    }
    // The derivative at x1, likewise on the last interval.
    if idx + 2 < n {
        let w3 = (t3 - t2) * (x1 - x0) / (nodes[idx + 2] - x0);
        w[1] -= w3;
        w[3] = w3;
    } else {
        let w3 = t3 - t2;
        w[1] -= w3;
        w[2] += w3;
        w[3] = 0.0;
    }
    Some((idx as isize - 1, w))
}

/// The derivatives (scaled to the interval width) at both ends of interval `i` of the
/// Catmull-Rom spline through (`x`, `f`): centred where a neighbour exists, else one-sided.
#[inline]
fn interval_derivatives(x: &[f32], i: usize, f: impl Fn(usize) -> f32) -> (f32, f32) {
    let n = x.len();
    let (x0, x1) = (x[i], x[i + 1]);
    let (f0, f1) = (f(i), f(i + 1));
    let width = x1 - x0;
    let d0 = if i > 0 {
        width * (f1 - f(i - 1)) / (x1 - x[i - 1])
    } else {
        f1 - f0
    };
    let d1 = if i + 2 < n {
        width * (f(i + 2) - f0) / (x[i + 2] - x0)
    } else {
        f1 - f0
    };
    (d0, d1)
}

/// Integrates the Catmull-Rom spline through (`x`, `values`) interval by interval (pbrt's
/// `IntegrateCatmullRom`): `cdf[j]` = ∫ from `x[0]` to `x[j]`, and returns the total.
pub fn integrate_catmull_rom(x: &[f32], values: &[f32], cdf: &mut [f32]) -> f32 {
    let mut sum = 0.0f32;
    cdf[0] = 0.0;
    for i in 0..x.len() - 1 {
        let (f0, f1) = (values[i], values[i + 1]);
        let width = x[i + 1] - x[i];
        let (d0, d1) = interval_derivatives(x, i, |k| values[k]);
        sum += ((d0 - d1) * (1.0 / 12.0) + (f0 + f1) * 0.5) * width;
        cdf[i + 1] = sum;
    }
    sum
}

/// The x at which the monotone Catmull-Rom spline through (`x`, `values`) equals `u`, by
/// Newton–bisection to 10⁻⁶ (pbrt's `InvertCatmullRom`); `x[0]` / `x[n−1]` outside the value
/// range (and `x[0]` for NaN).
pub fn invert_catmull_rom(x: &[f32], values: &[f32], u: f32) -> f32 {
    let n = x.len();
    if !(u > values[0]) {
        return x[0];
    } else if !(u < values[n - 1]) {
        return x[n - 1];
    }
    let i = find_interval(n, |k| values[k] <= u);
    let (x0, x1) = (x[i], x[i + 1]);
    let (f0, f1) = (values[i], values[i + 1]);
    let width = x1 - x0;
    let (d0, d1) = interval_derivatives(x, i, |k| values[k]);
    let (mut a, mut b, mut t) = (0.0f32, 1.0f32, 0.5f32);
    loop {
        if !(t > a && t < b) {
            t = 0.5 * (a + b);
        }
        let (t2, t3) = (t * t, t * t * t);
        // The Hermite form of the spline and its derivative on [0, 1].
        let fhat_int = (2.0 * t3 - 3.0 * t2 + 1.0) * f0
            + (-2.0 * t3 + 3.0 * t2) * f1
            + (t3 - 2.0 * t2 + t) * d0
            + (t3 - t2) * d1;
        let fhat = (6.0 * t2 - 6.0 * t) * f0
            + (-6.0 * t2 + 6.0 * t) * f1
            + (3.0 * t2 - 4.0 * t + 1.0) * d0
            + (3.0 * t2 - 2.0 * t) * d1;
        if (fhat_int - u).abs() < 1e-6 || b - a < 1e-6 {
            break;
        }
        if fhat_int - u < 0.0 {
            a = t;
        } else {
            b = t;
        }
        t -= (fhat_int - u) / fhat;
    }
    x0 + t * width
}

/// Samples the second coordinate of a 2-D Catmull-Rom tabulated function at first coordinate
/// `alpha` (pbrt's `SampleCatmullRom2D`): the rows of `values` (`nodes1.len()` × `nodes2.len()`,
/// row-major) and of their integrals `cdf` are blended with `alpha`'s Catmull-Rom weights,
/// `u` is scaled by the blended total, the interval found by binary search over the blended
/// CDF, and the spline's integral inverted on it by Newton–bisection to 10⁻⁶. 0 for `alpha`
/// outside the first axis.
pub fn sample_catmull_rom_2d(
    nodes1: &[f32],
    nodes2: &[f32],
    values: &[f32],
    cdf: &[f32],
    alpha: f32,
    u: f32,
) -> f32 {
    let Some((offset, weights)) = catmull_rom_weights(nodes1, alpha) else {
        return 0.0;
    };
    let n2 = nodes2.len();
    // Where the four rows start (a tap of zero weight, possibly outside the grid, is never
    // read), computed once rather than in every blended lookup.
    let rows: [usize; 4] = core::array::from_fn(|i| (offset + i as isize).max(0) as usize * n2);
    let interpolate = |array: &[f32], idx: usize| {
        let mut v = 0.0;
        for (&w, &row) in weights.iter().zip(&rows) {
            if w != 0.0 {
                v += array[row + idx] * w;
            }
        }
        v
    };
    let maximum = interpolate(cdf, n2 - 1);
    let u = u * maximum;
    let idx = find_interval(n2, |i| interpolate(cdf, i) <= u);
    let (f0, f1) = (interpolate(values, idx), interpolate(values, idx + 1));
    let (x0, x1) = (nodes2[idx], nodes2[idx + 1]);
    let width = x1 - x0;
    let (d0, d1) = interval_derivatives(nodes2, idx, |k| interpolate(values, k));
    // The target of the integral on this interval, in units of the width.
    let u = (u - interpolate(cdf, idx)) / width;
    // First guess: invert the linear interpolant's integral.
    let mut t = if f0 != f1 {
        (f0 - (f0 * f0 + 2.0 * u * (f1 - f0)).max(0.0).sqrt()) / (f0 - f1)
    } else {
        u / f0
    };
    let (mut a, mut b) = (0.0f32, 1.0f32);
    loop {
        if !(t >= a && t <= b) {
            t = 0.5 * (a + b);
        }
        // The spline's integral over [0, t] and the spline at t.
        let big_f = t
            * (f0
                + t * (0.5 * d0
                    + t * ((1.0 / 3.0) * (-2.0 * d0 - d1) + f1 - f0
                        + t * (0.25 * (d0 + d1) + 0.5 * (f0 - f1)))));
        let f = f0
            + t * (d0 + t * (-2.0 * d0 - d1 + 3.0 * (f1 - f0) + t * (d0 + d1 + 2.0 * (f0 - f1))));
        if (big_f - u).abs() < 1e-6 || b - a < 1e-6 {
            break;
        }
        if big_f - u < 0.0 {
            a = t;
        } else {
            b = t;
        }
        t -= (big_f - u) / f;
    }
    x0 + width * t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_reproduce_linear_functions_and_sum_to_one() {
        let x = radius_nodes();
        for &q in &[0.0f32, 1e-3, 2.5e-3, 0.01, 0.7, 3.3, 150.0, x[63]] {
            let (o, w) = catmull_rom_weights(&x, q).unwrap();
            let s: f32 = w.iter().sum();
            assert!((s - 1.0).abs() < 1e-5, "Σw = {s} at {q}");
            let lin: f32 = w
                .iter()
                .enumerate()
                .filter(|(_, w)| **w != 0.0)
                .map(|(i, w)| w * x[(o + i as isize) as usize])
                .sum();
            assert!((lin - q).abs() <= 1e-5 * q.max(1e-3), "{lin} vs {q}");
        }
        assert!(catmull_rom_weights(&x, -1e-9).is_none());
        assert!(catmull_rom_weights(&x, f32::NAN).is_none());
        assert!(catmull_rom_weights(&x, 204.0).is_none());
    }

    #[test]
    fn integral_and_inversions_of_a_quadratic() {
        // Catmull-Rom reproduces quadratics away from the one-sided ends.
        let x: Vec<f32> = (0..20).map(|i| i as f32 * 0.25).collect();
        let f: Vec<f32> = x.iter().map(|&x| 1.0 + x * x).collect();
        let mut c = vec![0.0; 20];
        let total = integrate_catmull_rom(&x, &f, &mut c);
        let exact = 4.75 + 4.75f32.powi(3) / 3.0;
        assert!((total / exact - 1.0).abs() < 2e-3, "{total} vs {exact}");
        // Inversion of a monotone function.
        let y = invert_catmull_rom(&x, &f, 1.0 + 2.0 * 2.0);
        assert!((y - 2.0).abs() < 1e-4, "{y}");
        // Sampling one "row" (all four rows equal) inverts its integral.
        let values: Vec<f32> = (0..4).flat_map(|_| f.clone()).collect();
        let cdf: Vec<f32> = (0..4).flat_map(|_| c.clone()).collect();
        let alpha_nodes = [0.0f32, 1.0, 2.0, 3.0];
        let r = sample_catmull_rom_2d(&alpha_nodes, &x, &values, &cdf, 1.5, 0.5);
        let half = r + r.powi(3) / 3.0;
        assert!((half / (0.5 * exact) - 1.0).abs() < 3e-3, "{r}: {half}");
    }
}
