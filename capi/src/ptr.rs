//! Checked conversions from C pointers: NULL, misalignment and impossible counts become status
//! codes before anything is dereferenced.

use crate::status::{
    BSSRDF_BAD_LENGTH, BSSRDF_MISALIGNED, BSSRDF_NULL_POINTER, BssrdfStatus, fail,
};

/// NULL → [`BSSRDF_NULL_POINTER`], misaligned for `T` → [`BSSRDF_MISALIGNED`].
pub(crate) fn check<T>(p: *const T, what: &str) -> Result<(), BssrdfStatus> {
    if p.is_null() {
        return Err(fail(BSSRDF_NULL_POINTER, &format_args!("`{what}` is NULL")));
    }
    if !p.is_aligned() {
        return Err(fail(
            BSSRDF_MISALIGNED,
            &format_args!(
                "`{what}` ({p:p}) is not aligned to {} bytes",
                core::mem::align_of::<T>()
            ),
        ));
    }
    Ok(())
}

/// [`check`] for `count` elements: nothing is checked for `count` = 0 (NULL is fine then), and
/// `count × size_of::<T>()` above `isize::MAX` is [`BSSRDF_BAD_LENGTH`].
pub(crate) fn check_many<T>(p: *const T, count: usize, what: &str) -> Result<(), BssrdfStatus> {
    if count == 0 {
        return Ok(());
    }
    match count.checked_mul(core::mem::size_of::<T>().max(1)) {
        Some(bytes) if bytes <= isize::MAX as usize => check(p, what),
        _ => Err(fail(
            BSSRDF_BAD_LENGTH,
            &format_args!("`{what}`: {count} elements exceed the address space"),
        )),
    }
}

/// `&T` from `p` after [`check`].
///
/// # Safety
///
/// A non-NULL, aligned `p` must point to a live `T` that nothing mutates for `'a`.
pub(crate) unsafe fn get<'a, T>(p: *const T, what: &str) -> Result<&'a T, BssrdfStatus> {
    check(p, what)?;
    // SAFETY: non-NULL and aligned (checked); live and not mutated (the caller's contract).
    Ok(unsafe { &*p })
}

/// `&mut T` from `p` after [`check`].
///
/// # Safety
///
/// A non-NULL, aligned `p` must point to a live `T` that nothing else accesses for `'a`.
pub(crate) unsafe fn get_mut<'a, T>(p: *mut T, what: &str) -> Result<&'a mut T, BssrdfStatus> {
    check(p, what)?;
    // SAFETY: non-NULL and aligned (checked); live and unaliased (the caller's contract).
    Ok(unsafe { &mut *p })
}

/// Writes `v` through `p` after [`check`] (no reference is made, so `p` may alias inputs).
///
/// # Safety
///
/// A non-NULL, aligned `p` must be valid for writing a `T`.
pub(crate) unsafe fn put<T>(p: *mut T, v: T, what: &str) -> Result<(), BssrdfStatus> {
    check(p, what)?;
    // SAFETY: non-NULL and aligned (checked); writable (the caller's contract). `T` is a
    // plain C value type here, so overwriting without dropping is what C expects.
    unsafe { p.write(v) };
    Ok(())
}
