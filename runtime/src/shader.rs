//! The GPU version of the queries: one WGSL source, `shaders/bssrdf.wgsl`, as a string.
//!
//! The shader reads a table file uploaded unchanged as a storage buffer of `u32` words (zero
//! padded to a multiple of four bytes) and answers the queries of [`Table`](crate::Table)
//! with the same arithmetic — `bssrdf_rho_eff`, `bssrdf_pdf`, `bssrdf_profile`, `bssrdf_cdf`,
//! `bssrdf_sample`, `bssrdf_r_max`, `bssrdf_albedo_from_rho_eff`, `bssrdf_r_end` — plus the
//! RGB channel-MIS step of [`Material`](crate::Material) (`bssrdf_sample_radius`,
//! `bssrdf_pdf_rgb`, `bssrdf_pdf_radius`) and probe sampling ([`probe`](crate::probe):
//! `bssrdf_frame`, `bssrdf_probe_material`, `bssrdf_sample_probe`, `bssrdf_probe_pdf`). Its
//! header comment states the bindings, the
//! totality rules (NaN and ±∞ handled by bit tests, every read bounded by `arrayLength`) and
//! which operations WGSL leaves implementation-defined. HLSL (shader model 6), GLSL 450, MSL
//! and SPIR-V translations made with naga ship beside it in `shaders/generated/`.
//!
//! This crate only carries the text: compiling and dispatching it is the engine's business
//! (the workspace's `tests/gpu` crate runs it through wgpu and checks it against the CPU).
//!
//! ```
//! let src = bssrdf_runtime::shader::WGSL;
//! assert!(src.contains("fn bssrdf_sample("));
//! assert!(src.contains(&format!(
//!     "const BSSRDF_FORMAT_VERSION: u32 = {}u;",
//!     bssrdf_runtime::format::VERSION
//! )));
//! ```

/// The WGSL source of the GPU sampler (`shaders/bssrdf.wgsl`).
pub const WGSL: &str = include_str!("../shaders/bssrdf.wgsl");

/// The format version the shader reads (its `BSSRDF_FORMAT_VERSION`): always
/// [`format::VERSION`](crate::format::VERSION), which a test checks against the source text.
pub const FORMAT_VERSION: u16 = crate::format::VERSION;

#[cfg(test)]
mod tests {
    use super::*;

    /// The literal after `const NAME: u32 = ` in the shader (without its `u` suffix).
    fn literal(name: &str) -> &'static str {
        WGSL.lines()
            .filter_map(|l| l.strip_prefix("const "))
            .filter_map(|l| l.split_once(": u32 = "))
            .find(|(n, _)| *n == name)
            .map(|(_, v)| v.trim_end_matches(';').trim_end_matches('u'))
            .unwrap_or_else(|| panic!("{name} not in the shader"))
    }

    fn shader_const(name: &str) -> u32 {
        literal(name).parse().expect("decimal literal")
    }

    #[test]
    fn shader_reads_the_runtime_format() {
        // A format change that forgets the shader fails here.
        assert_eq!(
            shader_const("BSSRDF_FORMAT_VERSION"),
            u32::from(crate::format::VERSION)
        );
        assert_eq!(
            shader_const("BSSRDF_HEADER_LEN") as usize,
            crate::format::HEADER_LEN
        );
        assert_eq!(
            shader_const("BSSRDF_ROW_FIELDS") as usize,
            crate::format::ROW_FIELDS
        );
        let magic = |i: usize| {
            let m = crate::format::MAGIC;
            u32::from_le_bytes([m[4 * i], m[4 * i + 1], m[4 * i + 2], m[4 * i + 3]])
        };
        let hex = |name: &str| {
            let v = literal(name).strip_prefix("0x").expect("hex literal");
            u32::from_str_radix(v, 16).expect("hex")
        };
        assert_eq!(hex("BSSRDF_MAGIC_0"), magic(0));
        assert_eq!(hex("BSSRDF_MAGIC_1"), magic(1));
        assert_eq!(FORMAT_VERSION, crate::format::VERSION);
    }
}
