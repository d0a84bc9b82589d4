//! OpenEXR export: the table's physical quantities, evaluated through the runtime's own
//! queries on axes stated in the header, and (in parts of their own) its raw encoded grids.
//!
//! `bssrdf-bake bake … --exr FILE` and `bssrdf-bake merge … --exr FILE` write it. Four parts,
//! image row y = table albedo row y in every one (row 0 is α' = 1, α' falls down the image):
//!
//! | part | width | channels (type) | what |
//! |---|---|---|---|
//! | `radius` | N_radius (below) | `R`, `pdf`, `cdf` (f32) | `Table::profile` (R_d per unit area), `Table::pdf` (radial density, per mean free path), `Table::cdf` at radius `radius[x]` |
//! | `u` | N_u | `radius_of_u` (f32) | `Table::sample` at u = `u[x]`: the radius, in mean free paths, below which fraction u of the energy lies |
//! | `encoded_radial` | N_r | `profile`, `forward` (table precision) | the PROFILE and FORWARD grids of the table file, value for value (runtime/FORMAT.md) |
//! | `encoded_inverse` | N_u | `inverse` (table precision) | the INVERSE grid, value for value |
//!
//! **Axes, stated in the header.** Every part carries the float-vector attributes `albedo`
//! (α' of each row, f32) and `absorption` (1 − α', f32: rows crowd towards α' = 1, where an f32
//! α' rounds to 1; every query is made with `Albedo::from_absorption(absorption[y])`); `radius`
//! carries `radius` (its columns: r·σ't = 10^(−3 + x/32), 32 per decade from 10⁻³ up to the
//! first power of ten at or above every row's r_end: the table's own radial nodes differ from
//! row to row, so they cannot be a common axis), `u` carries `u` (its columns: the table's own
//! inverse-CDF nodes, common to all rows, u = 1 − 2^(−τ_top (x/(N_u − 1))²) with the
//! pseudo-log₂ of FORMAT.md, within 1.7e-7 of log₂). `radius` also carries the per-row
//! `rho_eff` (`Table::rho_eff`), `r_max` (`Table::r_max(α', 0.999)`) and `r_end` (`Table::r_end`,
//! the last tabulated radius: R = pdf = 0 and cdf = 1 at and beyond it). All parts share the
//! table's identity: `bssrdf_format_version` (the table file's format version, 4),
//! `bssrdf_model`, `bssrdf_variant`, `bssrdf_eta`, `bssrdf_g`, `bssrdf_precision` (of the table's
//! grids) and `bssrdf_units`; each part's `comments` says what its channels and axes are.
//!
//! **Units.** Optical: radii in mean free paths (r·σ't); R per unit area in those units
//! (R_phys(r) = σ't² R(r·σ't)); pdf per mean free path; cdf, u, α', ρ_eff dimensionless.
//!
//! **Why f32.** f16 would round cdf to 1 above 1 − 2⁻¹¹ and flush R below 6e-8 (the far tails)
//! to zero; the physical parts are what engines and artists read, so they keep the runtime's
//! f32 answers exactly. The encoded parts keep the table's own precision (f16 by default), bit
//! for bit.
//!
//! **Why the encoded parts.** The project's WGSL shader reads the `.bssrdf` file itself (a
//! storage buffer), so it does not need them. They are for readers without storage buffers
//! (WebGL 2, GLES 3.0: textures only) that reimplement the runtime's decoding from
//! runtime/FORMAT.md; hardware filtering of them is not the runtime's Catmull-Rom on its warped
//! axes. They carry `rows` (the ROWS section, N_a × 5 row-major: ln r_end, −ln(1 − cdf(r_end)),
//! ρ_eff/α', r_max(0.999), 1/w(r_end)), `inverse_albedo` (the INVERSE_ALBEDO section) and the
//! header's numbers as `header_fields` (names) / `header_values`.
//!
//! **Determinism.** The exr crate keeps custom attributes in a `HashMap` and writes them in its
//! random order; [`encode`] then sorts every header's attributes by name (as the OpenEXR
//! library itself writes them). That permutes bytes inside each header without changing its
//! length, so the chunk offsets stay valid, and the file is bit-identical across runs, thread
//! counts and processes.

mod canonical;

use bssrdf_runtime::axis::UAxis;
use bssrdf_runtime::format::{Header, ROW_FIELDS, VERSION};
use bssrdf_runtime::{Albedo, Precision, R_MAX_QUANTILE, Section, Table};
use exr::prelude::*;
use std::collections::HashMap;
use std::fmt;
use std::io::Cursor;

/// First column of the `radius` part, in mean free paths.
pub const RADIUS_MIN: f64 = 1e-3;
/// Columns per decade of radius in the `radius` part.
pub const RADIUS_COLUMNS_PER_DECADE: usize = 32;

/// Why an EXR could not be made.
#[derive(Debug)]
pub enum ExrError {
    /// The exr crate refused to encode the image.
    Encode(exr::error::Error),
    /// A text attribute holds a character the export keeps out (non-ASCII).
    Text(&'static str),
    /// The encoded header did not parse as the EXR header layout while sorting its attributes
    /// (the byte offset where it stopped).
    Header(usize),
    /// The table's rows end beyond what the radius axis can cover (r_end not finite).
    RadiusAxis(f32),
}

impl fmt::Display for ExrError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ExrError::Encode(e) => write!(f, "EXR encoding failed: {e}"),
            ExrError::Text(what) => write!(f, "EXR text attribute {what} is not ASCII"),
            ExrError::Header(at) => {
                write!(
                    f,
                    "EXR header does not parse at byte {at} (sorting attributes)"
                )
            }
            ExrError::RadiusAxis(r) => write!(f, "no radius axis covers r_end = {r}"),
        }
    }
}

impl std::error::Error for ExrError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            ExrError::Encode(e) => Some(e),
            _ => None,
        }
    }
}

/// The axes of the export: per row the albedo, per column the radius and u.
#[derive(Clone, Debug, PartialEq)]
pub struct Axes {
    /// 1 − α' of every table row (f32 of the exact row coordinate).
    pub absorption: Vec<f32>,
    /// α' = 1 − absorption (as `Albedo::from_absorption` computes it).
    pub albedo: Vec<f32>,
    /// Columns of the `radius` part, mean free paths.
    pub radius: Vec<f32>,
    /// Columns of the `u` part.
    pub u: Vec<f32>,
}

impl Axes {
    /// The query albedo of row `y`.
    pub fn row(&self, y: usize) -> Albedo {
        Albedo::from_absorption(self.absorption[y])
    }
}

/// The axes [`encode`] uses for `table`.
///
/// # Errors
///
/// [`ExrError::RadiusAxis`] if a row's r_end is not finite (a valid table's is).
pub fn axes(table: &Table<'_>) -> std::result::Result<Axes, ExrError> {
    let h = table.header();
    let na = usize::from(h.n_albedo);
    let absorption: Vec<f32> = (0..na)
        .map(|y| h.albedo_axis.absorption_f64(y as f64 / (na - 1) as f64) as f32)
        .collect();
    let albedo = absorption
        .iter()
        .map(|&a| Albedo::from_absorption(a).albedo())
        .collect();
    let mut r_end_max = 0.0f32;
    for &a in &absorption {
        let r = table.r_end(Albedo::from_absorption(a));
        if !r.is_finite() {
            return Err(ExrError::RadiusAxis(r));
        }
        r_end_max = r_end_max.max(r);
    }
    // The first power of ten at or above every r_end (at least one decade).
    let decades = (f64::from(r_end_max) / RADIUS_MIN).log10().ceil().max(1.0) as usize;
    let per = RADIUS_COLUMNS_PER_DECADE;
    let radius = (0..=decades * per)
        .map(|x| 10f64.powf(RADIUS_MIN.log10() + x as f64 / per as f64) as f32)
        .collect();
    let nu = usize::from(h.n_u);
    let tau_top = f64::from(h.tau_top);
    let u = (0..nu)
        .map(|x| {
            let nu_x = x as f64 / (nu - 1) as f64;
            UAxis::u_of_tau_f64(tau_top * nu_x * nu_x) as f32
        })
        .collect();
    Ok(Axes {
        absorption,
        albedo,
        radius,
        u,
    })
}

/// The physical channels, row-major (row = albedo row), as [`encode`] writes them.
#[derive(Clone, Debug, PartialEq)]
pub struct Physical {
    /// `Table::profile(row, radius[x])`.
    pub r: Vec<f32>,
    /// `Table::pdf(row, radius[x])`.
    pub pdf: Vec<f32>,
    /// `Table::cdf(row, radius[x])`.
    pub cdf: Vec<f32>,
    /// `Table::sample(row, u[x])`.
    pub radius_of_u: Vec<f32>,
    /// `Table::rho_eff(row)`.
    pub rho_eff: Vec<f32>,
    /// `Table::r_max(row, 0.999)`.
    pub r_max: Vec<f32>,
    /// `Table::r_end(row)`.
    pub r_end: Vec<f32>,
}

/// Evaluates the physical channels of `table` on `axes` through the runtime's queries.
pub fn physical(table: &Table<'_>, axes: &Axes) -> Physical {
    let rows = 0..axes.absorption.len();
    let over = |f: &dyn Fn(Albedo, f32) -> f32, cols: &[f32]| -> Vec<f32> {
        rows.clone()
            .flat_map(|y| cols.iter().map(move |&c| (y, c)))
            .map(|(y, c)| f(axes.row(y), c))
            .collect()
    };
    let per_row =
        |f: &dyn Fn(Albedo) -> f32| -> Vec<f32> { rows.clone().map(|y| f(axes.row(y))).collect() };
    Physical {
        r: over(&|a, r| table.profile(a, r), &axes.radius),
        pdf: over(&|a, r| table.pdf(a, r), &axes.radius),
        cdf: over(&|a, r| table.cdf(a, r), &axes.radius),
        radius_of_u: over(&|a, u| table.sample(a, u), &axes.u),
        rho_eff: per_row(&|a| table.rho_eff(a)),
        r_max: per_row(&|a| table.r_max(a, R_MAX_QUANTILE)),
        r_end: per_row(&|a| table.r_end(a)),
    }
}

/// The numbers of the table header the encoded parts carry (`header_fields`, `header_values`).
pub fn header_fields(h: &Header) -> Vec<(&'static str, f32)> {
    vec![
        ("n_albedo", f32::from(h.n_albedo)),
        ("n_radius", f32::from(h.n_radius)),
        ("n_u", f32::from(h.n_u)),
        ("n_rho", f32::from(h.n_rho)),
        ("origin_order", f32::from(h.origin_order)),
        ("albedo_axis_d", h.albedo_axis.d),
        ("albedo_axis_k", h.albedo_axis.k),
        ("albedo_axis_b", h.albedo_axis.b),
        ("radius_warp_r0", h.radius_warp.r0),
        ("radius_warp_k", h.radius_warp.k),
        ("origin_scale_r1", h.origin_scale),
        ("rho_max", h.rho_max),
        ("tail_factor", h.tail_factor),
        ("tau_top", h.tau_top),
    ]
}

fn text(s: &str, what: &'static str) -> std::result::Result<Text, ExrError> {
    if !s.is_ascii() {
        return Err(ExrError::Text(what));
    }
    Text::new_or_none(s).ok_or(ExrError::Text(what))
}

/// An OpenEXR `floatvector` attribute (little-endian f32s).
fn float_vector(v: &[f32]) -> AttributeValue {
    AttributeValue::Custom {
        kind: Text::from("floatvector"),
        bytes: v.iter().flat_map(|x| x.to_le_bytes()).collect(),
    }
}

fn f32_channel(name: &str, v: Vec<f32>) -> AnyChannel<FlatSamples> {
    AnyChannel::new(name, FlatSamples::F32(v))
}

const RADIUS_COMMENTS: &str = "Physical quantities through the bssrdf runtime's queries, optical units (radius in mean free paths r*sigma_t'). \
Row y: table albedo row y, alpha' = albedo[y], 1 - alpha' = absorption[y] (row 0 is alpha' = 1). \
Column x: radius[x] = 10^(-3 + x/32) mean free paths. \
R = Table::profile: diffuse reflectance per unit area (physical: R_phys(r) = sigma_t'^2 R(r sigma_t')). \
pdf = Table::pdf: radial density of the sampled radius, 2 pi r R / rho_eff, per mean free path. \
cdf = Table::cdf: integral of pdf from 0 to r. At and beyond r_end[y]: R = pdf = 0, cdf = 1. \
Per row: rho_eff = Table::rho_eff, r_max = Table::r_max(alpha', 0.999), r_end = Table::r_end (mean free paths).";

const U_COMMENTS: &str = "radius_of_u = Table::sample(alpha', u[x]): the radius (mean free paths) below which fraction u of the energy lies (inverse cdf). \
Row y: table albedo row y (albedo, absorption as in part radius). \
Column x: u[x], the table's inverse-CDF nodes: u = 1 - 2^(-tau_top (x/(N_u - 1))^2) (pseudo-log2 of runtime/FORMAT.md, within 1.7e-7 of log2).";

const ENCODED_COMMENTS: &str = "Raw encoded grids of the bssrdf table file (runtime/FORMAT.md, format version in bssrdf_format_version), value for value, for texture upload by a reader that reimplements the runtime's decoding. \
Not physical quantities: see parts radius and u for those. Row y = table albedo row y. \
encoded_radial: profile = PROFILE section, forward = FORWARD (T = -ln(1 - cdf)) at the radial nodes; encoded_inverse: inverse = INVERSE section. \
rows = ROWS section, N_a x 5 row-major (ln r_end, -ln(1 - cdf(r_end)), rho_eff/alpha', r_max(0.999), 1/w(r_end)); inverse_albedo = INVERSE_ALBEDO; header_fields/header_values: the header's numbers.";

const UNITS: &str = "radius, r_max, r_end, radius_of_u: mean free paths (r*sigma_t'); R: per unit area in mean free paths^-2 (R_phys = sigma_t'^2 R); pdf: per mean free path; cdf, u, albedo, absorption, rho_eff: dimensionless";

/// Encodes `table` as a multi-part EXR image in memory (see the module docs for its layout).
///
/// # Errors
///
/// [`ExrError`]: the exr crate's own failure, or (not expected for a valid table) an axis or
/// header that cannot be written.
pub fn encode(table: &Table<'_>) -> std::result::Result<Vec<u8>, ExrError> {
    let h = *table.header();
    let (na, nr, nu) = (
        usize::from(h.n_albedo),
        usize::from(h.n_radius),
        usize::from(h.n_u),
    );
    let axes = axes(table)?;
    let p = physical(table, &axes);
    let encoding = Encoding {
        compression: Compression::ZIP16,
        blocks: Blocks::ScanLines,
        line_order: LineOrder::Increasing,
    };
    let layer_attrs = |name: &str,
                       comments: &str,
                       extra: Vec<(&str, AttributeValue)>|
     -> std::result::Result<LayerAttributes, ExrError> {
        let mut a = LayerAttributes::named(text(name, "name")?);
        a.software_name = Some(Text::from("bssrdf-bake"));
        a.comments = Some(text(comments, "comments")?);
        a.other
            .insert(Text::from("albedo"), float_vector(&axes.albedo));
        a.other
            .insert(Text::from("absorption"), float_vector(&axes.absorption));
        for (k, v) in extra {
            a.other.insert(text(k, "attribute name")?, v);
        }
        Ok(a)
    };
    let radius_part = Layer::new(
        (axes.radius.len(), na),
        layer_attrs(
            "radius",
            RADIUS_COMMENTS,
            vec![
                ("radius", float_vector(&axes.radius)),
                ("rho_eff", float_vector(&p.rho_eff)),
                ("r_max", float_vector(&p.r_max)),
                ("r_end", float_vector(&p.r_end)),
            ],
        )?,
        encoding,
        AnyChannels::sort(smallvec::smallvec![
            f32_channel("R", p.r),
            f32_channel("pdf", p.pdf),
            f32_channel("cdf", p.cdf),
        ]),
    );
    let u_part = Layer::new(
        (nu, na),
        layer_attrs("u", U_COMMENTS, vec![("u", float_vector(&axes.u))])?,
        encoding,
        AnyChannels::sort(smallvec::smallvec![f32_channel(
            "radius_of_u",
            p.radius_of_u
        )]),
    );

    // The encoded parts: the table's sections as stored, at the table's precision.
    let section = |s: Section, len: usize| -> Vec<f32> {
        (0..len)
            .map(|i| table.stored(s, i).unwrap_or(f32::NAN))
            .collect()
    };
    let stored_channel = |name: &str, v: Vec<f32>| match h.precision {
        Precision::F16 => AnyChannel::new(
            name,
            FlatSamples::F16(v.into_iter().map(f16::from_f32).collect()),
        ),
        Precision::F32 => f32_channel(name, v),
    };
    let fields = header_fields(&h);
    let encoded_extra = || -> std::result::Result<Vec<(&'static str, AttributeValue)>, ExrError> {
        Ok(vec![
            (
                "rows",
                float_vector(&section(Section::Rows, na * ROW_FIELDS)),
            ),
            (
                "inverse_albedo",
                float_vector(&section(Section::InverseAlbedo, usize::from(h.n_rho))),
            ),
            (
                "header_fields",
                AttributeValue::TextVector(
                    fields
                        .iter()
                        .map(|(n, _)| text(n, "header_fields"))
                        .collect::<std::result::Result<_, _>>()?,
                ),
            ),
            (
                "header_values",
                float_vector(&fields.iter().map(|&(_, v)| v).collect::<Vec<_>>()),
            ),
        ])
    };
    let encoded_radial = Layer::new(
        (nr, na),
        layer_attrs("encoded_radial", ENCODED_COMMENTS, encoded_extra()?)?,
        encoding,
        AnyChannels::sort(smallvec::smallvec![
            stored_channel("profile", section(Section::Profile, na * nr)),
            stored_channel("forward", section(Section::Forward, na * nr)),
        ]),
    );
    let encoded_inverse = Layer::new(
        (nu, na),
        layer_attrs("encoded_inverse", ENCODED_COMMENTS, encoded_extra()?)?,
        encoding,
        AnyChannels::sort(smallvec::smallvec![stored_channel(
            "inverse",
            section(Section::Inverse, na * nu)
        )]),
    );

    let width = axes.radius.len().max(nr).max(nu);
    let mut image_attrs = ImageAttributes::new(IntegerBounds::from_dimensions((width, na)));
    let shared: HashMap<Text, AttributeValue> = [
        (
            "bssrdf_format_version",
            AttributeValue::I32(i32::from(VERSION)),
        ),
        (
            "bssrdf_model",
            AttributeValue::Text(text(h.model.name(), "model")?),
        ),
        ("bssrdf_variant", AttributeValue::I32(i32::from(h.variant))),
        ("bssrdf_eta", AttributeValue::F32(h.eta)),
        ("bssrdf_g", AttributeValue::F32(h.g)),
        (
            "bssrdf_precision",
            AttributeValue::Text(text(h.precision.name(), "precision")?),
        ),
        ("bssrdf_units", AttributeValue::Text(text(UNITS, "units")?)),
    ]
    .into_iter()
    .map(|(k, v)| (Text::from(k), v))
    .collect();
    image_attrs.other = shared;
    let image = Image::from_layers(
        image_attrs,
        smallvec::smallvec![radius_part, u_part, encoded_radial, encoded_inverse],
    );
    let mut out = Cursor::new(Vec::new());
    image
        .write()
        .non_parallel()
        .to_buffered(&mut out)
        .map_err(ExrError::Encode)?;
    let mut bytes = out.into_inner();
    canonical::sort_attributes(&mut bytes).map_err(ExrError::Header)?;
    Ok(bytes)
}

#[cfg(test)]
mod tests;
