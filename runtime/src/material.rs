//! RGB materials in physical units on top of one [`Table`].
//!
//! A table is baked in optical units (σ't = 1). A material gives each colour channel its own
//! reduced extinction σ't (per unit of whatever length the caller uses) and reduced albedo α';
//! the physical queries are then exact scalings of the table's:
//!
//! | query | physical | from the table |
//! |---|---|---|
//! | profile R(r) (per unit area) | `profile(r)` | σ't² · R(α', r σ't) |
//! | radial pdf (per unit radius) | `pdf(r)` | σ't · pdf(α', r σ't) |
//! | area pdf (per unit area) | `pdf_area(r)` | pdf(r) / (2π r) |
//! | cdf | `cdf(r)` | cdf(α', r σ't) |
//! | sample | `sample(c, u)` | sample(α', u) / σ't |
//! | r_max | `r_max()` | r_max(α', 0.999) / σ't |
//!
//! ```
//! use bssrdf_runtime::{Material, Preset, Table};
//! use bssrdf_runtime::glam::Vec3;
//! static BYTES: &[u8] = include_bytes!("../data/pbd-eta1.3.bssrdf");
//! let table = Table::from_bytes(BYTES)?;
//! // Measured skin, in mm:
//! let skin = Material::from_preset(table, Preset::by_name("skin1").unwrap());
//! // Or an artist's colour with a 1 mm mean free path in every channel:
//! let paint = Material::from_color(table, Vec3::new(0.8, 0.5, 0.3), Vec3::splat(1.0), 1.3);
//! let (channel, r) = skin.sample_radius(0.42); // MIS over channels
//! let weight = skin.profile(r) / skin.pdf_radius(r); // per channel, for a radial estimator
//! assert!(channel < 3 && r > 0.0 && weight.is_finite());
//! // The colour comes back as the material's effective albedo:
//! assert!((paint.rho_eff() - Vec3::new(0.8, 0.5, 0.3)).abs().max_element() < 1e-3);
//! # Ok::<(), bssrdf_runtime::FormatError>(())
//! ```

use crate::Albedo;
use crate::channel::Channel;
use crate::fresnel::Directional;
use crate::math::{clamp_or, max_or_b};
use crate::presets::Preset;
use crate::radial_lut::{RadialLut, SampleLut, sample_with_pdf_lanes_of};
use crate::table::{MIN_PROFILE_RADIUS, R_MAX_QUANTILE, Table};
use core::f32::consts::PI;
use glam::Vec3;

/// Smallest reduced extinction a material keeps (per length unit); smaller (or zero) is raised
/// to this, so every radius stays finite.
pub const SIGMA_T_MIN: f32 = 1e-10;
/// Largest reduced extinction a material keeps (per length unit); larger (or +∞) is lowered
/// to this, so σ't² · R stays finite in f32.
pub const SIGMA_T_MAX: f32 = 1e10;

/// The three channels' component `c` (0, 1, 2; anything larger reads channel 2).
#[inline]
pub(crate) fn component(v: Vec3, c: usize) -> f32 {
    match c {
        0 => v.x,
        1 => v.y,
        _ => v.z,
    }
}

/// `Some([f(0), f(1), f(2)])` when every channel's `f` is `Some`.
fn all_channels<T>(f: impl Fn(usize) -> Option<T>) -> Option<[T; 3]> {
    Some([f(0)?, f(1)?, f(2)?])
}

/// A coefficient: NaN and negatives become 0, +∞ becomes `SIGMA_T_MAX`.
#[inline]
fn coefficient(x: f32) -> f32 {
    clamp_or(x, 0.0, SIGMA_T_MAX, 0.0)
}

/// Radii [`Material::sample_many`] computes side by side: sixteen measured fastest here (1.9×
/// the per-call rate; four gave 1.4×, sixty-four spilled to the stack).
pub const LANES: usize = 16;

/// `out[i] = one(x[i])` for i below the shorter length, [`LANES`] at a time through `lanes`
/// (which must give the same bits as `one`).
#[inline(always)]
pub(crate) fn many(
    x: &[f32],
    out: &mut [f32],
    lanes: impl Fn(&[f32; LANES]) -> [f32; LANES],
    one: impl Fn(f32) -> f32,
) {
    let n = x.len().min(out.len());
    let (xs, x_rest) = x[..n].as_chunks::<LANES>();
    let (os, o_rest) = out[..n].as_chunks_mut::<LANES>();
    for (o, x) in os.iter_mut().zip(xs) {
        *o = lanes(x);
    }
    for (o, &x) in o_rest.iter_mut().zip(x_rest) {
        *o = one(x);
    }
}

/// Unreal Engine's ratio of the length its Burley kernel is shaped with to the profile's mean
/// free path (`Dmfp2MfpMagicNumber` in its `SubsurfaceProfile.cpp` and
/// `BurleyNormalizedSSSCommon.ush`): see [`Material::from_unreal`].
pub const UNREAL_MFP_SCALE: f32 = 0.6;

/// σ = 1/ℓ for a mean free path ℓ: NaN reads as 1, ℓ ≤ 0 as the strongest extinction, +∞ as
/// none (the material then raises it to [`SIGMA_T_MIN`]).
fn extinction_of_mean_free_path(l: f32) -> f32 {
    if l.is_nan() {
        1.0
    } else if l > 0.0 {
        1.0 / l
    } else {
        SIGMA_T_MAX
    }
}

/// One material: per-channel σ't and α' bound to the table that answers its queries, with the
/// per-channel values every sampler needs precomputed (ρ_eff, r_max, the exit Fresnel lobe).
///
/// Lengths are in the unit the coefficients were given in (presets: mm); see
/// [`with_length_scale`](Self::with_length_scale) to change it.
///
/// **Prepared for the inner loop.** Construction blends each channel's table rows once
/// ([`Table::channel`]) and resamples them onto bit-indexed cubic intervals ([`RadialLut`] for
/// pdf and profile, [`SampleLut`] for sampling), so a per-channel query is a few integer
/// operations on the argument's bits, one table read and a cubic (15–26× the pbrt-style table
/// here; README, "Performance"); the three channels' pdfs share one set of intervals, so
/// [`pdf`](Self::pdf) and [`pdf_radius`](Self::pdf_radius) are one 4-wide lookup, their
/// profiles sit on intervals of the radius's own bits, so [`profile`](Self::profile) needs no
/// division and no scaling of r, and each sampler's intervals also hold the MIS density at
/// the radius they return, so the RGB step ([`sample_radius_pdf`](Self::sample_radius_pdf)) is
/// one lookup. The price: construction takes ≈ 1.5 ms here and the value is ≈ 212 KB, so
/// build one per scene material, not per shading point (textured parameters: a
/// [`PreparedTable`](crate::PreparedTable)). The resampling agrees with the table to ≤ 5e-5
/// relative where the pdf is ≥ 1e-3 of its peak (tested); tables with rows longer than
/// [`ROW_CAP`](crate::ROW_CAP) nodes, or ranges beyond the interval tables' octaves, answer
/// through the table instead.
#[derive(Clone, Copy, Debug)]
pub struct Material<'a> {
    table: Table<'a>,
    sigma_t: Vec3,
    albedo: Vec3,
    /// The same albedos with their absorption fractions in full precision.
    albedos: [Albedo; 3],
    rho_eff: Vec3,
    r_max: Vec3,
    /// Table cdf at r_max per channel (≈ 0.999): the mass of the truncated distributions that
    /// probe and kernel sampling draw from, so their pdfs integrate to exactly 1.
    kept: Vec3,
    lobe: Directional,
    /// 1/σ't per channel (sampling multiplies instead of dividing).
    inv_sigma_t: Vec3,
    /// [`MIN_PROFILE_RADIUS`]/σ't per channel: where `profile` and `pdf_area` stop following
    /// r toward 0.
    r_min: Vec3,
    /// ρ_eff/(2π) per channel: R = pdf · this / r.
    profile_scale: Vec3,
    /// Each channel's rows blended out of the table at its albedo ([`Channel`]), so a query is
    /// a 1-D lookup; `None` for tables with rows longer than [`ROW_CAP`](crate::ROW_CAP), which
    /// answer through the table.
    channels: Option<[Channel; 3]>,
    /// Each channel's physical pdf on bit-indexed intervals ([`RadialLut`]): the `pdf`,
    /// `profile` and RGB-pdf hot path.
    lut: Option<RadialLut>,
    /// Each channel's physical inverse CDF on bit-indexed octaves of u and 1 − u
    /// ([`SampleLut`]): the `sample` hot path.
    sample_luts: Option<[SampleLut; 3]>,
}

impl<'a> Material<'a> {
    /// From reduced albedo α' (clamped into [0, 1], NaN → 0) and reduced extinction σ't per
    /// channel (clamped into [`SIGMA_T_MIN`], [`SIGMA_T_MAX`], NaN → 1), with relative index `eta`
    /// for the Fresnel terms (sanitised as in [`fresnel::reflectance`](crate::fresnel::reflectance)).
    ///
    /// The profile shape comes from `table`, which was baked at one η (`table.header().eta`):
    /// pick the table baked at the material's η.
    pub fn from_albedo(table: Table<'a>, albedo: Vec3, sigma_t_prime: Vec3, eta: f32) -> Self {
        Self::from_albedos(
            table,
            albedo.to_array().map(Albedo::new),
            sigma_t_prime,
            eta,
        )
    }

    /// [`from_albedo`](Self::from_albedo) with each channel's [`Albedo`] (so an absorption
    /// fraction below 2⁻²⁴, which an f32 α' cannot hold, keeps its effect on the profile).
    pub fn from_albedos(
        table: Table<'a>,
        albedos: [Albedo; 3],
        sigma_t_prime: Vec3,
        eta: f32,
    ) -> Self {
        let albedo = Vec3::from_array(albedos.map(Albedo::albedo));
        let sigma_t = Vec3::from_array(
            sigma_t_prime
                .to_array()
                .map(|s| clamp_or(s, SIGMA_T_MIN, SIGMA_T_MAX, 1.0)),
        );
        let mut rho_eff = [0.0; 3];
        let mut r_max = [0.0; 3];
        let mut kept = [0.0; 3];
        for c in 0..3 {
            let (a, s) = (albedos[c], component(sigma_t, c));
            rho_eff[c] = table.rho_eff(a);
            let r_opt = table.r_max(a, R_MAX_QUANTILE);
            r_max[c] = r_opt / s;
            // Never 0: a table's cdf at its own 0.999 radius is ≈ 0.999.
            kept[c] = table.cdf(a, r_opt).max(0.5);
        }
        let channels = all_channels(|c| table.channel(albedos[c]));
        Material {
            table,
            sigma_t,
            albedo,
            albedos,
            rho_eff: Vec3::from_array(rho_eff),
            r_max: Vec3::from_array(r_max),
            kept: Vec3::from_array(kept),
            lobe: Directional::new(eta),
            inv_sigma_t: Vec3::ONE / sigma_t,
            r_min: Vec3::splat(MIN_PROFILE_RADIUS) / sigma_t,
            profile_scale: Vec3::from_array(rho_eff) / (2.0 * PI),
            lut: channels.and_then(|ch| {
                // The smallest physical warp scale of the three serves them all.
                let s = |c: usize| component(sigma_t, c);
                let r0 = (0..3)
                    .map(|c| ch[c].r0() / s(c))
                    .fold(f32::INFINITY, f32::min);
                // R = ρ_eff/(2π) · pdf/r: the definition `profile_channel` answers without an
                // interval table.
                RadialLut::fit(
                    |c, r| s(c) * ch[c].pdf(r * s(c)),
                    core::array::from_fn(|c| rho_eff[c] / (2.0 * PI)),
                    |c, r| ch[c].radial_nodes(r * s(c)),
                    r0,
                    core::array::from_fn(|c| ch[c].r_end() / s(c)),
                    core::array::from_fn(|c| MIN_PROFILE_RADIUS / s(c)),
                )
            }),
            sample_luts: channels.and_then(|ch| {
                // The density of `sample_radius`: the mean of the channels' pdfs (as
                // `pdf_radius` answers without interval tables).
                let mixture = |r: f32| {
                    let p = |c: usize| component(sigma_t, c) * ch[c].pdf(r * component(sigma_t, c));
                    (p(0) + p(1) + p(2)) / 3.0
                };
                all_channels(|c| {
                    let (inv, one) = (1.0 / component(sigma_t, c), &ch[c]);
                    SampleLut::fit(
                        |nu| one.radius_at_nu(nu) * inv,
                        |nu| nu * one.u_nodes(),
                        one.tau_top(),
                        mixture,
                    )
                })
            }),
            channels,
        }
    }

    /// From absorption σa, reduced scattering σ's = (1 − g) σs (per unit length; NaN and
    /// negatives count as 0) and `eta`: σ't = σa + σ's, α' = σ's / σ't. A medium with no
    /// extinction at all gets σ't = [`SIGMA_T_MIN`] and α' = 0 (a black, nearly empty medium).
    pub fn from_reduced(table: Table<'a>, sigma_a: Vec3, sigma_s_prime: Vec3, eta: f32) -> Self {
        let mut albedo = [Albedo::ZERO; 3];
        let mut sigma_t = [0.0; 3];
        for c in 0..3 {
            let sa = coefficient(component(sigma_a, c));
            let ss = coefficient(component(sigma_s_prime, c));
            sigma_t[c] = (sa + ss).clamp(SIGMA_T_MIN, SIGMA_T_MAX);
            // Both fractions from the coefficients: σa/σ't keeps its precision as σa → 0.
            albedo[c] = Albedo::from_coefficients(sa, ss);
        }
        Self::from_albedos(table, albedo, Vec3::from_array(sigma_t), eta)
    }

    /// From absorption σa, scattering σs, Henyey–Greenstein anisotropy `g` (clamped into
    /// [−1, 1], NaN → 0) and `eta`: uses σ's = (1 − g) σs.
    pub fn from_coefficients(
        table: Table<'a>,
        sigma_a: Vec3,
        sigma_s: Vec3,
        g: f32,
        eta: f32,
    ) -> Self {
        let g = clamp_or(g, -1.0, 1.0, 0.0);
        let ss = Vec3::from_array(sigma_s.to_array().map(|s| coefficient(s) * (1.0 - g)));
        Self::from_reduced(table, sigma_a, ss, eta)
    }

    /// From an artist's colour — the target effective albedo ρ_eff per channel (clamped into
    /// [0, 1], NaN → 0) — and the reduced mean free path ℓ = 1/σ't per channel (NaN → 1).
    ///
    /// α' comes from the table's own [`Table::albedo_from_rho_eff`], so the material's
    /// [`rho_eff`](Self::rho_eff) returns the colour back to within the table's inversion error
    /// (≤ 2e-4 on the default tables).
    pub fn from_color(table: Table<'a>, rho_eff: Vec3, mean_free_path: Vec3, eta: f32) -> Self {
        let sigma_t = mean_free_path.to_array().map(extinction_of_mean_free_path);
        Self::from_multiple_scattering(table, rho_eff, sigma_t, 0.0, eta)
    }

    /// From OpenPBR's subsurface parameters (OpenPBR Surface 1.1, "Subsurface"):
    /// `subsurface_color`, the multiple-scattering albedo the volume shows — ρ_eff here, per
    /// channel, clamped into [0, 1]; `subsurface_radius` × `subsurface_radius_scale`, the mean
    /// free path ℓ = 1/σt per channel (of the *unreduced* extinction: NaN → 1, ≤ 0 → the
    /// shortest); and `subsurface_scatter_anisotropy`, the Henyey–Greenstein g (clamped into
    /// [−0.999, 0.999], NaN → 0).
    ///
    /// α' is the table's inversion of the colour, as in [`from_color`](Self::from_color); with
    /// the absorption fraction a = 1 − α' and σs' = (1 − g)σs, the reduced extinction is
    /// σ't = σt (1 − g) / (1 − g·a) (from α' = σs(1 − g)/(σt − gσs)), so the unreduced
    /// σa + σs of the material is 1/ℓ again. g = 0 is exactly `from_color(color, ℓ)`.
    ///
    /// ```
    /// use bssrdf_runtime::{Material, Table, glam::Vec3};
    /// static BYTES: &[u8] = include_bytes!("../data/pbd-eta1.3.bssrdf");
    /// let t = Table::from_bytes(BYTES)?;
    /// // OpenPBR's defaults: colour 0.8, radius 1, radius scale (1, 0.5, 0.25), g = 0.
    /// let m = Material::from_openpbr(t, Vec3::splat(0.8), 1.0, Vec3::new(1.0, 0.5, 0.25), 0.0, 1.3);
    /// assert!((m.rho_eff() - Vec3::splat(0.8)).abs().max_element() < 2e-4);
    /// let sigma_t = m.sigma_a() + m.sigma_s_prime(); // g = 0: σ't = σt
    /// assert!((sigma_t - Vec3::new(1.0, 2.0, 4.0)).abs().max_element() < 1e-5);
    /// # Ok::<(), bssrdf_runtime::FormatError>(())
    /// ```
    pub fn from_openpbr(
        table: Table<'a>,
        subsurface_color: Vec3,
        subsurface_radius: f32,
        subsurface_radius_scale: Vec3,
        subsurface_scatter_anisotropy: f32,
        eta: f32,
    ) -> Self {
        let mfp = subsurface_radius_scale * subsurface_radius;
        let sigma_t = mfp.to_array().map(extinction_of_mean_free_path);
        Self::from_multiple_scattering(
            table,
            subsurface_color,
            sigma_t,
            subsurface_scatter_anisotropy,
            eta,
        )
    }

    /// From glTF's scattering volume: `KHR_materials_volume_scatter` (Khronos draft, PR 2453;
    /// its successor draft `KHR_materials_scatter`, PR 2579, keeps the same volumetric
    /// parameters) on top of the ratified `KHR_materials_volume`, with `KHR_materials_ior`:
    ///
    /// - `multiscatter_color`: the multi-scatter albedo ρ_ms (Kulla & Conty 2017), the colour
    ///   the medium shows after many bounces: ρ_eff here, per channel, clamped into [0, 1]. For
    ///   `KHR_materials_scatter`, pass `scatterStrength × multiscatterColor` (its ρ*_ms).
    /// - `attenuation_color` c and `attenuation_distance` d: with the scatter extension they
    ///   give the *extinction* σt = σa + σs = −ln(c)/d per channel (natural log;
    ///   `KHR_materials_volume`, "Attenuation"). c NaN or ≥ 1, or d = +∞ (glTF's default) or
    ///   NaN, mean no extinction (σ't = [`SIGMA_T_MIN`]); c ≤ 0 or d ≤ 0 the strongest
    ///   ([`SIGMA_T_MAX`]). Lengths are glTF's: metres, in the node's coordinate system.
    /// - `scatter_anisotropy`: the Henyey–Greenstein g (clamped into [−0.999, 0.999], NaN → 0).
    /// - `ior`: `KHR_materials_ior`'s `ior` (glTF's default is 1.5), the relative index η.
    ///
    /// The drafts derive the single-scatter albedo from ρ_ms with a closed-form fit (van de
    /// Hulst's relation for an index-matched half space). Here α' is the table's own inversion
    /// of ρ_ms, as in [`from_openpbr`](Self::from_openpbr), so the material shows exactly the
    /// colour asked for under the model the table holds, at its η; on a normalized-diffusion
    /// table (whose albedo axis *is* van de Hulst's relation) the two agree.
    ///
    /// ```
    /// use bssrdf_runtime::{Material, Table, glam::Vec3};
    /// static BYTES: &[u8] = include_bytes!("../data/pbd-eta1.3.bssrdf");
    /// let t = Table::from_bytes(BYTES)?;
    /// // Skin-like: light turns (0.5, 0.25, 0.1) after 2 mm of travel.
    /// let c = Vec3::new(0.5, 0.25, 0.1);
    /// let m = Material::from_gltf(t, Vec3::new(0.8, 0.5, 0.3), c, 0.002, 0.0, 1.3);
    /// let sigma_t = m.sigma_a() + m.sigma_s_prime(); // g = 0: σ't = σt
    /// let want = -Vec3::new(c.x.ln(), c.y.ln(), c.z.ln()) / 0.002;
    /// assert!(((sigma_t - want) / want).abs().max_element() < 1e-5);
    /// # Ok::<(), bssrdf_runtime::FormatError>(())
    /// ```
    pub fn from_gltf(
        table: Table<'a>,
        multiscatter_color: Vec3,
        attenuation_color: Vec3,
        attenuation_distance: f32,
        scatter_anisotropy: f32,
        ior: f32,
    ) -> Self {
        let d = attenuation_distance;
        let sigma_t = attenuation_color.to_array().map(|c| {
            // −ln c ∈ [0, +∞]: NaN reads as 1 (no attenuation), as does anything above 1.
            let k = -libm::logf(clamp_or(c, 0.0, 1.0, 1.0));
            if !(k > 0.0) || d.is_nan() || d == f32::INFINITY {
                0.0
            } else if !(d > 0.0) {
                f32::INFINITY
            } else {
                k / d
            }
        });
        Self::from_multiple_scattering(table, multiscatter_color, sigma_t, scatter_anisotropy, ior)
    }

    /// From an Unreal Engine subsurface profile in its Burley mode (UE 5: `SurfaceAlbedo`,
    /// `MeanFreePathColor`, `MeanFreePathDistance`), with the relative index `eta`:
    ///
    /// - `surface_albedo`: the profile's total diffuse reflectance A, ρ_eff here (clamped into
    ///   [0, 1]);
    /// - `mean_free_path_color` × `mean_free_path_distance` = ℓ per channel, in the profile's
    ///   length unit (centimetres; Unreal's screen pass multiplies by the profile's
    ///   `WorldUnitScale`, which `.with_length_scale(world_unit_scale)` repeats).
    ///
    /// Unreal shapes its normalized-diffusion kernel with d = [`UNREAL_MFP_SCALE`] · ℓ / s(A),
    /// s(A) = 1.85 − A + 7|A − 0.8|³ (its `GetPerpendicularScalingFactor`, the fit Christensen &
    /// Burley made with ℓ = 1/σt of an isotropic medium; the 0.6 is its
    /// `Dmfp2MfpMagicNumber`). So the medium that kernel stands for has σ't = 1/(0.6 ℓ) and g =
    /// 0, which is what this builds: on a normalized-diffusion table baked with the
    /// `searchlight` fit it is Unreal's kernel itself (tested against the closed form), and on
    /// a physical table the transport the kernel approximates.
    ///
    /// ```
    /// use bssrdf_runtime::{Material, Table, glam::Vec3};
    /// static BYTES: &[u8] = include_bytes!("../data/pbd-eta1.3.bssrdf");
    /// let t = Table::from_bytes(BYTES)?;
    /// let (albedo, color, distance) = (Vec3::new(0.8, 0.5, 0.2), Vec3::new(1.0, 0.5, 0.25), 1.2);
    /// let m = Material::from_unreal(t, albedo, color, distance, 1.4);
    /// assert!((m.rho_eff() - albedo).abs().max_element() < 2e-4);
    /// let want = Vec3::ONE / (0.6 * distance * color); // σ't = 1/(0.6 ℓ)
    /// assert!(((m.sigma_t_prime() - want) / want).abs().max_element() < 1e-6);
    /// # Ok::<(), bssrdf_runtime::FormatError>(())
    /// ```
    pub fn from_unreal(
        table: Table<'a>,
        surface_albedo: Vec3,
        mean_free_path_color: Vec3,
        mean_free_path_distance: f32,
        eta: f32,
    ) -> Self {
        let l = mean_free_path_color * (mean_free_path_distance * UNREAL_MFP_SCALE);
        let sigma_t = l.to_array().map(extinction_of_mean_free_path);
        Self::from_multiple_scattering(table, surface_albedo, sigma_t, 0.0, eta)
    }

    /// What the artist parameterisations share: the colour is ρ_eff (α' by the table's
    /// inversion), `sigma_t` the unreduced extinction σa + σs per channel and `g` the
    /// Henyey–Greenstein anisotropy (clamped into [−0.999, 0.999], NaN → 0). With the absorption
    /// fraction a = 1 − α' and σs' = (1 − g)σs, σ't = σt (1 − g) / (1 − g·a) (from α' =
    /// σs(1 − g)/(σt − gσs)).
    fn from_multiple_scattering(
        table: Table<'a>,
        color: Vec3,
        sigma_t: [f32; 3],
        g: f32,
        eta: f32,
    ) -> Self {
        let g = clamp_or(g, -0.999, 0.999, 0.0);
        let albedo = color
            .to_array()
            .map(|r| table.albedo_for_rho_eff(clamp_or(r, 0.0, 1.0, 0.0)));
        let sigma_t_prime =
            core::array::from_fn(|c| sigma_t[c] * (1.0 - g) / (1.0 - g * albedo[c].absorption()));
        Self::from_albedos(table, albedo, Vec3::from_array(sigma_t_prime), eta)
    }

    /// A measured [`Preset`], with its η; lengths in mm ([`PRESET_UNIT`](crate::PRESET_UNIT)).
    pub fn from_preset(table: Table<'a>, preset: &Preset) -> Self {
        Self::from_reduced(
            table,
            Vec3::from_array(preset.sigma_a),
            Vec3::from_array(preset.sigma_s_prime),
            preset.eta,
        )
    }

    /// The same medium with every length multiplied by `s` (σ't divided by `s`): a preset in mm
    /// used in a scene in metres takes `s = 0.001`. NaN, ≤ 0 or infinite `s` changes nothing.
    pub fn with_length_scale(self, s: f32) -> Self {
        if !(s.is_finite() && s > 0.0) {
            return self;
        }
        Self::from_albedos(self.table, self.albedos, self.sigma_t / s, self.lobe.eta())
    }

    /// The table answering the queries.
    pub fn table(&self) -> &Table<'a> {
        &self.table
    }

    /// Reduced extinction σ't per channel (per length unit).
    pub fn sigma_t_prime(&self) -> Vec3 {
        self.sigma_t
    }

    /// Reduced albedo α' per channel.
    pub fn albedo(&self) -> Vec3 {
        self.albedo
    }

    /// Absorption σa = (1 − α') σ't per channel.
    pub fn sigma_a(&self) -> Vec3 {
        Vec3::from_array(self.albedos.map(Albedo::absorption)) * self.sigma_t
    }

    /// Reduced scattering σ's = α' σ't per channel.
    pub fn sigma_s_prime(&self) -> Vec3 {
        self.albedo * self.sigma_t
    }

    /// Relative index η used by the Fresnel terms.
    pub fn eta(&self) -> f32 {
        self.lobe.eta()
    }

    /// Effective albedo ρ_eff per channel (the colour of a flat, uniformly lit slab).
    pub fn rho_eff(&self) -> Vec3 {
        self.rho_eff
    }

    /// Radius holding 0.999 of each channel's energy, in length units: the probe and kernel
    /// support. Precomputed (read from the table's row records, never a second sample).
    pub fn r_max(&self) -> Vec3 {
        self.r_max
    }

    /// The exit Fresnel lobe Sw (normalised with the first Fresnel moment).
    pub fn directional(&self) -> &Directional {
        &self.lobe
    }

    /// Diffuse reflectance R(r) per unit area at physical distance `r`: σ't² · R(α', r σ't).
    /// Same clamps as [`Table::profile`] (r below [`MIN_PROFILE_RADIUS`]/σ't, negative or NaN
    /// evaluates there; 0 beyond the table's last radius).
    #[inline]
    pub fn profile(&self, r: f32) -> Vec3 {
        Vec3::new(
            self.profile_channel(0, r),
            self.profile_channel(1, r),
            self.profile_channel(2, r),
        )
    }

    /// [`profile`](Self::profile) of one `channel` (0, 1, 2; larger reads 2).
    #[inline]
    pub fn profile_channel(&self, channel: usize, r: f32) -> f32 {
        match &self.lut {
            Some(l) => l.profile(channel, r),
            None => self.profile_channel_exact(channel, r),
        }
    }

    /// [`profile_channel`](Self::profile_channel) of a material without interval tables (out
    /// of line, as [`pdf_channel_exact`](Self::pdf_channel_exact)).
    #[cold]
    #[inline(never)]
    fn profile_channel_exact(&self, channel: usize, r: f32) -> f32 {
        let r = self.profile_radius(channel, r);
        // Saturates rather than overflowing: only a table with extreme (legal) values at an
        // extreme σ't gets near f32::MAX here.
        (self.pdf_channel(channel, r) * component(self.profile_scale, channel) / r).min(f32::MAX)
    }

    /// `r` raised to [`MIN_PROFILE_RADIUS`]/σ't of `channel` (NaN reads there): the radius
    /// `profile` and `pdf_area` evaluate (the 1/r models diverge at the origin).
    #[inline(always)]
    fn profile_radius(&self, channel: usize, r: f32) -> f32 {
        max_or_b(r, component(self.r_min, channel))
    }

    /// Radial density of [`sample`](Self::sample) per channel (per unit length):
    /// σ't · pdf(α', r σ't). 0 for r < 0, NaN, or beyond the last radius.
    #[inline]
    pub fn pdf(&self, r: f32) -> Vec3 {
        if let Some(l) = &self.lut {
            // All three channels from one 4-wide lookup.
            let [x, y, z, _] = l.pdf3(r).to_array();
            return Vec3::new(x, y, z);
        }
        Vec3::new(
            self.pdf_channel(0, r),
            self.pdf_channel(1, r),
            self.pdf_channel(2, r),
        )
    }

    /// [`pdf`](Self::pdf) of one `channel` (0, 1, 2; larger reads 2).
    #[inline]
    pub fn pdf_channel(&self, channel: usize, r: f32) -> f32 {
        match &self.lut {
            Some(l) => l.pdf(channel, r),
            None => self.pdf_channel_exact(channel, r),
        }
    }

    /// [`pdf_channel`](Self::pdf_channel) of a material without interval tables: through its
    /// channels or the table (out of line, so the interval path stays small enough to inline).
    #[cold]
    #[inline(never)]
    fn pdf_channel_exact(&self, channel: usize, r: f32) -> f32 {
        let s = component(self.sigma_t, channel);
        let r = r * s;
        s * match &self.channels {
            Some(ch) => ch[channel.min(2)].pdf(r),
            None => self.table.pdf(self.albedos[channel.min(2)], r),
        }
    }

    /// Area density per channel: [`pdf`](Self::pdf) / (2π r) = R(r)/ρ_eff, with r raised to
    /// [`MIN_PROFILE_RADIUS`]/σ't (the 1/r models diverge at the origin).
    pub fn pdf_area(&self, r: f32) -> Vec3 {
        Vec3::from_array(core::array::from_fn(|c| {
            let r = self.profile_radius(c, r);
            (self.pdf_channel(c, r) / (2.0 * PI * r)).min(f32::MAX)
        }))
    }

    /// CDF per channel at physical radius `r`: cdf(α', r σ't).
    pub fn cdf(&self, r: f32) -> Vec3 {
        Vec3::from_array(core::array::from_fn(|c| {
            let r = r * component(self.sigma_t, c);
            match &self.channels {
                Some(ch) => ch[c].cdf(r),
                None => self.table.cdf(self.albedos[c], r),
            }
        }))
    }

    /// Many radii of one `channel`: `out[i]` = [`sample`](Self::sample)`(channel, u[i])`, bit
    /// for bit, for i below the shorter length (a kernel, a batch of probe rays, a wavefront).
    /// [`LANES`] at a time, each step across them, which the compiler runs as SIMD (about
    /// twice the per-call rate here).
    pub fn sample_many(&self, channel: usize, u: &[f32], out: &mut [f32]) {
        match &self.sample_luts {
            Some(l) => {
                let l = &l[channel.min(2)];
                many(u, out, |u| l.sample_lanes(u), |u| l.sample(u));
            }
            None => many(
                u,
                out,
                |u| u.map(|u| self.sample(channel, u)),
                |u| self.sample(channel, u),
            ),
        }
    }

    /// [`pdf_channel`](Self::pdf_channel) at many radii, for i below the shorter length. One
    /// radius at a time: the pdf's intervals hold the three channels side by side (for the
    /// RGB pdf), so one channel's coefficients are strided and a lane-parallel loop measured
    /// slower (7.1 ns against 5.2 ns per radius here).
    pub fn pdf_many(&self, channel: usize, r: &[f32], out: &mut [f32]) {
        for (o, &r) in out.iter_mut().zip(r) {
            *o = self.pdf_channel(channel, r);
        }
    }

    /// [`profile_channel`](Self::profile_channel) at many radii, for i below the shorter
    /// length, one radius at a time as [`pdf_many`](Self::pdf_many).
    pub fn profile_many(&self, channel: usize, r: &[f32], out: &mut [f32]) {
        for (o, &r) in out.iter_mut().zip(r) {
            *o = self.profile_channel(channel, r);
        }
    }

    /// Radius for random number `u` in `channel` (0, 1, 2; larger reads 2): sample(α', u)/σ't.
    #[inline(always)]
    pub fn sample(&self, channel: usize, u: f32) -> f32 {
        self.sample_by(channel, u, SampleLut::sample)
    }

    /// [`sample`](Self::sample), the interval table read by `lut` (`SampleLut::sample`, or
    /// `sample_unit` for a `u` known to be in [0, 1]: `sample_radius`'s rescaled number skips
    /// the clamp, two operations fewer on the RGB step's chain, the same bits). The clamp
    /// stays inside the table's arm: ahead of the match it measured 8.5 against 7.5 ns.
    #[inline(always)]
    fn sample_by(&self, channel: usize, u: f32, lut: impl Fn(&SampleLut, f32) -> f32) -> f32 {
        match &self.sample_luts {
            Some(l) => lut(&l[channel.min(2)], u),
            None => self.sample_exact(channel, u),
        }
    }

    /// [`sample`](Self::sample) of a material without interval tables (out of line, as
    /// [`pdf_channel_exact`](Self::pdf_channel_exact)).
    #[cold]
    #[inline(never)]
    fn sample_exact(&self, channel: usize, u: f32) -> f32 {
        let opt = match &self.channels {
            Some(ch) => ch[channel.min(2)].sample(u),
            None => self.table.sample(self.albedos[channel.min(2)], u),
        };
        opt * component(self.inv_sigma_t, channel)
    }

    /// Picks a channel uniformly with `u` and returns it with `u` rescaled to [0, 1) for reuse
    /// (u ∈ [c/3, (c+1)/3) → channel c, 3u − c). NaN counts as 0; u is clamped into [0, 1].
    #[inline]
    pub fn select_channel(u: f32) -> (usize, f32) {
        let u3 = clamp_or(u, 0.0, 1.0, 0.0) * 3.0;
        // Counted, not branched on: the channel of a random u is unpredictable.
        let c = usize::from(u3 >= 1.0) + usize::from(u3 >= 2.0);
        (c, (u3 - c as f32).clamp(0.0, 1.0))
    }

    /// One-sample MIS over channels: picks a channel with `u`, then samples its radius with the
    /// same number rescaled. The density of the returned radius is
    /// [`pdf_radius`](Self::pdf_radius), the average of the three channels' pdfs.
    #[inline]
    pub fn sample_radius(&self, u: f32) -> (usize, f32) {
        let (c, u) = Self::select_channel(u);
        (c, self.sample_by(c, u, SampleLut::sample_unit))
    }

    /// [`sample_radius`](Self::sample_radius) and the density of the radius it returns, from
    /// one lookup: `(channel, radius, pdf)`, the channel and radius bit for bit
    /// `sample_radius(u)`'s and `pdf` the one-sample MIS density there, read from the
    /// radius's own interval (fitted at the radius that interval returns), where
    /// [`pdf_radius`](Self::pdf_radius) would take a second lookup in the pdf's table, on
    /// the first one's answer. The two agree to the tables' resampling error (≤ 1e-4
    /// relative where the density is ≥ 1e-3 of its peak, `tests/tests/engine.rs`); each is a
    /// fit of the same mean of the channels' pdfs.
    ///
    /// ```
    /// # static BYTES: &[u8] = include_bytes!("../data/pbd-eta1.3.bssrdf");
    /// use bssrdf_runtime::{Material, Table, glam::Vec3};
    /// let t = Table::from_bytes(BYTES)?;
    /// let m = Material::from_color(t, Vec3::new(0.8, 0.4, 0.3), Vec3::ONE, 1.3);
    /// let (channel, r, pdf) = m.sample_radius_pdf(0.37);
    /// assert_eq!((channel, r), m.sample_radius(0.37));
    /// assert!((pdf / m.pdf_radius(r) - 1.0).abs() < 1e-4);
    /// # Ok::<(), bssrdf_runtime::FormatError>(())
    /// ```
    #[inline]
    pub fn sample_radius_pdf(&self, u: f32) -> (usize, f32, f32) {
        let (c, u) = Self::select_channel(u);
        match &self.sample_luts {
            Some(l) => {
                let (r, pdf) = l[c.min(2)].sample_unit_with_pdf(u);
                (c, r, pdf)
            }
            None => {
                let r = self.sample_exact(c, u);
                (c, r, self.pdf_radius(r))
            }
        }
    }

    /// The RGB step for many numbers (a wavefront of hits on this material): `radius[i]`,
    /// `pdf[i]` = [`sample_radius_pdf`](Self::sample_radius_pdf)`(u[i])`'s radius and density,
    /// bit for bit, for i below the shortest length; [`LANES`] at a time, each step across
    /// them.
    pub fn sample_radius_many(&self, u: &[f32], radius: &mut [f32], pdf: &mut [f32]) {
        let n = u.len().min(radius.len()).min(pdf.len());
        let (u, radius, pdf) = (&u[..n], &mut radius[..n], &mut pdf[..n]);
        // Whole chunks of LANES in lanes where the interval tables exist; the rest per call.
        let mut done = 0;
        if let Some(luts) = &self.sample_luts {
            let us = u.as_chunks::<LANES>().0;
            let rs = radius.as_chunks_mut::<LANES>().0;
            let ps = pdf.as_chunks_mut::<LANES>().0;
            for ((u, r), p) in us.iter().zip(rs.iter_mut()).zip(ps.iter_mut()) {
                let pick = u.map(Self::select_channel);
                (*r, *p) =
                    sample_with_pdf_lanes_of(|k| &luts[pick[k].0.min(2)], &pick.map(|p| p.1));
            }
            done = us.len() * LANES;
        }
        for ((&u, r), p) in u[done..]
            .iter()
            .zip(&mut radius[done..])
            .zip(&mut pdf[done..])
        {
            (_, *r, *p) = self.sample_radius_pdf(u);
        }
    }

    /// Density of [`sample_radius`](Self::sample_radius): the mean over channels of
    /// [`pdf`](Self::pdf). Divide a per-channel radial integrand by this (balance heuristic).
    #[inline]
    pub fn pdf_radius(&self, r: f32) -> f32 {
        let p = self.pdf(r);
        (p.x + p.y + p.z) / 3.0
    }

    /// Table cdf at r_max per channel: the mass kept by the truncated distributions.
    #[inline]
    pub(crate) fn kept(&self) -> Vec3 {
        self.kept
    }

    /// Truncated radial sampling used by probes and kernels: cdf mass `kept` below r_max.
    #[inline]
    pub(crate) fn sample_truncated(&self, channel: usize, u: f32) -> f32 {
        let u = clamp_or(u, 0.0, 1.0, 0.0) * component(self.kept, channel);
        self.sample(channel, u).min(component(self.r_max, channel))
    }

    /// Density (per unit radius) of `sample_truncated` per channel: pdf/kept below r_max.
    #[inline]
    pub(crate) fn pdf_truncated(&self, r: f32) -> Vec3 {
        // NaN r compares false: density 0.
        let inside = Vec3::splat(r).cmplt(self.r_max);
        Vec3::select(inside, self.pdf(r) / self.kept, Vec3::ZERO)
    }
}
