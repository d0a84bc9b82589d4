use bssrdf_generator::bake::{BakeSpec, GridSpec, bake};
use bssrdf_generator::models::{ModelKind, ModelSpec};
use bssrdf_runtime::{Precision, Table};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let kind = ModelKind::from_name(&args[1]).unwrap();
    let mut grid = GridSpec::default();
    grid.albedo_inner = args[2].parse().unwrap();
    grid.n_rho = 8;
    grid.r0 = args[3].parse().unwrap();
    let spec = BakeSpec { model: ModelSpec::new(kind), grid };
    let m = bake(&spec, &|| {});
    let bytes = m.encode(Precision::F32);
    let t = Table::from_bytes(&bytes).unwrap();
    let model = spec.model.build();
    let poss: Vec<f64> = args[4..].iter().map(|s| s.parse().unwrap()).collect();
    for pos in poss {
        let x: f64 = pos / 63.0;
        let a = grid.albedo_axis().albedo_f64(x);
        let p = model.at(a);
        let mut worst = (0.0, 0.0); let mut peak: f64 = 0.0;
        let rs: Vec<f64> = (0..80).map(|k| { let s = (k as f64 + 0.5) / 80.0; p.sample(-(-(s*s*13.8)).exp_m1()) }).collect();
        for &r in &rs { peak = peak.max(p.pdf(r)); }
        for &r in &rs { if p.pdf(r) < 1e-3 * peak { continue; }
            let e = ((t.pdf(a as f32, r as f32) as f64 - p.pdf(r)) / p.pdf(r)).abs();
            if e > worst.0 { worst = (e, r); } }
        let mut ws = 0.0f64; for k in 0..40 { let u = (k as f64 + 0.5)/40.0*0.999; ws = ws.max((p.cdf(t.sample(a as f32, u as f32) as f64) - u).abs()); }
        println!("pos {pos} a {a:.6} worst core pdf err {:.3e} at r {:.4}; sample {:.3e}", worst.0, worst.1, ws);
    }
}
