//! Reader and sampler for baked BSSRDF tables: `no_std`, no allocation, no panics.
#![no_std]
#![forbid(unsafe_code)]

#[cfg(feature = "std")]
extern crate std;
