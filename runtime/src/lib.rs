//! Reader and sampler for baked BSSRDF tables: `no_std`, no allocation, no panics.
//!
//! A table (see `FORMAT.md`) holds, for one diffusion model, the normalised radial profile,
//! its CDF and inverse CDF over reduced albedo α' and optical radius r·σ't, plus the effective
//! albedo per row. [`Table::from_bytes`] validates the bytes in place (any alignment, so
//! `include_bytes!` works as is); every query is then a handful of multiply-adds. For many
//! queries at fixed albedos — a material in a path tracer's inner loop — [`Material`] (and
//! [`Table::channel`] for one albedo) precomputes everything that depends on the albedo, so a
//! lookup no longer touches the albedo axis at all.
//!
//! ```no_run
//! static BYTES: &[u8] = include_bytes!("../../tables/pbd-eta1.33.bssrdf");
//! let t = bssrdf_runtime::Table::from_bytes(BYTES).expect("valid table");
//! let albedo = t.albedo_from_rho_eff(0.8);     // artist colour → α'
//! let r = t.sample(albedo, 0.37);              // importance-sample a radius
//! let weight = t.profile(albedo, r) / t.pdf(albedo, r);
//! # let _ = weight;
//! ```
#![no_std]
#![forbid(unsafe_code)]

#[cfg(feature = "std")]
extern crate std;

mod albedo;
pub mod axis;
mod channel;
pub mod checksum;
pub mod format;
pub mod fresnel;
pub mod interp;
pub mod kernel;
pub mod material;
mod math;
pub mod presets;
pub mod probe;
mod radial_lut;
mod table;

/// The `glam` this crate's vectors come from (so callers can match its version).
pub use glam;

pub use albedo::Albedo;
pub use channel::{CHANNEL_BYTES, Channel, ROW_CAP};
pub use format::{FormatError, Header, ModelKind, Precision};
pub use kernel::KernelTap;
pub use material::Material;
pub use presets::{PRESET_UNIT, PRESETS, Preset};
pub use probe::{Frame, Probe};
pub use radial_lut::{LUT_INTERVALS, RadialLut, SampleLut};
pub use table::{INVERSE_SCALE, MIN_PROFILE_RADIUS, R_MAX_QUANTILE, Table};
