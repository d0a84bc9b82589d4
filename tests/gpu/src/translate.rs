//! The naga translations of the runtime's WGSL (`runtime/shaders/generated/`).
//!
//! Every output is produced from [`bssrdf_runtime::shader::WGSL`] with fixed options (no
//! dependence on the build profile: naga's SPIR-V default adds debug info in debug builds, so
//! the flags are set explicitly), so the committed files reproduce byte for byte.

use naga::valid::{Capabilities, ModuleInfo, ValidationFlags, Validator};
use naga::{Module, ResourceBinding, ShaderStage};

/// The compute entry point every translation is written for.
pub const ENTRY_POINT: &str = "bssrdf_batch";

/// A target language.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lang {
    /// WGSL, naga's normalised rewrite of the source (what naga understood).
    Wgsl,
    /// HLSL, shader model 6.0.
    Hlsl,
    /// GLSL 4.50 core (compute stage).
    Glsl,
    /// Metal Shading Language 2.0.
    Msl,
    /// SPIR-V 1.0, binary, little-endian words.
    Spirv,
}

impl Lang {
    /// Every language, in the order `regenerate.sh` writes them.
    pub const ALL: [Lang; 5] = [Lang::Wgsl, Lang::Hlsl, Lang::Glsl, Lang::Msl, Lang::Spirv];

    /// From the command-line name (`wgsl`, `hlsl`, `glsl`, `msl`, `spirv`).
    pub fn from_name(name: &str) -> Option<Lang> {
        Lang::ALL.into_iter().find(|l| l.name() == name)
    }

    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            Lang::Wgsl => "wgsl",
            Lang::Hlsl => "hlsl",
            Lang::Glsl => "glsl",
            Lang::Msl => "msl",
            Lang::Spirv => "spirv",
        }
    }

    /// File name under `runtime/shaders/generated/`.
    pub fn file_name(self) -> &'static str {
        match self {
            Lang::Wgsl => "bssrdf.naga.wgsl",
            Lang::Hlsl => "bssrdf.hlsl",
            Lang::Glsl => "bssrdf.comp.glsl",
            Lang::Msl => "bssrdf.metal",
            Lang::Spirv => "bssrdf.spv",
        }
    }
}

/// Parses and validates WGSL `source`.
///
/// # Errors
///
/// naga's parse or validation error, rendered against the source.
pub fn parse(source: &str) -> Result<(Module, ModuleInfo), String> {
    let module = naga::front::wgsl::parse_str(source).map_err(|e| e.emit_to_string(source))?;
    let info = Validator::new(
        ValidationFlags::all(),
        Capabilities::SHADER_FLOAT16_IN_FLOAT32,
    )
    .validate(&module)
    .map_err(|e| e.emit_to_string(source))?;
    Ok((module, info))
}

/// The runtime's shader translated to `lang`.
///
/// # Errors
///
/// A parse, validation or back-end error from naga.
pub fn translate(lang: Lang) -> Result<Vec<u8>, String> {
    translate_source(bssrdf_runtime::shader::WGSL, lang)
}

/// WGSL `source` translated to `lang` (see [`translate`]).
///
/// # Errors
///
/// A parse, validation or back-end error from naga.
pub fn translate_source(source: &str, lang: Lang) -> Result<Vec<u8>, String> {
    let (module, info) = parse(source)?;
    let bindings = [0u32, 1, 2];
    let ep = || Some((ShaderStage::Compute, ENTRY_POINT.to_string()));
    Ok(match lang {
        Lang::Wgsl => naga::back::wgsl::write_string(
            &module,
            &info,
            naga::back::wgsl::WriterFlags::EXPLICIT_TYPES,
        )
        .map_err(|e| e.to_string())?
        .into_bytes(),
        Lang::Hlsl => {
            let options = naga::back::hlsl::Options {
                shader_model: naga::back::hlsl::ShaderModel::V6_0,
                ..Default::default()
            };
            let pipeline = naga::back::hlsl::PipelineOptions { entry_point: ep() };
            let mut out = String::new();
            naga::back::hlsl::Writer::new(&mut out, &options, &pipeline)
                .write(&module, &info, None)
                .map_err(|e| e.to_string())?;
            out.into_bytes()
        }
        Lang::Glsl => {
            let options = naga::back::glsl::Options {
                version: naga::back::glsl::Version::Desktop(450),
                writer_flags: naga::back::glsl::WriterFlags::empty(),
                binding_map: bindings
                    .iter()
                    .map(|&b| {
                        (
                            ResourceBinding {
                                group: 0,
                                binding: b,
                            },
                            b as u8,
                        )
                    })
                    .collect(),
                zero_initialize_workgroup_memory: true,
            };
            let pipeline = naga::back::glsl::PipelineOptions {
                shader_stage: ShaderStage::Compute,
                entry_point: ENTRY_POINT.to_string(),
                multiview: None,
            };
            let mut out = String::new();
            naga::back::glsl::Writer::new(
                &mut out,
                &module,
                &info,
                &options,
                &pipeline,
                naga::proc::BoundsCheckPolicies::default(),
            )
            .and_then(|mut w| w.write().map(|_| ()))
            .map_err(|e| e.to_string())?;
            out.into_bytes()
        }
        Lang::Msl => {
            let options = naga::back::msl::Options {
                lang_version: (2, 0),
                ..Default::default()
            };
            let pipeline = naga::back::msl::PipelineOptions {
                entry_point: ep(),
                ..Default::default()
            };
            naga::back::msl::write_string(&module, &info, &options, &pipeline)
                .map_err(|e| e.to_string())?
                .0
                .into_bytes()
        }
        Lang::Spirv => {
            let options = naga::back::spv::Options {
                lang_version: (1, 0),
                flags: naga::back::spv::WriterFlags::empty(),
                ..Default::default()
            };
            let pipeline = naga::back::spv::PipelineOptions {
                shader_stage: ShaderStage::Compute,
                entry_point: ENTRY_POINT.to_string(),
            };
            naga::back::spv::write_vec(&module, &info, &options, Some(&pipeline))
                .map_err(|e| e.to_string())?
                .iter()
                .flat_map(|w| w.to_le_bytes())
                .collect()
        }
    })
}

/// Reads a translation back with naga's front end for its language and validates the module
/// (WGSL, GLSL and SPIR-V; naga has no HLSL or MSL front end, so those two are checked for
/// the entry point only: CI compiles the HLSL with glslangValidator's HLSL front end).
///
/// # Errors
///
/// What naga reports.
pub fn validate_output(lang: Lang, bytes: &[u8]) -> Result<(), String> {
    let text = || core::str::from_utf8(bytes).map_err(|e| e.to_string());
    let module = match lang {
        Lang::Wgsl => return parse(text()?).map(|_| ()),
        Lang::Glsl => naga::front::glsl::Frontend::default()
            .parse(&ShaderStage::Compute.into(), text()?)
            .map_err(|e| format!("{e:?}"))?,
        Lang::Spirv => naga::front::spv::parse_u8_slice(bytes, &Default::default())
            .map_err(|e| e.to_string())?,
        Lang::Hlsl | Lang::Msl => {
            let t = text()?;
            return if t.contains(ENTRY_POINT) {
                Ok(())
            } else {
                Err(format!("no {ENTRY_POINT} in the {} output", lang.name()))
            };
        }
    };
    Validator::new(
        ValidationFlags::all(),
        Capabilities::SHADER_FLOAT16_IN_FLOAT32,
    )
    .validate(&module)
    .map(|_| ())
    .map_err(|e| format!("{} output does not validate: {e:?}", lang.name()))
}
