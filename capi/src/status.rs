//! Status codes, their names and messages, and the calling thread's last error message.

use core::ffi::c_char;
use std::cell::RefCell;

/// What a function returns: [`BSSRDF_OK`] or one of the `BSSRDF_*` error codes.
pub type BssrdfStatus = i32;

/// Success.
pub const BSSRDF_OK: BssrdfStatus = 0;
/// A required pointer argument was NULL.
pub const BSSRDF_NULL_POINTER: BssrdfStatus = 1;
/// A pointer was not aligned for its type (floats: 4 bytes, handles and structs: their own).
pub const BSSRDF_MISALIGNED: BssrdfStatus = 2;
/// A length or count is impossible (its byte size exceeds `isize::MAX`, or a buffer count is
/// above the limit the function documents).
pub const BSSRDF_BAD_LENGTH: BssrdfStatus = 3;
/// Table bytes shorter than a header.
pub const BSSRDF_TOO_SHORT: BssrdfStatus = 4;
/// Table bytes do not start with the magic `BSSRDFtb`.
pub const BSSRDF_BAD_MAGIC: BssrdfStatus = 5;
/// A format version this library does not read.
pub const BSSRDF_UNSUPPORTED_VERSION: BssrdfStatus = 6;
/// A header field is out of range.
pub const BSSRDF_BAD_HEADER_FIELD: BssrdfStatus = 7;
/// A section offset disagrees with the layout the header implies.
pub const BSSRDF_BAD_OFFSET: BssrdfStatus = 8;
/// The byte length differs from the length the header implies (a truncated or padded file).
pub const BSSRDF_LENGTH_MISMATCH: BssrdfStatus = 9;
/// The stored checksum does not match the bytes (a corrupted file).
pub const BSSRDF_CHECKSUM_MISMATCH: BssrdfStatus = 10;
/// A payload value is not finite or out of its range.
pub const BSSRDF_BAD_VALUE: BssrdfStatus = 11;
/// CDF data that must be monotone is not.
pub const BSSRDF_NOT_MONOTONE: BssrdfStatus = 12;
/// Another table format error (a newer runtime's check); the message names it.
pub const BSSRDF_BAD_FORMAT: BssrdfStatus = 13;
/// No measured preset has that name.
pub const BSSRDF_UNKNOWN_PRESET: BssrdfStatus = 14;
/// A string argument is not UTF-8.
pub const BSSRDF_INVALID_UTF8: BssrdfStatus = 15;
/// A bug in this library (a Rust panic, caught at the boundary); please report it.
pub const BSSRDF_INTERNAL_ERROR: BssrdfStatus = 16;

/// (code, name, message) for every status, NUL-terminated for C.
const STATUSES: [(BssrdfStatus, &str, &str); 17] = [
    (BSSRDF_OK, "BSSRDF_OK\0", "success\0"),
    (
        BSSRDF_NULL_POINTER,
        "BSSRDF_NULL_POINTER\0",
        "a required pointer argument was NULL\0",
    ),
    (
        BSSRDF_MISALIGNED,
        "BSSRDF_MISALIGNED\0",
        "a pointer was not aligned for its type\0",
    ),
    (
        BSSRDF_BAD_LENGTH,
        "BSSRDF_BAD_LENGTH\0",
        "a length or count is out of range\0",
    ),
    (
        BSSRDF_TOO_SHORT,
        "BSSRDF_TOO_SHORT\0",
        "table bytes shorter than a header\0",
    ),
    (
        BSSRDF_BAD_MAGIC,
        "BSSRDF_BAD_MAGIC\0",
        "not a BSSRDF table (bad magic)\0",
    ),
    (
        BSSRDF_UNSUPPORTED_VERSION,
        "BSSRDF_UNSUPPORTED_VERSION\0",
        "unsupported table format version\0",
    ),
    (
        BSSRDF_BAD_HEADER_FIELD,
        "BSSRDF_BAD_HEADER_FIELD\0",
        "a header field is out of range\0",
    ),
    (
        BSSRDF_BAD_OFFSET,
        "BSSRDF_BAD_OFFSET\0",
        "a section offset disagrees with the header\0",
    ),
    (
        BSSRDF_LENGTH_MISMATCH,
        "BSSRDF_LENGTH_MISMATCH\0",
        "the byte length differs from the length the header implies\0",
    ),
    (
        BSSRDF_CHECKSUM_MISMATCH,
        "BSSRDF_CHECKSUM_MISMATCH\0",
        "checksum mismatch (corrupted table)\0",
    ),
    (
        BSSRDF_BAD_VALUE,
        "BSSRDF_BAD_VALUE\0",
        "a table value is not finite or out of range\0",
    ),
    (
        BSSRDF_NOT_MONOTONE,
        "BSSRDF_NOT_MONOTONE\0",
        "table CDF data is not monotone\0",
    ),
    (BSSRDF_BAD_FORMAT, "BSSRDF_BAD_FORMAT\0", "invalid table\0"),
    (
        BSSRDF_UNKNOWN_PRESET,
        "BSSRDF_UNKNOWN_PRESET\0",
        "no preset has that name\0",
    ),
    (
        BSSRDF_INVALID_UTF8,
        "BSSRDF_INVALID_UTF8\0",
        "a string argument is not UTF-8\0",
    ),
    (
        BSSRDF_INTERNAL_ERROR,
        "BSSRDF_INTERNAL_ERROR\0",
        "internal error in the bssrdf library (a bug)\0",
    ),
];

fn lookup(status: BssrdfStatus) -> Option<&'static (BssrdfStatus, &'static str, &'static str)> {
    STATUSES.iter().find(|s| s.0 == status)
}

/// The name of a status code (`"BSSRDF_OK"`, `"BSSRDF_NULL_POINTER"`, ...), or
/// `"BSSRDF_UNKNOWN_STATUS"` for a value that is none. A static NUL-terminated string.
#[unsafe(no_mangle)]
pub extern "C" fn bssrdf_status_name(status: BssrdfStatus) -> *const c_char {
    lookup(status)
        .map_or("BSSRDF_UNKNOWN_STATUS\0", |s| s.1)
        .as_ptr()
        .cast()
}

/// A one-line description of a status code (`"unknown status"` for a value that is none). A
/// static NUL-terminated string; [`bssrdf_last_error_message`] has the details of a failure.
#[unsafe(no_mangle)]
pub extern "C" fn bssrdf_status_message(status: BssrdfStatus) -> *const c_char {
    lookup(status)
        .map_or("unknown status\0", |s| s.2)
        .as_ptr()
        .cast()
}

thread_local! {
    static LAST_ERROR: RefCell<String> = const { RefCell::new(String::new()) };
}

/// Records `message` as this thread's last error and returns `status`.
pub(crate) fn fail(status: BssrdfStatus, message: &dyn core::fmt::Display) -> BssrdfStatus {
    use core::fmt::Write;
    // try_with: during thread teardown the message is dropped rather than panicking.
    let _ = LAST_ERROR.try_with(|e| {
        if let Ok(mut e) = e.try_borrow_mut() {
            e.clear();
            let _ = write!(e, "{message}");
        }
    });
    status
}

/// Copies the message of the last failed call on this thread (empty if none failed yet) into
/// `buf`, truncated to `capacity − 1` bytes and NUL-terminated, like `snprintf`. Returns the
/// message's full length in bytes (without the NUL): a return value ≥ `capacity` means it was
/// truncated. `buf` may be NULL when `capacity` is 0, to ask for the length.
///
/// # Safety
///
/// `buf` must be NULL or valid for writing `capacity` bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_last_error_message(buf: *mut c_char, capacity: usize) -> usize {
    LAST_ERROR
        .try_with(|e| {
            let Ok(e) = e.try_borrow() else { return 0 };
            let bytes = e.as_bytes();
            if !buf.is_null() && capacity > 0 {
                let n = bytes.len().min(capacity - 1);
                // SAFETY: the caller guarantees `buf` is valid for `capacity` bytes and
                // n + 1 ≤ capacity; `bytes` is our own string, which cannot overlap C's buffer.
                unsafe {
                    core::ptr::copy_nonoverlapping(bytes.as_ptr(), buf.cast::<u8>(), n);
                    buf.add(n).write(0);
                }
            }
            bytes.len()
        })
        .unwrap_or(0)
}
