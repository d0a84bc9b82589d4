//! The boundary every entry point goes through: a Rust panic (a bug: the runtime never panics)
//! becomes [`BSSRDF_INTERNAL_ERROR`] instead of unwinding into C.

use crate::status::{BSSRDF_INTERNAL_ERROR, BSSRDF_OK, BssrdfStatus, fail};
use std::panic::{AssertUnwindSafe, catch_unwind};

/// Runs `f`; `Ok` → [`BSSRDF_OK`], `Err(code)` → that code, a panic → [`BSSRDF_INTERNAL_ERROR`].
pub(crate) fn guard(f: impl FnOnce() -> Result<(), BssrdfStatus>) -> BssrdfStatus {
    // AssertUnwindSafe: on a panic nothing the closure touched is used again (out-pointers
    // are written only on success).
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(())) => BSSRDF_OK,
        Ok(Err(code)) => code,
        Err(_) => fail(
            BSSRDF_INTERNAL_ERROR,
            &"a Rust panic was caught at the C boundary",
        ),
    }
}
