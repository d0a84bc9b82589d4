//! The C value types: vectors, frames, probes, kernel taps, and the info records.

use bssrdf_runtime::glam::Vec3;

/// Three floats: an RGB triple or a point/direction.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BssrdfVec3 {
    /// Red, or x.
    pub x: f32,
    /// Green, or y.
    pub y: f32,
    /// Blue, or z.
    pub z: f32,
}

impl From<Vec3> for BssrdfVec3 {
    fn from(v: Vec3) -> Self {
        BssrdfVec3 {
            x: v.x,
            y: v.y,
            z: v.z,
        }
    }
}

impl From<BssrdfVec3> for Vec3 {
    fn from(v: BssrdfVec3) -> Self {
        Vec3::new(v.x, v.y, v.z)
    }
}

/// What a table's header says (`bssrdf_table_info`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BssrdfTableInfo {
    /// Format version of the file.
    pub format_version: u32,
    /// Model: 1 dipole, 2 better dipole, 3 photon beam diffusion, 4 Burley, 5 Monte Carlo.
    pub model: u32,
    /// Model variant (Burley's s(A) fit: 1 searchlight, 2 transmission, 3 mfp; else 0).
    pub variant: u32,
    /// Bytes per grid value: 2 (f16) or 4 (f32).
    pub precision_bytes: u32,
    /// Relative index of refraction η the table was baked at.
    pub eta: f32,
    /// Henyey–Greenstein g the model used.
    pub g: f32,
    /// ρ_eff at α' = 1.
    pub rho_max: f32,
    /// Albedo rows.
    pub n_albedo: u32,
    /// Radial nodes per row.
    pub n_radius: u32,
    /// Inverse-CDF nodes per row.
    pub n_u: u32,
    /// Entries of the ρ_eff → albedo inverse.
    pub n_rho: u32,
    /// Length of the table in bytes.
    pub byte_len: usize,
}

/// A material's per-channel parameters (`bssrdf_material_info`), lengths in the material's
/// unit.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BssrdfMaterialInfo {
    /// Reduced extinction σ't per channel.
    pub sigma_t_prime: BssrdfVec3,
    /// Reduced albedo α' per channel.
    pub albedo: BssrdfVec3,
    /// Absorption σa per channel.
    pub sigma_a: BssrdfVec3,
    /// Reduced scattering σ's per channel.
    pub sigma_s_prime: BssrdfVec3,
    /// Effective albedo ρ_eff per channel.
    pub rho_eff: BssrdfVec3,
    /// Radius holding 0.999 of each channel's energy.
    pub r_max: BssrdfVec3,
    /// Relative index η of the Fresnel terms.
    pub eta: f32,
}

/// One step of a path tracer's radial estimator (`bssrdf_material_rgb_step`): a channel and
/// radius drawn by one-sample MIS, with what it is weighted by.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BssrdfRgbStep {
    /// The channel (0, 1, 2) whose distribution drew the radius.
    pub channel: u32,
    /// The radius, in length units.
    pub radius: f32,
    /// Per-channel profile R(r) at the radius (per unit area).
    pub profile: BssrdfVec3,
    /// Per-channel radial pdf at the radius (per unit length).
    pub pdf: BssrdfVec3,
    /// The MIS density of the radius: the mean of the three channels' pdfs.
    pub pdf_radius: f32,
}

/// An orthonormal shading frame.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BssrdfFrame {
    /// First tangent.
    pub tangent: BssrdfVec3,
    /// Second tangent (normal × tangent).
    pub bitangent: BssrdfVec3,
    /// Surface normal.
    pub normal: BssrdfVec3,
}

/// A probe segment: search the scene along `origin + t · direction`, t ∈ [0, `length`].
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BssrdfProbe {
    /// Start of the segment.
    pub origin: BssrdfVec3,
    /// Unit direction (the chosen frame axis).
    pub direction: BssrdfVec3,
    /// Segment length.
    pub length: f32,
    /// The colour channel whose distribution drew the radius (0, 1, 2).
    pub channel: u32,
    /// The frame axis (0 tangent, 1 bitangent, 2 normal).
    pub axis: u32,
    /// Radius on the disk.
    pub radius: f32,
}

/// A screen-space kernel tap: a radius and per-channel weights (each channel's weights sum to
/// 1 over the taps).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BssrdfKernelTap {
    /// Distance from the shaded point, in length units.
    pub radius: f32,
    /// Weight per channel.
    pub weight: BssrdfVec3,
}
