//! The runtime's WGSL sampler (`bssrdf_runtime::shader::WGSL`) on a real GPU API.
//!
//! - [`gpu`]: a wgpu device running the shader's batch kernel `bssrdf_batch`;
//! - [`translate`]: the naga translations committed under `runtime/shaders/generated/`
//!   (binary `bssrdf-shader`, script `runtime/shaders/regenerate.sh`).
//!
//! The test `tests/gpu_vs_cpu.rs` compares every query on every default table with the CPU
//! runtime and with the exact models.

pub mod gpu;
pub mod translate;

use std::path::PathBuf;

/// The repository's `tables/` folder.
pub fn tables_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tables")
}

/// `runtime/shaders/generated/`.
pub fn generated_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../runtime/shaders/generated")
}
