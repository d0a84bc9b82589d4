//! Tables: load/validate from caller-owned bytes, header info, every query, slice variants.

use crate::guard::guard;
use crate::ptr::{check_many, get, put};
use crate::status::*;
use crate::types::BssrdfTableInfo;
use bssrdf_runtime::format::VERSION;
use bssrdf_runtime::{FormatError, Table};

/// A validated table borrowing the caller's bytes (opaque; free with [`bssrdf_table_free`]).
pub struct BssrdfTable {
    pub(crate) table: Table<'static>,
    len: usize,
}

/// The status for a format error (a newer runtime's extra variants → [`BSSRDF_BAD_FORMAT`]).
fn format_status(e: &FormatError) -> BssrdfStatus {
    use FormatError as F;
    let code = if matches!(e, F::TooShort { .. }) {
        BSSRDF_TOO_SHORT
    } else if matches!(e, F::BadMagic) {
        BSSRDF_BAD_MAGIC
    } else if matches!(e, F::UnsupportedVersion { .. }) {
        BSSRDF_UNSUPPORTED_VERSION
    } else if matches!(e, F::BadHeaderField { .. }) {
        BSSRDF_BAD_HEADER_FIELD
    } else if matches!(e, F::BadOffset { .. }) {
        BSSRDF_BAD_OFFSET
    } else if matches!(e, F::BadLength { .. }) {
        BSSRDF_LENGTH_MISMATCH
    } else if matches!(e, F::ChecksumMismatch { .. }) {
        BSSRDF_CHECKSUM_MISMATCH
    } else if matches!(e, F::BadValue { .. }) {
        BSSRDF_BAD_VALUE
    } else if matches!(e, F::NotMonotone { .. }) {
        BSSRDF_NOT_MONOTONE
    } else {
        BSSRDF_BAD_FORMAT
    };
    fail(code, &format_args!("invalid table: {e}"))
}

/// Parses `len` bytes at `bytes` as a table.
///
/// # Safety
///
/// A non-NULL `bytes` must be valid for reading `len` bytes, unchanged for `'static` (in C
/// terms: until the table and its materials are freed).
unsafe fn parse(bytes: *const u8, len: usize) -> Result<(Table<'static>, usize), BssrdfStatus> {
    check_many(bytes, len.max(1), "bytes")?;
    // SAFETY: `bytes` is non-NULL (checked; u8 needs no alignment), `len` ≤ isize::MAX
    // (checked), and the caller keeps the bytes alive and unchanged while the table lives.
    let slice: &'static [u8] = unsafe { core::slice::from_raw_parts(bytes, len) };
    Table::from_bytes(slice)
        .map(|t| (t, len))
        .map_err(|e| format_status(&e))
}

/// Validates `len` bytes at `bytes` as a table without keeping anything: [`BSSRDF_OK`] or the
/// first check that fails (`BSSRDF_TOO_SHORT`, `BSSRDF_BAD_MAGIC`, ..., `BSSRDF_NOT_MONOTONE`).
///
/// # Safety
///
/// `bytes` must be NULL or valid for reading `len` bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_table_validate(bytes: *const u8, len: usize) -> BssrdfStatus {
    // SAFETY: the caller's contract for `bytes`; nothing borrows them past this call.
    guard(|| unsafe { parse(bytes, len) }.map(|_| ()))
}

/// Validates `len` bytes at `bytes` in place (no copy) and writes a new table handle to
/// `*out`. The bytes must stay alive and unchanged until the table and every material made from
/// it are freed. Any alignment of `bytes` is fine.
///
/// # Safety
///
/// `bytes` must be NULL or valid for reading `len` bytes for the table's life; `out` must be
/// NULL or valid for writing a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_table_load(
    bytes: *const u8,
    len: usize,
    out: *mut *mut BssrdfTable,
) -> BssrdfStatus {
    guard(|| {
        crate::ptr::check(out, "out")?;
        // SAFETY: the caller's contract for `bytes` (valid and unchanged while the table lives).
        let (table, len) = unsafe { parse(bytes, len) }?;
        let handle = Box::into_raw(Box::new(BssrdfTable { table, len }));
        // SAFETY: `out` is non-NULL and aligned (checked above), writable by contract.
        unsafe { put(out, handle, "out") }
    })
}

/// Frees a table from [`bssrdf_table_load`] (NULL does nothing). Materials made from it stay
/// valid (they hold their own copy of the table view; the bytes must still be alive).
///
/// # Safety
///
/// `table` must be NULL or a handle from [`bssrdf_table_load`] not freed yet.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_table_free(table: *mut BssrdfTable) {
    if !table.is_null() && table.is_aligned() {
        // SAFETY: a live handle from `bssrdf_table_load` (the caller's contract), made by
        // Box::into_raw, freed once.
        drop(unsafe { Box::from_raw(table) });
    }
}

/// The table behind a handle.
///
/// # Safety
///
/// A non-NULL, aligned `t` must be a live handle.
unsafe fn table<'a>(t: *const BssrdfTable) -> Result<&'a BssrdfTable, BssrdfStatus> {
    // SAFETY: forwarded contract: a live, immutable handle.
    unsafe { get(t, "table") }
}

/// Runs a scalar query on a table and writes its result.
///
/// # Safety
///
/// `t` NULL or a live handle; `out` NULL or valid for writing a float.
unsafe fn query(
    t: *const BssrdfTable,
    out: *mut f32,
    f: impl FnOnce(&Table<'static>) -> f32,
) -> BssrdfStatus {
    guard(|| {
        // SAFETY: the caller's contract for `t` and `out`; both are checked for NULL and
        // alignment before use.
        let t = unsafe { table(t) }?;
        crate::ptr::check(out, "out")?;
        let v = f(&t.table);
        // SAFETY: as above.
        unsafe { put(out, v, "out") }
    })
}

/// Writes what the table's header says to `*out`.
///
/// # Safety
///
/// `table` NULL or a live handle; `out` NULL or valid for writing a [`BssrdfTableInfo`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_table_info(
    table: *const BssrdfTable,
    out: *mut BssrdfTableInfo,
) -> BssrdfStatus {
    guard(|| {
        // SAFETY: the caller's contract; NULL and alignment are checked.
        let t = unsafe { self::table(table) }?;
        let h = t.table.header();
        let info = BssrdfTableInfo {
            format_version: u32::from(VERSION),
            model: h.model as u32,
            variant: u32::from(h.variant),
            precision_bytes: h.precision.size() as u32,
            eta: h.eta,
            g: h.g,
            rho_max: h.rho_max,
            n_albedo: u32::from(h.n_albedo),
            n_radius: u32::from(h.n_radius),
            n_u: u32::from(h.n_u),
            n_rho: u32::from(h.n_rho),
            byte_len: t.len,
        };
        // SAFETY: the caller's contract for `out`; NULL and alignment are checked.
        unsafe { put(out, info, "out") }
    })
}

/// Diffuse reflectance profile R(α', r) per unit area at optical radius `r`.
///
/// # Safety
///
/// `table` NULL or a live handle; `out` NULL or valid for writing a float.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_table_profile(
    table: *const BssrdfTable,
    albedo: f32,
    r: f32,
    out: *mut f32,
) -> BssrdfStatus {
    // SAFETY: forwarded contract for `table` and `out`.
    unsafe { query(table, out, |t| t.profile(albedo, r)) }
}

/// Radial density 2πr R(r)/ρ_eff of [`bssrdf_table_sample`] at optical radius `r`.
///
/// # Safety
///
/// `table` NULL or a live handle; `out` NULL or valid for writing a float.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_table_pdf(
    table: *const BssrdfTable,
    albedo: f32,
    r: f32,
    out: *mut f32,
) -> BssrdfStatus {
    // SAFETY: forwarded contract for `table` and `out`.
    unsafe { query(table, out, |t| t.pdf(albedo, r)) }
}

/// CDF of the radial density at optical radius `r`.
///
/// # Safety
///
/// `table` NULL or a live handle; `out` NULL or valid for writing a float.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_table_cdf(
    table: *const BssrdfTable,
    albedo: f32,
    r: f32,
    out: *mut f32,
) -> BssrdfStatus {
    // SAFETY: forwarded contract for `table` and `out`.
    unsafe { query(table, out, |t| t.cdf(albedo, r)) }
}

/// The optical radius with cdf = `u` (importance sampling).
///
/// # Safety
///
/// `table` NULL or a live handle; `out` NULL or valid for writing a float.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_table_sample(
    table: *const BssrdfTable,
    albedo: f32,
    u: f32,
    out: *mut f32,
) -> BssrdfStatus {
    // SAFETY: forwarded contract for `table` and `out`.
    unsafe { query(table, out, |t| t.sample(albedo, u)) }
}

/// The radius holding fraction `q` of the energy.
///
/// # Safety
///
/// `table` NULL or a live handle; `out` NULL or valid for writing a float.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_table_r_max(
    table: *const BssrdfTable,
    albedo: f32,
    q: f32,
    out: *mut f32,
) -> BssrdfStatus {
    // SAFETY: forwarded contract for `table` and `out`.
    unsafe { query(table, out, |t| t.r_max(albedo, q)) }
}

/// Effective albedo ρ_eff(α').
///
/// # Safety
///
/// `table` NULL or a live handle; `out` NULL or valid for writing a float.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_table_rho_eff(
    table: *const BssrdfTable,
    albedo: f32,
    out: *mut f32,
) -> BssrdfStatus {
    // SAFETY: forwarded contract for `table` and `out`.
    unsafe { query(table, out, |t| t.rho_eff(albedo)) }
}

/// The albedo α' whose ρ_eff is `rho` (an artist's colour → albedo).
///
/// # Safety
///
/// `table` NULL or a live handle; `out` NULL or valid for writing a float.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_table_albedo_from_rho_eff(
    table: *const BssrdfTable,
    rho: f32,
    out: *mut f32,
) -> BssrdfStatus {
    // SAFETY: forwarded contract for `table` and `out`.
    unsafe { query(table, out, |t| t.albedo_from_rho_eff(rho)) }
}

/// The row's last radius r_end(α'): every density is 0 beyond it.
///
/// # Safety
///
/// `table` NULL or a live handle; `out` NULL or valid for writing a float.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_table_r_end(
    table: *const BssrdfTable,
    albedo: f32,
    out: *mut f32,
) -> BssrdfStatus {
    // SAFETY: forwarded contract for `table` and `out`.
    unsafe { query(table, out, |t| t.r_end(albedo)) }
}

/// Floats handled per chunk by the slice functions (copied through stack buffers, so inputs
/// and outputs may overlap, even be the same array).
const CHUNK: usize = 64;

/// `out[i] = f(a[i], x[i])` for i < count, through stack chunks.
///
/// # Safety
///
/// `t` NULL or a live handle; `a`, `x` NULL or valid for reading `count` floats; `out` NULL or
/// valid for writing `count` floats.
unsafe fn eval_into(
    t: *const BssrdfTable,
    a: *const f32,
    x: *const f32,
    out: *mut f32,
    count: usize,
    f: impl Fn(&Table<'static>, &[f32], &[f32], &mut [f32]),
) -> BssrdfStatus {
    guard(|| {
        // SAFETY: the caller's contract; NULL and alignment checked.
        let t = unsafe { table(t) }?;
        check_many(a, count, "albedo")?;
        check_many(x, count, "x")?;
        check_many(out, count, "out")?;
        let (mut ab, mut xb, mut ob) = ([0f32; CHUNK], [0f32; CHUNK], [0f32; CHUNK]);
        let mut i = 0;
        while i < count {
            let n = (count - i).min(CHUNK);
            for k in 0..n {
                // SAFETY: i + k < count, and `a`, `x` are valid for `count` aligned floats
                // (checked non-NULL/aligned; valid by contract). Read by value: no reference
                // to C memory is held, so `out` may alias them.
                unsafe {
                    ab[k] = a.add(i + k).read();
                    xb[k] = x.add(i + k).read();
                }
            }
            f(&t.table, &ab[..n], &xb[..n], &mut ob[..n]);
            for (k, &v) in ob[..n].iter().enumerate() {
                // SAFETY: i + k < count and `out` is valid for `count` aligned floats.
                unsafe { out.add(i + k).write(v) };
            }
            i += n;
        }
        Ok(())
    })
}

fn each(f: impl Fn(f32, f32) -> f32) -> impl Fn(&[f32], &[f32], &mut [f32]) {
    move |a, x, o| {
        for ((o, &a), &x) in o.iter_mut().zip(a).zip(x) {
            *o = f(a, x);
        }
    }
}

/// `out[i] = profile(albedo[i], r[i])` for i < `count`.
/// `count` = 0 does nothing (the pointers may then be NULL); inputs and output may overlap.
///
/// # Safety
///
/// `table` NULL or a live handle; `albedo` and `r` NULL or valid for reading `count` floats;
/// `out` NULL or valid for writing `count` floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_table_profile_into(
    table: *const BssrdfTable,
    albedo: *const f32,
    r: *const f32,
    out: *mut f32,
    count: usize,
) -> BssrdfStatus {
    // SAFETY: forwarded contract.
    unsafe {
        eval_into(table, albedo, r, out, count, |t, a, x, o| {
            each(|a, r| t.profile(a, r))(a, x, o)
        })
    }
}

/// `out[i] = pdf(albedo[i], r[i])` for i < `count`.
/// `count` = 0 does nothing (the pointers may then be NULL); inputs and output may overlap.
///
/// # Safety
///
/// `table` NULL or a live handle; `albedo` and `r` NULL or valid for reading `count` floats;
/// `out` NULL or valid for writing `count` floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_table_pdf_into(
    table: *const BssrdfTable,
    albedo: *const f32,
    r: *const f32,
    out: *mut f32,
    count: usize,
) -> BssrdfStatus {
    // SAFETY: forwarded contract.
    unsafe {
        eval_into(table, albedo, r, out, count, |t, a, x, o| {
            each(|a, r| t.pdf(a, r))(a, x, o)
        })
    }
}

/// `out[i] = cdf(albedo[i], r[i])` for i < `count`.
/// `count` = 0 does nothing (the pointers may then be NULL); inputs and output may overlap.
///
/// # Safety
///
/// `table` NULL or a live handle; `albedo` and `r` NULL or valid for reading `count` floats;
/// `out` NULL or valid for writing `count` floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_table_cdf_into(
    table: *const BssrdfTable,
    albedo: *const f32,
    r: *const f32,
    out: *mut f32,
    count: usize,
) -> BssrdfStatus {
    // SAFETY: forwarded contract.
    unsafe {
        eval_into(table, albedo, r, out, count, |t, a, x, o| {
            each(|a, r| t.cdf(a, r))(a, x, o)
        })
    }
}

/// `out[i] = sample(albedo[i], u[i])` for i < `count` (the runtime's `sample_into`).
/// `count` = 0 does nothing (the pointers may then be NULL); inputs and output may overlap.
///
/// # Safety
///
/// `table` NULL or a live handle; `albedo` and `u` NULL or valid for reading `count` floats;
/// `out` NULL or valid for writing `count` floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_table_sample_into(
    table: *const BssrdfTable,
    albedo: *const f32,
    u: *const f32,
    out: *mut f32,
    count: usize,
) -> BssrdfStatus {
    // SAFETY: forwarded contract.
    unsafe {
        eval_into(table, albedo, u, out, count, |t, a, u, o| {
            t.sample_into(a, u, o)
        })
    }
}

/// Many radii for one albedo: `out[i]` = the runtime's `sample_many(albedo, u)[i]`, i.e. the
/// albedo's rows blended once (`Table::channel`) and sampled per `u[i]`, for i < `count`.
/// `count` = 0 does nothing (the pointers may then be NULL); `u` and `out` may overlap.
///
/// # Safety
///
/// `table` NULL or a live handle; `u` NULL or valid for reading `count` floats; `out` NULL or
/// valid for writing `count` floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_table_sample_many(
    table: *const BssrdfTable,
    albedo: f32,
    u: *const f32,
    out: *mut f32,
    count: usize,
) -> BssrdfStatus {
    guard(|| {
        // SAFETY: the caller's contract; NULL and alignment checked.
        let t = unsafe { self::table(table) }?;
        check_many(u, count, "u")?;
        check_many(out, count, "out")?;
        let channel = t.table.channel(albedo);
        for i in 0..count {
            // SAFETY: i < count; `u` and `out` are valid for `count` aligned floats (checked
            // non-NULL/aligned, valid by contract); read then write by value, so they may alias.
            unsafe {
                let x = u.add(i).read();
                let r = match &channel {
                    Some(c) => c.sample(x),
                    None => t.table.sample(albedo, x),
                };
                out.add(i).write(r);
            }
        }
        Ok(())
    })
}
