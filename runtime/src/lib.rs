//! Reader and sampler for baked BSSRDF tables: `no_std`, no allocation, no panics.
//!
//! A table (see [`format`]) holds, for one diffusion model, the normalised radial profile,
//! its CDF and inverse CDF over reduced albedo α' and optical radius r·σ't, plus the effective
//! albedo per row. [`Table::from_bytes`] validates the bytes in place (any alignment, so
//! `include_bytes!` works as is); every query is then a handful of multiply-adds. For many
//! queries at fixed albedos — a material in a path tracer's inner loop — [`Material`] (and
//! [`Table::channel`] for one albedo) precomputes everything that depends on the albedo, so a
//! lookup no longer touches the albedo axis at all. For queries at a free albedo per call
//! (textured materials), [`PreparedTable`] decodes the table once into f32 cubics in storage
//! the caller owns and answers the same queries 2–11× faster than reading the bytes in place.
//!
//! Tables are baked by `bssrdf-bake` (crate `bssrdf-generator`); this crate ships one,
//! `data/pbd-eta1.3.bssrdf` (photon beam diffusion, η = 1.3, the default grid), which the
//! examples here use.
//!
//! ```
//! static BYTES: &[u8] = include_bytes!("../data/pbd-eta1.3.bssrdf");
//! let t = bssrdf_runtime::Table::from_bytes(BYTES)?;
//! let albedo = t.albedo_from_rho_eff(0.8);     // artist colour → α'
//! assert!((t.rho_eff(albedo) - 0.8).abs() < 1e-3);
//! let r = t.sample(albedo, 0.37);              // importance-sample a radius
//! assert!((t.cdf(albedo, r) - 0.37).abs() < 1e-3);
//! let weight = t.profile(albedo, r) * 2.0 * core::f32::consts::PI * r / t.pdf(albedo, r);
//! assert!((weight - t.rho_eff(albedo)).abs() < 1e-3); // 2πr R / pdf = ρ_eff
//! # Ok::<(), bssrdf_runtime::FormatError>(())
//! ```
//!
//! # Features
//!
//! No feature is on by default, and every combination builds, with or without `std`.
//!
//! - **`std`**: `std`-only conveniences (the table writer `format::write_table` the baker
//!   uses) and glam's `std` feature, so glam's vector maths uses the platform's `std` maths.
//! - **`libm`**: glam's `libm` feature: its vector maths goes through the `libm` crate even
//!   when something in the build enables glam's `std` (bit-identical results on every target).
//!   Cargo features are additive, so this applies to every crate in the build that shares this
//!   glam — an engine's own glam maths too; leave it off unless that is what you want.
//!
//! Without either, glam is built with `nostd-libm`: `libm` maths when nothing in the build
//! enables glam's `std`, the `std` maths otherwise, so depending on this crate never changes
//! how an engine's own glam computes. The scalar arithmetic of this crate (its `exp`, `sqrt`,
//! `pow`) always goes through the `libm` crate, so a table answers the same on every target
//! whatever the features.
#![no_std]
#![forbid(unsafe_code)]

#[cfg(feature = "std")]
extern crate std;

mod albedo;
pub mod axis;
mod bit_warp;
mod channel;
pub mod checksum;
pub mod encoding;
#[doc = include_str!("../FORMAT.md")]
pub mod format;
pub mod fresnel;
mod interp;
pub mod kernel;
pub mod material;
mod math;
mod prepared;
pub mod presets;
pub mod probe;
mod radial_lut;
pub mod shader;
mod table;

/// The `glam` this crate's vectors come from (so callers can match its version).
pub use glam;

pub use albedo::Albedo;
pub use channel::{CHANNEL_BYTES, Channel, ROW_CAP};
pub use format::{FormatError, Header, ModelKind, Precision};
pub use kernel::KernelTap;
pub use material::Material;
pub use prepared::{Cubic, PreparedTable, StorageTooSmall};
pub use presets::{PRESET_UNIT, PRESETS, Preset};
pub use probe::{Frame, Probe};
pub use radial_lut::{LUT_INTERVALS, RGB_LUT_INTERVALS, RadialLut, SampleLut};
pub use table::{
    INVERSE_SCALE, MIN_PROFILE_RADIUS, R_MAX_QUANTILE, R_MAX_QUANTILE_F64, Section, Table,
};
