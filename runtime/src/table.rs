//! One baked table and its queries, all in optical units (radius × σ't).

use crate::Albedo;
use crate::axis::UAxis;
use crate::axis::plog2_with_derivative;
use crate::channel::{CubicRow, ROW_CAP};
use crate::encoding::{decode_forward, decode_inverse, decode_profile};
use crate::format::{self, FormatError, Header, Precision, ROW_FIELDS};
use crate::interp::{F32s, Grid, taps_on};
use crate::math::{clamp_or, exp, sqrt};
use core::f32::consts::PI;

/// Smallest radius `profile` evaluates at (its value at r = 0 is the value here: finite for
/// the dipoles, large for the 1/r models).
pub const MIN_PROFILE_RADIUS: f32 = 1e-6;

/// The inverse-CDF grid stores `INVERSE_SCALE · (r / r_end)²` (over ν² for origin order 0; a
/// power of two, so exact in f16).
pub const INVERSE_SCALE: f32 = 32768.0;

/// The energy fraction whose radius every row stores ([`Table::r_max`] reads it directly).
pub const R_MAX_QUANTILE: f32 = R_MAX_QUANTILE_F64 as f32;

/// [`R_MAX_QUANTILE`] as the generator's f64 models take it (exactly 0.999, not the f32 value
/// widened): the baker stores r_max(α', `R_MAX_QUANTILE_F64`) in every row record.
pub const R_MAX_QUANTILE_F64: f64 = 0.999;

/// Bounds on stored values (FORMAT.md, "Validation"): ln r_end ∈ [−10, 20] (r_end from 4.5e-5
/// to 4.9e8 mean free paths; the default tables span 0.6–11).
const LN_R_END_MIN: f32 = -10.0;
const LN_R_END_MAX: f32 = 20.0;
/// T = −ln(1 − cdf) is capped at 80 by the baker.
const T_MAX: f32 = 80.0;
/// 1/w(r_end) ≤ 1e4 (w(r_end) ≥ 1e-4; the default tables' w(r_end) ≥ 5).
const INV_W_END_MAX: f32 = 1e4;
/// The profile grid holds a density in ŵ ∈ [0, 1] times a factor ≤ r₁/r₀ ≤ 1e4 (default
/// tables: below 40).
const PROFILE_MAX: f32 = 1e6;
/// Y = 2¹⁵ (r/r_end)² ≤ 2¹⁵, with one f16 rounding unit of slack.
const INVERSE_MAX: f32 = INVERSE_SCALE * (1.0 + 1.0 / 512.0);

/// A validated table borrowed from its bytes.
///
/// Size: about 2.3 KB (`size_of::<Table>()`), nearly all of it the ρ_eff inverse decoded into
/// interval cubics at [`from_bytes`](Self::from_bytes) (at most [`ROW_CAP`] nodes; a table with
/// more reads its nodes in place). Everything else is read from the bytes in place.
///
/// ```
/// static BYTES: &[u8] = include_bytes!("../data/pbd-eta1.3.bssrdf");
/// let t = bssrdf_runtime::Table::from_bytes(BYTES)?;
/// let r = t.sample(0.99, 0.5); // the median radius, in mean free paths
/// assert!((t.cdf(0.99, r) - 0.5).abs() < 1e-3);
/// let weight = t.profile(0.99, r) / t.pdf(0.99, r);
/// assert!(weight.is_finite() && weight > 0.0);
/// # Ok::<(), bssrdf_runtime::FormatError>(())
/// ```
#[derive(Clone, Copy, Debug)]
pub struct Table<'a> {
    header: Header,
    rows: F32s<'a>,
    inverse_albedo: F32s<'a>,
    profile: Grid<'a>,
    forward: Grid<'a>,
    inverse: Grid<'a>,
    /// Reciprocals of header values, so the queries multiply instead of divide.
    recip: Reciprocals,
    /// `inverse_albedo` as interval cubics (N_ρ ≤ [`ROW_CAP`]; `None` above, where the queries
    /// take the Catmull-Rom taps on the nodes): one 16-byte read and a cubic instead of the
    /// weights, their end folds and four reads, which halves `albedo_for_rho_eff`.
    inverse_albedo_cubics: Option<CubicRow>,
}

/// 1/x of the header values the queries divide by (a division costs ~4× a multiply and sat on
/// every query's dependency chain).
#[derive(Clone, Copy, Debug)]
struct Reciprocals {
    /// N_a − 1, N_ρ − 1 as f32 (positions are computed in node units on every call).
    albedo_last: f32,
    /// W(α' = 1) and (N_a − 1)/span of the albedo axis: the row position is (W − w_one)·scale.
    albedo_w_one: f32,
    albedo_scale: f32,
    rho_last: f32,
    radius_last: f32,
    u_last: f32,
    rho_max: f32,
    tau_top: f32,
    tail_factor: f32,
    r0: f32,
}

/// Per-albedo quantities interpolated across rows (what every query needs first).
#[derive(Clone, Copy, Debug)]
struct RowParams {
    taps: ([usize; 4], [f32; 4]),
    r_end: f32,
    inv_r_end: f32,
    /// 1/w(r_end), interpolated across rows like the other row fields (exact at the rows).
    inv_w_end: f32,
}

impl<'a> Table<'a> {
    /// Parses and validates `bytes` (any alignment) without allocating: the payload is read in
    /// place; only the ρ_eff inverse's ≤ [`ROW_CAP`] nodes are decoded into the table's own
    /// interval cubics (the same Catmull-Rom interpolation, 2 KB).
    ///
    /// Checks, in order: length, magic, version, header fields, section offsets, total length,
    /// checksum, then every value (finite; non-negative where it must be) and the monotonicity
    /// of the CDF data. Never panics.
    ///
    /// # Errors
    ///
    /// The first check that fails, as a [`FormatError`]: [`TooShort`](FormatError::TooShort),
    /// [`BadMagic`](FormatError::BadMagic), an unsupported version, a header field out of range,
    /// [`BadLength`](FormatError::BadLength) when `bytes` is not exactly the length the header
    /// implies, [`ChecksumMismatch`](FormatError::ChecksumMismatch), then
    /// [`BadValue`](FormatError::BadValue) or [`NotMonotone`](FormatError::NotMonotone) for the
    /// payload.
    pub fn from_bytes(bytes: &'a [u8]) -> Result<Table<'a>, FormatError> {
        let header = format::parse_header(bytes)?;
        let l = header.layout();
        if bytes.len() != l.len {
            return Err(FormatError::BadLength {
                expected: l.len,
                found: bytes.len(),
            });
        }
        let stored = format::stored_checksum(bytes);
        let computed = format::checksum(bytes);
        if stored != computed {
            return Err(FormatError::ChecksumMismatch { stored, computed });
        }
        let (nr, nu) = (usize::from(header.n_radius), usize::from(header.n_u));
        let p = header.precision;
        let recip = Reciprocals {
            albedo_last: f32::from(header.n_albedo - 1),
            albedo_w_one: header.albedo_axis.w_one(),
            albedo_scale: f32::from(header.n_albedo - 1) / header.albedo_axis.w_span(),
            rho_last: f32::from(header.n_rho - 1),
            radius_last: f32::from(header.n_radius - 1),
            u_last: f32::from(header.n_u - 1),
            rho_max: 1.0 / header.rho_max,
            tau_top: 1.0 / header.tau_top,
            tail_factor: 1.0 / header.tail_factor,
            r0: 1.0 / header.radius_warp.r0,
        };
        let t = Table {
            recip,
            header,
            rows: F32s(&bytes[l.rows..l.inverse_albedo]),
            inverse_albedo: F32s(&bytes[l.inverse_albedo..l.profile]),
            profile: Grid::new(&bytes[l.profile..l.forward], nr, p),
            forward: Grid::new(&bytes[l.forward..l.inverse], nr, p),
            inverse: Grid::new(&bytes[l.inverse..l.len], nu, p),
            inverse_albedo_cubics: None,
        };
        t.validate()?;
        // After validation: the nodes are finite and in [0, 1], so the cubics are finite.
        let n = t.inverse_albedo.len();
        let inverse_albedo_cubics = (n <= ROW_CAP).then(|| {
            let mut nodes = [0.0f32; ROW_CAP];
            for (i, v) in nodes.iter_mut().enumerate().take(n) {
                *v = t.inverse_albedo.get(i);
            }
            CubicRow::from_nodes(&nodes[..n])
        });
        Ok(Table {
            inverse_albedo_cubics,
            ..t
        })
    }

    fn validate(&self) -> Result<(), FormatError> {
        let na = usize::from(self.header.n_albedo);
        for i in 0..na {
            let [ln_r_end, t_end, rho, r999, inv_w_end] =
                core::array::from_fn(|f| self.rows.get(i * ROW_FIELDS + f));
            // Physical ranges (FORMAT.md, "Validation"), so no interpolation of them can
            // overflow: r_end ∈ [e^−10, e^20] keeps k/r_end, r_end/r₀ and exp of an
            // overshooting Catmull-Rom blend finite; ρ_eff/α' ≤ 4 as ρ_max is.
            let in_range = |v: f32, lo: f32, hi: f32| v.is_finite() && v >= lo && v <= hi;
            let ok = in_range(ln_r_end, LN_R_END_MIN, LN_R_END_MAX)
                && in_range(t_end, f32::MIN_POSITIVE, T_MAX)
                && in_range(rho, 0.0, 4.0)
                && in_range(r999, 0.0, f32::MAX)
                && in_range(inv_w_end, f32::MIN_POSITIVE, INV_W_END_MAX);
            if !ok {
                return Err(FormatError::BadValue {
                    section: "rows",
                    index: i,
                });
            }
        }
        let mut prev = f32::INFINITY;
        for i in 0..self.inverse_albedo.len() {
            let x = self.inverse_albedo.get(i);
            if !(x.is_finite() && (0.0..=1.0).contains(&x)) {
                return Err(FormatError::BadValue {
                    section: "inverse_albedo",
                    index: i,
                });
            }
            if x > prev {
                return Err(FormatError::NotMonotone {
                    section: "inverse_albedo",
                    row: 0,
                });
            }
            prev = x;
        }
        // The inverse grid holds Y/ν² for origin order 0: Y itself must be monotone.
        let over_nu2 = self.header.origin_order == 0;
        for (grid, name, monotone, times_nu2) in [
            (&self.profile, "profile", false, false),
            (&self.forward, "forward", true, false),
            (&self.inverse, "inverse", true, over_nu2),
        ] {
            let cols = grid.len() / na.max(1);
            let nu_first = 1.0 / (cols.max(2) - 1) as f32;
            for row in 0..na {
                let mut prev = 0.0f32;
                for col in 0..cols {
                    let v = grid.get_checked(row * cols + col);
                    let nu = col as f32 / (cols.max(2) - 1) as f32;
                    // Upper bounds: what a normalised density, T = −ln(1 − cdf) ≤ 80 and
                    // Y ≤ 2¹⁵ can be (Y/ν² ≤ 2¹⁵/ν², counting the node at ν = 0 as the next).
                    let max = match name {
                        "profile" => PROFILE_MAX,
                        "forward" => T_MAX,
                        _ if times_nu2 => INVERSE_MAX / (nu * nu).max(nu_first * nu_first),
                        _ => INVERSE_MAX,
                    };
                    if !(v.is_finite() && v >= 0.0 && v <= max) {
                        return Err(FormatError::BadValue {
                            section: name,
                            index: row * cols + col,
                        });
                    }
                    // Y = G·ν² from rounded G may step back by a rounding unit where Y is flat
                    // (clamped at r_end in the α' = 1 tail): allow that much, no more.
                    let (y, slack) = if times_nu2 {
                        (v * nu * nu, 1.0 - 1.0 / 512.0)
                    } else {
                        (v, 1.0)
                    };
                    if monotone && y < prev * slack {
                        return Err(FormatError::NotMonotone { section: name, row });
                    }
                    prev = y;
                }
            }
        }
        Ok(())
    }

    /// The header.
    pub fn header(&self) -> &Header {
        &self.header
    }

    /// Payload precision.
    pub fn precision(&self) -> Precision {
        self.header.precision
    }

    #[inline(always)]
    fn row_taps(&self, albedo: Albedo) -> ([usize; 4], [f32; 4]) {
        let s =
            (self.header.albedo_axis.w(albedo) - self.recip.albedo_w_one) * self.recip.albedo_scale;
        let n = usize::from(self.header.n_albedo);
        // taps_on clamps the position into [0, N_a − 1].
        taps_on(s, self.recip.albedo_last, n)
    }

    #[inline(always)]
    fn row_params(&self, albedo: Albedo) -> RowParams {
        let taps = self.row_taps(albedo);
        let ln_r_end = self.rows.weighted(&taps, ROW_FIELDS, 0);
        // Two exps side by side rather than an exp then a division: they run in parallel.
        RowParams {
            taps,
            r_end: exp(ln_r_end),
            inv_r_end: exp(-ln_r_end),
            inv_w_end: self.rows.weighted(&taps, ROW_FIELDS, 4),
        }
    }

    /// Normalised radial coordinate ŵ ∈ [0, 1] of radius `r` (already sanitised, < r_end), and
    /// dŵ/dr.
    #[inline(always)]
    fn radial(&self, r: f32, p: &RowParams) -> (f32, f32) {
        radial(
            r,
            self.recip.r0,
            self.header.radius_warp.k,
            p.inv_r_end,
            p.inv_w_end,
        )
    }

    /// Effective albedo ρ_eff(α'). NaN or out-of-range albedo is clamped into [0, 1] (NaN → 0).
    pub fn rho_eff(&self, albedo: impl Into<Albedo>) -> f32 {
        let albedo = albedo.into();
        self.rho_eff_at(albedo, &self.row_taps(albedo))
    }

    #[inline(always)]
    fn rho_eff_at(&self, albedo: Albedo, taps: &([usize; 4], [f32; 4])) -> f32 {
        (albedo.albedo() * self.rows.weighted(taps, ROW_FIELDS, 2)).max(0.0)
    }

    /// Radial density of [`sample`](Self::sample) at optical radius `r`: 2πr R(r)/ρ_eff.
    ///
    /// 0 for r < 0, r ≥ r_end (the row's last radius), NaN or infinite r. Albedo as in
    /// [`rho_eff`](Self::rho_eff).
    pub fn pdf(&self, albedo: impl Into<Albedo>, r: f32) -> f32 {
        self.pdf_at(&self.row_params(albedo.into()), r)
    }

    #[inline(always)]
    fn pdf_at(&self, p: &RowParams, r: f32) -> f32 {
        if !(r >= 0.0 && r < p.r_end) {
            return 0.0;
        }
        let (w, dw) = self.radial(r, p);
        let stored = self
            .profile
            .bicubic(&p.taps, w * self.recip.radius_last)
            .max(0.0);
        decode_profile(
            stored,
            r,
            self.header.radius_warp.r0,
            self.header.origin_scale,
            self.header.origin_order,
            dw,
        )
    }

    /// Diffuse reflectance R(r) per unit area (optical units): ρ_eff · pdf / (2πr).
    ///
    /// Radii below [`MIN_PROFILE_RADIUS`] (and NaN) evaluate there; 0 beyond r_end.
    pub fn profile(&self, albedo: impl Into<Albedo>, r: f32) -> f32 {
        let albedo = albedo.into();
        let r = clamp_or(r, MIN_PROFILE_RADIUS, f32::INFINITY, MIN_PROFILE_RADIUS);
        // One set of row taps serves both factors.
        let p = self.row_params(albedo);
        self.rho_eff_at(albedo, &p.taps) * self.pdf_at(&p, r) / (2.0 * PI * r)
    }

    /// ∫₀^r pdf. 0 for r ≤ 0 or NaN; 1 for r ≥ r_end (the energy beyond the table's last radius,
    /// 1 − e^{−t_end}, is lumped there: at most ~3e-4 at α' = 1, negligible below).
    pub fn cdf(&self, albedo: impl Into<Albedo>, r: f32) -> f32 {
        let p = self.row_params(albedo.into());
        if !(r > 0.0) {
            return 0.0;
        }
        if r >= p.r_end {
            return 1.0;
        }
        let (w, _) = self.radial(r, &p);
        let t = self
            .forward
            .bicubic(&p.taps, w * self.recip.radius_last)
            .max(0.0);
        decode_forward(t)
    }

    /// The radius r with cdf(r) = u (inverse CDF), in optical units.
    ///
    /// u is clamped into [0, 1] (NaN → 0); u above the last tabulated quantile
    /// 1 − e^{−tau_top} (1 − 1e-5 by default) returns the radius there; radii never exceed r_end.
    pub fn sample(&self, albedo: impl Into<Albedo>, u: f32) -> f32 {
        let p = self.row_params(albedo.into());
        let (nu2, s) = self.u_position(u);
        let stored = if s >= 1.0 {
            self.inverse.bicubic(&p.taps, s)
        } else {
            // First interval: the stored function starts like s² (both origin orders, see
            // `radius_from_inverse`); use that power law, since a cubic through G(0) = 0 can
            // dip below 0 and return r = 0, where the dipoles' pdf vanishes.
            self.inverse.bicubic(&p.taps, 1.0) * (s * s)
        };
        self.radius_from_inverse(stored, nu2, p.r_end)
    }

    /// u → (ν², column position s = ν (N_u − 1)) on the inverse-CDF axis, u clamped into
    /// [0, 1] (NaN → 0) and ν into [0, 1].
    #[inline(always)]
    fn u_position(&self, u: f32) -> (f32, f32) {
        u_position(u, self.recip.tau_top, self.recip.u_last)
    }

    /// The radius from the stored inverse-CDF value G at ν² ([`decode_inverse`]).
    #[inline(always)]
    fn radius_from_inverse(&self, stored: f32, nu2: f32, r_end: f32) -> f32 {
        decode_inverse(stored, nu2, self.header.origin_order, r_end)
    }

    /// [`sample`](Self::sample) over slices: `out[i] = sample(albedo[i], u[i])` for every i below
    /// the shortest of the three lengths (the rest of `out` is left as is). Same results as the
    /// scalar call, bit for bit; one loop the compiler can unroll and pipeline.
    ///
    /// ```
    /// # static BYTES: &[u8] = include_bytes!("../data/pbd-eta1.3.bssrdf");
    /// # let t = bssrdf_runtime::Table::from_bytes(BYTES).unwrap();
    /// let (albedo, u) = ([0.9f32, 0.99, 0.999], [0.1f32, 0.5, 0.9]);
    /// let mut r = [0.0f32; 3];
    /// t.sample_into(&albedo, &u, &mut r);
    /// assert_eq!(r[1], t.sample(0.99f32, 0.5)); // an f32 α', like the slice
    /// ```
    pub fn sample_into(&self, albedo: &[f32], u: &[f32], out: &mut [f32]) {
        for ((o, &a), &u) in out.iter_mut().zip(albedo).zip(u) {
            *o = self.sample(a, u);
        }
    }

    /// Many radii for one albedo (a kernel, a batch of probe rays for one material):
    /// `out[i]` = [`Table::channel`]`(albedo).sample(u[i])` for i below the shorter length.
    ///
    /// The albedo's inverse-CDF row alone is blended once into a channel's sampler (when rows
    /// have at most [`ROW_CAP`](crate::ROW_CAP) nodes, as every default table's do; otherwise
    /// this is [`sample`](Self::sample) in a loop), then four numbers at a time go through
    /// the same 1-D lookup (the u → position part on four lanes). The channel interpolates
    /// the radius between the table's inverse-CDF nodes, so results equal
    /// [`sample`](Self::sample) at the nodes and within its interpolation error between them
    /// (tested: |cdf(r) − u| within 1e-4 of the table's).
    pub fn sample_many(&self, albedo: impl Into<Albedo>, u: &[f32], out: &mut [f32]) {
        let albedo = albedo.into();
        // The sampler alone: blending the profile and CDF rows too was 15 % of a 4096-number
        // call.
        match self.radius_row(albedo) {
            Some(c) => {
                crate::material::many(u, out, |u| c.sample_lanes(u), |u| c.sample(u));
            }
            None => {
                for (o, &u) in out.iter_mut().zip(u) {
                    *o = self.sample(albedo, u);
                }
            }
        }
    }

    /// Nodes per radial and per inverse-CDF row, `None` when either is above ROW_CAP (no
    /// channel then: [`blend`](Self::blend) and [`radius_row`](Self::radius_row) agree).
    fn row_lengths(&self) -> Option<(usize, usize)> {
        let (nr, nu) = (
            usize::from(self.header.n_radius),
            usize::from(self.header.n_u),
        );
        let cap = crate::channel::ROW_CAP;
        (nr <= cap && nu <= cap).then_some((nr, nu))
    }

    /// The grids' rows at `albedo` blended into node arrays (first `n_r` / `n_u` values used)
    /// with the row constants; `None` when a row has more than ROW_CAP nodes.
    #[allow(clippy::type_complexity)]
    pub(crate) fn blend(
        &self,
        albedo: Albedo,
    ) -> Option<(
        [f32; crate::channel::ROW_CAP],
        [f32; crate::channel::ROW_CAP],
        [f32; crate::channel::ROW_CAP],
        crate::channel::RowConsts,
    )> {
        let (nr, nu) = self.row_lengths()?;
        let a = albedo;
        let p = self.row_params(a);
        let rows = (
            blend_grid(&self.profile, &p.taps, nr),
            blend_grid(&self.forward, &p.taps, nr),
            blend_grid(&self.inverse, &p.taps, nu),
        );
        let c = crate::channel::RowConsts {
            albedo: a,
            rho_eff: self.rho_eff_at(a, &p.taps),
            r_end: p.r_end,
            inv_r_end: p.inv_r_end,
            inv_w_end: p.inv_w_end,
            r0: self.header.radius_warp.r0,
            r1: self.header.origin_scale,
            k: self.header.radius_warp.k,
            order_one: self.header.origin_order == 1,
            n_r: nr,
            n_u: nu,
            inv_tau_top: self.recip.tau_top,
        };
        Some((rows.0, rows.1, rows.2, c))
    }

    /// The inverse-CDF row of `albedo` alone, as [`Channel`](crate::Channel)'s sampler (the
    /// same bits as `channel(albedo)`'s), for [`sample_many`](Self::sample_many): a third of
    /// [`blend`](Self::blend)'s work. `None` where `channel` is `None` (a row longer than
    /// ROW_CAP nodes).
    pub(crate) fn radius_row(&self, albedo: Albedo) -> Option<crate::channel::RadiusRow> {
        let (_, nu) = self.row_lengths()?;
        let p = self.row_params(albedo);
        let inverse = blend_grid(&self.inverse, &p.taps, nu);
        Some(crate::channel::RadiusRow::new(
            &inverse[..nu],
            p.r_end,
            self.header.origin_order == 1,
            self.recip.tau_top,
        ))
    }

    /// The radius holding fraction `q` of the energy (probe-ray length, kernel size).
    ///
    /// At `q` = [`R_MAX_QUANTILE`] (0.999) this is r_end / tail factor: every row's exact value,
    /// interpolated across rows in log space (four loads and an exp, no inversion); any other
    /// `q` is the inverse CDF,
    /// [`sample`](Self::sample)`(albedo, q)`.
    pub fn r_max(&self, albedo: impl Into<Albedo>, q: f32) -> f32 {
        let albedo = albedo.into();
        if q == R_MAX_QUANTILE {
            // r_end = tail_factor · r_max(0.999) on every row, and ln r_end interpolates far
            // better across rows than r_max itself (which grows like (1 − α')^(−½)).
            self.row_params(albedo).r_end * self.recip.tail_factor
        } else {
            self.sample(albedo, q)
        }
    }

    /// The albedo α' whose ρ_eff is `rho` (how an artist's colour becomes coefficients).
    /// ρ ≤ 0 or NaN gives 0; ρ at or above ρ_eff(1) gives 1. [`albedo_for_rho_eff`] gives the
    /// same albedo with its absorption fraction in full precision.
    ///
    /// [`albedo_for_rho_eff`]: Self::albedo_for_rho_eff
    pub fn albedo_from_rho_eff(&self, rho: f32) -> f32 {
        self.albedo_for_rho_eff(rho).albedo()
    }

    /// [`albedo_from_rho_eff`](Self::albedo_from_rho_eff) as an [`Albedo`]: the inverse holds
    /// √(1 − α'), so 1 − α' keeps its relative precision as ρ approaches ρ_eff(1).
    pub fn albedo_for_rho_eff(&self, rho: f32) -> Albedo {
        let n = usize::from(self.header.n_rho);
        invert_rho_eff(
            rho,
            self.recip.rho_max,
            self.recip.rho_last,
            |s| match &self.inverse_albedo_cubics {
                Some(c) => c.at_inside(s),
                None => self
                    .inverse_albedo
                    .weighted(&taps_on(s, self.recip.rho_last, n), 1, 0),
            },
        )
    }

    /// Field `i` of the row records (row · ROW_FIELDS + field), for [`PreparedTable`].
    ///
    /// [`PreparedTable`]: crate::PreparedTable
    pub(crate) fn row_field(&self, i: usize) -> f32 {
        self.rows.get(i)
    }

    /// Node (row, col) of grid 0 (profile), 1 (forward CDF) or 2 (inverse CDF), as stored.
    pub(crate) fn grid_value(&self, grid: usize, row: usize, col: usize) -> f32 {
        match grid {
            0 => self.profile.at(row, col),
            1 => self.forward.at(row, col),
            _ => self.inverse.at(row, col),
        }
    }

    /// Node `j` of the inverse-albedo section.
    pub(crate) fn inverse_albedo_value(&self, j: usize) -> f32 {
        self.inverse_albedo.get(j)
    }

    /// The last tabulated radius r_end(α').
    pub fn r_end(&self, albedo: impl Into<Albedo>) -> f32 {
        self.row_params(albedo.into()).r_end
    }

    /// Value `index` of a stored `section`, as the file holds it (FORMAT.md; f16 grids widened
    /// to f32 exactly): row-major N_a × [`ROW_FIELDS`](crate::format::ROW_FIELDS) for
    /// [`Section::Rows`], N_ρ values for [`Section::InverseAlbedo`], N_a × N_r (profile,
    /// forward CDF) or N_a × N_u (inverse CDF) for the grids. `None` past the section's end.
    ///
    /// For exports (the generator's EXR) and tools that upload the encoded data themselves;
    /// queries never need it. Never panics.
    ///
    /// ```
    /// # static BYTES: &[u8] = include_bytes!("../data/pbd-eta1.3.bssrdf");
    /// use bssrdf_runtime::{Section, Table};
    /// let t = Table::from_bytes(BYTES)?;
    /// let h = t.header();
    /// let n = usize::from(h.n_albedo) * usize::from(h.n_u);
    /// assert!(t.stored(Section::Inverse, n - 1).is_some());
    /// assert_eq!(t.stored(Section::Inverse, n), None);
    /// assert_eq!(t.stored(Section::Rows, usize::MAX), None);
    /// // Row 0's first field is ln r_end at α' = 1.
    /// let ln_r_end = t.stored(Section::Rows, 0).unwrap();
    /// assert!((ln_r_end.exp() / t.r_end(1.0f32) - 1.0).abs() < 1e-6);
    /// # Ok::<(), bssrdf_runtime::FormatError>(())
    /// ```
    pub fn stored(&self, section: Section, index: usize) -> Option<f32> {
        let len = match section {
            Section::Rows => self.rows.len(),
            Section::InverseAlbedo => self.inverse_albedo.len(),
            Section::Profile => self.profile.len(),
            Section::Forward => self.forward.len(),
            Section::Inverse => self.inverse.len(),
        };
        if index >= len {
            return None;
        }
        Some(match section {
            Section::Rows => self.rows.get(index),
            Section::InverseAlbedo => self.inverse_albedo.get(index),
            Section::Profile => self.profile.get_checked(index),
            Section::Forward => self.forward.get_checked(index),
            Section::Inverse => self.inverse.get_checked(index),
        })
    }
}

/// The data sections of a table file, in file order (FORMAT.md), for [`Table::stored`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Section {
    /// ROWS: per albedo row ln r_end, −ln(1 − cdf(r_end)), ρ_eff/α', r_max(0.999), 1/w(r_end).
    Rows,
    /// INVERSE_ALBEDO: √(1 − α') at the ρ_eff-inverse nodes.
    InverseAlbedo,
    /// PROFILE: the encoded radial density.
    Profile,
    /// FORWARD: T = −ln(1 − cdf) at the radial nodes.
    Forward,
    /// INVERSE: the encoded inverse CDF.
    Inverse,
}

/// Grid `g`'s rows blended with the albedo taps `taps` into the first `n` (≤ ROW_CAP) nodes.
fn blend_grid(
    g: &Grid<'_>,
    taps: &([usize; 4], [f32; 4]),
    n: usize,
) -> [f32; crate::channel::ROW_CAP] {
    let mut row = [0.0f32; crate::channel::ROW_CAP];
    for (k, &w) in taps.0.iter().zip(&taps.1) {
        // Zero weights (the ends of the albedo axis) skip their row's decodes.
        if w != 0.0 {
            for (j, v) in row.iter_mut().enumerate().take(n) {
                *v += w * g.at(*k, j);
            }
        }
    }
    row
}

/// u → (ν², column position s = ν·`nodes`) on the inverse-CDF axis, u clamped into [0, 1]
/// (NaN → 0) and ν into [0, 1]; `inv_tau_top` = 1/tau_top, `nodes` = N_u − 1.
#[inline(always)]
pub(crate) fn u_position(u: f32, inv_tau_top: f32, nodes: f32) -> (f32, f32) {
    // max/min rather than a NaN test: f32::max(NaN, 0) is 0.
    let u = crate::math::unit(u);
    let nu2 = (UAxis::tau(u) * inv_tau_top).min(1.0);
    (nu2, sqrt(nu2) * nodes)
}

/// Normalised radial coordinate ŵ = w(r)/w(r_end) and dŵ/dr at radius `r` (sanitised,
/// 0 ≤ r < r_end), w(r) = λ(1 + r/r₀) + k r/r_end (FORMAT.md), from the row's reciprocals.
#[inline(always)]
pub(crate) fn radial(r: f32, inv_r0: f32, k: f32, inv_r_end: f32, inv_w_end: f32) -> (f32, f32) {
    let (l, dl) = plog2_with_derivative(1.0 + r * inv_r0);
    let w = l + k * r * inv_r_end;
    let dw = dl * inv_r0 + k * inv_r_end;
    (w * inv_w_end, dw * inv_w_end)
}

/// The albedo inversion's frame, shared by [`Table`] and
/// [`PreparedTable`](crate::PreparedTable) so the two stay bit for bit: the inverse's nodes are
/// uniform in σ = √(ρ/ρ_max) and hold y = √(1 − α'), both ends then smooth (α' ∝ ρ at the
/// bottom, ρ_max − ρ ∝ √(1 − α') at the top). `root(s)` interpolates y at node position
/// s ∈ [0, `rho_last`) (`rho_last` = N_ρ − 1, `inv_rho_max` = 1/ρ_max); ρ ≤ 0 or NaN gives 0,
/// s at or beyond the last node 1.
#[inline(always)]
pub(crate) fn invert_rho_eff(
    rho: f32,
    inv_rho_max: f32,
    rho_last: f32,
    root: impl FnOnce(f32) -> f32,
) -> Albedo {
    if !(rho > 0.0) {
        return Albedo::ZERO;
    }
    let s = sqrt(rho * inv_rho_max) * rho_last;
    if !(s < rho_last) {
        return Albedo::ONE;
    }
    let y = root(s).clamp(0.0, 1.0);
    Albedo::from_absorption(y * y)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The interval cubics `from_bytes` decodes the ρ_eff inverse into are the Catmull-Rom
    /// interpolation of the nodes, end ghosts included: they agree with the weights-and-folds
    /// form ([`taps_on`]) to rounding at 64 positions per interval, the end intervals
    /// included, and equal the nodes at the interval starts.
    #[test]
    fn inverse_albedo_cubics_are_the_node_interpolation() {
        static BYTES: &[u8] = include_bytes!("../data/pbd-eta1.3.bssrdf");
        let t = Table::from_bytes(BYTES).expect("shipped table");
        let cubics = t.inverse_albedo_cubics.as_ref().expect("N_ρ ≤ ROW_CAP");
        let n = usize::from(t.header.n_rho);
        let last = t.recip.rho_last;
        let steps = 64 * (n - 1);
        let mut worst = 0.0f32;
        for k in 0..steps {
            let s = k as f32 / steps as f32 * last;
            let taps = t.inverse_albedo.weighted(&taps_on(s, last, n), 1, 0);
            let cubic = cubics.at_inside(s);
            worst = worst.max((cubic - taps).abs());
            // At a node both are the node (to rounding).
            if k % 64 == 0 {
                let node = t.inverse_albedo.get(k / 64);
                assert!(
                    (cubic - node).abs() <= 2e-7,
                    "node {}: {cubic} vs {node}",
                    k / 64
                );
            }
        }
        assert!(worst <= 4e-7, "cubic vs taps: {worst:e}");
        // And the query reads them: its √(1 − α') is the cubic's, clamped.
        let rho = 0.3;
        let s = sqrt(rho * t.recip.rho_max) * last;
        let y = cubics.at_inside(s).clamp(0.0, 1.0);
        assert_eq!(t.albedo_for_rho_eff(rho).absorption(), y * y);
    }
}
