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

pub mod accuracy;
pub mod atomic;
pub mod bake;
#[cfg(feature = "tool")]
pub mod cli;
pub mod coefficients;
#[cfg(feature = "tool")]
pub mod exr_export;
pub mod fresnel;
pub mod goodness;
pub mod models;
pub mod monte_carlo;
pub mod quad;
#[cfg(feature = "tool")]
pub mod report;
pub mod rng;
pub mod smoothing;
pub mod tally;
