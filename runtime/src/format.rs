//! The table file format (version 3): header, sections, validation, and (with `std`) the
//! writer. `FORMAT.md` is the normative description; this module is its implementation.

// Every narrowing cast in the format code is checked or justified where it is made.
#![warn(clippy::cast_possible_truncation)]

use crate::axis::{AlbedoAxis, RadiusWarp};
use crate::checksum::Fnv1a;
use core::fmt;

/// The eight bytes every table starts with.
pub const MAGIC: [u8; 8] = *b"BSSRDFtb";
/// The format version this crate reads and writes.
pub const VERSION: u16 = 4;
/// Header length in bytes.
pub const HEADER_LEN: usize = 104;
/// [`HEADER_LEN`] as the header's u16 field stores it.
const HEADER_LEN_U16: u16 = 104;
const _: () = assert!(HEADER_LEN_U16 as usize == HEADER_LEN);
/// Byte offset of the checksum inside the header.
const CHECKSUM_AT: usize = 88;
/// Floats per row record: ln r_end, −ln(1 − cdf(r_end)), ρ_eff/α', r_max(0.999),
/// 1/w(r_end).
pub const ROW_FIELDS: usize = 5;
/// Limit on every axis size (keeps the layout arithmetic far from overflow on 32-bit targets).
pub const MAX_AXIS: u16 = 4096;

/// Which diffusion model a table was baked from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum ModelKind {
    /// Classical dipole (Jensen et al. 2001).
    Dipole = 1,
    /// Better dipole (d'Eon 2012).
    BetterDipole = 2,
    /// Photon beam diffusion (Habel et al. 2013).
    PhotonBeam = 3,
    /// Normalized diffusion (Christensen & Burley 2015).
    Burley = 4,
    /// Monte Carlo ground truth.
    MonteCarlo = 5,
}

impl ModelKind {
    /// Every model, in the order of their header bytes (and of the generator's CLI).
    pub const ALL: [ModelKind; 5] = [
        ModelKind::Dipole,
        ModelKind::BetterDipole,
        ModelKind::PhotonBeam,
        ModelKind::Burley,
        ModelKind::MonteCarlo,
    ];

    /// From the short [`name`](Self::name) (`dipole`, `better-dipole`, `pbd`, `burley`, `mc`).
    pub fn from_name(s: &str) -> Option<ModelKind> {
        Self::ALL.into_iter().find(|k| k.name() == s)
    }

    /// The header byte ([`from_u8`](Self::from_u8)'s inverse).
    pub fn to_u8(self) -> u8 {
        self as u8
    }

    /// From the header byte.
    pub fn from_u8(b: u8) -> Option<ModelKind> {
        Some(match b {
            1 => ModelKind::Dipole,
            2 => ModelKind::BetterDipole,
            3 => ModelKind::PhotonBeam,
            4 => ModelKind::Burley,
            5 => ModelKind::MonteCarlo,
            _ => return None,
        })
    }
    /// Short name (`dipole`, `better-dipole`, `pbd`, `burley`, `mc`).
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Dipole => "dipole",
            ModelKind::BetterDipole => "better-dipole",
            ModelKind::PhotonBeam => "pbd",
            ModelKind::Burley => "burley",
            ModelKind::MonteCarlo => "mc",
        }
    }
}

/// Storage precision of the three 2-D grids (row records and the albedo inverse are f32 always).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum Precision {
    /// IEEE binary16.
    F16 = 1,
    /// IEEE binary32.
    F32 = 2,
}

impl Precision {
    /// Bytes per value.
    pub fn size(self) -> usize {
        match self {
            Precision::F16 => 2,
            Precision::F32 => 4,
        }
    }
    /// Name (`f16`, `f32`).
    pub fn name(self) -> &'static str {
        match self {
            Precision::F16 => "f16",
            Precision::F32 => "f32",
        }
    }
}

/// Everything the fixed header records.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Header {
    /// Source model.
    pub model: ModelKind,
    /// Model variant byte (Burley's s(A) fit: 1 searchlight, 2 transmission, 3 mfp; else 0).
    pub variant: u8,
    /// Payload precision of the 2-D grids.
    pub precision: Precision,
    /// Relative index of refraction η.
    pub eta: f32,
    /// Henyey–Greenstein g the model used.
    pub g: f32,
    /// Origin order m of the profile grid: 1 when R(0) is finite (the dipoles, whose pdf
    /// starts like r), 0 when R ~ 1/r (pdf finite at 0). The grid stores the ŵ-density times
    /// ((r + r₀)/r)^m, which is flat near the origin either way.
    pub origin_order: u8,
    /// Albedo rows.
    pub n_albedo: u16,
    /// Radial nodes per row (profile and forward CDF).
    pub n_radius: u16,
    /// Inverse-CDF nodes per row.
    pub n_u: u16,
    /// Entries of the ρ_eff → albedo inverse.
    pub n_rho: u16,
    /// Albedo warp.
    pub albedo_axis: AlbedoAxis,
    /// Radial warp.
    pub radius_warp: RadiusWarp,
    /// r₁ ≥ r₀, the scale of the origin factor: the profile grid stores the ŵ-density times
    /// (r + r₁)/(r + r₀) · ((r + r₀)/r)^m.
    pub origin_scale: f32,
    /// ρ_eff at α' = 1 (the end of the inverse's axis).
    pub rho_max: f32,
    /// Each row ends at r_end = tail_factor × r_max(α', 0.999).
    pub tail_factor: f32,
    /// The inverse-CDF axis ends at τ(u) = τ_top for every row ([`UAxis`](crate::axis::UAxis)).
    pub tau_top: f32,
}

/// Where each section lives (byte offsets from the start of the file).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Layout {
    /// Row records, `n_albedo × ROW_FIELDS` f32.
    pub rows: usize,
    /// ρ_eff → albedo inverse: √(1 − α') at σ = √(ρ/ρ_max) uniform, `n_rho` f32.
    pub inverse_albedo: usize,
    /// Profile grid, `n_albedo × n_radius`.
    pub profile: usize,
    /// Forward CDF grid, `n_albedo × n_radius`.
    pub forward: usize,
    /// Inverse CDF grid, `n_albedo × n_u`.
    pub inverse: usize,
    /// Total file length.
    pub len: usize,
}

impl Header {
    /// The section layout this header implies.
    pub fn layout(&self) -> Layout {
        let p = self.precision.size();
        let (na, nr, nu) = (
            usize::from(self.n_albedo),
            usize::from(self.n_radius),
            usize::from(self.n_u),
        );
        let rows = HEADER_LEN;
        let inverse_albedo = rows + na * ROW_FIELDS * 4;
        let profile = inverse_albedo + usize::from(self.n_rho) * 4;
        let forward = profile + na * nr * p;
        let inverse = forward + na * nr * p;
        Layout {
            rows,
            inverse_albedo,
            profile,
            forward,
            inverse,
            len: inverse + na * nu * p,
        }
    }
}

/// Why bytes were rejected as a table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FormatError {
    /// Fewer bytes than a header.
    TooShort {
        /// Bytes given.
        len: usize,
    },
    /// The first eight bytes are not [`MAGIC`].
    BadMagic,
    /// A version this crate does not read.
    UnsupportedVersion {
        /// Version found.
        found: u16,
    },
    /// A header field is out of its legal range.
    BadHeaderField {
        /// Which field.
        field: &'static str,
    },
    /// A recorded section offset disagrees with the layout the header implies.
    BadOffset {
        /// Which section.
        section: &'static str,
    },
    /// The byte length disagrees with the header.
    BadLength {
        /// Length implied by the header.
        expected: usize,
        /// Bytes given.
        found: usize,
    },
    /// The checksum does not match the contents.
    ChecksumMismatch {
        /// Checksum stored in the header.
        stored: u64,
        /// Checksum of the bytes.
        computed: u64,
    },
    /// A value is NaN or infinite (or negative where it cannot be).
    BadValue {
        /// Which section.
        section: &'static str,
        /// Index of the value within it.
        index: usize,
    },
    /// CDF data that must be non-decreasing is not.
    NotMonotone {
        /// Which section.
        section: &'static str,
        /// Row.
        row: usize,
    },
}

impl fmt::Display for FormatError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            FormatError::TooShort { len } => write!(
                f,
                "{len} bytes is shorter than the {HEADER_LEN}-byte header"
            ),
            FormatError::BadMagic => write!(f, "not a BSSRDF table (bad magic)"),
            FormatError::UnsupportedVersion { found } => {
                write!(
                    f,
                    "format version {found} is not supported (this reader knows {VERSION})"
                )
            }
            FormatError::BadHeaderField { field } => {
                write!(f, "header field `{field}` is out of range")
            }
            FormatError::BadOffset { section } => {
                write!(f, "section `{section}` is not where the header says")
            }
            FormatError::BadLength { expected, found } => {
                write!(f, "length {found} bytes, header implies {expected}")
            }
            FormatError::ChecksumMismatch { stored, computed } => {
                write!(
                    f,
                    "checksum mismatch (stored {stored:#018x}, computed {computed:#018x})"
                )
            }
            FormatError::BadValue { section, index } => {
                write!(f, "non-finite or invalid value in `{section}` at {index}")
            }
            FormatError::NotMonotone { section, row } => {
                write!(f, "`{section}` row {row} is not non-decreasing")
            }
        }
    }
}

impl core::error::Error for FormatError {}

#[inline(always)]
pub(crate) fn u16_at(b: &[u8], at: usize) -> u16 {
    match b.get(at..at + 2) {
        Some(s) => u16::from_le_bytes([s[0], s[1]]),
        None => 0,
    }
}
#[inline(always)]
pub(crate) fn u32_at(b: &[u8], at: usize) -> u32 {
    match b.get(at..at + 4) {
        Some(s) => u32::from_le_bytes([s[0], s[1], s[2], s[3]]),
        None => 0,
    }
}
#[inline(always)]
pub(crate) fn f32_at(b: &[u8], at: usize) -> f32 {
    f32::from_bits(u32_at(b, at))
}
fn u64_at(b: &[u8], at: usize) -> u64 {
    u64::from(u32_at(b, at)) | (u64::from(u32_at(b, at + 4)) << 32)
}

/// The checksum of a whole file: FNV-1a over every byte except the 8 checksum bytes.
pub fn checksum(bytes: &[u8]) -> u64 {
    let mut h = Fnv1a::default();
    h.update(bytes.get(..CHECKSUM_AT).unwrap_or(bytes));
    h.update(bytes.get(CHECKSUM_AT + 8..).unwrap_or(&[]));
    h.finish()
}

/// Parses and range-checks the header (not the payload).
///
/// # Errors
///
/// A [`FormatError`] naming the first header check that fails (length, magic, version, a field
/// out of range, a section offset that disagrees with the layout); never panics.
pub fn parse_header(bytes: &[u8]) -> Result<Header, FormatError> {
    if bytes.len() < HEADER_LEN {
        return Err(FormatError::TooShort { len: bytes.len() });
    }
    if bytes[..8] != MAGIC {
        return Err(FormatError::BadMagic);
    }
    let version = u16_at(bytes, 8);
    if version != VERSION {
        return Err(FormatError::UnsupportedVersion { found: version });
    }
    let bad = |field| Err(FormatError::BadHeaderField { field });
    if usize::from(u16_at(bytes, 10)) != HEADER_LEN {
        return bad("header_len");
    }
    let Some(model) = ModelKind::from_u8(bytes[12]) else {
        return bad("model");
    };
    let variant = bytes[13];
    let precision = match bytes[14] {
        1 => Precision::F16,
        2 => Precision::F32,
        _ => return bad("precision"),
    };
    let origin_order = bytes[15];
    if origin_order > 1 {
        return bad("origin_order");
    }
    let h = Header {
        model,
        variant,
        precision,
        eta: f32_at(bytes, 16),
        g: f32_at(bytes, 20),
        origin_order,
        n_albedo: u16_at(bytes, 24),
        n_radius: u16_at(bytes, 26),
        n_u: u16_at(bytes, 28),
        n_rho: u16_at(bytes, 30),
        albedo_axis: AlbedoAxis {
            d: f32_at(bytes, 32),
            b: f32_at(bytes, 76),
            k: f32_at(bytes, 84),
        },
        radius_warp: RadiusWarp {
            r0: f32_at(bytes, 36),
            k: f32_at(bytes, 40),
        },
        origin_scale: f32_at(bytes, 96),
        rho_max: f32_at(bytes, 44),
        tail_factor: f32_at(bytes, 48),
        tau_top: f32_at(bytes, 80),
    };
    let in_range = |v: f32, lo: f32, hi: f32| v.is_finite() && v >= lo && v <= hi;
    if !in_range(h.eta, 0.01, 100.0) {
        return bad("eta");
    }
    if !in_range(h.g, -0.9999, 0.9999) {
        return bad("g");
    }
    for (n, field) in [
        (h.n_albedo, "n_albedo"),
        (h.n_radius, "n_radius"),
        (h.n_u, "n_u"),
        (h.n_rho, "n_rho"),
    ] {
        if !(4..=MAX_AXIS).contains(&n) {
            return bad(field);
        }
    }
    if !in_range(h.albedo_axis.d, 1.0, 1e9) {
        return bad("albedo_d");
    }
    if !in_range(h.albedo_axis.k, 0.0, 1e3) {
        return bad("albedo_k");
    }
    if !in_range(h.albedo_axis.b, 0.0, 1e9) {
        return bad("albedo_b");
    }
    if !in_range(h.radius_warp.r0, 1e-6, 1e3) {
        return bad("r0");
    }
    if !in_range(h.radius_warp.k, 0.0, 1e3) {
        return bad("k");
    }
    if !in_range(
        h.origin_scale,
        h.radius_warp.r0,
        1e3f32.min(1e4 * h.radius_warp.r0),
    ) {
        return bad("origin_scale");
    }
    if !in_range(h.rho_max, 1e-6, 4.0) {
        return bad("rho_max");
    }
    if !in_range(h.tail_factor, 1.0, 1e3) {
        return bad("tail_factor");
    }
    if !in_range(h.tau_top, 0.1, 120.0) {
        return bad("tau_top");
    }
    let layout = h.layout();
    let sections = [
        (52, layout.rows, "rows"),
        (56, layout.inverse_albedo, "inverse_albedo"),
        (60, layout.profile, "profile"),
        (64, layout.forward, "forward"),
        (68, layout.inverse, "inverse"),
    ];
    for (at, expected, section) in sections {
        if u32_at(bytes, at) as usize != expected {
            return Err(FormatError::BadOffset { section });
        }
    }
    if u32_at(bytes, 72) as usize != layout.len {
        return bad("file_len");
    }
    if bytes[100..HEADER_LEN].iter().any(|&b| b != 0) {
        return bad("reserved");
    }
    Ok(h)
}

/// The checksum stored in a header (no validation).
pub fn stored_checksum(bytes: &[u8]) -> u64 {
    u64_at(bytes, CHECKSUM_AT)
}

#[cfg(feature = "std")]
mod write {
    use super::*;
    use std::vec::Vec;

    /// The sections of a table, in f64 (the writer rounds to the header's precision).
    #[derive(Clone, Copy, Debug)]
    pub struct Sections<'a> {
        /// `n_albedo × ROW_FIELDS` row records.
        pub rows: &'a [f64],
        /// `n_rho` inverse-albedo entries.
        pub inverse_albedo: &'a [f64],
        /// `n_albedo × n_radius` profile values.
        pub profile: &'a [f64],
        /// `n_albedo × n_radius` forward-CDF values.
        pub forward: &'a [f64],
        /// `n_albedo × n_u` inverse-CDF values.
        pub inverse: &'a [f64],
    }

    /// Serialises a table (with the `std` feature).
    ///
    /// # Panics
    ///
    /// If a section's length disagrees with the header's counts (a bug in the caller, not bad
    /// input).
    pub fn write_table(h: &Header, s: &Sections<'_>) -> Vec<u8> {
        let l = h.layout();
        let (na, nr, nu) = (
            usize::from(h.n_albedo),
            usize::from(h.n_radius),
            usize::from(h.n_u),
        );
        assert_eq!(s.rows.len(), na * ROW_FIELDS, "rows");
        assert_eq!(
            s.inverse_albedo.len(),
            usize::from(h.n_rho),
            "inverse_albedo"
        );
        assert_eq!(s.profile.len(), na * nr, "profile");
        assert_eq!(s.forward.len(), na * nr, "forward");
        assert_eq!(s.inverse.len(), na * nu, "inverse");
        let mut b = Vec::with_capacity(l.len);
        b.extend_from_slice(&MAGIC);
        b.extend_from_slice(&VERSION.to_le_bytes());
        b.extend_from_slice(&HEADER_LEN_U16.to_le_bytes());
        b.extend_from_slice(&[
            h.model.to_u8(),
            h.variant,
            h.precision as u8,
            h.origin_order,
        ]);
        for v in [h.eta, h.g] {
            b.extend_from_slice(&v.to_le_bytes());
        }
        for n in [h.n_albedo, h.n_radius, h.n_u, h.n_rho] {
            b.extend_from_slice(&n.to_le_bytes());
        }
        for v in [
            h.albedo_axis.d,
            h.radius_warp.r0,
            h.radius_warp.k,
            h.rho_max,
            h.tail_factor,
        ] {
            b.extend_from_slice(&v.to_le_bytes());
        }
        for off in [
            l.rows,
            l.inverse_albedo,
            l.profile,
            l.forward,
            l.inverse,
            l.len,
        ] {
            // MAX_AXIS bounds every section far below 4 GiB (checked by `Layout`).
            let off = u32::try_from(off).expect("a table layout fits u32 offsets");
            b.extend_from_slice(&off.to_le_bytes());
        }
        b.extend_from_slice(&h.albedo_axis.b.to_le_bytes());
        b.extend_from_slice(&h.tau_top.to_le_bytes());
        b.extend_from_slice(&h.albedo_axis.k.to_le_bytes());
        b.resize(CHECKSUM_AT + 8, 0);
        b.extend_from_slice(&h.origin_scale.to_le_bytes());
        b.resize(HEADER_LEN, 0);
        for &v in s.rows.iter().chain(s.inverse_albedo) {
            b.extend_from_slice(&stored_f32(v).to_le_bytes());
        }
        for &v in s.profile.iter().chain(s.forward).chain(s.inverse) {
            match h.precision {
                Precision::F16 => b.extend_from_slice(&half::f16::from_f64(v).to_le_bytes()),
                Precision::F32 => b.extend_from_slice(&stored_f32(v).to_le_bytes()),
            }
        }
        debug_assert_eq!(b.len(), l.len);
        let c = checksum(&b);
        b[CHECKSUM_AT..CHECKSUM_AT + 8].copy_from_slice(&c.to_le_bytes());
        b
    }
}

#[cfg(feature = "std")]
pub use write::{Sections, write_table};

/// An f64 value as the file stores an f32 (round to nearest: the stored precision is the point).
#[cfg(feature = "std")]
#[allow(clippy::cast_possible_truncation)]
fn stored_f32(v: f64) -> f32 {
    v as f32
}
