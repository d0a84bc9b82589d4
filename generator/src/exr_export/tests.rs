//! The export's own checks: determinism, axes, encoded parts. The read-back of every channel
//! against the runtime's queries, through the CLI, is `generator/tests/cli_exr.rs`.

use super::*;
use crate::bake::{BakeSpec, GridSpec, bake};
use crate::models::{ModelKind, ModelSpec};

fn small(kind: ModelKind, precision: Precision) -> Vec<u8> {
    let spec = BakeSpec {
        model: ModelSpec::new(kind),
        grid: GridSpec {
            n_albedo: 9,
            n_radius: 12,
            n_u: 7,
            ..GridSpec::default()
        },
    };
    bake(&spec, &|| {}).encode(precision)
}

fn read_back(exr: &[u8]) -> Image<Layers<AnyChannels<FlatSamples>>> {
    read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .all_layers()
        .all_attributes()
        .from_buffered(Cursor::new(exr))
        .unwrap()
}

/// The attribute names of every header, in file order.
fn attribute_names(exr: &[u8]) -> Vec<Vec<String>> {
    let mut at = 8;
    let mut headers = Vec::new();
    loop {
        let mut names = Vec::new();
        loop {
            let end = at + exr[at..].iter().position(|&b| b == 0).unwrap();
            if end == at {
                break;
            }
            names.push(String::from_utf8(exr[at..end].to_vec()).unwrap());
            let t = end + 1 + exr[end + 1..].iter().position(|&b| b == 0).unwrap();
            let size = i32::from_le_bytes(exr[t + 1..t + 5].try_into().unwrap());
            at = t + 5 + size as usize;
        }
        headers.push(names);
        at += 1;
        if exr[at] == 0 {
            return headers;
        }
    }
}

/// The exr crate writes custom attributes in hash-map order, which differs between maps:
/// repeated encodes must still give the same bytes, with every header sorted by name.
#[test]
fn bit_identical_across_encodes_and_sorted() {
    let bytes = small(ModelKind::Dipole, Precision::F16);
    let t = Table::from_bytes(&bytes).unwrap();
    let first = encode(&t).unwrap();
    for _ in 0..8 {
        assert!(encode(&t).unwrap() == first);
    }
    let headers = attribute_names(&first);
    assert_eq!(headers.len(), 4);
    for names in &headers {
        let mut sorted = names.clone();
        sorted.sort();
        assert_eq!(names, &sorted);
        for want in [
            "albedo",
            "absorption",
            "bssrdf_format_version",
            "bssrdf_model",
            "comments",
        ] {
            assert!(
                names.iter().any(|n| n == want),
                "{want} missing from {names:?}"
            );
        }
    }
    // The sorted file still reads, with all four parts.
    assert_eq!(read_back(&first).layer_data.len(), 4);
}

/// The radius axis is 32 columns per decade from 1e-3 and covers every row's r_end; the u axis
/// is the table's own inverse-CDF nodes.
#[test]
fn axes_cover_the_rows_and_hit_the_u_nodes() {
    for kind in [ModelKind::Dipole, ModelKind::Burley] {
        let bytes = small(kind, Precision::F32);
        let t = Table::from_bytes(&bytes).unwrap();
        let a = axes(&t).unwrap();
        assert_eq!(a.radius[0], 1e-3);
        assert_eq!(a.radius[32], 1e-2);
        assert_eq!((a.radius.len() - 1) % 32, 0);
        let last = *a.radius.last().unwrap();
        for y in 0..a.absorption.len() {
            assert!(t.r_end(a.row(y)) <= last);
            assert_eq!(a.albedo[y], 1.0 - a.absorption[y]);
        }
        assert!(t.r_end(a.row(0)) * 10.0 > last, "no decade wasted");
        assert_eq!(a.absorption[0], 0.0);
        assert_eq!(a.absorption[8], 1.0);
        let h = t.header();
        assert_eq!(a.u.len(), usize::from(h.n_u));
        assert_eq!(a.u[0], 0.0);
        for (x, &u) in a.u.iter().enumerate() {
            // ν(u) = √(τ(u)/τ_top) lands on the node x/(N_u − 1) (to f32 rounding of u).
            let nu = (UAxis::tau_f64(f64::from(u)) / f64::from(h.tau_top)).sqrt();
            let tol = if x + 1 == a.u.len() { 2e-3 } else { 1e-5 };
            assert!(
                (nu * 6.0 - x as f64).abs() < tol,
                "u[{x}] = {u}: ν·6 = {}",
                nu * 6.0
            );
        }
    }
}

/// The encoded parts hold the table's sections value for value, f16 as f16.
#[test]
fn encoded_parts_are_the_table_sections() {
    for precision in [Precision::F16, Precision::F32] {
        let bytes = small(ModelKind::Burley, precision);
        let t = Table::from_bytes(&bytes).unwrap();
        let image = read_back(&encode(&t).unwrap());
        let mut seen = 0;
        for layer in &image.layer_data {
            for ch in &layer.channel_data.list {
                let section = match ch.name.to_string().as_str() {
                    "profile" => Section::Profile,
                    "forward" => Section::Forward,
                    "inverse" => Section::Inverse,
                    _ => continue,
                };
                let v: Vec<f32> = match (&ch.sample_data, precision) {
                    (FlatSamples::F16(v), Precision::F16) => v.iter().map(|x| x.to_f32()).collect(),
                    (FlatSamples::F32(v), Precision::F32) => v.clone(),
                    _ => panic!("{} not at the table's precision", ch.name),
                };
                for (i, x) in v.iter().enumerate() {
                    assert_eq!(x.to_bits(), t.stored(section, i).unwrap().to_bits());
                }
                assert_eq!(t.stored(section, v.len()), None);
                seen += 1;
            }
            if layer.attributes.layer_name == Some(Text::from("encoded_radial")) {
                let Some(AttributeValue::Custom { kind, bytes: b }) =
                    layer.attributes.other.get(&Text::from("rows"))
                else {
                    panic!("rows attribute")
                };
                assert_eq!(kind.to_string(), "floatvector");
                assert_eq!(b.len(), 4 * 9 * ROW_FIELDS);
                for (i, c) in b.chunks_exact(4).enumerate() {
                    let v = f32::from_le_bytes(c.try_into().unwrap());
                    assert_eq!(v.to_bits(), t.stored(Section::Rows, i).unwrap().to_bits());
                }
            }
        }
        assert_eq!(seen, 3);
    }
}
