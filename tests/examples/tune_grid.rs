//! Grid tuning aid: bakes one model in memory with grid parameters from the command line and
//! prints its dense-scan errors (`DensePlan::SUITE`) against the exact model.
//!
//! `cargo run --release -p bssrdf-tests --example tune_grid -- MODEL [ETA] [key=value...]`
//! with keys `rows d k b r0 kr tail nr nu`.

use bssrdf_generator::accuracy::{DensePlan, measure_dense};
use bssrdf_generator::bake::{BakeSpec, GridSpec, bake};
use bssrdf_generator::models::{ModelKind, ModelSpec};
use bssrdf_runtime::{Precision, Table};

fn main() {
    let mut args = std::env::args().skip(1);
    let kind = ModelKind::from_name(&args.next().expect("model")).expect("model name");
    let mut model = ModelSpec::new(kind);
    let mut grid = GridSpec::for_model(kind);
    for a in args {
        if let Some((k, v)) = a.split_once('=') {
            let x: f64 = v.parse().expect("number");
            match k {
                "rows" => grid.n_albedo = x as u16,
                "d" => grid.albedo_d = x as f32,
                "k" => grid.albedo_k = x as f32,
                "b" => grid.albedo_b = x as f32,
                "r0" => grid.r0 = x as f32,
                "r1" => grid.r1 = x as f32,
                "kr" => grid.k = x as f32,
                "tail" => grid.tail_factor = x,
                "nr" => grid.n_radius = x as u16,
                "nu" => grid.n_u = x as u16,
                "eta" => model.eta = x,
                _ => panic!("unknown key {k}"),
            }
        }
    }
    let spec = BakeSpec { model, grid };
    let start = std::time::Instant::now();
    let bytes = bake(&spec, &|| {}).encode(Precision::F16);
    let baked = start.elapsed().as_secs_f64();
    let t = Table::from_bytes(&bytes).expect("valid");
    // Photon beam diffusion on its fixed-order rules (within 1e-9 of the adaptive model,
    // tested in the generator); the adaptive model takes ~15 min for one dense scan.
    let exact = model.build_for_bake();
    let e = measure_dense(exact.as_ref(), &t, &DensePlan::SUITE);
    println!(
        "{} bytes, bake {baked:.2} s, scan {:.1} s",
        bytes.len(),
        start.elapsed().as_secs_f64() - baked
    );
    for (line, w) in e.lines() {
        println!(
            "  {line:28} {:.3e}  1−α'={:.3e} at {:.5}",
            w.error, w.absorption, w.at
        );
    }
}
