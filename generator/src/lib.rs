//! Exact diffusion models and the table baker for `bssrdf-runtime`.
//!
//! Everything here runs in f64 and optical units (σ't = 1): the exact models in [`models`]
//! are the reference every table is measured against.
//!
//! ```
//! use bssrdf_generator::models::{ModelKind, ModelSpec};
//! let dipole = ModelSpec { eta: 1.3, ..ModelSpec::new(ModelKind::Dipole) }.build();
//! assert!((dipole.rho_eff(0.9) - 0.299129).abs() < 1e-6);
//! let p = dipole.at(0.9);
//! let r = p.sample(0.5);
//! assert!((p.cdf(r) - 0.5).abs() < 1e-13);
//! ```

//! # Layers
//!
//! The modules form three layers, each using only those below it (see `runtime/ARCHITECTURE.md`):
//!
//! - **physics** — [`models`] (the exact models behind one trait), [`monte_carlo`] (the
//!   transport walker), [`quad`], [`fresnel`], [`rng`]; internal: smoothing, coefficients.
//! - **baker** — [`bake`] (grids, encoded through the runtime's format and encoders),
//!   [`accuracy`] (a table against its model, and the accuracy [`Targets`](accuracy::Targets)),
//!   [`goodness`] (χ² of a table's sampler), [`tally`] (shard tallies of a Monte Carlo bake).
//! - **tool** (feature `tool`, on by default) — `cli` (the `bssrdf-bake` command line),
//!   `report`, `exr_export` (and its atomic file writes). Only this layer compiles clap, plotters, png, exr, indicatif,
//!   ctrlc and serde_json; depend with `default-features = false` for the library alone.

// Library code reports through return values; only the command line prints.
#![cfg_attr(not(test), warn(clippy::print_stdout, clippy::print_stderr))]

// Physics.
mod coefficients;
pub mod fresnel;
pub mod models;
pub mod monte_carlo;
pub mod quad;
pub mod rng;
mod smoothing;

// Baker.
pub mod accuracy;
pub mod bake;
pub mod goodness;
pub mod tally;

// Tool.
#[cfg(feature = "tool")]
mod atomic;
#[cfg(feature = "tool")]
#[allow(clippy::print_stdout, clippy::print_stderr)] // printing is the command line's job
pub mod cli;
#[cfg(feature = "tool")]
pub mod exr_export;
#[cfg(feature = "tool")]
pub mod report;
