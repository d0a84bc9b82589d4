//! One albedo's rows, blended out of a [`Table`] once: the prepared form behind
//! [`Material`](crate::Material) and [`Table::sample_many`].
//!
//! A table lookup at a free albedo is bicubic: the albedo warp, four row taps, r_end from the
//! interpolated ln r_end, then 4 × 4 grid values. A material asks about the same three albedos
//! millions of times, so this blends the four row taps of each grid into one f32 row (with the
//! quadratic end ghosts of [`taps`](crate::interp::taps) stored as two extra nodes, so a lookup
//! needs no end cases) and keeps every per-row constant (r_end, the warp normalisation, ρ_eff,
//! their reciprocals). A query is then one 1-D Catmull-Rom lookup: no albedo warp, no row taps,
//! no exp, no f16 decode, no branch on the table's end intervals. Blending rows before columns
//! rounds differently from the bicubic: results equal the table's to a few f32 ulps.

use crate::math::{
    by_two_fours, clamp_or, select, split_interval, split_interval4, sqrt, transpose,
};
use crate::table::radial;
use crate::table::{INVERSE_SCALE, MIN_PROFILE_RADIUS, Table};
use core::f32::consts::PI;
use glam::Vec4;

/// Most nodes per row a prepared channel holds (every default table has 72). Tables with longer
/// rows answer through the general [`Table`] path instead (same results, slower).
pub const ROW_CAP: usize = 128;
/// Node storage: the nodes plus one ghost at each end.
const PADDED: usize = ROW_CAP + 2;

/// A row of `n` nodes as per-interval cubic coefficients (Catmull-Rom with the table's quadratic
/// end ghosts, p₋₁ = 3p₀ − 3p₁ + p₂): interval i holds [a, b, c, d], value a + t(b + t(c + t d))
/// at fraction t. Four loads and three multiply-adds per lookup, no weights to compute and no
/// end cases (the ghosts are folded in).
#[derive(Clone, Copy, Debug)]
pub(crate) struct CubicRow {
    c: [[f32; 4]; ROW_CAP],
    /// n − 1 as f32 (the last position).
    last: f32,
    /// n − 2 as f32 (what the interval split clamps the fraction's base to).
    last_interval_f: f32,
}

impl CubicRow {
    /// From node values `nodes` (4 ≤ len ≤ ROW_CAP; longer is cut).
    pub(crate) fn from_nodes(nodes: &[f32]) -> CubicRow {
        let n = nodes.len().clamp(4, ROW_CAP);
        let mut v = [0.0; PADDED];
        v[1..=n].copy_from_slice(&nodes[..n]);
        v[0] = crate::interp::end_ghost(v[1], v[2], v[3]);
        v[n + 1] = crate::interp::end_ghost(v[n], v[n - 1], v[n - 2]);
        let mut c = [[0.0; 4]; ROW_CAP];
        for (i, ci) in c.iter_mut().enumerate().take(n - 1) {
            *ci = crate::interp::interval_cubic(v[i], v[i + 1], v[i + 2], v[i + 3]);
        }
        CubicRow {
            c,
            last: (n - 1) as f32,
            last_interval_f: (n - 2) as f32,
        }
    }

    /// Value at position `s` (node units), clamped into [0, n − 1]; NaN reads node 0.
    #[inline(always)]
    pub(crate) fn at(&self, s: f32) -> f32 {
        // max/min (not clamp) so NaN lands on 0.
        self.at_inside(s.max(0.0).min(self.last))
    }

    /// [`at`](Self::at) of a position the caller has already put in [0, n − 1] (the same bits
    /// there; elsewhere some value of the row's cubics, possibly not finite, never a panic).
    #[inline(always)]
    pub(crate) fn at_inside(&self, s: f32) -> f32 {
        // The fraction in floats beside the index (no int → float conversion on the chain);
        // the same i and t as ⌊s⌋ clamped to the last interval.
        let (i, t) = split_interval(s, self.last_interval_f);
        // (A mask, as in at4: it changes nothing for s in the row.)
        let [a, b, c, d] = self.c[i & (ROW_CAP - 1)];
        // Estrin's scheme (a + tb) + t²(c + td): shorter dependency chain than Horner.
        (a + t * b) + (t * t) * (c + t * d)
    }

    /// [`at`](Self::at) of four positions in SIMD registers (glam's Vec4), the same bits lane
    /// for lane: the index and fraction of `split_interval4` (those of `at`), the four cubics
    /// read and transposed so that each coefficient is one register.
    #[inline(always)]
    pub(crate) fn at4(&self, s: Vec4) -> Vec4 {
        let s = s.max(Vec4::ZERO).min(Vec4::splat(self.last));
        let (i, t) = split_interval4(s, self.last_interval_f);
        // (ROW_CAP is a power of two above the last interval: the mask changes nothing but
        // drops a bounds check.)
        let [a, b, c, d] = transpose(i.map(|i| self.c[i & (ROW_CAP - 1)]));
        (a + t * b) + (t * t) * (c + t * d)
    }

    /// Node `j` (0 ≤ j ≤ n − 2).
    #[inline(always)]
    pub(crate) fn node(&self, j: usize) -> f32 {
        self.c[j.min(ROW_CAP - 1)][0]
    }
}

/// The constants of one table row at one albedo (optical units), from [`Table::channel`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct RowConsts {
    /// Albedo α' the rows were blended at.
    pub albedo: crate::Albedo,
    /// ρ_eff(α').
    pub rho_eff: f32,
    /// Last tabulated radius.
    pub r_end: f32,
    /// 1 / r_end (interpolated as the table does).
    pub inv_r_end: f32,
    /// 1 / w(r_end) (interpolated as the table does).
    pub inv_w_end: f32,
    /// Radial warp r₀.
    pub r0: f32,
    /// Origin factor scale r₁.
    pub r1: f32,
    /// Radial warp k.
    pub k: f32,
    /// Origin order m is 1.
    pub order_one: bool,
    /// Nodes per radial row.
    pub n_r: usize,
    /// Nodes per inverse-CDF row.
    pub n_u: usize,
    /// 1 / τ_top.
    pub inv_tau_top: f32,
}

/// One albedo's profile, CDF and inverse-CDF rows with every per-row constant, in optical
/// units (σ't = 1), from [`Table::channel`].
///
/// `pdf`, `profile` and `cdf` interpolate the same nodes as the table at this albedo (equal to
/// a few f32 ulps). `sample` interpolates the radius itself, r_end·√(Y/2¹⁵) at the table's
/// inverse-CDF nodes, instead of Y (the table stores Y because f16 rounding is relative; here
/// the row is f32, and storing what is returned saves a square root per sample): equal to the
/// table at the nodes and within its interpolation error between them.
///
/// Size: [`CHANNEL_BYTES`] (three rows of [`ROW_CAP`] cubic intervals and the constants).
#[derive(Clone, Copy, Debug)]
pub struct Channel {
    profile: CubicRow,
    forward: CubicRow,
    sampler: RadiusRow,
    c: RowConsts,
    inv_r0: f32,
    /// N_r − 1.
    r_nodes: f32,
}

/// Bytes of one [`Channel`].
pub const CHANNEL_BYTES: usize = core::mem::size_of::<Channel>();

impl Channel {
    /// From blended node rows (Y of the inverse grid, as stored) and their constants.
    pub(crate) fn new(profile: &[f32], forward: &[f32], inverse: &[f32], c: RowConsts) -> Channel {
        Channel {
            profile: CubicRow::from_nodes(profile),
            forward: CubicRow::from_nodes(forward),
            sampler: RadiusRow::new(inverse, c.r_end, c.order_one, c.inv_tau_top),
            inv_r0: 1.0 / c.r0,
            r_nodes: (c.n_r - 1) as f32,
            c,
        }
    }

    /// The albedo α' the rows were blended at.
    pub fn albedo(&self) -> f32 {
        self.c.albedo.albedo()
    }

    /// The albedo the rows were blended at, with its absorption fraction.
    pub fn albedo_full(&self) -> crate::Albedo {
        self.c.albedo
    }

    /// ρ_eff at this albedo.
    pub fn rho_eff(&self) -> f32 {
        self.c.rho_eff
    }

    /// The last tabulated radius r_end (optical units).
    pub fn r_end(&self) -> f32 {
        self.c.r_end
    }

    /// Radial warp r₀ (optical units).
    pub(crate) fn r0(&self) -> f32 {
        self.c.r0
    }

    /// The sampled radius at ν ∈ [0, 1] (what [`sample`](Self::sample) returns for the u
    /// whose ν it is), and ν in inverse-CDF node units.
    pub(crate) fn radius_at_nu(&self, nu: f32) -> f32 {
        self.sampler.at_nu(nu)
    }

    /// ν in inverse-CDF node units.
    pub(crate) fn u_nodes(&self) -> f32 {
        self.sampler.u_nodes
    }

    /// 1/τ_top.
    pub(crate) fn tau_top(&self) -> f32 {
        1.0 / self.c.inv_tau_top
    }

    /// Position of optical radius r (0 ≤ r < r_end) on the radial grid, in node units.
    pub(crate) fn radial_nodes(&self, r: f32) -> f32 {
        self.radial(r).0 * self.r_nodes
    }

    /// ŵ(r) and dŵ/dr, exactly as the table computes them at this albedo.
    #[inline(always)]
    fn radial(&self, r: f32) -> (f32, f32) {
        radial(r, self.inv_r0, self.c.k, self.c.inv_r_end, self.c.inv_w_end)
    }

    /// Radial density of [`sample`](Self::sample) at optical radius `r`; 0 for r < 0, r ≥
    /// r_end, NaN.
    #[inline(always)]
    pub fn pdf(&self, r: f32) -> f32 {
        let inside = r >= 0.0 && r < self.c.r_end;
        // Sanitised so the arithmetic below stays finite; the answer is masked at the end.
        let r = select(inside, r, 0.0);
        let (w, dw) = self.radial(r);
        let stored = self.profile.at(w * self.r_nodes).max(0.0);
        // The grid stores the density times (r + r₁)/(r + r₀) · ((r + r₀)/r)^m.
        let factor = select(self.c.order_one, r, r + self.c.r0) / (r + self.c.r1);
        // max: a table's row constants blended across rows (1/w_end) may overshoot below 0
        // when neighbouring rows differ wildly; a density is never negative.
        select(inside, (stored * factor * dw).max(0.0), 0.0)
    }

    /// Diffuse reflectance R(r) per unit area: ρ_eff · pdf / (2πr), r raised to
    /// [`MIN_PROFILE_RADIUS`] (NaN reads there).
    #[inline(always)]
    pub fn profile(&self, r: f32) -> f32 {
        let r = clamp_or(r, MIN_PROFILE_RADIUS, f32::INFINITY, MIN_PROFILE_RADIUS);
        self.c.rho_eff * self.pdf(r) / (2.0 * PI * r)
    }

    /// ∫₀^r pdf: 0 for r ≤ 0 or NaN, 1 for r ≥ r_end.
    #[inline(always)]
    pub fn cdf(&self, r: f32) -> f32 {
        if !(r > 0.0) {
            return 0.0;
        }
        if r >= self.c.r_end {
            return 1.0;
        }
        let (w, _) = self.radial(r);
        let t = self.forward.at(w * self.r_nodes).max(0.0);
        -crate::math::exp_m1(-t)
    }

    /// The radius with cdf = `u` (u clamped into [0, 1], NaN → 0), as [`Table::sample`]
    /// (interpolating the radius rather than Y; see the type's docs).
    #[inline(always)]
    pub fn sample(&self, u: f32) -> f32 {
        self.sampler.sample(u)
    }

    /// [`sample`](Self::sample) for `W` numbers at once (what [`Table::sample_many`] runs per
    /// step, W = [`LANES`](crate::material::LANES), on the same sampler): the u → position
    /// arithmetic is written across the lanes, which the compiler runs as SIMD (SSE2, NEON,
    /// simd128: no `unsafe`, no target features), then each lane reads its row. The same
    /// arithmetic per lane as `sample`, so the same results, bit for bit.
    #[inline(always)]
    pub fn sample_lanes<const W: usize>(&self, u: &[f32; W]) -> [f32; W] {
        self.sampler.sample_lanes(u)
    }
}

/// One albedo's inverse CDF as a row of radii (r_end·√(Y/2¹⁵) at the table's inverse-CDF
/// nodes, interpolated as cubics) with what the u → position step needs: a [`Channel`]'s
/// sampler, and all [`Table::sample_many`] builds (a third of a channel's blending).
#[derive(Clone, Copy, Debug)]
pub(crate) struct RadiusRow {
    radius: CubicRow,
    r_end: f32,
    /// Origin order m is 1.
    order_one: bool,
    /// N_u − 1.
    u_nodes: f32,
    inv_tau_top: f32,
}

impl RadiusRow {
    /// From the blended inverse-CDF row (Y as stored, at most [`ROW_CAP`] nodes) and its
    /// row's constants.
    pub(crate) fn new(inverse: &[f32], r_end: f32, order_one: bool, inv_tau_top: f32) -> Self {
        let n_u = inverse.len().min(ROW_CAP);
        let scale = r_end / sqrt(INVERSE_SCALE);
        let mut radius = [0.0f32; ROW_CAP];
        for (j, (r, &g)) in radius.iter_mut().zip(inverse).enumerate() {
            let nu = j as f32 / (n_u - 1) as f32;
            let y = if order_one { g } else { g * nu * nu };
            *r = sqrt(y.clamp(0.0, INVERSE_SCALE)) * scale;
        }
        RadiusRow {
            radius: CubicRow::from_nodes(&radius[..n_u]),
            r_end,
            order_one,
            u_nodes: (n_u - 1) as f32,
            inv_tau_top,
        }
    }

    /// The sampled radius at ν ∈ [0, 1].
    pub(crate) fn at_nu(&self, nu: f32) -> f32 {
        self.at(nu * self.u_nodes)
    }

    /// The sampled radius at inverse-CDF position `s` = ν (N_u − 1). First interval: r ∝ s
    /// for origin order 1 (Y ∝ ν²), ∝ s² for order 0 (Y/ν² ∝ ν²), as the table's power-law
    /// first interval (see Table::sample).
    #[inline(always)]
    fn at(&self, s: f32) -> f32 {
        let first = self.radius.node(1) * select(self.order_one, s, s * s);
        // Radii are interpolated directly: keep them in [0, r_end] as the table's are.
        select(s >= 1.0, self.radius.at(s), first)
            .max(0.0)
            .min(self.r_end)
    }

    /// [`at`](Self::at) of four positions, lane for lane the same operations.
    #[inline(always)]
    fn at4(&self, s: Vec4) -> Vec4 {
        let node = Vec4::splat(self.radius.node(1));
        let power = if self.order_one { s } else { s * s };
        let first = node * power;
        Vec4::select(s.cmpge(Vec4::ONE), self.radius.at4(s), first)
            .max(Vec4::ZERO)
            .min(Vec4::splat(self.r_end))
    }

    /// [`Channel::sample`].
    #[inline(always)]
    pub(crate) fn sample(&self, u: f32) -> f32 {
        let (_, s) = crate::table::u_position(u, self.inv_tau_top, self.u_nodes);
        self.at(s)
    }

    /// [`Channel::sample_lanes`].
    #[inline(always)]
    pub(crate) fn sample_lanes<const W: usize>(&self, u: &[f32; W]) -> [f32; W] {
        let s: [f32; W] = core::array::from_fn(|k| {
            crate::table::u_position(u[k], self.inv_tau_top, self.u_nodes).1
        });
        // The row reads four lanes at a time in SIMD registers, two such sets per step: per
        // lane, LLVM had left the gathered cubics scalar.
        let mut out = [0.0f32; W];
        by_two_fours(&s, &mut out, |s| self.at4(s), |s| self.at(s));
        out
    }
}

impl Table<'_> {
    /// The rows of albedo `albedo` (clamped into [0, 1], NaN → 0) blended once, for repeated
    /// queries at that albedo; `None` when the table's rows are longer than [`ROW_CAP`] nodes
    /// (no default table is).
    ///
    /// ```
    /// # static BYTES: &[u8] = include_bytes!("../data/pbd-eta1.3.bssrdf");
    /// # let t = bssrdf_runtime::Table::from_bytes(BYTES).unwrap();
    /// let c = t.channel(0.99).expect("the default grid's rows fit ROW_CAP");
    /// let r = c.sample(0.5);
    /// assert!((r - t.sample(0.99, 0.5)).abs() <= 1e-5 * r);
    /// ```
    pub fn channel(&self, albedo: impl Into<crate::Albedo>) -> Option<Channel> {
        let (profile, forward, inverse, c) = self.blend(albedo.into())?;
        Some(Channel::new(
            &profile[..c.n_r],
            &forward[..c.n_r],
            &inverse[..c.n_u],
            c,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cubic_row_is_the_table_interpolation() {
        // Coefficients with folded ghosts are the same function as the table's folded taps.
        let n = 9;
        let nodes: [f32; 9] = core::array::from_fn(|i| 1.0 + libm::sinf(i as f32 * 0.7));
        let row = CubicRow::from_nodes(&nodes);
        for k in 0..=200 {
            let s = (n - 1) as f32 * k as f32 / 200.0;
            let (i, w) = crate::interp::taps(s, n);
            let want: f32 = (0..4).map(|j| w[j] * nodes[i[j]]).sum();
            let got = row.at(s);
            assert!((got - want).abs() < 2e-6, "s={s}: {got} vs {want}");
        }
        // Out of range and NaN positions clamp.
        assert_eq!(row.at(f32::NAN), nodes[0]);
        assert!((row.at(-3.0) - nodes[0]).abs() < 1e-6);
        assert!((row.at(1e30) - nodes[8]).abs() < 1e-6);
        assert_eq!(row.node(3), nodes[3]);
    }

    #[test]
    fn four_lanes_are_the_scalar_calls() {
        // at4 is at lane for lane, at every kind of position (exact nodes, just below them,
        // both ends, beyond them, NaN, ±∞).
        let nodes: [f32; 9] = core::array::from_fn(|i| 1.0 + libm::sinf(i as f32 * 0.7));
        let row = CubicRow::from_nodes(&nodes);
        let mut s: [f32; 4003] = core::array::from_fn(|k| k as f32 * 0.002 - 0.003);
        let edges = [
            8.0,
            7.999_999_5,
            7.5,
            0.0,
            -0.0,
            1e30,
            f32::NAN,
            f32::INFINITY,
        ];
        s[..8].copy_from_slice(&edges);
        s[8..11].copy_from_slice(&[f32::NEG_INFINITY, 0.5, 1.0]);
        for c in s.as_chunks::<4>().0 {
            let got = row.at4(Vec4::from_array(*c)).to_array();
            for (g, &x) in got.iter().zip(c) {
                assert_eq!(g.to_bits(), row.at(x).to_bits(), "s = {x}");
            }
        }
        // sample_lanes at a width that is not a multiple of eight (lanes in sets and one by
        // one) is sample, bit for bit.
        static BYTES: &[u8] = include_bytes!("../data/pbd-eta1.3.bssrdf");
        let t = Table::from_bytes(BYTES).unwrap();
        for a in [0.0f32, 0.7, 0.99, 0.9999, 1.0] {
            let c = t.channel(a).unwrap();
            for k in 0..300 {
                let u: [f32; 13] = core::array::from_fn(|l| match (k * 13 + l) % 7 {
                    0 => f32::NAN,
                    1 => 1.0,
                    2 => 1.0 - ((k * 13 + l) as f32 * 1e-3).min(1.0) * 1e-4,
                    _ => (k * 13 + l) as f32 / 3900.0,
                });
                let got = c.sample_lanes(&u);
                for (g, &u) in got.iter().zip(&u) {
                    assert_eq!(g.to_bits(), c.sample(u).to_bits(), "α' = {a}, u = {u}");
                }
            }
        }
    }
}
