//! A table decoded once into f32 cubics, for queries at a free albedo per call (textured
//! materials, volumetric paths, anything that cannot build a [`Material`](crate::Material)).
//!
//! [`Table`] reads its f16 bytes in place: every query computes Catmull-Rom weights along the
//! albedo axis with branches for the end intervals, then, for each of four rows, a second set of
//! weights along the row and four f16 decodes: ~750 instructions for one `sample`, most of
//! them the same on every call. [`PreparedTable`] does that work once, into storage the caller
//! owns (no allocation here):
//!
//! - every row's Catmull-Rom interpolation along the radius (or u) is stored as per-interval
//!   polynomial coefficients [a, b, c, d] in f32, the table's quadratic end ghosts folded in, so
//!   a row costs one 16-byte load and no weights;
//! - one ghost row is stored at each end of the albedo axis (the quadratic extrapolation the
//!   table folds into its end weights, p₋₁ = 3p₀ − 3p₁ + p₂, which is linear and so applies
//!   to coefficients as well), so the albedo weights are plain Catmull-Rom, without branches;
//! - a query blends the four rows' coefficient vectors with those weights (four 4-wide
//!   multiply-adds) and evaluates one cubic;
//! - the inverse of ρ_eff is stored the same way.
//!
//! The arithmetic is the table's up to the order of rounding, so every query agrees with
//! [`Table`]'s to a few f32 ulps of the values it blends (tested over random and edge inputs on
//! every default table, `tests/tests/prepared.rs`): the table's accuracy figures hold for it.
//!
//! Size: [`PreparedTable::storage_len`] cubics of 16 bytes, about 230 KiB for the default
//! 62 × 80 × 72 grid.

use crate::Albedo;
use crate::axis::UAxis;
use crate::bit_warp::{self, WARP_LEN};
use crate::channel::ROW_CAP;
use crate::format::{Header, ROW_FIELDS};
use crate::interp::{catmull_rom_weights, end_ghost, interval_cubic};
use crate::material::LANES;
use crate::math::{clamp_or, exp, exp_m1, floor_index, select, sqrt};
use crate::math::{max_or_b, min_or_b};
use crate::table::{INVERSE_SCALE, MIN_PROFILE_RADIUS, R_MAX_QUANTILE, Table};
use core::f32::consts::PI;

/// Coefficients [a, b, c, d] of a + t(b + t(c + t d)) on one interval, or one row record.
pub type Cubic = [f32; 4];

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

/// A [`Table`] decoded into f32 per-interval cubics held in caller-owned storage: the same
/// queries, several times faster, at any albedo per call (see the module docs).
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
    /// Padded rows: [ln r_end, ρ_eff/α', 1/w(r_end), 0], ghost rows at both ends.
    rows: &'s [Cubic],
    /// (N_r − 1) intervals × padded rows, interval-major: the four rows one query blends are
    /// adjacent (one bounds check, one or two cache lines).
    profile: &'s [Cubic],
    forward: &'s [Cubic],
    /// (N_u − 1) intervals × padded rows.
    inverse: &'s [Cubic],
    /// N_ρ − 1 intervals of √(1 − α') over σ = √(ρ/ρ_max).
    inverse_albedo: &'s [Cubic],
    /// Row position on the bits of 1 − α' (up to ½), then of α'.
    albedo_warp: &'s [Cubic],
    /// Column position s(u) on the bits of u (u ≤ ½), then of 1 − u (u > ½).
    u_warp: &'s [Cubic],
    c: Consts,
}

/// Header values in the form the queries use them.
#[derive(Clone, Copy, Debug)]
struct Consts {
    /// N_a + 2 (rows per interval in the grids).
    padded: usize,
    albedo_last: f32,
    albedo_last_interval: usize,
    radius_last: f32,
    radius_intervals: usize,
    u_last: f32,
    u_intervals: usize,
    inv_u_last: f32,
    rho_last: f32,
    rho_intervals: usize,
    inv_rho_max: f32,
    inv_tail_factor: f32,
    inv_r0: f32,
    r0: f32,
    r1: f32,
    k: f32,
    order_one: bool,
}

/// Per-albedo values every query needs first.
#[derive(Clone, Copy, Debug)]
struct At {
    /// First padded row and the four Catmull-Rom weights.
    row: usize,
    w: [f32; 4],
    /// Blended [ln r_end, ρ_eff/α', 1/w(r_end)].
    ln_r_end: f32,
    rho: f32,
    inv_w_end: f32,
}

impl Table<'_> {
    /// Decodes this table into `storage` (at least [`PreparedTable::storage_len`] cubics; the
    /// rest is left as is) and returns the [`PreparedTable`] reading it. Cost: one pass over
    /// the table (about 50 µs for a default table).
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
    /// Cubics a prepared `table` needs: (N_a + 2)(2N_r + N_u − 2) + N_ρ − 1 + 4 · 1024.
    pub fn storage_len(table: &Table<'_>) -> usize {
        let h = table.header();
        let (rows, r, u, rho) = dims(h);
        rows * (1 + 2 * (r - 1) + (u - 1)) + (rho - 1) + 4 * WARP_LEN
    }

    fn new(table: &Table<'_>, storage: &'s mut [Cubic]) -> Result<Self, StorageTooSmall> {
        let needed = Self::storage_len(table);
        if storage.len() < needed {
            return Err(StorageTooSmall {
                needed,
                found: storage.len(),
            });
        }
        let h = *table.header();
        let (padded, nr, nu, nrho) = dims(&h);
        let na = padded - 2;
        let (rows, rest) = storage.split_at_mut(padded);
        let (profile, rest) = rest.split_at_mut(padded * (nr - 1));
        let (forward, rest) = rest.split_at_mut(padded * (nr - 1));
        let (inverse, rest) = rest.split_at_mut(padded * (nu - 1));
        let (inverse_albedo, rest) = rest.split_at_mut(nrho - 1);
        let (albedo_warp, rest) = rest.split_at_mut(2 * WARP_LEN);
        let u_warp = &mut rest[..2 * WARP_LEN];

        // Padded row p is table row p − 1; rows −1 and N_a are the quadratic ghosts.
        let ghost = |f: &dyn Fn(usize) -> f32, p: usize| -> f32 {
            match p {
                0 => end_ghost(f(0), f(1), f(2)),
                p if p == na + 1 => end_ghost(f(na - 1), f(na - 2), f(na - 3)),
                p => f(p - 1),
            }
        };
        let record = |row: usize, field: usize| table.row_field(row * ROW_FIELDS + field);
        for (p, out) in rows.iter_mut().enumerate() {
            *out = [
                ghost(&|i| record(i, 0), p),
                ghost(&|i| record(i, 2), p),
                ghost(&|i| record(i, 4), p),
                0.0,
            ];
        }
        for (grid, out, n) in [
            (0, &mut *profile, nr),
            (1, &mut *forward, nr),
            (2, &mut *inverse, nu),
        ] {
            for p in 0..padded {
                let node = |j: usize| ghost(&|i| table.grid_value(grid, i, j), p);
                fill_intervals(&node, n, &mut |j, c| out[j * padded + p] = c);
            }
        }
        fill_intervals(&|j| table.inverse_albedo_value(j), nrho, &mut |j, c| {
            inverse_albedo[j] = c;
        });
        // Positions in node units, fitted to the exact (f64) warps the baker placed nodes with.
        let axis = h.albedo_axis;
        let rows_last = (na - 1) as f64;
        // Two-sided, as for u: octaves of 1 − α' up to ½, then of α' (where the b term,
        // logarithmic in α', is steep).
        let (low, high) = albedo_warp.split_at_mut(WARP_LEN);
        bit_warp::fit(|a| axis.coord_f64(a.min(0.75)) * rows_last, low);
        bit_warp::fit(|x| axis.coord_f64(1.0 - x.min(0.75)) * rows_last, high);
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

        let c = Consts {
            padded,
            albedo_last: (na - 1) as f32,
            albedo_last_interval: na - 2,
            radius_last: (nr - 1) as f32,
            radius_intervals: nr - 1,
            u_last: (nu - 1) as f32,
            u_intervals: nu - 1,
            inv_u_last: 1.0 / (nu - 1) as f32,
            rho_last: (nrho - 1) as f32,
            rho_intervals: nrho - 1,
            inv_rho_max: 1.0 / h.rho_max,
            inv_tail_factor: 1.0 / h.tail_factor,
            inv_r0: 1.0 / h.radius_warp.r0,
            r0: h.radius_warp.r0,
            r1: h.origin_scale,
            k: h.radius_warp.k,
            order_one: h.origin_order == 1,
        };
        Ok(PreparedTable {
            header: h,
            rows,
            profile,
            forward,
            inverse,
            inverse_albedo,
            albedo_warp,
            u_warp,
            c,
        })
    }

    /// The header of the table this was prepared from.
    pub fn header(&self) -> &Header {
        &self.header
    }

    /// Row position, weights and row constants at `albedo` (the table's `row_params`).
    #[inline(always)]
    fn at(&self, albedo: Albedo) -> At {
        // 1 − α' up to ½, α' above (both exact, in [0, 1]: Albedo sanitises).
        let high = albedo.absorption() > 0.5;
        let x = select(high, albedo.albedo(), albedo.absorption());
        let warp = &self.albedo_warp[usize::from(high) * WARP_LEN..];
        let s = min_or_b(max_or_b(bit_warp::eval(warp, x), 0.0), self.c.albedo_last);
        let i = floor_index(s).min(self.c.albedo_last_interval);
        let w = catmull_rom_weights(s - i as f32);
        // Table row i − 1 is padded row i.
        let r = blend(self.rows, i, &w);
        At {
            row: i,
            w,
            ln_r_end: r[0],
            rho: r[1],
            inv_w_end: r[2],
        }
    }

    /// Value of `grid` (rows of `intervals` cubics) at position `s` along the row, blended
    /// across the four rows of `a`.
    #[inline(always)]
    fn grid_at(&self, grid: &[Cubic], intervals: usize, last: f32, a: &At, s: f32) -> f32 {
        let s = min_or_b(max_or_b(s, 0.0), last);
        let j = floor_index(s).min(intervals - 1);
        let t = s - j as f32;
        let [p, q, r, u] = blend(grid, j * self.c.padded + a.row, &a.w);
        (p + t * q) + (t * t) * (r + t * u)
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
        exp(self.at(albedo.into()).ln_r_end)
    }

    /// Radial density at optical radius `r`, as [`Table::pdf`]: 0 for r < 0, r ≥ r_end, NaN.
    #[inline]
    pub fn pdf(&self, albedo: impl Into<Albedo>, r: f32) -> f32 {
        self.pdf_at(&self.at(albedo.into()), r)
    }

    #[inline(always)]
    fn pdf_at(&self, a: &At, r: f32) -> f32 {
        let r_end = exp(a.ln_r_end);
        // One division instead of a second exp (r_end ∈ [e^−10, e^20]: no overflow); within
        // a few ulps of the table's exp(−ln r_end).
        let inv_r_end = 1.0 / r_end;
        let inside = (r >= 0.0) & (r < r_end);
        // Sanitised so the arithmetic stays finite; the answer is masked at the end.
        let r = select(inside, r, 0.0);
        let (w, dw) = crate::table::radial(r, self.c.inv_r0, self.c.k, inv_r_end, a.inv_w_end);
        let stored = self
            .grid_at(
                self.profile,
                self.c.radius_intervals,
                self.c.radius_last,
                a,
                w * self.c.radius_last,
            )
            .max(0.0);
        let num = select(self.c.order_one, r, r + self.c.r0);
        select(inside, (stored * num / (r + self.c.r1) * dw).max(0.0), 0.0)
    }

    /// Diffuse reflectance R(r) per unit area, as [`Table::profile`].
    #[inline]
    pub fn profile(&self, albedo: impl Into<Albedo>, r: f32) -> f32 {
        let albedo = albedo.into();
        let r = clamp_or(r, MIN_PROFILE_RADIUS, f32::INFINITY, MIN_PROFILE_RADIUS);
        let a = self.at(albedo);
        (albedo.albedo() * a.rho).max(0.0) * self.pdf_at(&a, r) / (2.0 * PI * r)
    }

    /// ∫₀^r pdf, as [`Table::cdf`].
    #[inline]
    pub fn cdf(&self, albedo: impl Into<Albedo>, r: f32) -> f32 {
        let a = self.at(albedo.into());
        let r_end = exp(a.ln_r_end);
        if !(r > 0.0) {
            return 0.0;
        }
        if r >= r_end {
            return 1.0;
        }
        let (w, _) = crate::table::radial(r, self.c.inv_r0, self.c.k, 1.0 / r_end, a.inv_w_end);
        let t = self
            .grid_at(
                self.forward,
                self.c.radius_intervals,
                self.c.radius_last,
                &a,
                w * self.c.radius_last,
            )
            .max(0.0);
        -exp_m1(-t)
    }

    /// The radius with cdf = `u`, as [`Table::sample`] (u clamped into [0, 1], NaN → 0).
    #[inline]
    pub fn sample(&self, albedo: impl Into<Albedo>, u: f32) -> f32 {
        let a = self.at(albedo.into());
        let (s, nu2) = self.column(u);
        // The table's first interval is the power law G(1)·s² (see Table::sample); without a
        // branch, which random u would mispredict.
        let g = self.grid_at(
            self.inverse,
            self.c.u_intervals,
            self.c.u_last,
            &a,
            s.max(1.0),
        );
        self.radius(g, s, nu2, exp(a.ln_r_end))
    }

    /// Many radii at one albedo (a kernel, a batch of probe rays, a slice of a path tracer's
    /// wavefront): `out[i]` = [`sample`](Self::sample)`(albedo, u[i])`, bit for bit, for i
    /// below the shorter length. The albedo's four rows are blended once into one row of
    /// cubics (on the stack, rows of at most [`ROW_CAP`](crate::ROW_CAP) intervals; longer
    /// rows answer through `sample`), so each u costs its position, one cubic and a square root.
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
        let r_end = exp(a.ln_r_end);
        let mut row = [[0.0f32; 4]; ROW_CAP];
        for (j, c) in row.iter_mut().enumerate().take(n) {
            *c = blend(self.inverse, j * self.c.padded + a.row, &a.w);
        }
        // grid_at's arithmetic on the pre-blended row, from a column position and ν².
        let at = |(s, nu2): (f32, f32)| {
            let sc = min_or_b(max_or_b(s.max(1.0), 0.0), self.c.u_last);
            let j = floor_index(sc).min(n - 1);
            let t = sc - j as f32;
            let [p, q, r, w] = row[j.min(ROW_CAP - 1)];
            let g = (p + t * q) + (t * t) * (r + t * w);
            self.radius(g, s, nu2, r_end)
        };
        let one = |u: f32| at(self.column(u));
        // The positions first, across LANES numbers (SIMD where the target has it).
        let lanes = |u: &[f32; LANES]| u.map(|u| self.column(u)).map(at);
        crate::material::many(u, out, lanes, one);
    }

    /// Inverse-CDF column position s = ν (N_u − 1) and ν² of `u` (clamped into [0, 1], NaN →
    /// 0), from the bits of u (u ≤ ½) or of 1 − u.
    #[inline(always)]
    fn column(&self, u: f32) -> (f32, f32) {
        // NaN → 0 (max_or_b), then into [0, 1].
        let u = min_or_b(max_or_b(u, 0.0), 1.0);
        let high = u > 0.5;
        // u below ½, 1 − u above (exact in f32): each keeps its relative precision.
        let x = select(high, 1.0 - u, u);
        let warp = &self.u_warp[usize::from(high) * WARP_LEN..];
        let s = min_or_b(max_or_b(bit_warp::eval(warp, x), 0.0), self.c.u_last);
        let nu = s * self.c.inv_u_last;
        (s, nu * nu)
    }

    /// The radius from the inverse-CDF cubic's value `g` at max(s, 1), as `Table::sample`.
    #[inline(always)]
    fn radius(&self, g: f32, s: f32, nu2: f32, r_end: f32) -> f32 {
        let stored = select(s >= 1.0, g, g * (s * s));
        let y = select(self.c.order_one, stored, stored * nu2);
        sqrt(y.clamp(0.0, INVERSE_SCALE) * (1.0 / INVERSE_SCALE)) * r_end
    }

    /// The radius holding fraction `q` of the energy, as [`Table::r_max`].
    #[inline]
    pub fn r_max(&self, albedo: impl Into<Albedo>, q: f32) -> f32 {
        let albedo = albedo.into();
        if q == R_MAX_QUANTILE {
            exp(self.at(albedo).ln_r_end) * self.c.inv_tail_factor
        } else {
            self.sample(albedo, q)
        }
    }

    /// The albedo whose ρ_eff is `rho`, as [`Table::albedo_for_rho_eff`].
    #[inline]
    pub fn albedo_for_rho_eff(&self, rho: f32) -> Albedo {
        if !(rho > 0.0) {
            return Albedo::ZERO;
        }
        let s = sqrt(rho * self.c.inv_rho_max) * self.c.rho_last;
        if !(s < self.c.rho_last) {
            return Albedo::ONE;
        }
        let j = floor_index(s).min(self.c.rho_intervals - 1);
        let t = s - j as f32;
        let [p, q, r, u] = self.inverse_albedo.get(j).copied().unwrap_or_default();
        let y = ((p + t * q) + (t * t) * (r + t * u)).clamp(0.0, 1.0);
        Albedo::from_absorption(y * y)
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

/// (N_a + 2, N_r, N_u, N_ρ).
fn dims(h: &Header) -> (usize, usize, usize, usize) {
    (
        usize::from(h.n_albedo) + 2,
        usize::from(h.n_radius),
        usize::from(h.n_u),
        usize::from(h.n_rho),
    )
}

/// The n − 1 interval cubics of the Catmull-Rom interpolation through `node(0..n)` with the
/// table's quadratic end ghosts, handed to `put(interval, cubic)`.
fn fill_intervals(node: &dyn Fn(usize) -> f32, n: usize, put: &mut dyn FnMut(usize, Cubic)) {
    let v = |j: isize| -> f32 {
        if j < 0 {
            end_ghost(node(0), node(1), node(2))
        } else if j as usize >= n {
            end_ghost(node(n - 1), node(n - 2), node(n - 3))
        } else {
            node(j as usize)
        }
    };
    for j in 0..n - 1 {
        let i = j as isize;
        put(j, interval_cubic(v(i - 1), v(i), v(i + 1), v(i + 2)));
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
