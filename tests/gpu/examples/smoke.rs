//! Smoke run.
fn main() {
    let g = bssrdf_gpu_tests::gpu::Gpu::new().unwrap();
    println!("{:?}", g.info);
    let t = std::fs::read(bssrdf_gpu_tests::tables_dir().join("pbd-eta1.3.bssrdf")).unwrap();
    let tab = bssrdf_runtime::Table::from_bytes(&t).unwrap();
    use bssrdf_gpu_tests::gpu::{Query, op};
    let qs: Vec<Query> = (0..10)
        .map(|i| Query::new(op::SAMPLE, &[0.99, i as f32 / 10.0]))
        .collect();
    let a = g.run(&t, &qs).unwrap();
    for (i, v) in a.values.iter().enumerate() {
        println!(
            "{} {} {}",
            i,
            f32::from_bits(v[0]),
            tab.sample(0.99f32, i as f32 / 10.0)
        );
    }
}
