//! Grid tuning scratch: bake each model with the default grid and print its errors.
use bssrdf_generator::accuracy::{Plan, measure};
use bssrdf_generator::bake::{BakeSpec, GridSpec, bake};
use bssrdf_generator::models::{ModelKind, ModelSpec};
use bssrdf_runtime::{Precision, Table};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let kinds: Vec<ModelKind> = match args.get(1).map(String::as_str) { None | Some("all") => ModelKind::ALL.to_vec(), Some(s) => vec![ModelKind::from_name(s).unwrap()] };
    for kind in kinds {
        let mut grid = GridSpec::for_model(kind);
        if let Some(p) = args.get(2) { grid.albedo_inner = p.parse().unwrap(); }
        if let Some(p) = args.get(3) { grid.r0 = p.parse().unwrap(); }
        if let Some(p) = args.get(4) { grid.n_albedo = p.parse().unwrap(); }
        if let Some(p) = args.get(5) { grid.n_radius = p.parse().unwrap(); grid.n_u = grid.n_radius; }
        let spec = BakeSpec { model: ModelSpec::new(kind), grid };
        let t0 = std::time::Instant::now();
        let n = std::sync::atomic::AtomicUsize::new(0);
        let m = bake(&spec, &|| { let k = n.fetch_add(1, std::sync::atomic::Ordering::Relaxed); if k == spec.grid.n_albedo as usize { eprintln!("rows done {:.2?}", t0.elapsed()); } });
        let dt = t0.elapsed();
        let model = spec.model.build();
        for prec in [Precision::F16, Precision::F32] {
            let bytes = m.encode(prec);
            let t = Table::from_bytes(&bytes).unwrap();
            let e = measure(model.as_ref(), &t, &Plan::QUICK);
            println!("{} {} {} bytes, bake {:.2?}", kind.name(), prec.name(), bytes.len(), dt);
            for (n, w) in e.lines() { println!("  {n:28} {:.3e}  at α'={:.6} r/u={:.4}", w.error, w.albedo, w.at); }
        }
    }
}
