//! The slice APIs agree with the scalar queries.

use bssrdf_runtime::Table;

static TABLES: [&[u8]; 3] = [
    include_bytes!("../../tables/dipole-eta1.33.bssrdf"),
    include_bytes!("../../tables/pbd-eta1.33.bssrdf"),
    include_bytes!("../../tables/burley.bssrdf"),
];

#[test]
fn sample_into_is_the_scalar_call() {
    for bytes in TABLES {
        let t = Table::from_bytes(bytes).unwrap();
        let albedo: Vec<f32> = (0..5000)
            .map(|i| 1.0 - (i as f32 / 5000.0).powi(3))
            .collect();
        let u: Vec<f32> = (0..5000).map(|i| (i as f32 * 0.618_034).fract()).collect();
        let mut out = vec![-1.0f32; 5003];
        t.sample_into(&albedo, &u, &mut out);
        for i in 0..5000 {
            assert_eq!(out[i].to_bits(), t.sample(albedo[i], u[i]).to_bits());
        }
        assert_eq!(out[5000], -1.0, "beyond the inputs, out is untouched");
    }
}

#[test]
fn sample_many_matches_sample_to_f32_rounding() {
    for bytes in TABLES {
        let t = Table::from_bytes(bytes).unwrap();
        for a in [0.0f32, 0.2, 0.9, 0.99, 0.9993, 1.0, f32::NAN] {
            let u: Vec<f32> = (0..=4000)
                .map(|i| i as f32 / 4000.0)
                .chain([1e-7, 1e-4, 0.999_99, f32::NAN, -1.0, 2.0])
                .collect();
            let mut out = vec![0.0f32; u.len()];
            t.sample_many(a, &u, &mut out);
            for (i, &ui) in u.iter().enumerate() {
                let want = t.sample(a, ui);
                assert!(
                    (out[i] - want).abs() <= 1e-5 * want + 1e-30,
                    "α'={a} u={ui}: {} vs {want}",
                    out[i]
                );
            }
        }
    }
}
