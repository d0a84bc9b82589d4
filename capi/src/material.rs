//! Prepared RGB materials: constructors, parameters, per-channel queries, the MIS RGB step and
//! its slice variants, plus the Fresnel helpers.

use crate::guard::guard;
use crate::ptr::{check, check_many, get, get_mut, put};
use crate::status::*;
use crate::table::BssrdfTable;
use crate::types::{BssrdfMaterialInfo, BssrdfRgbStep, BssrdfVec3};
use bssrdf_runtime::{Material, Preset, Table, fresnel};
use core::ffi::{CStr, c_char};

/// A prepared material (opaque, ≈ 212 KB; free with [`bssrdf_material_free`]). It borrows the
/// table's bytes, not the table handle.
pub struct BssrdfMaterial {
    pub(crate) material: Material<'static>,
}

/// Builds a material from a table handle and writes the new handle to `*out`.
///
/// # Safety
///
/// `t` NULL or a live handle; `out` NULL or valid for writing a pointer.
unsafe fn build(
    t: *const BssrdfTable,
    out: *mut *mut BssrdfMaterial,
    f: impl FnOnce(Table<'static>) -> Result<Material<'static>, BssrdfStatus>,
) -> BssrdfStatus {
    guard(|| {
        // SAFETY: the caller's contract; NULL and alignment checked.
        let t = unsafe { get(t, "table") }?;
        check(out, "out")?;
        let material = f(t.table)?;
        let handle = Box::into_raw(Box::new(BssrdfMaterial { material }));
        // SAFETY: `out` checked non-NULL and aligned, writable by contract.
        unsafe { put(out, handle, "out") }
    })
}

/// A material from reduced albedo α' and reduced extinction σ't per channel (per length unit)
/// and relative index `eta` (the runtime's `Material::from_albedo`).
///
/// # Safety
///
/// `table` NULL or a live handle; `out` NULL or valid for writing a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_material_from_albedo(
    table: *const BssrdfTable,
    albedo: BssrdfVec3,
    sigma_t_prime: BssrdfVec3,
    eta: f32,
    out: *mut *mut BssrdfMaterial,
) -> BssrdfStatus {
    // SAFETY: forwarded contract.
    unsafe {
        build(table, out, |t| {
            Ok(Material::from_albedo(
                t,
                albedo.into(),
                sigma_t_prime.into(),
                eta,
            ))
        })
    }
}

/// A material from absorption σa and reduced scattering σ's per channel (`from_reduced`).
///
/// # Safety
///
/// `table` NULL or a live handle; `out` NULL or valid for writing a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_material_from_reduced(
    table: *const BssrdfTable,
    sigma_a: BssrdfVec3,
    sigma_s_prime: BssrdfVec3,
    eta: f32,
    out: *mut *mut BssrdfMaterial,
) -> BssrdfStatus {
    // SAFETY: forwarded contract.
    unsafe {
        build(table, out, |t| {
            Ok(Material::from_reduced(
                t,
                sigma_a.into(),
                sigma_s_prime.into(),
                eta,
            ))
        })
    }
}

/// A material from absorption σa, scattering σs, anisotropy `g` and `eta`
/// (`from_coefficients`: σ's = (1 − g) σs).
///
/// # Safety
///
/// `table` NULL or a live handle; `out` NULL or valid for writing a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_material_from_coefficients(
    table: *const BssrdfTable,
    sigma_a: BssrdfVec3,
    sigma_s: BssrdfVec3,
    g: f32,
    eta: f32,
    out: *mut *mut BssrdfMaterial,
) -> BssrdfStatus {
    // SAFETY: forwarded contract.
    unsafe {
        build(table, out, |t| {
            Ok(Material::from_coefficients(
                t,
                sigma_a.into(),
                sigma_s.into(),
                g,
                eta,
            ))
        })
    }
}

/// A material from an artist's colour (target ρ_eff per channel) and reduced mean free path
/// per channel (`from_color`).
///
/// # Safety
///
/// `table` NULL or a live handle; `out` NULL or valid for writing a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_material_from_color(
    table: *const BssrdfTable,
    rho_eff: BssrdfVec3,
    mean_free_path: BssrdfVec3,
    eta: f32,
    out: *mut *mut BssrdfMaterial,
) -> BssrdfStatus {
    // SAFETY: forwarded contract.
    unsafe {
        build(table, out, |t| {
            Ok(Material::from_color(
                t,
                rho_eff.into(),
                mean_free_path.into(),
                eta,
            ))
        })
    }
}

/// A material from OpenPBR's subsurface parameters: `subsurface_color` (the multiple-scattering
/// albedo), `subsurface_radius` × `subsurface_radius_scale` (the mean free path 1/σt per
/// channel) and `subsurface_scatter_anisotropy` (the runtime's `Material::from_openpbr`).
///
/// # Safety
///
/// `table` NULL or a live handle; `out` NULL or valid for writing a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_material_from_openpbr(
    table: *const BssrdfTable,
    subsurface_color: BssrdfVec3,
    subsurface_radius: f32,
    subsurface_radius_scale: BssrdfVec3,
    subsurface_scatter_anisotropy: f32,
    eta: f32,
    out: *mut *mut BssrdfMaterial,
) -> BssrdfStatus {
    // SAFETY: forwarded contract.
    unsafe {
        build(table, out, |t| {
            Ok(Material::from_openpbr(
                t,
                subsurface_color.into(),
                subsurface_radius,
                subsurface_radius_scale.into(),
                subsurface_scatter_anisotropy,
                eta,
            ))
        })
    }
}

/// A material from glTF's scattering volume (`KHR_materials_volume_scatter` /
/// `KHR_materials_scatter` drafts over `KHR_materials_volume`, with `KHR_materials_ior`):
/// `multiscatter_color` (the multi-scatter albedo), `attenuation_color` and
/// `attenuation_distance` (the extinction σt = −ln(c)/d), `scatter_anisotropy` and `ior`
/// (the runtime's `Material::from_gltf`).
///
/// # Safety
///
/// `table` NULL or a live handle; `out` NULL or valid for writing a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_material_from_gltf(
    table: *const BssrdfTable,
    multiscatter_color: BssrdfVec3,
    attenuation_color: BssrdfVec3,
    attenuation_distance: f32,
    scatter_anisotropy: f32,
    ior: f32,
    out: *mut *mut BssrdfMaterial,
) -> BssrdfStatus {
    // SAFETY: forwarded contract.
    unsafe {
        build(table, out, |t| {
            Ok(Material::from_gltf(
                t,
                multiscatter_color.into(),
                attenuation_color.into(),
                attenuation_distance,
                scatter_anisotropy,
                ior,
            ))
        })
    }
}

/// A material from an Unreal Engine subsurface profile in Burley mode: `surface_albedo`,
/// `mean_free_path_color` × `mean_free_path_distance` (the runtime's `Material::from_unreal`:
/// σ't = 1/(0.6 ℓ), g = 0).
///
/// # Safety
///
/// `table` NULL or a live handle; `out` NULL or valid for writing a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_material_from_unreal(
    table: *const BssrdfTable,
    surface_albedo: BssrdfVec3,
    mean_free_path_color: BssrdfVec3,
    mean_free_path_distance: f32,
    eta: f32,
    out: *mut *mut BssrdfMaterial,
) -> BssrdfStatus {
    // SAFETY: forwarded contract.
    unsafe {
        build(table, out, |t| {
            Ok(Material::from_unreal(
                t,
                surface_albedo.into(),
                mean_free_path_color.into(),
                mean_free_path_distance,
                eta,
            ))
        })
    }
}

/// A measured preset by name (`"skin1"`, `"marble"`, ...; ASCII case-insensitive), lengths in
/// mm. Unknown names give [`BSSRDF_UNKNOWN_PRESET`], non-UTF-8 [`BSSRDF_INVALID_UTF8`].
///
/// # Safety
///
/// `table` NULL or a live handle; `name` NULL or a NUL-terminated string; `out` NULL or valid
/// for writing a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_material_from_preset(
    table: *const BssrdfTable,
    name: *const c_char,
    out: *mut *mut BssrdfMaterial,
) -> BssrdfStatus {
    let make = |t| {
        check(name, "name")?;
        // SAFETY: non-NULL (checked), NUL-terminated by contract; only read here.
        let name = unsafe { CStr::from_ptr(name) };
        let name = name
            .to_str()
            .map_err(|e| fail(BSSRDF_INVALID_UTF8, &format_args!("preset name: {e}")))?;
        let preset = Preset::by_name(name).ok_or_else(|| {
            fail(
                BSSRDF_UNKNOWN_PRESET,
                &format_args!("no preset is called {name:?}"),
            )
        })?;
        Ok(Material::from_preset(t, preset))
    };
    // SAFETY: forwarded contract.
    unsafe { build(table, out, make) }
}

/// Frees a material (NULL does nothing).
///
/// # Safety
///
/// `material` must be NULL or a handle from a `bssrdf_material_from_*` function not freed yet.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_material_free(material: *mut BssrdfMaterial) {
    if !material.is_null() && material.is_aligned() {
        // SAFETY: a live handle made by Box::into_raw (the caller's contract), freed once.
        drop(unsafe { Box::from_raw(material) });
    }
}

/// Multiplies every length of the material by `s` in place (a preset in mm used in metres:
/// `s` = 0.001); NaN, ≤ 0 or infinite `s` changes nothing. Not thread-safe against concurrent
/// queries of the same material.
///
/// # Safety
///
/// `material` NULL or a live handle no other thread is using.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_material_set_length_scale(
    material: *mut BssrdfMaterial,
    s: f32,
) -> BssrdfStatus {
    guard(|| {
        // SAFETY: the caller's contract (live, unaliased); NULL and alignment checked.
        let m = unsafe { get_mut(material, "material") }?;
        m.material = m.material.with_length_scale(s);
        Ok(())
    })
}

/// The material behind a handle.
///
/// # Safety
///
/// A non-NULL, aligned `m` must be a live handle.
pub(crate) unsafe fn material<'a>(
    m: *const BssrdfMaterial,
) -> Result<&'a Material<'static>, BssrdfStatus> {
    // SAFETY: forwarded contract.
    unsafe { get(m, "material") }.map(|m| &m.material)
}

/// Runs a query on a material and writes its result.
///
/// # Safety
///
/// `m` NULL or a live handle; `out` NULL or valid for writing a `T`.
pub(crate) unsafe fn query<T>(
    m: *const BssrdfMaterial,
    out: *mut T,
    f: impl FnOnce(&Material<'static>) -> T,
) -> BssrdfStatus {
    guard(|| {
        // SAFETY: the caller's contract; NULL and alignment checked.
        let m = unsafe { material(m) }?;
        check(out, "out")?;
        let v = f(m);
        // SAFETY: as above.
        unsafe { put(out, v, "out") }
    })
}

/// Writes the material's per-channel parameters to `*out`.
///
/// # Safety
///
/// `material` NULL or a live handle; `out` NULL or valid for writing a [`BssrdfMaterialInfo`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_material_info(
    material: *const BssrdfMaterial,
    out: *mut BssrdfMaterialInfo,
) -> BssrdfStatus {
    // SAFETY: forwarded contract.
    unsafe {
        query(material, out, |m| BssrdfMaterialInfo {
            sigma_t_prime: m.sigma_t_prime().into(),
            albedo: m.albedo().into(),
            sigma_a: m.sigma_a().into(),
            sigma_s_prime: m.sigma_s_prime().into(),
            rho_eff: m.rho_eff().into(),
            r_max: m.r_max().into(),
            eta: m.eta(),
        })
    }
}

/// Per-channel profile R(r) per unit area at physical radius `r`.
///
/// # Safety
///
/// `material` NULL or a live handle; `out` NULL or valid for writing a [`BssrdfVec3`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_material_profile(
    material: *const BssrdfMaterial,
    r: f32,
    out: *mut BssrdfVec3,
) -> BssrdfStatus {
    // SAFETY: forwarded contract.
    unsafe { query(material, out, |m| m.profile(r).into()) }
}

/// Per-channel radial pdf (per unit length) at physical radius `r`.
///
/// # Safety
///
/// `material` NULL or a live handle; `out` NULL or valid for writing a [`BssrdfVec3`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_material_pdf(
    material: *const BssrdfMaterial,
    r: f32,
    out: *mut BssrdfVec3,
) -> BssrdfStatus {
    // SAFETY: forwarded contract.
    unsafe { query(material, out, |m| m.pdf(r).into()) }
}

/// Per-channel area density pdf/(2πr) = R/ρ_eff at physical radius `r`.
///
/// # Safety
///
/// `material` NULL or a live handle; `out` NULL or valid for writing a [`BssrdfVec3`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_material_pdf_area(
    material: *const BssrdfMaterial,
    r: f32,
    out: *mut BssrdfVec3,
) -> BssrdfStatus {
    // SAFETY: forwarded contract.
    unsafe { query(material, out, |m| m.pdf_area(r).into()) }
}

/// Per-channel CDF at physical radius `r`.
///
/// # Safety
///
/// `material` NULL or a live handle; `out` NULL or valid for writing a [`BssrdfVec3`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_material_cdf(
    material: *const BssrdfMaterial,
    r: f32,
    out: *mut BssrdfVec3,
) -> BssrdfStatus {
    // SAFETY: forwarded contract.
    unsafe { query(material, out, |m| m.cdf(r).into()) }
}

/// One channel's profile at physical radius `r`.
/// `channel` 0, 1, 2 (larger reads 2).
///
/// # Safety
///
/// `material` NULL or a live handle; `out` NULL or valid for writing a float.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_material_profile_channel(
    material: *const BssrdfMaterial,
    channel: u32,
    r: f32,
    out: *mut f32,
) -> BssrdfStatus {
    // SAFETY: forwarded contract.
    unsafe { query(material, out, |m| m.profile_channel(channel as usize, r)) }
}

/// One channel's radial pdf at physical radius `r`.
/// `channel` 0, 1, 2 (larger reads 2).
///
/// # Safety
///
/// `material` NULL or a live handle; `out` NULL or valid for writing a float.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_material_pdf_channel(
    material: *const BssrdfMaterial,
    channel: u32,
    r: f32,
    out: *mut f32,
) -> BssrdfStatus {
    // SAFETY: forwarded contract.
    unsafe { query(material, out, |m| m.pdf_channel(channel as usize, r)) }
}

/// One channel's sampled radius for random number `u`.
/// `channel` 0, 1, 2 (larger reads 2).
///
/// # Safety
///
/// `material` NULL or a live handle; `out` NULL or valid for writing a float.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_material_sample(
    material: *const BssrdfMaterial,
    channel: u32,
    u: f32,
    out: *mut f32,
) -> BssrdfStatus {
    // SAFETY: forwarded contract.
    unsafe { query(material, out, |m| m.sample(channel as usize, u)) }
}

/// One-sample MIS over channels: picks a channel with `u` and reuses `u` rescaled for the
/// radius; writes both.
///
/// # Safety
///
/// `material` NULL or a live handle; `channel` and `radius` NULL or valid for writing.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_material_sample_radius(
    material: *const BssrdfMaterial,
    u: f32,
    channel: *mut u32,
    radius: *mut f32,
) -> BssrdfStatus {
    guard(|| {
        // SAFETY: the caller's contract; every pointer is checked for NULL and alignment.
        let m = unsafe { self::material(material) }?;
        check(channel, "channel")?;
        check(radius, "radius")?;
        let (c, r) = m.sample_radius(u);
        // SAFETY: both checked above, writable by contract.
        unsafe {
            put(channel, c as u32, "channel")?;
            put(radius, r, "radius")
        }
    })
}

/// [`bssrdf_material_sample_radius`] and the density of the radius it returns, from one
/// lookup (the runtime's `Material::sample_radius_pdf`): the channel and radius are
/// `bssrdf_material_sample_radius`'s, bit for bit; `pdf` is the one-sample MIS density there,
/// within the interval tables' resampling error (≤ 1e-4 relative where the density is ≥ 1e-3
/// of its peak) of [`bssrdf_material_pdf_radius`] at that radius, at about half the cost of
/// the two calls.
///
/// # Safety
///
/// `material` NULL or a live handle; `channel`, `radius` and `pdf` NULL or valid for writing.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_material_sample_radius_pdf(
    material: *const BssrdfMaterial,
    u: f32,
    channel: *mut u32,
    radius: *mut f32,
    pdf: *mut f32,
) -> BssrdfStatus {
    guard(|| {
        // SAFETY: the caller's contract; every pointer is checked for NULL and alignment.
        let m = unsafe { self::material(material) }?;
        check(channel, "channel")?;
        check(radius, "radius")?;
        check(pdf, "pdf")?;
        let (c, r, p) = m.sample_radius_pdf(u);
        // SAFETY: all three checked above, writable by contract.
        unsafe {
            put(channel, c as u32, "channel")?;
            put(radius, r, "radius")?;
            put(pdf, p, "pdf")
        }
    })
}

/// Density of [`bssrdf_material_sample_radius`]: the mean of the channels' pdfs at `r`.
///
/// # Safety
///
/// `material` NULL or a live handle; `out` NULL or valid for writing a float.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_material_pdf_radius(
    material: *const BssrdfMaterial,
    r: f32,
    out: *mut f32,
) -> BssrdfStatus {
    // SAFETY: forwarded contract.
    unsafe { query(material, out, |m| m.pdf_radius(r)) }
}

fn rgb_step(m: &Material<'_>, u: f32) -> BssrdfRgbStep {
    let (channel, radius) = m.sample_radius(u);
    let pdf = m.pdf(radius);
    BssrdfRgbStep {
        channel: channel as u32,
        radius,
        profile: m.profile(radius).into(),
        pdf: pdf.into(),
        pdf_radius: (pdf.x + pdf.y + pdf.z) / 3.0,
    }
}

/// The RGB step of a radial estimator: [`bssrdf_material_sample_radius`] at `u`, then the
/// per-channel profile and pdf there and their MIS density (`pdf_radius`).
///
/// # Safety
///
/// `material` NULL or a live handle; `out` NULL or valid for writing a [`BssrdfRgbStep`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_material_rgb_step(
    material: *const BssrdfMaterial,
    u: f32,
    out: *mut BssrdfRgbStep,
) -> BssrdfStatus {
    // SAFETY: forwarded contract.
    unsafe { query(material, out, |m| rgb_step(m, u)) }
}

/// [`bssrdf_material_rgb_step`] for `count` random numbers: `out[i]` for `u[i]`. `count` = 0
/// does nothing (the pointers may then be NULL).
///
/// # Safety
///
/// `material` NULL or a live handle; `u` NULL or valid for reading `count` floats; `out` NULL
/// or valid for writing `count` steps.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_material_rgb_step_many(
    material: *const BssrdfMaterial,
    u: *const f32,
    out: *mut BssrdfRgbStep,
    count: usize,
) -> BssrdfStatus {
    guard(|| {
        // SAFETY: the caller's contract; NULL and alignment checked.
        let m = unsafe { self::material(material) }?;
        check_many(u, count, "u")?;
        check_many(out, count, "out")?;
        for i in 0..count {
            // SAFETY: i < count; both arrays valid for `count` aligned elements (checked
            // non-NULL/aligned, valid by contract); read and write by value.
            unsafe { out.add(i).write(rgb_step(m, u.add(i).read())) };
        }
        Ok(())
    })
}

/// `out[i]` = [`bssrdf_material_pdf_radius`] at `r[i]` for i < `count`; `count` = 0 does
/// nothing; `r` and `out` may overlap.
///
/// # Safety
///
/// `material` NULL or a live handle; `r` NULL or valid for reading `count` floats; `out` NULL
/// or valid for writing `count` floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_material_pdf_radius_many(
    material: *const BssrdfMaterial,
    r: *const f32,
    out: *mut f32,
    count: usize,
) -> BssrdfStatus {
    guard(|| {
        // SAFETY: the caller's contract; NULL and alignment checked.
        let m = unsafe { self::material(material) }?;
        check_many(r, count, "r")?;
        check_many(out, count, "out")?;
        for i in 0..count {
            // SAFETY: i < count; both arrays valid for `count` aligned floats; by value.
            unsafe { out.add(i).write(m.pdf_radius(r.add(i).read())) };
        }
        Ok(())
    })
}

/// The exit Fresnel lobe Sw(cos θ) of the material (normalised with the first Fresnel moment).
///
/// # Safety
///
/// `material` NULL or a live handle; `out` NULL or valid for writing a float.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_material_directional(
    material: *const BssrdfMaterial,
    cos_theta: f32,
    out: *mut f32,
) -> BssrdfStatus {
    // SAFETY: forwarded contract.
    unsafe { query(material, out, |m| m.directional().eval(cos_theta)) }
}

/// Fresnel reflectance for unpolarised light at `cos_theta` into a medium of relative index
/// `eta` (total, no pointers).
#[unsafe(no_mangle)]
pub extern "C" fn bssrdf_fresnel_reflectance(cos_theta: f32, eta: f32) -> f32 {
    fresnel::reflectance(cos_theta, eta)
}

/// Fresnel transmittance 1 − reflectance.
#[unsafe(no_mangle)]
pub extern "C" fn bssrdf_fresnel_transmittance(cos_theta: f32, eta: f32) -> f32 {
    fresnel::transmittance(cos_theta, eta)
}

/// First Fresnel moment of internal reflection at `eta`.
#[unsafe(no_mangle)]
pub extern "C" fn bssrdf_fresnel_first_moment(eta: f32) -> f32 {
    fresnel::first_moment(eta)
}
