//! `bake --exr` end to end: the EXR read back with the exr crate holds, at every node of its
//! stated axes, exactly (bit for bit) what the runtime's queries answer on the table written
//! next to it; two processes write the same bytes.

use bssrdf_runtime::{Albedo, Section, Table};
use exr::prelude::*;
use std::collections::HashMap;
use std::path::Path;

mod common;

use common::{run, s, scratch};

/// Bakes a small table and its EXR; returns (table bytes, EXR bytes).
fn bake(d: &Path, tag: &str, model: &[&str], precision: &str) -> (Vec<u8>, Vec<u8>) {
    let (t, e) = (
        d.join(format!("{tag}.bssrdf")),
        d.join(format!("{tag}.exr")),
    );
    let mut args = vec!["bake"];
    args.extend_from_slice(model);
    args.extend_from_slice(&[
        "--precision",
        precision,
        "--albedo-rows",
        "14",
        "--radius-nodes",
        "20",
        "--u-nodes",
        "17",
        "-o",
        s(&t),
        "--exr",
        s(&e),
        "--quiet",
        "--no-check",
    ]);
    let (rc, _, err) = run(&args);
    assert_eq!(rc, 0, "{err}");
    (std::fs::read(&t).unwrap(), std::fs::read(&e).unwrap())
}

fn floats(v: &AttributeValue) -> Vec<f32> {
    match v {
        AttributeValue::Custom { kind, bytes } if kind == &Text::from("floatvector") => bytes
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect(),
        other => panic!("not a floatvector: {other:?}"),
    }
}

fn same(what: &str, got: &[f32], want: &[f32]) {
    assert_eq!(got.len(), want.len(), "{what}: length");
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            g.to_bits() == w.to_bits(),
            "{what}[{i}]: EXR {g:e}, runtime {w:e}"
        );
    }
}

/// Checks every part, channel and per-row attribute of `exr` against `table`'s queries.
fn check(table_bytes: &[u8], exr: &[u8]) {
    let t = Table::from_bytes(table_bytes).unwrap();
    let h = *t.header();
    let na = usize::from(h.n_albedo);
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .all_layers()
        .all_attributes()
        .from_buffered(std::io::Cursor::new(exr))
        .unwrap();
    let names: Vec<String> = image
        .layer_data
        .iter()
        .map(|l| l.attributes.layer_name.as_ref().unwrap().to_string())
        .collect();
    assert_eq!(names, ["radius", "u", "encoded_radial", "encoded_inverse"]);
    let mut channels_seen = 0;
    for layer in &image.layer_data {
        let name = layer.attributes.layer_name.as_ref().unwrap().to_string();
        let attr = |k: &str| {
            layer
                .attributes
                .other
                .get(&Text::from(k))
                .unwrap_or_else(|| panic!("{name}: no attribute {k}"))
        };
        // The table's identity, on every part.
        match attr("bssrdf_format_version") {
            AttributeValue::I32(v) => {
                assert_eq!(
                    *v,
                    i32::from(u16::from_le_bytes([table_bytes[8], table_bytes[9]]))
                )
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(
            attr("bssrdf_model"),
            &AttributeValue::Text(Text::from(h.model.name()))
        );
        assert_eq!(attr("bssrdf_eta"), &AttributeValue::F32(h.eta));
        assert_eq!(attr("bssrdf_g"), &AttributeValue::F32(h.g));
        let absorption = floats(attr("absorption"));
        let albedo = floats(attr("albedo"));
        assert_eq!(absorption.len(), na);
        // Rows are the table's rows: α' = 1 first, then falling, and the stated α' is 1 − a.
        assert_eq!(absorption[0], 0.0);
        assert_eq!(absorption[na - 1], 1.0);
        assert!(absorption.windows(2).all(|w| w[0] < w[1]));
        for (a, al) in absorption.iter().zip(&albedo) {
            assert_eq!(*al, 1.0 - a);
        }
        let row = |y: usize| Albedo::from_absorption(absorption[y]);
        let grid = |cols: &[f32], f: &dyn Fn(Albedo, f32) -> f32| -> Vec<f32> {
            (0..na)
                .flat_map(|y| cols.iter().map(move |&c| (y, c)))
                .map(|(y, c)| f(row(y), c))
                .collect()
        };
        let per_row =
            |f: &dyn Fn(Albedo) -> f32| -> Vec<f32> { (0..na).map(|y| f(row(y))).collect() };
        let mut want: HashMap<&str, Vec<f32>> = HashMap::new();
        let width = match name.as_str() {
            "radius" => {
                let radius = floats(attr("radius"));
                // 32 columns per decade from 1e-3, past every r_end.
                for (x, &r) in radius.iter().enumerate() {
                    let want_r = 10f64.powf(-3.0 + x as f64 / 32.0);
                    assert!(
                        (f64::from(r) / want_r - 1.0).abs() < 1e-7,
                        "radius[{x}] = {r}"
                    );
                }
                let r_end = per_row(&|a| t.r_end(a));
                assert!(r_end.iter().all(|&e| e <= *radius.last().unwrap()));
                same(
                    "rho_eff",
                    &floats(attr("rho_eff")),
                    &per_row(&|a| t.rho_eff(a)),
                );
                same(
                    "r_max",
                    &floats(attr("r_max")),
                    &per_row(&|a| t.r_max(a, 0.999)),
                );
                same("r_end", &floats(attr("r_end")), &r_end);
                want.insert("R", grid(&radius, &|a, r| t.profile(a, r)));
                want.insert("pdf", grid(&radius, &|a, r| t.pdf(a, r)));
                want.insert("cdf", grid(&radius, &|a, r| t.cdf(a, r)));
                radius.len()
            }
            "u" => {
                let u = floats(attr("u"));
                assert_eq!(u.len(), usize::from(h.n_u));
                assert_eq!(u[0], 0.0);
                assert!(u.windows(2).all(|w| w[0] < w[1]) && u[u.len() - 1] < 1.0);
                want.insert("radius_of_u", grid(&u, &|a, u| t.sample(a, u)));
                u.len()
            }
            "encoded_radial" | "encoded_inverse" => {
                let stored = |s: Section, n: usize| -> Vec<f32> {
                    (0..n).map(|i| t.stored(s, i).unwrap()).collect()
                };
                let (nr, nu) = (usize::from(h.n_radius), usize::from(h.n_u));
                same(
                    "rows",
                    &floats(attr("rows")),
                    &stored(Section::Rows, na * 5),
                );
                same(
                    "inverse_albedo",
                    &floats(attr("inverse_albedo")),
                    &stored(Section::InverseAlbedo, usize::from(h.n_rho)),
                );
                if name == "encoded_radial" {
                    want.insert("profile", stored(Section::Profile, na * nr));
                    want.insert("forward", stored(Section::Forward, na * nr));
                    nr
                } else {
                    want.insert("inverse", stored(Section::Inverse, na * nu));
                    nu
                }
            }
            other => panic!("unexpected part {other}"),
        };
        assert_eq!(layer.size, Vec2(width, na), "{name}");
        assert_eq!(layer.channel_data.list.len(), want.len(), "{name}");
        for ch in &layer.channel_data.list {
            let cname = ch.name.to_string();
            let expect = want
                .get(cname.as_str())
                .unwrap_or_else(|| panic!("{name}: unexpected channel {cname}"));
            let got: Vec<f32> = match &ch.sample_data {
                FlatSamples::F32(v) => v.clone(),
                // Only the encoded parts of an f16 table are f16, holding the table's values.
                FlatSamples::F16(v) if name.starts_with("encoded") => {
                    assert_eq!(h.precision.name(), "f16");
                    v.iter().map(|x| x.to_f32()).collect()
                }
                other => panic!("{name}.{cname}: unexpected sample type {other:?}"),
            };
            same(&format!("{name}.{cname}"), &got, expect);
            channels_seen += 1;
        }
    }
    assert_eq!(channels_seen, 7);
}

#[test]
fn every_channel_at_every_node_is_the_runtime_query() {
    let d = scratch("values");
    for (tag, model, precision) in [
        ("dipole16", &["--model", "dipole"][..], "f16"),
        ("burley32", &["--model", "burley"][..], "f32"),
        ("pbd16", &["--model", "pbd", "--eta", "1.5"][..], "f16"),
    ] {
        let (table, exr) = bake(&d, tag, model, precision);
        check(&table, &exr);
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// Two processes (two hash-map seeds) write the same EXR bytes.
#[test]
fn two_processes_write_identical_exrs() {
    let d = scratch("determinism");
    let (ta, a) = bake(&d, "a", &["--model", "better-dipole"], "f16");
    let (tb, b) = bake(&d, "b", &["--model", "better-dipole"], "f16");
    assert!(ta == tb);
    assert!(a == b, "EXRs of two identical bakes differ");
    let _ = std::fs::remove_dir_all(&d);
}

/// A check that cannot pass on a wrong file: a value changed in the EXR is found.
#[test]
fn a_changed_value_is_caught() {
    let d = scratch("tamper");
    let (table, mut exr) = bake(&d, "t", &["--model", "dipole"], "f32");
    // Re-encode with one R value off by one ulp, through the exr crate.
    let mut image = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .all_layers()
        .all_attributes()
        .from_buffered(std::io::Cursor::new(&exr))
        .unwrap();
    let ch = &mut image.layer_data[0].channel_data.list[0];
    assert_eq!(ch.name.to_string(), "R");
    let FlatSamples::F32(v) = &mut ch.sample_data else {
        panic!()
    };
    v[40] = f32::from_bits(v[40].to_bits() + 1);
    let mut out = std::io::Cursor::new(Vec::new());
    image.write().non_parallel().to_buffered(&mut out).unwrap();
    exr = out.into_inner();
    let caught = std::panic::catch_unwind(|| check(&table, &exr));
    assert!(caught.is_err(), "a one-ulp change went unnoticed");
    let _ = std::fs::remove_dir_all(&d);
}

/// The committed `tables/*.exr` hold what the runtime answers on their `.bssrdf` twins.
#[test]
fn committed_tables_exrs_match_their_tables() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tables");
    let mut checked = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let table = entry.unwrap().path();
        if table.extension().and_then(|e| e.to_str()) != Some("bssrdf") {
            continue;
        }
        let exr = table.with_extension("exr");
        let (t, e) = (std::fs::read(&table).unwrap(), std::fs::read(&exr).unwrap());
        check(&t, &e);
        checked += 1;
    }
    assert!(checked >= 9, "only {checked} tables in {}", dir.display());
}
