use bssrdf_generator::bake::{BakeSpec, GridSpec, bake};
use bssrdf_generator::models::{ModelKind, ModelSpec};
use bssrdf_runtime::{Precision, Table};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let kind = ModelKind::from_name(&args[1]).unwrap();
    let mut grid = GridSpec::default();
    grid.albedo_power = args[2].parse().unwrap();
    let spec = BakeSpec { model: ModelSpec::new(kind), grid };
    let m = bake(&spec, &|| {});
    let bytes = m.encode(Precision::F32);
    let t = Table::from_bytes(&bytes).unwrap();
    let model = spec.model.build();
    for pos in [1.0, 1.5, 6.0, 6.5, 20.0, 20.5] {
        let x: f64 = pos / 63.0;
        let a = 1.0 - x.powf(1.0 / grid.albedo_power as f64);
        let p = model.at(a);
        let mut worst = (0.0, 0.0);
        for k in 0..200 { let r = 10f64.powf(-3.0 + 3.0 * k as f64 / 200.0);
            let e = ((t.profile(a as f32, r as f32) as f64 - p.profile(r)) / p.profile(r)).abs();
            if e > worst.0 { worst = (e, r); } }
        println!("pos {pos} a {a:.6} worst small-r err {:.3e} at r {:.4}", worst.0, worst.1);
    }
}
