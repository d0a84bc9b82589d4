//! OpenEXR export: the table's three grids as named channels (rows = albedo), and everything
//! needed to reproduce the runtime's lookups in one header attribute.
//!
//! Two parts (layers), since the grids can differ in width: `radial` (N_r wide) with channels
//! `profile` and `cdf`, and `inverse` (N_u wide) with channel `inverse_cdf`. They hold exactly
//! the values of the table file's profile, forward-CDF and inverse-CDF grids (f16 or f32 like
//! the table; see runtime/FORMAT.md for their encodings). The attribute (on the first part)
//! `bssrdf` is a JSON text with the axes, warps and per-row values (ln r_end, −ln(1−cdf(r_end)),
//! ρ_eff/α', r_max(0.999)); see runtime/FORMAT.md for the formulas. It is a single attribute on
//! purpose: the exr crate writes extra attributes in hash-map order, and one attribute keeps the
//! file bit-identical across runs.

use bssrdf_runtime::format::{Header, ROW_FIELDS};
use bssrdf_runtime::{Precision, Table};
use exr::prelude::*;
use std::io::Cursor;

/// Encodes `table` as an EXR image in memory.
pub fn encode(table: &Table<'_>, bytes: &[u8]) -> std::result::Result<Vec<u8>, String> {
    let h = *table.header();
    let (na, nr, nu) = (
        usize::from(h.n_albedo),
        usize::from(h.n_radius),
        usize::from(h.n_u),
    );
    let l = h.layout();
    let grid = |from: usize, width: usize| -> Vec<f32> {
        let g = bssrdf_runtime::interp::Grid::new(
            &bytes[from..from + na * width * h.precision.size()],
            width,
            h.precision,
        );
        (0..na * width).map(|i| g.get(i)).collect()
    };
    let channel = |name: &str, v: Vec<f32>| match h.precision {
        Precision::F16 => AnyChannel::new(
            name,
            FlatSamples::F16(v.into_iter().map(f16::from_f32).collect()),
        ),
        Precision::F32 => AnyChannel::new(name, FlatSamples::F32(v)),
    };
    let radial = AnyChannels::sort(smallvec::smallvec![
        channel("profile", grid(l.profile, nr)),
        channel("cdf", grid(l.forward, nr)),
    ]);
    let inverse = AnyChannels::sort(smallvec::smallvec![channel(
        "inverse_cdf",
        grid(l.inverse, nu)
    )]);
    let mut attrs = LayerAttributes::named("radial");
    attrs.software_name = Some(Text::from("bssrdf-bake"));
    attrs.other.insert(
        Text::from("bssrdf"),
        AttributeValue::Text(Text::from(metadata(&h, bytes).as_str())),
    );
    let encoding = Encoding {
        compression: Compression::ZIP16,
        blocks: Blocks::ScanLines,
        line_order: LineOrder::Increasing,
    };
    let mut inverse_attrs = LayerAttributes::named("inverse");
    inverse_attrs.software_name = Some(Text::from("bssrdf-bake"));
    let image = Image::from_layers(
        ImageAttributes::new(IntegerBounds::from_dimensions((nr.max(nu), na))),
        smallvec::smallvec![
            Layer::new((nr, na), attrs, encoding, radial),
            Layer::new((nu, na), inverse_attrs, encoding, inverse),
        ],
    );
    let mut out = Cursor::new(Vec::new());
    image
        .write()
        .non_parallel()
        .to_buffered(&mut out)
        .map_err(|e| e.to_string())?;
    Ok(out.into_inner())
}

fn metadata(h: &Header, bytes: &[u8]) -> String {
    let l = h.layout();
    let na = usize::from(h.n_albedo);
    let row = |f: usize| -> Vec<f32> {
        (0..na)
            .map(|i| {
                let at = l.rows + 4 * (i * ROW_FIELDS + f);
                f32::from_le_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]])
            })
            .collect()
    };
    let inv: Vec<f32> = (0..usize::from(h.n_rho))
        .map(|i| {
            let at = l.inverse_albedo + 4 * i;
            f32::from_le_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]])
        })
        .collect();
    serde_json::json!({
        "format": format!("bssrdf table v{} as EXR; see runtime/FORMAT.md", bssrdf_runtime::format::VERSION),
        "model": h.model.name(),
        "variant": h.variant,
        "eta": h.eta,
        "g": h.g,
        "precision": h.precision.name(),
        "parts": { "radial": ["profile", "cdf"], "inverse": ["inverse_cdf"] },
        "rows": "albedo rows y = 0..n_albedo-1, uniform in the normalised albedo coordinate x = y/(n_albedo-1)",
        "albedo_axis": { "formula": "W = plog2(1 + d delta) + k delta - plog2(1 + b albedo), delta = sqrt(1 - albedo); x = (W - W(1)) / (W(0) - W(1))", "d": h.albedo_axis.d, "k": h.albedo_axis.k, "b": h.albedo_axis.b },
        "plog2": "plog2(2^e (1+m)) = e + P(m), P the degree-8 polynomial axis::MANTISSA_POLY (FORMAT.md)",
        "radius_warp": {
            "formula": "w(r) = plog2(1 + r/r0) + k r/r_end; column c = (n_radius-1) w(r) inv_w_end",
            "r0": h.radius_warp.r0, "k": h.radius_warp.k, "origin_order": h.origin_order,
            "origin_scale": h.origin_scale,
            "profile": "density in w/w_end times (r + origin_scale)/(r + r0) * ((r + r0)/r)^origin_order",
        },
        "u_axis": { "formula": "column c = (n_u-1) sqrt(tau(u)/tau_top), tau(u) = -plog2(1-u) (its polynomial Q(u) below u = 1/2, FORMAT.md)", "tau_top": h.tau_top },
        "tail_factor": h.tail_factor,
        "rho_max": h.rho_max,
        "ln_r_end": row(0),
        "t_end": row(1),
        "rho_eff_per_albedo": row(2),
        "r_max_0999": row(3),
        "inv_w_end": row(4),
        "inverse_albedo_sqrt_absorption": inv,
    })
    .to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bake::{BakeSpec, GridSpec, bake};
    use crate::models::{ModelKind, ModelSpec};

    /// Both parts read back with their own widths and hold the table's grids value for value.
    #[test]
    fn parts_read_back_as_the_table_grids() {
        let spec = BakeSpec {
            model: ModelSpec::new(ModelKind::Dipole),
            grid: GridSpec {
                n_albedo: 9,
                n_radius: 12,
                n_u: 7,
                ..GridSpec::default()
            },
        };
        let bytes = bake(&spec, &|| {}).encode(Precision::F32);
        let t = Table::from_bytes(&bytes).unwrap();
        let exr = encode(&t, &bytes).unwrap();
        let image = read_all_flat_layers_from_file_or_buffer(&exr);
        let l = t.header().layout();
        let want = |from: usize, i: usize| {
            let at = from + 4 * i;
            f32::from_le_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]])
        };
        let mut seen = 0;
        for layer in &image.layer_data {
            let name = layer.attributes.layer_name.as_ref().unwrap().to_string();
            for ch in &layer.channel_data.list {
                let (from, width) = match ch.name.to_string().as_str() {
                    "profile" => (l.profile, 12),
                    "cdf" => (l.forward, 12),
                    "inverse_cdf" => (l.inverse, 7),
                    other => panic!("unexpected channel {other}"),
                };
                assert_eq!(layer.size, Vec2(width, 9), "{name}");
                let FlatSamples::F32(v) = &ch.sample_data else {
                    panic!("f32 table, f32 samples")
                };
                for (i, &x) in v.iter().enumerate() {
                    assert_eq!(x, want(from, i));
                }
                seen += 1;
            }
        }
        assert_eq!(seen, 3);
    }

    fn read_all_flat_layers_from_file_or_buffer(
        exr: &[u8],
    ) -> Image<Layers<AnyChannels<FlatSamples>>> {
        read()
            .no_deep_data()
            .largest_resolution_level()
            .all_channels()
            .all_layers()
            .all_attributes()
            .from_buffered(Cursor::new(exr))
            .unwrap()
    }
}
