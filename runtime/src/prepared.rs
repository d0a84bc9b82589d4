//! A table decoded once into f32 polynomials, for queries at a free albedo per call (textured
//! materials, volumetric paths, anything that cannot build a [`Material`](crate::Material)).
//!
//! [`Table`] reads its f16 bytes in place: every query computes Catmull-Rom weights along the
//! albedo axis with branches for the end intervals, then, for each of four rows, a second set of
//! weights along the row and four f16 decodes, and between them an exp for r_end, a
//! pseudo-logarithm and its derivative for the radial warp and a division: ~750 instructions
//! for one `sample`, most of them the same on every call. [`PreparedTable`] does that work
//! once, into storage the caller owns (no allocation here), and stores what the queries use,
//! so that no query takes an exp, a logarithm or a division (other than
//! `albedo_for_rho_eff`'s square root and `cdf`'s final expm1):
//!
//! - **the albedo**, on the bits of 1 − α' (up to ½) or of α' (octaves of 64
//!   sub-intervals): per bit interval the grid row interval, the fraction ta in it,
//!   A = (N_r − 1)/w(r_end), B = A·k/r_end, r_end itself and ρ_eff/α', each a quadratic in
//!   the bits' fraction, fitted to the table's exact (f64) interpolation at the exact albedo;
//!   where a bit interval straddles a table row, the row interval of its midpoint serves all
//!   of it (its cubics read a little beyond their interval), so there is no knot to test.
//!   One 64-byte entry, read at an address that depends on the albedo's bits alone, and one
//!   4-wide quadratic replace the albedo warp, the row weights and the exp;
//! - **every grid as bicubic patches**, one per albedo interval × grid interval: the table's
//!   Catmull-Rom interpolation across the four rows (the albedo weights are cubics in ta) of
//!   the rows' Catmull-Rom cubics along the radius (or u), multiplied out into 4 × 4
//!   power-basis coefficients (in f64, rounded once), the quadratic end ghosts folded in. A
//!   lookup is one 64-byte read, a 4-wide cubic in ta and one in the grid fraction (for pdf
//!   and profile a dot product with its powers, which are ready before the read is): no
//!   weights, no blending of rows;
//! - **the radial warp on the bits of r** (16 cubic intervals per octave, fitted to the exact
//!   f64 functions): λ(1 + r/r₀), r, and the warp's derivative times the origin factor split
//!   as F·A + G·B (over 2πr in a second table for the profile), so the grid position
//!   λ·A + r·B and the density factor are one 4-wide product with [A, A, B, B] and one
//!   4-wide sum of its halves;
//! - the inverse-CDF column position from the bits of u (or 1 − u), the side picked with min,
//!   not a branch; the inverse of ρ_eff as per-interval cubics.
//!
//! The arithmetic is the table's up to rounding and the fits (each far below the table's own
//! error), so every query agrees with [`Table`]'s (tested over random and edge inputs on every
//! default table, `tests/tests/prepared.rs`): the table's accuracy figures hold for it.
//!
//! Size: [`PreparedTable::storage_len`] cubics of 16 bytes, 2.01 MB for the default
//! 62 × 80 × 72 grid (1.05 MB of it the albedo entries, 0.77 MB the patches); 6–9 ms to
//! build (most of it the albedo entries' fits, 49 152 exact row evaluations).

use crate::Albedo;
use crate::axis::{UAxis, plog2_derivative_f64, plog2_f64};
use crate::bit_warp::{self, WARP_LEN};
use crate::channel::ROW_CAP;
use crate::format::{Header, ROW_FIELDS};
use crate::interp::{catmull_rom_weights, cubic_through_thirds, end_ghost, interval_cubic};
use crate::math::{
    by_two_fours, exp_m1, floor_index, select, split_interval, split_interval4, sqrt, transpose,
};
use crate::math::{cold_path, max_or_b, min_or_b};
use crate::table::{INVERSE_SCALE, MIN_PROFILE_RADIUS, R_MAX_QUANTILE, Table, invert_rho_eff};
use glam::{Vec4, Vec4Swizzles};

/// Coefficients [a, b, c, d] of a + t(b + t(c + t d)) on one interval, or four lanes of one
/// coefficient of a vector polynomial.
pub type Cubic = [f32; 4];

/// Vectors per bit interval of the albedo (see `PreparedTable::albedo`), 64 bytes: three
/// coefficient vectors of [ta, A, B, r_end] (quadratics), then [the ρ_eff/α' quadratic, the
/// albedo interval (as bits)].
const ALBEDO_ENTRY: usize = 4;
/// Mantissa bits that pick the sub-interval of an octave of 1 − α' or α' (64 per octave: fine
/// enough that the albedo interval of an entry's midpoint serves all of it and a quadratic
/// fits each lane, see `PreparedTable::albedo`; at 32 the agreement with `Table` in the pdf's
/// far tail was 4.4e-5 relative, at 64 it is the 1.7e-5 of the other steps).
const ALBEDO_SUB_BITS: u32 = 6;
/// Entries of one side of the albedo table (octaves 0 … 127).
const ALBEDO_SIDE: usize = 128 << ALBEDO_SUB_BITS;
/// The range ta is clamped to: the entries read an interval's cubics a little beyond it (see
/// `PreparedTable::albedo`; a bounded range keeps a hostile table's patches finite).
const TA_RANGE: (f32, f32) = (-0.5, 1.5);
/// Mantissa bits that pick the sub-interval of an octave of r in the radial table.
const RADIAL_SUB_BITS: u32 = 4;
/// Biased exponent of the radial table's first octave: r = 2⁻⁶³ (queries clamp smaller radii to it).
const RADIAL_FIRST_OCTAVE: u32 = 127 - 63;
/// Octaves of the radial table: 2⁻⁶³ up to 2⁶⁵ (a power of two of entries, far beyond any
/// r_end a table can interpolate to, e²⁰ and Catmull-Rom's overshoot, so the queries need no
/// clamp above: larger radii, outside, wrap to finite entries and are masked).
const RADIAL_OCTAVES: usize = 128;
/// Entries of the radial table (four cubics each).
const RADIAL_LEN: usize = RADIAL_OCTAVES << RADIAL_SUB_BITS;
/// The smallest radius the radial table resolves, 2⁻⁶³.
const R_LOW: f32 = 1.084_202_2e-19;
/// r_end as the queries use it is at least 2⁻¹⁶ (the format's rows hold ln r_end ∈ [−10, 20];
/// this only bounds what interpolation of a hostile table can reach).
const R_END_MIN: f32 = 1.525_878_9e-5;

/// The storage given to [`Table::prepare`] is shorter than the table needs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StorageTooSmall {
    /// Cubics the table needs ([`PreparedTable::storage_len`]).
    pub needed: usize,
    /// Cubics given.
    pub found: usize,
}

impl core::fmt::Display for StorageTooSmall {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "storage for a prepared table holds {} cubics, the table needs {}",
            self.found, self.needed
        )
    }
}

impl core::error::Error for StorageTooSmall {}

/// A [`Table`] decoded into f32 polynomials held in caller-owned storage: the same queries,
/// several times faster, at any albedo per call (see the module docs).
///
/// ```
/// # static BYTES: &[u8] = include_bytes!("../data/pbd-eta1.3.bssrdf");
/// use bssrdf_runtime::{PreparedTable, Table};
/// let t = Table::from_bytes(BYTES)?;
/// // Any storage of the right length: a Vec, a static array, an arena.
/// let mut storage = vec![[0.0f32; 4]; PreparedTable::storage_len(&t)];
/// let p = t.prepare(&mut storage).expect("storage_len cubics");
/// let (albedo, u) = (0.97f32, 0.5f32);
/// let r = p.sample(albedo, u);
/// assert!((r - t.sample(albedo, u)).abs() <= 1e-5 * r);
/// assert!((p.pdf(albedo, r) / t.pdf(albedo, r) - 1.0).abs() < 1e-5);
/// # Ok::<(), bssrdf_runtime::FormatError>(())
/// ```
#[derive(Clone, Copy, Debug)]
pub struct PreparedTable<'s> {
    header: Header,
    /// Everything a query needs of the albedo, on the bits of 1 − α' (up to ½), then of α'
    /// (octaves of 64 sub-intervals, [`ALBEDO_SUB_BITS`]): per bit interval, the albedo
    /// interval i of the patches and the lanes [ta, A, B, r_end] and ρ_eff/α' as quadratics in
    /// the bits' fraction, ta = s − i the grid position s less i, A = (N_r − 1)/w(r_end) and
    /// B = A·k/r_end (the radial grid position is λ(1 + r/r₀)·A + r·B), fitted (Chebyshev
    /// points) to the exact f64 interpolation at the exact albedo. i is the interval of the bit
    /// interval's midpoint, for all of it: where the bit interval straddles a table row (a knot
    /// of the Catmull-Rom interpolation, only C¹ there), its other side reads interval i's
    /// cubics a little beyond their interval (ta slightly below 0 or above 1) rather than the
    /// next interval's, so every lane is one smooth function, with no knot to test and no
    /// load waiting on one. The two cubics agree at the knot in value and slope and part by
    /// the jump of the second derivative times the square of the overhang, at most half a
    /// bit interval, a small part of a row (`tests/tests/prepared.rs` bounds the agreement
    /// with [`Table`]). Entry (64 bytes): the three coefficient vectors, then [the ρ quadratic,
    /// i as bits].
    albedo: &'s [[Cubic; ALBEDO_ENTRY]; 2 * ALBEDO_SIDE],
    /// Bicubic patches (4 cubics: the coefficients of ta⁰ … ta³, each a cubic in the grid
    /// fraction), albedo-interval-major: N_a − 1 rows of N_r − 1 (N_u − 1) patches.
    profile: &'s [[Cubic; 4]],
    inverse: &'s [[Cubic; 4]],
    /// The forward CDF (cdf only; off the hot paths): per-interval row cubics, (N_r − 1)
    /// intervals × padded rows (ghost rows at both ends), blended with Catmull-Rom weights.
    forward: &'s [Cubic],
    /// N_ρ − 1 intervals of √(1 − α') over σ = √(ρ/ρ_max).
    inverse_albedo: &'s [Cubic],
    /// Column position s(u) on the bits of u (u ≤ ½), then of 1 − u (u > ½).
    u_warp: &'s [Cubic; 2 * WARP_LEN],
    /// On the bits of r: per entry 4 cubics (coefficient-major) of the lanes [λ(1 + r/r₀), F,
    /// r, G], F = g(r)·λ′(1 + r/r₀)/(r₀(N_r − 1)), G = g(r)/(N_r − 1), g(r) the origin factor
    /// (r + r₀)/(r + r₁) · (r/(r + r₀))^m: the grid position is λ·A + r·B and the density
    /// per unit radius the stored value times F·A + G·B, one 4-wide product with [A, A, B, B]
    /// and one sum of its two halves (lanes 0 and 1). (The r lane is linear in the bits'
    /// fraction, so its cubic is exact.)
    radial: &'s [[Cubic; 4]; RADIAL_LEN],
    /// The same with F and G over 2πr, for the profile (R per unit area).
    radial_area: &'s [[Cubic; 4]; RADIAL_LEN],
    c: Consts,
}

/// Header values in the form the queries use them.
#[derive(Clone, Copy, Debug)]
struct Consts {
    /// N_a + 2 (rows per interval in the forward grid).
    padded: usize,
    radius_last: f32,
    radius_intervals: usize,
    radius_last_interval_f: f32,
    u_last: f32,
    u_intervals: usize,
    u_last_interval_f: f32,
    inv_u_last: f32,
    rho_last: f32,
    rho_intervals: usize,
    inv_rho_max: f32,
    inv_tail_factor: f32,
    order_one: bool,
    /// Smallest radius with a nonzero pdf: 0 (m = 0), [`R_LOW`] (m = 1, where pdf ∝ r).
    r_lo: f32,
}

/// Per-albedo values every query needs first.
#[derive(Clone, Copy, Debug)]
struct At {
    /// Albedo interval and the fraction in it (within [`TA_RANGE`]: a little outside [0, 1]
    /// where the albedo's bit interval overhangs the row interval, see `PreparedTable::albedo`).
    row: usize,
    t: f32,
    r_end: f32,
    /// A = (N_r − 1)/w(r_end) and B = A·k/r_end.
    a: f32,
    b: f32,
    rho: f32,
}

impl Table<'_> {
    /// Decodes this table into `storage` (at least [`PreparedTable::storage_len`] cubics; the
    /// rest is left as is) and returns the [`PreparedTable`] reading it. Cost: one pass over
    /// the table and the fits (6–9 ms for a default table).
    ///
    /// # Errors
    ///
    /// [`StorageTooSmall`] when `storage` is shorter than the table needs.
    pub fn prepare<'s>(
        &self,
        storage: &'s mut [Cubic],
    ) -> Result<PreparedTable<'s>, StorageTooSmall> {
        PreparedTable::new(self, storage)
    }
}

impl<'s> PreparedTable<'s> {
    /// Cubics a prepared `table` needs: 4(N_a − 1)(N_r + N_u − 2) + (N_a + 2)(N_r − 1) +
    /// N_ρ − 1 + 2 · 1024 + 4 · 16 384 + 8 · 2048, which is 125 751 for the default
    /// 62 × 80 × 72 × 128 grid (2 012 016 bytes).
    pub fn storage_len(table: &Table<'_>) -> usize {
        let h = table.header();
        let (padded, r, u, rho) = dims(h);
        let intervals = padded - 3;
        4 * intervals * (r - 1 + u - 1)
            + padded * (r - 1)
            + (rho - 1)
            + 2 * WARP_LEN
            + ALBEDO_ENTRY * 2 * ALBEDO_SIDE
            + 8 * RADIAL_LEN
    }

    fn new(table: &Table<'_>, storage: &'s mut [Cubic]) -> Result<Self, StorageTooSmall> {
        let needed = Self::storage_len(table);
        let storage_len = storage.len();
        if storage.len() < needed {
            return Err(StorageTooSmall {
                needed,
                found: storage.len(),
            });
        }
        let h = *table.header();
        let (padded, nr, nu, nrho) = dims(&h);
        let na = padded - 2;
        let intervals = na - 1;
        let (profile, rest) = storage.split_at_mut(intervals * (nr - 1) * 4);
        let (inverse, rest) = rest.split_at_mut(intervals * (nu - 1) * 4);
        let (forward, rest) = rest.split_at_mut(padded * (nr - 1));
        let (inverse_albedo, rest) = rest.split_at_mut(nrho - 1);
        // Fixed-size views (the length is checked above), so their lookups need no bounds
        // checks.
        let too_small = StorageTooSmall {
            needed,
            found: storage_len,
        };
        let Some((albedo, rest)) =
            rest.split_first_chunk_mut::<{ ALBEDO_ENTRY * 2 * ALBEDO_SIDE }>()
        else {
            return Err(too_small);
        };
        let Some((u_warp, rest)) = rest.split_first_chunk_mut::<{ 2 * WARP_LEN }>() else {
            return Err(too_small);
        };
        let Some((radial, rest)) = rest.split_first_chunk_mut::<{ 4 * RADIAL_LEN }>() else {
            return Err(too_small);
        };
        let Some((radial_area, _)) = rest.split_first_chunk_mut::<{ 4 * RADIAL_LEN }>() else {
            return Err(too_small);
        };

        // Padded row p is table row p − 1; rows −1 and N_a are the quadratic ghosts.
        let ghost = |f: &dyn Fn(usize) -> f32, p: usize| -> f32 {
            match p {
                0 => end_ghost(f(0), f(1), f(2)),
                p if p == na + 1 => end_ghost(f(na - 1), f(na - 2), f(na - 3)),
                p => f(p - 1),
            }
        };
        let record = |row: usize, field: usize| table.row_field(row * ROW_FIELDS + field);

        // The albedo entries, from the exact f64 row interpolation at the exact albedo.
        let (last_r, k_r) = ((nr - 1) as f64, f64::from(h.radius_warp.k));
        // Interval i's cubics at position s (clamped to the axis), t = s − i possibly a little
        // outside [0, 1] (see `PreparedTable::albedo`).
        let row_f64 = |i: usize, s: f64| -> [f64; 4] {
            let s = s.clamp(0.0, (na - 1) as f64);
            let t = s - i as f64;
            let lane = |field: usize| -> f64 {
                let v = |p: usize| f64::from(ghost(&|r| record(r, field), p));
                let c = interval_cubic_f64(v(i), v(i + 1), v(i + 2), v(i + 3));
                c[0] + t * (c[1] + t * (c[2] + t * c[3]))
            };
            let (ln_r_end, inv_w_end, rho) = (lane(0), lane(4), lane(2));
            [
                last_r * inv_w_end,
                last_r * k_r * inv_w_end * libm::exp(-ln_r_end),
                libm::exp(ln_r_end),
                rho,
            ]
        };
        let axis = h.albedo_axis;
        let rows_last = (na - 1) as f64;
        // Side 0: x = 1 − α' up to ½ (octaves of the absorption, where the log part in
        // √(1 − α') is steep); side 1: x = α' (where the b term, logarithmic in α', is).
        let position = |side: usize, x: f64| {
            let a = if side == 0 {
                x.min(0.75)
            } else {
                1.0 - x.min(0.75)
            };
            axis.coord_f64(a) * rows_last
        };
        fit_albedo(albedo, &position, &row_f64, na - 2);
        // Bicubic patches of the profile and inverse grids.
        for (grid, out, n) in [(0, &mut *profile, nr), (2, &mut *inverse, nu)] {
            // A padded row's interval cubic along the grid, in f64.
            let direct = |p: usize, j: usize| -> [f64; 4] {
                let node = |col: usize| ghost(&|r| table.grid_value(grid, r, col), p);
                let v = |col: isize| -> f64 { f64::from(row_node(&node, n, col)) };
                let j = j as isize;
                interval_cubic_f64(v(j - 1), v(j), v(j + 1), v(j + 2))
            };
            // Each is needed by four albedo intervals: computed once and kept (as f32 pairs
            // hi + lo, f64 to 1e-14) in the radial tables' storage, filled after, when they
            // fit there (every default table), else recomputed.
            let cached = padded * (n - 1) <= RADIAL_LEN * 4;
            if cached {
                for p in 0..padded {
                    for j in 0..n - 1 {
                        let c = direct(p, j);
                        let hi = c.map(|c| c as f32);
                        radial[p * (n - 1) + j] = hi;
                        radial_area[p * (n - 1) + j] =
                            core::array::from_fn(|q| (c[q] - f64::from(hi[q])) as f32);
                    }
                }
            }
            let row_cubic = |p: usize, j: usize| -> [f64; 4] {
                if cached {
                    let (hi, lo) = (radial[p * (n - 1) + j], radial_area[p * (n - 1) + j]);
                    core::array::from_fn(|q| f64::from(hi[q]) + f64::from(lo[q]))
                } else {
                    direct(p, j)
                }
            };
            for i in 0..intervals {
                for j in 0..n - 1 {
                    let c: [[f64; 4]; 4] = core::array::from_fn(|k| row_cubic(i + k, j));
                    // Coefficient q of ta^e: the Catmull-Rom cubic across the rows, per q.
                    let patch = &mut out[(i * (n - 1) + j) * 4..][..4];
                    for q in 0..4 {
                        let across = interval_cubic_f64(c[0][q], c[1][q], c[2][q], c[3][q]);
                        for (e, p) in patch.iter_mut().enumerate() {
                            p[q] = across[e] as f32;
                        }
                    }
                }
            }
        }
        for p in 0..padded {
            let node = |j: usize| ghost(&|i| table.grid_value(1, i, j), p);
            fill_intervals(&node, nr, &mut |j, c| forward[j * padded + p] = c);
        }
        fill_intervals(&|j| table.inverse_albedo_value(j), nrho, &mut |j, c| {
            inverse_albedo[j] = c;
        });
        // Positions in node units, fitted to the exact (f64) warps the baker placed nodes with.
        // Column position ν (N_u − 1), ν = √(τ/τ_top), left unclamped at τ_top (the query
        // clamps the position), so the fit stays smooth through the last quantile.
        let (u_last, tau_top) = ((nu - 1) as f64, f64::from(h.tau_top));
        let column = |tau: f64| libm::sqrt(tau.max(0.0) / tau_top) * u_last;
        let (low, high) = u_warp.split_at_mut(WARP_LEN);
        bit_warp::fit(|u| column(UAxis::tau_f64(u.min(0.75))), low);
        // 1 − u = x: τ = −λ(x) directly, exact for x far below f64's ulp at 1.
        bit_warp::fit(
            |x| {
                column(-crate::axis::plog2_f64(
                    x.clamp(f64::from(f32::MIN_POSITIVE), 0.5),
                ))
            },
            high,
        );
        fit_radial(&h, radial, false);
        fit_radial(&h, radial_area, true);
        let Some(albedo) = albedo.as_chunks().0.first_chunk::<{ 2 * ALBEDO_SIDE }>() else {
            return Err(too_small);
        };
        let (Some(radial), Some(radial_area)) = (
            radial.as_chunks().0.first_chunk::<RADIAL_LEN>(),
            radial_area.as_chunks().0.first_chunk::<RADIAL_LEN>(),
        ) else {
            return Err(too_small);
        };

        let c = Consts {
            padded,
            radius_last: (nr - 1) as f32,
            radius_intervals: nr - 1,
            radius_last_interval_f: (nr - 2) as f32,
            u_last: (nu - 1) as f32,
            u_intervals: nu - 1,
            u_last_interval_f: (nu - 2) as f32,
            inv_u_last: 1.0 / (nu - 1) as f32,
            rho_last: (nrho - 1) as f32,
            rho_intervals: nrho - 1,
            inv_rho_max: 1.0 / h.rho_max,
            inv_tail_factor: 1.0 / h.tail_factor,
            order_one: h.origin_order == 1,
            r_lo: if h.origin_order == 1 { R_LOW } else { 0.0 },
        };
        Ok(PreparedTable {
            header: h,
            profile: profile.as_chunks().0,
            inverse: inverse.as_chunks().0,
            forward,
            inverse_albedo,
            albedo,
            u_warp,
            radial,
            radial_area,
            c,
        })
    }

    /// The header of the table this was prepared from.
    pub fn header(&self) -> &Header {
        &self.header
    }

    /// Albedo interval, fraction and row values at `albedo` (the table's `row_params`), from
    /// one entry of `albedo` read on the bits of 1 − α' or α'.
    #[inline(always)]
    fn at(&self, albedo: Albedo) -> At {
        // 1 − α' up to ½, α' above (both exact, in [0, 1]: Albedo sanitises): the smaller of
        // the two, and the side from the same comparison, without a branch.
        let (absorption, albedo) = (albedo.absorption(), albedo.albedo());
        let high = absorption > albedo;
        let x = min_or_b(absorption, albedo);
        let b = x.to_bits();
        let e =
            &self.albedo[bit_warp::index_in::<ALBEDO_SUB_BITS>(usize::from(high) * ALBEDO_SIDE, b)];
        let t = bit_warp::fraction_in::<ALBEDO_SUB_BITS>(b);
        let [ta, a, b, r_end] = (v4(&e[0]) + v4(&e[1]) * t + v4(&e[2]) * (t * t)).to_array();
        let [r0, r1, r2, row] = e[3];
        At {
            row: row.to_bits() as usize,
            t: min_or_b(max_or_b(ta, TA_RANGE.0), TA_RANGE.1),
            r_end: max_or_b(r_end, R_END_MIN),
            a,
            b,
            rho: r0 + r1 * t + r2 * (t * t),
        }
    }

    /// Value of the radial profile patches at position `s` along the row, at the albedo of
    /// `a`.
    #[inline(always)]
    fn profile_at(&self, a: &At, s: f32) -> f32 {
        let s = min_or_b(max_or_b(s, 0.0), self.c.radius_last);
        let n = self.c.radius_intervals;
        let (j, tb) = split_interval(s, self.c.radius_last_interval_f);
        patch_value(self.profile, a.row * n + j, a.t, tb)
    }

    /// Value of the inverse-CDF patches at position `s` ∈ [0, N_u − 1], at the albedo of `a`
    /// (Horner in ta, then the cubic in tb: the same steps as `sample_many`'s reduced row).
    #[inline(always)]
    fn inverse_at(&self, a: &At, s: f32) -> f32 {
        let n = self.c.u_intervals;
        let (j, t) = split_interval(s, self.c.u_last_interval_f);
        cubic(patch_row(self.inverse, a.row * n + j, a.t), t)
    }

    /// The radial lanes at radius `r` ≥ 2⁻⁶³ (callers clamp below; up to 2⁶⁵ the lanes are
    /// the fitted ones, and the mask keeps any larger radius, ∞ included, in the table).
    #[inline(always)]
    fn radial_at(lut: &[[Cubic; 4]; RADIAL_LEN], r: f32) -> Vec4 {
        let b = r.to_bits();
        let k = ((b >> (23 - RADIAL_SUB_BITS)) as usize)
            .wrapping_sub((RADIAL_FIRST_OCTAVE as usize) << RADIAL_SUB_BITS)
            & (RADIAL_LEN - 1);
        let t = f32::from_bits(((b << RADIAL_SUB_BITS) & 0x007f_ffff) | 0x3f80_0000) - 1.0;
        let [a, b, c, d] = &lut[k];
        v4(a) + (v4(b) + (v4(c) + v4(d) * t) * t) * t
    }

    /// Grid position along a radial row and the factor that turns the stored ŵ-density into
    /// the density per unit radius (or, with `per_area`, per unit area over 2π), at a sanitised
    /// radius (≥ 2⁻⁶³, see [`radial_at`](Self::radial_at)).
    #[inline(always)]
    fn radial_terms(&self, a: &At, r: f32, per_area: bool) -> (f32, f32) {
        let lut = if per_area {
            self.radial_area
        } else {
            self.radial
        };
        // [λA, FA, rB, GB]: its two halves summed are [λA + rB, FA + GB] in one addition.
        let p = Self::radial_at(lut, r) * Vec4::new(a.a, a.a, a.b, a.b);
        let q = p + p.zwzw();
        (q.x, q.y)
    }

    /// Effective albedo ρ_eff(α'), as [`Table::rho_eff`].
    #[inline]
    pub fn rho_eff(&self, albedo: impl Into<Albedo>) -> f32 {
        let albedo = albedo.into();
        (albedo.albedo() * self.at(albedo).rho).max(0.0)
    }

    /// The last tabulated radius r_end(α'), as [`Table::r_end`].
    #[inline]
    pub fn r_end(&self, albedo: impl Into<Albedo>) -> f32 {
        self.at(albedo.into()).r_end
    }

    /// Radial density at optical radius `r`, as [`Table::pdf`]: 0 for r < 0, r ≥ r_end, NaN.
    #[inline]
    pub fn pdf(&self, albedo: impl Into<Albedo>, r: f32) -> f32 {
        let a = self.at(albedo.into());
        let inside = (r >= self.c.r_lo) & (r < a.r_end);
        // Sanitised into the radial table (NaN → 2⁻⁶³) without waiting for r_end: the radial
        // lookup runs beside the albedo's; the answer is masked at the end (so radii beyond
        // the table's 2⁶⁵, which wrap to finite entries, need no clamp: r_end is far below).
        let r = max_or_b(r, R_LOW);
        let (s, d) = self.radial_terms(&a, r, false);
        let stored = self.profile_at(&a, s);
        // One max, on the product: the stored value is bounded (ta and s are clamped into the
        // patch) and d finite, and a negative either (a cubic's dip below 0, or a hostile
        // table's factor) reads 0, as a density must.
        select(inside, max_or_b(stored * d, 0.0), 0.0)
    }

    /// Diffuse reflectance R(r) per unit area, as [`Table::profile`] (r below 1e-6 or NaN
    /// reads 1e-6).
    #[inline]
    pub fn profile(&self, albedo: impl Into<Albedo>, r: f32) -> f32 {
        let albedo = albedo.into();
        // NaN → 1e-6 (max_or_b), +∞ stays (outside below; see `pdf`).
        let r = max_or_b(r, MIN_PROFILE_RADIUS);
        let a = self.at(albedo);
        // Not clamped at 0 on its own: the product's max (as `pdf`'s) covers it.
        let rho = albedo.albedo() * a.rho;
        let inside = r < a.r_end;
        let (s, d) = self.radial_terms(&a, r, true);
        let stored = self.profile_at(&a, s);
        select(inside, max_or_b(stored * (rho * d), 0.0), 0.0)
    }

    /// ∫₀^r pdf, as [`Table::cdf`].
    #[inline]
    pub fn cdf(&self, albedo: impl Into<Albedo>, r: f32) -> f32 {
        let a = self.at(albedo.into());
        if !(r > 0.0) {
            return 0.0;
        }
        if r >= a.r_end {
            return 1.0;
        }
        let (s, _) = self.radial_terms(&a, max_or_b(r, R_LOW), false);
        let s = min_or_b(max_or_b(s, 0.0), self.c.radius_last);
        let (j, t) = split_interval(s, self.c.radius_last_interval_f);
        let w = catmull_rom_weights(a.t);
        // Padded rows row … row + 3 are table rows row − 1 … row + 2.
        let c = blend(self.forward, j * self.c.padded + a.row, &w);
        -exp_m1(-max_or_b(cubic(c, t), 0.0))
    }

    /// The radius with cdf = `u`, as [`Table::sample`] (u clamped into [0, 1], NaN → 0).
    #[inline]
    pub fn sample(&self, albedo: impl Into<Albedo>, u: f32) -> f32 {
        let a = self.at(albedo.into());
        let (s, scale) = self.column(u);
        let g = self.inverse_at(&a, s);
        radius(g, scale, a.r_end)
    }

    /// Many radii at one albedo (a kernel, a batch of probe rays, a slice of a path tracer's
    /// wavefront): `out[i]` = [`sample`](Self::sample)`(albedo, u[i])`, bit for bit, for i
    /// below the shorter length. The albedo's patches are reduced once to one row of cubics
    /// (on the stack, rows of at most [`ROW_CAP`](crate::ROW_CAP) intervals; longer rows answer
    /// through `sample`), so each u costs its position, one cubic and a square root, four
    /// numbers at a time in SIMD registers, two such sets per step.
    pub fn sample_many(&self, albedo: impl Into<Albedo>, u: &[f32], out: &mut [f32]) {
        let albedo = albedo.into();
        let n = self.c.u_intervals;
        if n > ROW_CAP {
            for (o, &u) in out.iter_mut().zip(u) {
                *o = self.sample(albedo, u);
            }
            return;
        }
        let a = self.at(albedo);
        let mut row = [[0.0f32; 4]; ROW_CAP];
        for (j, c) in row.iter_mut().enumerate().take(n) {
            *c = patch_row(self.inverse, a.row * n + j, a.t);
        }
        // patch_in's arithmetic on the reduced row, from a column position and scale.
        let at = |(s, scale): (f32, f32)| {
            let (j, t) = split_interval(s, self.c.u_last_interval_f);
            let g = cubic(row[j & (ROW_CAP - 1)], t);
            radius(g, scale, a.r_end)
        };
        let one = |u: f32| at(self.column(u));
        // The same steps four numbers at a time in SIMD registers (glam's Vec4), only the two
        // table reads per number; the cubics read are transposed so that each coefficient is
        // one register.
        // Two independent sets of four per step: each set's chain (two dependent reads, the
        // square root) then overlaps the other's (29.3× → 34.3× the peer; one set per step,
        // or four in a loop, measured 28.7–29.4×).
        by_two_fours(u, out, |u| self.sample4(&row, a.r_end, u), one);
    }

    /// [`sample`](Self::sample) of four numbers on a reduced row (see
    /// `sample_many`): lane for lane the operations of `column`, `split_interval`, `cubic` and
    /// `radius`, so the same bits.
    #[inline(always)]
    fn sample4(&self, row: &[Cubic; ROW_CAP], r_end: f32, u: Vec4) -> Vec4 {
        // u_side: min and max as minps/maxps are min_or_b/max_or_b lane for lane.
        let high = u.cmpgt(Vec4::splat(0.5)).bitmask();
        let x = u.min(Vec4::ONE - u).max(Vec4::ZERO);
        let b = x.to_array().map(f32::to_bits);
        let first = |l: usize| usize::from(high & (1 << l) != 0) * WARP_LEN;
        let c: [Cubic; 4] = core::array::from_fn(|l| self.u_warp[bit_warp::index(first(l), b[l])]);
        let t = Vec4::from_array(b.map(bit_warp::fraction));
        let [p, q, rr, w] = transpose(c);
        let s = (p + t * q) + (t * t) * (rr + t * w);
        // column_of.
        let s = s.max(Vec4::ZERO).min(Vec4::splat(self.c.u_last));
        let nu = s * self.c.inv_u_last;
        let power = Vec4::select(s.cmpge(Vec4::ONE), Vec4::ONE, s * s);
        let order = if self.c.order_one { Vec4::ONE } else { nu * nu };
        let scale = (power * order) * (1.0 / INVERSE_SCALE);
        let s = s.max(Vec4::ONE);
        // split_interval (s ≤ N_u − 1, clamped above). (n ≤ ROW_CAP, a power of two: the
        // mask changes nothing but drops a bounds check.)
        let (j, t) = split_interval4(s, self.c.u_last_interval_f);
        let [p, q, rr, w] = transpose(j.map(|j| row[j & (ROW_CAP - 1)]));
        let g = (p + t * q) + (t * t) * (rr + t * w);
        let z = (g * scale).max(Vec4::ZERO).min(Vec4::ONE);
        Vec4::from_array(z.to_array().map(sqrt)) * r_end
    }

    /// The inverse-CDF grid position max(s, 1), s = ν (N_u − 1), of `u` (clamped into [0, 1],
    /// NaN → 0; from the bits of u for u ≤ ½, of 1 − u above), and the factor that turns the
    /// grid's value there into (r/r_end)²: as `Table::sample`, the first interval is the power
    /// law G(1)·s², the grid holds Y/ν² for origin order 0, and Y is scaled by 2¹⁵. The factor
    /// depends on u alone, so it is ready before the grid value is.
    #[inline(always)]
    fn column(&self, u: f32) -> (f32, f32) {
        let (first, x) = u_side(u);
        self.column_of(bit_warp::eval_at(self.u_warp, first, x))
    }

    /// [`column`](Self::column) from the fitted position s (before clamping).
    #[inline(always)]
    fn column_of(&self, s: f32) -> (f32, f32) {
        let s = min_or_b(max_or_b(s, 0.0), self.c.u_last);
        let nu = s * self.c.inv_u_last;
        let power = select(s >= 1.0, 1.0, s * s);
        let order = select(self.c.order_one, 1.0, nu * nu);
        (max_or_b(s, 1.0), (power * order) * (1.0 / INVERSE_SCALE))
    }

    /// The radius holding fraction `q` of the energy, as [`Table::r_max`].
    #[inline]
    pub fn r_max(&self, albedo: impl Into<Albedo>, q: f32) -> f32 {
        let albedo = albedo.into();
        if q == R_MAX_QUANTILE {
            self.at(albedo).r_end * self.c.inv_tail_factor
        } else {
            self.sample(albedo, q)
        }
    }

    /// The albedo whose ρ_eff is `rho`, as [`Table::albedo_for_rho_eff`].
    #[inline]
    pub fn albedo_for_rho_eff(&self, rho: f32) -> Albedo {
        invert_rho_eff(rho, self.c.inv_rho_max, self.c.rho_last, |s| {
            let j = floor_index(s).min(self.c.rho_intervals - 1);
            let c = self.inverse_albedo.get(j).copied().unwrap_or_default();
            cubic(c, s - j as f32)
        })
    }

    /// The albedo whose ρ_eff is `rho`, as [`Table::albedo_from_rho_eff`].
    #[inline]
    pub fn albedo_from_rho_eff(&self, rho: f32) -> f32 {
        self.albedo_for_rho_eff(rho).albedo()
    }

    /// [`sample`](Self::sample) over slices: `out[i] = sample(albedo[i], u[i])` for i below the
    /// shortest length (the rest of `out` is left as is).
    pub fn sample_into(&self, albedo: &[f32], u: &[f32], out: &mut [f32]) {
        for ((o, &a), &u) in out.iter_mut().zip(albedo).zip(u) {
            *o = self.sample(a, u);
        }
    }

    /// [`pdf`](Self::pdf) over slices: `out[i] = pdf(albedo[i], r[i])`.
    pub fn pdf_into(&self, albedo: &[f32], r: &[f32], out: &mut [f32]) {
        for ((o, &a), &r) in out.iter_mut().zip(albedo).zip(r) {
            *o = self.pdf(a, r);
        }
    }

    /// [`profile`](Self::profile) over slices: `out[i] = profile(albedo[i], r[i])`.
    pub fn profile_into(&self, albedo: &[f32], r: &[f32], out: &mut [f32]) {
        for ((o, &a), &r) in out.iter_mut().zip(albedo).zip(r) {
            *o = self.profile(a, r);
        }
    }
}

/// The u warp's side (its first cubic) and x for random number `u`: u below ½, 1 − u above
/// (exact in f32), so each keeps its relative precision. The smaller of the two is that
/// choice without a select (LLVM made one a branch); u beyond [0, 1] gives a negative x and
/// NaN a NaN one, both read as x = 0 (u = 0 or 1).
#[inline(always)]
fn u_side(u: f32) -> (usize, f32) {
    let high = u > 0.5;
    (
        usize::from(high) * WARP_LEN,
        max_or_b(min_or_b(u, 1.0 - u), 0.0),
    )
}

/// The radius from the inverse-CDF cubic's value `g` and the factor of
/// [`column`](PreparedTable::column): r_end·√(clamp(g·scale, 0, 1)).
#[inline(always)]
fn radius(g: f32, scale: f32, r_end: f32) -> f32 {
    sqrt(min_or_b(max_or_b(g * scale, 0.0), 1.0)) * r_end
}

/// a + t(b + t(c + t d)).
#[inline(always)]
fn cubic([a, b, c, d]: Cubic, t: f32) -> f32 {
    (a + t * b) + (t * t) * (c + t * d)
}

/// The cubic along the grid of patch `index` at albedo fraction `ta` (the sample's and
/// `sample_many`'s reduced row): the patch's four coefficient vectors in Horner form (one
/// 4-wide multiply-add each); a patch beyond the grid (never for a storage built by `new`)
/// reads zeros.
#[inline(always)]
fn patch_row(grid: &[[Cubic; 4]], index: usize, ta: f32) -> Cubic {
    match grid.get(index) {
        Some([c0, c1, c2, c3]) => (v4(c0) + (v4(c1) + (v4(c2) + v4(c3) * ta) * ta) * ta).to_array(),
        _ => {
            cold_path();
            [0.0; 4]
        }
    }
}

/// Patch `index` at albedo fraction `ta` and grid fraction `tb` (for the radial queries, whose
/// chain runs through the patch read): Estrin's scheme in ta, then the dot product with
/// [1, tb, tb², tb³], whose powers are ready before the patch is (the chain after the read is
/// two multiply-adds and a pairwise sum, against Horner's three and a cubic of the lanes); a
/// patch beyond the grid reads 0.
#[inline(always)]
fn patch_value(grid: &[[Cubic; 4]], index: usize, ta: f32, tb: f32) -> f32 {
    let Some([c0, c1, c2, c3]) = grid.get(index) else {
        cold_path();
        return 0.0;
    };
    let (t, t2) = (Vec4::splat(ta), Vec4::splat(ta * ta));
    let v = (v4(c0) + v4(c1) * t) + (v4(c2) + v4(c3) * t) * t2;
    let tb2 = tb * tb;
    let h = v * Vec4::new(1.0, tb, tb2, tb2 * tb);
    let h = h + h.zwzw();
    h.x + h.y
}

/// A stored cubic as one SIMD register (glam's Vec4: SSE2/NEON/simd128 where the target has
/// it), so that four lanes run as one operation (LLVM split plain arrays into 1 + 2 lanes).
#[inline(always)]
fn v4(c: &Cubic) -> Vec4 {
    Vec4::from_array(*c)
}

/// Fills the albedo entries (see `PreparedTable::albedo`): `position(side, x)` is the exact
/// albedo position of bit argument x on side 0 (x = 1 − α') or 1 (x = α'), `row(i, s)` the
/// exact lanes [A, B, r_end, ρ_eff/α'] of interval i's cubics at position s, `last` the last
/// albedo interval.
fn fit_albedo(
    out: &mut [Cubic],
    position: &dyn Fn(usize, f64) -> f64,
    row: &dyn Fn(usize, f64) -> [f64; 4],
    last: usize,
) {
    let per = 1usize << ALBEDO_SUB_BITS;
    for (k, e) in out
        .chunks_exact_mut(ALBEDO_ENTRY)
        .enumerate()
        .take(2 * ALBEDO_SIDE)
    {
        let (side, o, j) = (k / ALBEDO_SIDE, (k % ALBEDO_SIDE) / per, k % per);
        let s_of = |t: f64| position(side, bit_warp::x_of_in::<ALBEDO_SUB_BITS>(o, j, t));
        // The interval of the midpoint serves the whole bit interval.
        let i = (libm::floor(s_of(0.5)).max(0.0) as usize).min(last);
        // The five lanes at the Chebyshev points of degree 2, each evaluated once.
        let at: [[f64; 5]; 3] = CHEBYSHEV_3.map(|t| {
            let s = s_of(t);
            let [a, b, r_end, rho] = row(i, s);
            [s - i as f64, a, b, r_end, rho]
        });
        let fits: [[f64; 3]; 5] = core::array::from_fn(|q| {
            quadratic_through(at.map(|v| v[q])).map(|c| {
                if c.is_finite() {
                    c.clamp(-1e30, 1e30)
                } else {
                    0.0
                }
            })
        });
        for q in 0..3 {
            e[q] = core::array::from_fn(|l| fits[l][q] as f32);
        }
        e[3] = [
            fits[4][0] as f32,
            fits[4][1] as f32,
            fits[4][2] as f32,
            f32::from_bits(i as u32),
        ];
    }
}

/// (N_a + 2, N_r, N_u, N_ρ).
fn dims(h: &Header) -> (usize, usize, usize, usize) {
    (
        usize::from(h.n_albedo) + 2,
        usize::from(h.n_radius),
        usize::from(h.n_u),
        usize::from(h.n_rho),
    )
}

/// Node `j` of a row of `n` nodes, with the quadratic end ghosts at j = −1 and j = n.
fn row_node(node: &dyn Fn(usize) -> f32, n: usize, j: isize) -> f32 {
    if j < 0 {
        end_ghost(node(0), node(1), node(2))
    } else if j as usize >= n {
        end_ghost(node(n - 1), node(n - 2), node(n - 3))
    } else {
        node(j as usize)
    }
}

/// The n − 1 interval cubics of the Catmull-Rom interpolation through `node(0..n)` with the
/// table's quadratic end ghosts, handed to `put(interval, cubic)`.
fn fill_intervals(node: &dyn Fn(usize) -> f32, n: usize, put: &mut dyn FnMut(usize, Cubic)) {
    let v = |j: isize| row_node(node, n, j);
    for j in 0..n - 1 {
        let i = j as isize;
        put(j, interval_cubic(v(i - 1), v(i), v(i + 1), v(i + 2)));
    }
}

/// [`interval_cubic`] in f64.
fn interval_cubic_f64(p0: f64, p1: f64, p2: f64, p3: f64) -> [f64; 4] {
    [
        p1,
        0.5 * (p2 - p0),
        0.5 * (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3),
        0.5 * (-p0 + 3.0 * p1 - 3.0 * p2 + p3),
    ]
}

/// The three Chebyshev points of [0, 1], ½(1 − cos((2k + 1)π/6)).
const CHEBYSHEV_3: [f64; 3] = [0.066_987_298_107_780_68, 0.5, 0.933_012_701_892_219_3];

/// Power-basis coefficients (constant first) of the quadratic through `values` at
/// [`CHEBYSHEV_3`] (Newton's divided differences).
fn quadratic_through([v0, v1, v2]: [f64; 3]) -> [f64; 3] {
    let [x0, x1, x2] = CHEBYSHEV_3;
    let d01 = (v1 - v0) / (x1 - x0);
    let d12 = (v2 - v1) / (x2 - x1);
    let c2 = (d12 - d01) / (x2 - x0);
    // v0 + d01 (t − x0) + c2 (t − x0)(t − x1), multiplied out.
    let c1 = d01 - c2 * (x0 + x1);
    let c0 = v0 - d01 * x0 + c2 * x0 * x1;
    [c0, c1, c2]
}

/// A radial table of a header (`per_area`: F and G over 2πr): entry k covers
/// r ∈ 2^(o − 127) · [1 + j/16, 1 + (j + 1)/16], o = 64 + k/16, j = k mod 16; each lane the
/// cubic through the exact f64 function at t = 0, ⅓, ⅔, 1, stored coefficient-major.
fn fit_radial(h: &Header, out: &mut [Cubic], per_area: bool) {
    let (r0, r1) = (f64::from(h.radius_warp.r0), f64::from(h.origin_scale));
    let last = f64::from(h.n_radius) - 1.0;
    let order_one = h.origin_order == 1;
    let per = 1usize << RADIAL_SUB_BITS;
    let lanes = |r: f64| -> [f64; 4] {
        let g = if order_one { r } else { r + r0 } / (r + r1);
        let h = if per_area {
            1.0 / (2.0 * core::f64::consts::PI * r)
        } else {
            1.0
        };
        [
            plog2_f64(1.0 + r / r0),
            g * plog2_derivative_f64(1.0 + r / r0) / (r0 * last) * h,
            r,
            g / last * h,
        ]
    };
    for k in 0..RADIAL_LEN {
        let (o, j) = (RADIAL_FIRST_OCTAVE as usize + k / per, k % per);
        let r_of = |t: f64| libm::exp2(o as f64 - 127.0) * (1.0 + (j as f64 + t) / per as f64);
        let v = [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0].map(|t| lanes(r_of(t)));
        let c: [Cubic; 4] =
            core::array::from_fn(|q| cubic_through_thirds([v[0][q], v[1][q], v[2][q], v[3][q]]));
        for (e, slot) in out[4 * k..4 * k + 4].iter_mut().enumerate() {
            *slot = core::array::from_fn(|q| c[q][e]);
        }
    }
}

/// Σₖ w[k] · grid[first + k], componentwise (four 4-wide multiply-adds); a run beyond the
/// grid (never for a storage built by `new`) reads zeros.
#[inline(always)]
fn blend(grid: &[Cubic], first: usize, w: &[f32; 4]) -> Cubic {
    match grid.get(first..first + 4) {
        Some(&[r0, r1, r2, r3]) => {
            core::array::from_fn(|q| (w[0] * r0[q] + w[1] * r1[q]) + (w[2] * r2[q] + w[3] * r3[q]))
        }
        _ => [0.0; 4],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quadratic_through_reproduces_a_quadratic() {
        for [a, b, c] in [
            [1.0, -2.0, 0.5],
            [3e-7, 1e5, -4.0],
            [0.0, 0.0, 1.0],
            [-7.0, 0.0, 0.0],
        ] {
            let f = |t: f64| a + b * t + c * t * t;
            let q = quadratic_through(CHEBYSHEV_3.map(f));
            let scale = 1e-13 * (a.abs() + b.abs() + c.abs());
            for (got, want) in q.into_iter().zip([a, b, c]) {
                assert!((got - want).abs() <= scale, "{q:?} vs {:?}", [a, b, c]);
            }
        }
    }

    #[test]
    fn chebyshev_3_are_the_chebyshev_points() {
        for (k, x) in CHEBYSHEV_3.into_iter().enumerate() {
            let want = 0.5 * (1.0 - libm::cos((2 * k + 1) as f64 * core::f64::consts::PI / 6.0));
            assert!((x - want).abs() < 1e-15, "{k}: {x} vs {want}");
        }
    }
}
