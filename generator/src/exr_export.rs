//! OpenEXR export: the table's three grids as named channels of one image (rows = albedo), and
//! everything needed to reproduce the runtime's lookups in one header attribute.
//!
//! Channels `profile`, `cdf` and `inverse_cdf` hold exactly the values of the table file's
//! profile, forward-CDF and inverse-CDF grids (f16 or f32 like the table; `inverse_cdf` is
//! 2¹⁵ (r/r_end)²). The attribute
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
    if nr != nu {
        return Err(format!(
            "EXR export needs as many inverse-CDF nodes as radial nodes (have {nu} and {nr})"
        ));
    }
    let l = h.layout();
    let grid = |from: usize| -> Vec<f32> {
        let g = bssrdf_runtime::interp::Grid::new(
            &bytes[from..from + na * nr * h.precision.size()],
            nr,
            h.precision,
        );
        (0..na * nr).map(|i| g.get(i)).collect()
    };
    let channel = |name: &str, v: Vec<f32>| match h.precision {
        Precision::F16 => AnyChannel::new(
            name,
            FlatSamples::F16(v.into_iter().map(f16::from_f32).collect()),
        ),
        Precision::F32 => AnyChannel::new(name, FlatSamples::F32(v)),
    };
    let channels = AnyChannels::sort(smallvec::smallvec![
        channel("profile", grid(l.profile)),
        channel("cdf", grid(l.forward)),
        channel("inverse_cdf", grid(l.inverse)),
    ]);
    let mut attrs = LayerAttributes::named("bssrdf");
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
    let layer = Layer::new((nr, na), attrs, encoding, channels);
    let image = Image::from_layer(layer);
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
        "rows": "albedo rows y = 0..n_albedo-1 at x = y/(n_albedo-1), alpha' = (1 - x^(1/p))^(1/q)",
        "albedo_axis": { "d": h.albedo_axis.d, "k": h.albedo_axis.k, "b": h.albedo_axis.b },
        "radius_warp": {
            "formula": "w(r) = plog2(1 + r/r0) + k r/r_end, plog2(2^e (1+m)) = e + m(4-m)/3; column c = (n_radius-1) w(r) inv_w_end",
            "r0": h.radius_warp.r0, "k": h.radius_warp.k, "origin_order": h.origin_order,
        },
        "u_axis": { "formula": "column c = (n_u-1) sqrt(tau(u)/tau_top), tau(u) = 4u(1+u)/3 (u <= 1/2), -plog2(1-u) (u > 1/2)", "tau_top": h.tau_top },
        "tail_factor": h.tail_factor,
        "rho_max": h.rho_max,
        "ln_r_end": row(0),
        "t_end": row(1),
        "rho_eff_per_albedo": row(2),
        "r_max_0999": row(3),
        "inv_w_end": row(4),
        "inverse_albedo_x": inv,
    })
    .to_string()
}
