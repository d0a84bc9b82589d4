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
const CHECKSUM_AT: usize = at::CHECKSUM;
/// Floats per row record: ln r_end, −ln(1 − cdf(r_end)), ρ_eff/α', r_max(0.999),
/// 1/w(r_end).
pub const ROW_FIELDS: usize = 5;
/// Limit on every axis size (keeps the layout arithmetic far from overflow on 32-bit targets).
pub const MAX_AXIS: u16 = 4096;

/// Byte offsets of the header fields (FORMAT.md, "Header"): the one place the reader and the
/// writer take them from.
mod at {
    pub(super) const MAGIC: usize = 0;
    pub(super) const VERSION: usize = 8;
    pub(super) const HEADER_LEN: usize = 10;
    pub(super) const MODEL: usize = 12;
    pub(super) const VARIANT: usize = 13;
    pub(super) const PRECISION: usize = 14;
    pub(super) const ORIGIN_ORDER: usize = 15;
    pub(super) const ETA: usize = 16;
    pub(super) const G: usize = 20;
    pub(super) const N_ALBEDO: usize = 24;
    pub(super) const N_RADIUS: usize = 26;
    pub(super) const N_U: usize = 28;
    pub(super) const N_RHO: usize = 30;
    pub(super) const ALBEDO_D: usize = 32;
    pub(super) const R0: usize = 36;
    pub(super) const WARP_K: usize = 40;
    pub(super) const RHO_MAX: usize = 44;
    pub(super) const TAIL_FACTOR: usize = 48;
    pub(super) const ROWS: usize = 52;
    pub(super) const INVERSE_ALBEDO: usize = 56;
    pub(super) const PROFILE: usize = 60;
    pub(super) const FORWARD: usize = 64;
    pub(super) const INVERSE: usize = 68;
    pub(super) const FILE_LEN: usize = 72;
    pub(super) const ALBEDO_B: usize = 76;
    pub(super) const TAU_TOP: usize = 80;
    pub(super) const ALBEDO_K: usize = 84;
    pub(super) const CHECKSUM: usize = 88;
    pub(super) const ORIGIN_SCALE: usize = 96;
    /// Zero to the end of the header.
    pub(super) const RESERVED: usize = 100;
}

/// The closed range of legal values of an f32 header field (finite, `min ≤ v ≤ max`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FieldRange {
    /// Smallest legal value.
    pub min: f32,
    /// Largest legal value.
    pub max: f32,
}

impl FieldRange {
    /// Whether `v` is finite and inside the range.
    pub fn contains(self, v: f32) -> bool {
        v.is_finite() && v >= self.min && v <= self.max
    }
}

/// Legal η (n_inside / n_outside).
pub const ETA_RANGE: FieldRange = FieldRange {
    min: 0.01,
    max: 100.0,
};
/// Legal Henyey–Greenstein g.
pub const G_RANGE: FieldRange = FieldRange {
    min: -0.9999,
    max: 0.9999,
};
/// Legal albedo-axis d.
pub const ALBEDO_D_RANGE: FieldRange = FieldRange { min: 1.0, max: 1e9 };
/// Legal albedo-axis k.
pub const ALBEDO_K_RANGE: FieldRange = FieldRange { min: 0.0, max: 1e3 };
/// Legal albedo-axis b.
pub const ALBEDO_B_RANGE: FieldRange = FieldRange { min: 0.0, max: 1e9 };
/// Legal radius-warp r₀.
pub const R0_RANGE: FieldRange = FieldRange {
    min: 1e-6,
    max: 1e3,
};
/// Legal radius-warp k.
pub const WARP_K_RANGE: FieldRange = FieldRange { min: 0.0, max: 1e3 };
/// Legal ρ_eff(1).
pub const RHO_MAX_RANGE: FieldRange = FieldRange {
    min: 1e-6,
    max: 4.0,
};
/// Legal tail factor (r_end / r_max).
pub const TAIL_FACTOR_RANGE: FieldRange = FieldRange { min: 1.0, max: 1e3 };
/// Legal τ_top of the inverse-CDF axis.
pub const TAU_TOP_RANGE: FieldRange = FieldRange {
    min: 0.1,
    max: 120.0,
};
/// Legal origin scale r₁, which depends on r₀: [r₀, min(1e3, 1e4 r₀)].
pub fn origin_scale_range(r0: f32) -> FieldRange {
    FieldRange {
        min: r0,
        max: 1e3f32.min(1e4 * r0),
    }
}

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
    /// From the header byte.
    pub fn from_u8(b: u8) -> Option<Precision> {
        match b {
            1 => Some(Precision::F16),
            2 => Some(Precision::F32),
            _ => None,
        }
    }
    /// The header byte ([`from_u8`](Self::from_u8)'s inverse).
    pub fn to_u8(self) -> u8 {
        self as u8
    }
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
    /// Model variant byte (Burley's s(A) fit: 1 searchlight, 2 transmission, 3 mfp; Monte
    /// Carlo: log₂ of the white run's photons; else 0).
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
    check_preamble(bytes)?;
    let h = read_fields(bytes)?;
    check_ranges(&h)?;
    check_layout(bytes, &h)?;
    Ok(h)
}

/// A header field outside its legal values.
fn bad<T>(field: &'static str) -> Result<T, FormatError> {
    Err(FormatError::BadHeaderField { field })
}

/// The fixed start of a header: long enough, the magic, this version, this header length.
fn check_preamble(bytes: &[u8]) -> Result<(), FormatError> {
    if bytes.len() < HEADER_LEN {
        return Err(FormatError::TooShort { len: bytes.len() });
    }
    if bytes[at::MAGIC..at::MAGIC + 8] != MAGIC {
        return Err(FormatError::BadMagic);
    }
    let version = u16_at(bytes, at::VERSION);
    if version != VERSION {
        return Err(FormatError::UnsupportedVersion { found: version });
    }
    if usize::from(u16_at(bytes, at::HEADER_LEN)) != HEADER_LEN {
        return bad("header_len");
    }
    Ok(())
}

/// Every field at its offset; the enumerated bytes (model, precision, origin order) must name
/// a value, the numbers are checked by [`check_ranges`].
fn read_fields(bytes: &[u8]) -> Result<Header, FormatError> {
    let Some(model) = ModelKind::from_u8(bytes[at::MODEL]) else {
        return bad("model");
    };
    let variant = bytes[at::VARIANT];
    let Some(precision) = Precision::from_u8(bytes[at::PRECISION]) else {
        return bad("precision");
    };
    let origin_order = bytes[at::ORIGIN_ORDER];
    if origin_order > 1 {
        return bad("origin_order");
    }
    Ok(Header {
        model,
        variant,
        precision,
        eta: f32_at(bytes, at::ETA),
        g: f32_at(bytes, at::G),
        origin_order,
        n_albedo: u16_at(bytes, at::N_ALBEDO),
        n_radius: u16_at(bytes, at::N_RADIUS),
        n_u: u16_at(bytes, at::N_U),
        n_rho: u16_at(bytes, at::N_RHO),
        albedo_axis: AlbedoAxis {
            d: f32_at(bytes, at::ALBEDO_D),
            b: f32_at(bytes, at::ALBEDO_B),
            k: f32_at(bytes, at::ALBEDO_K),
        },
        radius_warp: RadiusWarp {
            r0: f32_at(bytes, at::R0),
            k: f32_at(bytes, at::WARP_K),
        },
        origin_scale: f32_at(bytes, at::ORIGIN_SCALE),
        rho_max: f32_at(bytes, at::RHO_MAX),
        tail_factor: f32_at(bytes, at::TAIL_FACTOR),
        tau_top: f32_at(bytes, at::TAU_TOP),
    })
}

/// Every number in its legal range (the `*_RANGE` constants), the first one outside named.
fn check_ranges(h: &Header) -> Result<(), FormatError> {
    for (v, range, field) in [(h.eta, ETA_RANGE, "eta"), (h.g, G_RANGE, "g")] {
        if !range.contains(v) {
            return bad(field);
        }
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
    for (v, range, field) in [
        (h.albedo_axis.d, ALBEDO_D_RANGE, "albedo_d"),
        (h.albedo_axis.k, ALBEDO_K_RANGE, "albedo_k"),
        (h.albedo_axis.b, ALBEDO_B_RANGE, "albedo_b"),
        (h.radius_warp.r0, R0_RANGE, "r0"),
        (h.radius_warp.k, WARP_K_RANGE, "k"),
        (
            h.origin_scale,
            origin_scale_range(h.radius_warp.r0),
            "origin_scale",
        ),
        (h.rho_max, RHO_MAX_RANGE, "rho_max"),
        (h.tail_factor, TAIL_FACTOR_RANGE, "tail_factor"),
        (h.tau_top, TAU_TOP_RANGE, "tau_top"),
    ] {
        if !range.contains(v) {
            return bad(field);
        }
    }
    Ok(())
}

/// The stored section offsets and file length are the layout the axes imply; the reserved
/// bytes are zero.
fn check_layout(bytes: &[u8], h: &Header) -> Result<(), FormatError> {
    let layout = h.layout();
    let sections = [
        (at::ROWS, layout.rows, "rows"),
        (at::INVERSE_ALBEDO, layout.inverse_albedo, "inverse_albedo"),
        (at::PROFILE, layout.profile, "profile"),
        (at::FORWARD, layout.forward, "forward"),
        (at::INVERSE, layout.inverse, "inverse"),
    ];
    for (at, expected, section) in sections {
        if u32_at(bytes, at) as usize != expected {
            return Err(FormatError::BadOffset { section });
        }
    }
    if u32_at(bytes, at::FILE_LEN) as usize != layout.len {
        return bad("file_len");
    }
    if bytes[at::RESERVED..HEADER_LEN].iter().any(|&b| b != 0) {
        return bad("reserved");
    }
    Ok(())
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
        b.resize(HEADER_LEN, 0);
        let mut put = |at: usize, bytes: &[u8]| b[at..at + bytes.len()].copy_from_slice(bytes);
        put(at::MAGIC, &MAGIC);
        put(at::VERSION, &VERSION.to_le_bytes());
        put(at::HEADER_LEN, &HEADER_LEN_U16.to_le_bytes());
        put(at::MODEL, &[h.model.to_u8()]);
        put(at::VARIANT, &[h.variant]);
        put(at::PRECISION, &[h.precision.to_u8()]);
        put(at::ORIGIN_ORDER, &[h.origin_order]);
        for (at, n) in [
            (at::N_ALBEDO, h.n_albedo),
            (at::N_RADIUS, h.n_radius),
            (at::N_U, h.n_u),
            (at::N_RHO, h.n_rho),
        ] {
            put(at, &n.to_le_bytes());
        }
        for (at, v) in [
            (at::ETA, h.eta),
            (at::G, h.g),
            (at::ALBEDO_D, h.albedo_axis.d),
            (at::R0, h.radius_warp.r0),
            (at::WARP_K, h.radius_warp.k),
            (at::RHO_MAX, h.rho_max),
            (at::TAIL_FACTOR, h.tail_factor),
            (at::ALBEDO_B, h.albedo_axis.b),
            (at::TAU_TOP, h.tau_top),
            (at::ALBEDO_K, h.albedo_axis.k),
            (at::ORIGIN_SCALE, h.origin_scale),
        ] {
            put(at, &v.to_le_bytes());
        }
        for (at, off) in [
            (at::ROWS, l.rows),
            (at::INVERSE_ALBEDO, l.inverse_albedo),
            (at::PROFILE, l.profile),
            (at::FORWARD, l.forward),
            (at::INVERSE, l.inverse),
            (at::FILE_LEN, l.len),
        ] {
            // MAX_AXIS bounds every section far below 4 GiB (checked by `Layout`).
            let off = u32::try_from(off).expect("a table layout fits u32 offsets");
            put(at, &off.to_le_bytes());
        }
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
