//! Prepared tables: a table decoded once into f32 cubics (the runtime's `PreparedTable`), for
//! queries at a free albedo per call (textured materials), 2–11× faster than the table handle.

use crate::guard::guard;
use crate::ptr::{check, check_many, get, put};
use crate::status::*;
use crate::table::BssrdfTable;
use bssrdf_runtime::{Cubic, PreparedTable};

/// A table decoded into storage this handle owns (≈ 300 KB for a default table; opaque; free
/// with [`bssrdf_prepared_free`]). It keeps no reference to the table handle, only to the
/// table's bytes, which it no longer reads.
pub struct BssrdfPreparedTable {
    prepared: PreparedTable<'static>,
    /// The storage `prepared` reads, from `Box::into_raw`; freed in `Drop`.
    storage: *mut [Cubic],
}

// SAFETY: the handle is immutable after creation; `storage` is only freed by Drop, which needs
// exclusive ownership. Sharing `&BssrdfPreparedTable` across threads shares only reads.
unsafe impl Send for BssrdfPreparedTable {}
// SAFETY: as above: every method reads.
unsafe impl Sync for BssrdfPreparedTable {}

impl Drop for BssrdfPreparedTable {
    fn drop(&mut self) {
        // SAFETY: `storage` came from Box::into_raw in `bssrdf_prepared_new` and is freed only
        // here, once; `prepared`, which borrows it, is never used after this.
        drop(unsafe { Box::from_raw(self.storage) });
    }
}

/// Decodes `table` once into a prepared table (the runtime's `Table::prepare`).
///
/// # Safety
///
/// `table` NULL or a live handle; `out` NULL or valid for writing a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_prepared_new(
    table: *const BssrdfTable,
    out: *mut *mut BssrdfPreparedTable,
) -> BssrdfStatus {
    guard(|| {
        // SAFETY: the caller's contract; NULL and alignment checked.
        let t = unsafe { get(table, "table") }?;
        check(out, "out")?;
        let len = PreparedTable::storage_len(&t.table);
        let storage: *mut [Cubic] = Box::into_raw(vec![[0.0f32; 4]; len].into_boxed_slice());
        // SAFETY: fresh from Box::into_raw, uniquely owned by the handle built below, which
        // frees it (Drop) only after its last use.
        let view: &'static mut [Cubic] = unsafe { &mut *storage };
        let prepared = match t.table.prepare(view) {
            Ok(p) => p,
            Err(e) => {
                // SAFETY: as above; nothing borrows it any more.
                drop(unsafe { Box::from_raw(storage) });
                return Err(fail(BSSRDF_BAD_LENGTH, &format_args!("{e}")));
            }
        };
        let handle = Box::into_raw(Box::new(BssrdfPreparedTable { prepared, storage }));
        // SAFETY: `out` checked non-NULL and aligned, writable by contract.
        unsafe { put(out, handle, "out") }
    })
}

/// Frees a prepared table from [`bssrdf_prepared_new`] (NULL does nothing).
///
/// # Safety
///
/// `prepared` must be NULL or a handle from [`bssrdf_prepared_new`] not freed yet.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_prepared_free(prepared: *mut BssrdfPreparedTable) {
    if !prepared.is_null() && prepared.is_aligned() {
        // SAFETY: a live handle from Box::into_raw (the caller's contract), freed once.
        drop(unsafe { Box::from_raw(prepared) });
    }
}

/// Runs a scalar query on a prepared table and writes its result.
///
/// # Safety
///
/// `p` NULL or a live handle; `out` NULL or valid for writing a float.
unsafe fn query(
    p: *const BssrdfPreparedTable,
    out: *mut f32,
    f: impl FnOnce(&PreparedTable<'static>) -> f32,
) -> BssrdfStatus {
    guard(|| {
        // SAFETY: the caller's contract; NULL and alignment are checked before use.
        let p = unsafe { get(p, "prepared") }?;
        check(out, "out")?;
        let v = f(&p.prepared);
        // SAFETY: as above.
        unsafe { put(out, v, "out") }
    })
}

/// Effective albedo ρ_eff(α').
///
/// # Safety
///
/// `prepared` NULL or a live handle; `out` NULL or valid for writing a float.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_prepared_rho_eff(
    prepared: *const BssrdfPreparedTable,
    albedo: f32,
    out: *mut f32,
) -> BssrdfStatus {
    // SAFETY: forwarded contract for `prepared` and `out`.
    unsafe { query(prepared, out, |p| p.rho_eff(albedo)) }
}

/// Radial density 2πr R(r)/ρ_eff at optical radius `r`.
///
/// # Safety
///
/// `prepared` NULL or a live handle; `out` NULL or valid for writing a float.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_prepared_pdf(
    prepared: *const BssrdfPreparedTable,
    albedo: f32,
    r: f32,
    out: *mut f32,
) -> BssrdfStatus {
    // SAFETY: forwarded contract for `prepared` and `out`.
    unsafe { query(prepared, out, |p| p.pdf(albedo, r)) }
}

/// Diffuse reflectance R(r) per unit area (optical units).
///
/// # Safety
///
/// `prepared` NULL or a live handle; `out` NULL or valid for writing a float.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_prepared_profile(
    prepared: *const BssrdfPreparedTable,
    albedo: f32,
    r: f32,
    out: *mut f32,
) -> BssrdfStatus {
    // SAFETY: forwarded contract for `prepared` and `out`.
    unsafe { query(prepared, out, |p| p.profile(albedo, r)) }
}

/// ∫₀^r pdf.
///
/// # Safety
///
/// `prepared` NULL or a live handle; `out` NULL or valid for writing a float.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_prepared_cdf(
    prepared: *const BssrdfPreparedTable,
    albedo: f32,
    r: f32,
    out: *mut f32,
) -> BssrdfStatus {
    // SAFETY: forwarded contract for `prepared` and `out`.
    unsafe { query(prepared, out, |p| p.cdf(albedo, r)) }
}

/// The optical radius with cdf = `u` (importance sampling).
///
/// # Safety
///
/// `prepared` NULL or a live handle; `out` NULL or valid for writing a float.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_prepared_sample(
    prepared: *const BssrdfPreparedTable,
    albedo: f32,
    u: f32,
    out: *mut f32,
) -> BssrdfStatus {
    // SAFETY: forwarded contract for `prepared` and `out`.
    unsafe { query(prepared, out, |p| p.sample(albedo, u)) }
}

/// The radius holding fraction `q` of the energy.
///
/// # Safety
///
/// `prepared` NULL or a live handle; `out` NULL or valid for writing a float.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_prepared_r_max(
    prepared: *const BssrdfPreparedTable,
    albedo: f32,
    q: f32,
    out: *mut f32,
) -> BssrdfStatus {
    // SAFETY: forwarded contract for `prepared` and `out`.
    unsafe { query(prepared, out, |p| p.r_max(albedo, q)) }
}

/// The albedo α' whose ρ_eff is `rho`.
///
/// # Safety
///
/// `prepared` NULL or a live handle; `out` NULL or valid for writing a float.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_prepared_albedo_from_rho_eff(
    prepared: *const BssrdfPreparedTable,
    rho: f32,
    out: *mut f32,
) -> BssrdfStatus {
    // SAFETY: forwarded contract for `prepared` and `out`.
    unsafe { query(prepared, out, |p| p.albedo_from_rho_eff(rho)) }
}

/// Many radii for one albedo: `out[i]` = `sample(albedo, u[i])` bit for bit, for i < `count`
/// (the runtime's `PreparedTable::sample_many`). `count` = 0 does nothing (the pointers may
/// then be NULL); `u` and `out` may be the same array.
///
/// # Safety
///
/// `prepared` NULL or a live handle; `u` NULL or valid for reading `count` floats; `out` NULL
/// or valid for writing `count` floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_prepared_sample_many(
    prepared: *const BssrdfPreparedTable,
    albedo: f32,
    u: *const f32,
    out: *mut f32,
    count: usize,
) -> BssrdfStatus {
    guard(|| {
        // SAFETY: the caller's contract; NULL and alignment checked.
        let p = unsafe { get(prepared, "prepared") }?;
        if count == 0 {
            return Ok(());
        }
        check_many(u, count, "u")?;
        check_many(out.cast_const(), count, "out")?;
        // In chunks through a local copy, so `u` and `out` may alias.
        let mut buf = [0.0f32; 256];
        let mut res = [0.0f32; 256];
        let mut done = 0;
        while done < count {
            let n = (count - done).min(256);
            // SAFETY: `u` is valid for `count` floats (contract; checked non-NULL, aligned,
            // not oversized); this reads floats done..done + n of them.
            buf[..n].copy_from_slice(unsafe { core::slice::from_raw_parts(u.add(done), n) });
            p.prepared.sample_many(albedo, &buf[..n], &mut res[..n]);
            // SAFETY: `out` is valid for writing `count` floats (contract, checked as above).
            unsafe { core::slice::from_raw_parts_mut(out.add(done), n) }.copy_from_slice(&res[..n]);
            done += n;
        }
        Ok(())
    })
}
