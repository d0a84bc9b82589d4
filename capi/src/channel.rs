//! One albedo's rows blended once (`Table::channel`): 1-D queries for repeated use at a fixed
//! albedo.

use crate::guard::guard;
use crate::ptr::{check, check_many, get, put};
use crate::status::BssrdfStatus;
use crate::table::BssrdfTable;
use bssrdf_runtime::{Channel, Table};

/// A table's rows blended at one albedo (opaque; free with [`bssrdf_channel_free`]). It
/// borrows the table's bytes, not the table handle. For a table whose rows are too long to
/// prepare (no default table), it answers through the table at the same albedo.
pub struct BssrdfChannel {
    table: Table<'static>,
    albedo: f32,
    channel: Option<Channel>,
}

impl BssrdfChannel {
    fn pdf(&self, r: f32) -> f32 {
        match &self.channel {
            Some(c) => c.pdf(r),
            None => self.table.pdf(self.albedo, r),
        }
    }
    fn profile(&self, r: f32) -> f32 {
        match &self.channel {
            Some(c) => c.profile(r),
            None => self.table.profile(self.albedo, r),
        }
    }
    fn cdf(&self, r: f32) -> f32 {
        match &self.channel {
            Some(c) => c.cdf(r),
            None => self.table.cdf(self.albedo, r),
        }
    }
    fn sample(&self, u: f32) -> f32 {
        match &self.channel {
            Some(c) => c.sample(u),
            None => self.table.sample(self.albedo, u),
        }
    }
}

/// Blends `table`'s rows at `albedo` (clamped into [0, 1], NaN → 0) and writes the new handle
/// to `*out`.
///
/// # Safety
///
/// `table` NULL or a live handle; `out` NULL or valid for writing a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_table_channel(
    table: *const BssrdfTable,
    albedo: f32,
    out: *mut *mut BssrdfChannel,
) -> BssrdfStatus {
    guard(|| {
        // SAFETY: the caller's contract; NULL and alignment checked.
        let t = unsafe { get(table, "table") }?.table;
        check(out, "out")?;
        let albedo = if albedo.is_nan() {
            0.0
        } else {
            albedo.clamp(0.0, 1.0)
        };
        let handle = Box::into_raw(Box::new(BssrdfChannel {
            table: t,
            albedo,
            channel: t.channel(albedo),
        }));
        // SAFETY: checked above; writable by contract.
        unsafe { put(out, handle, "out") }
    })
}

/// Frees a channel (NULL does nothing).
///
/// # Safety
///
/// `channel` must be NULL or a handle from [`bssrdf_table_channel`] not freed yet.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_channel_free(channel: *mut BssrdfChannel) {
    if !channel.is_null() && channel.is_aligned() {
        // SAFETY: a live handle made by Box::into_raw (the caller's contract), freed once.
        drop(unsafe { Box::from_raw(channel) });
    }
}

/// Runs a query on a channel and writes its result.
///
/// # Safety
///
/// `c` NULL or a live handle; `out` NULL or valid for writing a float.
unsafe fn query(
    c: *const BssrdfChannel,
    out: *mut f32,
    f: impl FnOnce(&BssrdfChannel) -> f32,
) -> BssrdfStatus {
    guard(|| {
        // SAFETY: the caller's contract; NULL and alignment checked.
        let c = unsafe { get(c, "channel") }?;
        check(out, "out")?;
        let v = f(c);
        // SAFETY: as above.
        unsafe { put(out, v, "out") }
    })
}

/// The albedo the rows were blended at, ρ_eff there and the last radius r_end.
///
/// # Safety
///
/// `channel` NULL or a live handle; the three out-pointers NULL or valid for writing a float.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_channel_info(
    channel: *const BssrdfChannel,
    albedo: *mut f32,
    rho_eff: *mut f32,
    r_end: *mut f32,
) -> BssrdfStatus {
    guard(|| {
        // SAFETY: the caller's contract; every pointer is checked for NULL and alignment.
        let c = unsafe { get(channel, "channel") }?;
        check(albedo, "albedo")?;
        check(rho_eff, "rho_eff")?;
        check(r_end, "r_end")?;
        let a = c.albedo;
        let (rho, end) = (c.table.rho_eff(a), c.table.r_end(a));
        let (rho, end) = c
            .channel
            .as_ref()
            .map_or((rho, end), |ch| (ch.rho_eff(), ch.r_end()));
        // SAFETY: all three checked above, writable by contract.
        unsafe {
            put(albedo, a, "albedo")?;
            put(rho_eff, rho, "rho_eff")?;
            put(r_end, end, "r_end")
        }
    })
}

/// The channel's radial pdf at optical radius `r`.
///
/// # Safety
///
/// `channel` NULL or a live handle; `out` NULL or valid for writing a float.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_channel_pdf(
    channel: *const BssrdfChannel,
    r: f32,
    out: *mut f32,
) -> BssrdfStatus {
    // SAFETY: forwarded contract.
    unsafe { query(channel, out, |c| c.pdf(r)) }
}

/// The channel's profile R(r) per unit area at optical radius `r`.
///
/// # Safety
///
/// `channel` NULL or a live handle; `out` NULL or valid for writing a float.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_channel_profile(
    channel: *const BssrdfChannel,
    r: f32,
    out: *mut f32,
) -> BssrdfStatus {
    // SAFETY: forwarded contract.
    unsafe { query(channel, out, |c| c.profile(r)) }
}

/// The channel's CDF at optical radius `r`.
///
/// # Safety
///
/// `channel` NULL or a live handle; `out` NULL or valid for writing a float.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_channel_cdf(
    channel: *const BssrdfChannel,
    r: f32,
    out: *mut f32,
) -> BssrdfStatus {
    // SAFETY: forwarded contract.
    unsafe { query(channel, out, |c| c.cdf(r)) }
}

/// The channel's radius with cdf = `u`.
///
/// # Safety
///
/// `channel` NULL or a live handle; `out` NULL or valid for writing a float.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_channel_sample(
    channel: *const BssrdfChannel,
    u: f32,
    out: *mut f32,
) -> BssrdfStatus {
    // SAFETY: forwarded contract.
    unsafe { query(channel, out, |c| c.sample(u)) }
}

/// `out[i]` = [`bssrdf_channel_sample`] at `u[i]` for i < `count`; `count` = 0 does nothing
/// (the pointers may then be NULL); `u` and `out` may overlap.
///
/// # Safety
///
/// `channel` NULL or a live handle; `u` NULL or valid for reading `count` floats; `out` NULL
/// or valid for writing `count` floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_channel_sample_many(
    channel: *const BssrdfChannel,
    u: *const f32,
    out: *mut f32,
    count: usize,
) -> BssrdfStatus {
    guard(|| {
        // SAFETY: the caller's contract; NULL and alignment checked.
        let c = unsafe { get(channel, "channel") }?;
        check_many(u, count, "u")?;
        check_many(out, count, "out")?;
        for i in 0..count {
            // SAFETY: i < count; both arrays valid for `count` aligned floats (checked
            // non-NULL/aligned, valid by contract); read then write by value.
            unsafe { out.add(i).write(c.sample(u.add(i).read())) };
        }
        Ok(())
    })
}
