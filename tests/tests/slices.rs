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
fn sample_many_is_the_prepared_channel() {
    // sample_many blends the albedo's rows once (Table::channel) and answers every u from that
    // channel: bit for bit the channel's scalar sample, and as good an inverse
    // of the table's cdf as the table's own sample (within 1e-4 of its error).
    for bytes in TABLES {
        let t = Table::from_bytes(bytes).unwrap();
        for a in [0.0f32, 0.2, 0.9, 0.99, 0.9993, 1.0, f32::NAN] {
            let u: Vec<f32> = (0..=4000)
                .map(|i| i as f32 / 4000.0)
                .chain([1e-7, 1e-4, 0.999_99, f32::NAN, -1.0, 2.0])
                .collect();
            let mut out = vec![0.0f32; u.len() + 3];
            t.sample_many(a, &u, &mut out);
            let ch = t.channel(a).unwrap();
            for (i, &ui) in u.iter().enumerate() {
                assert_eq!(out[i].to_bits(), ch.sample(ui).to_bits(), "α'={a} u={ui}");
                let a_ok = if a.is_nan() { 0.0 } else { a };
                let uc = if ui.is_nan() {
                    0.0
                } else {
                    ui.clamp(0.0, 1.0 - 1e-5)
                };
                let want = t.sample(a_ok, ui);
                let mine = (t.cdf(a_ok, out[i]) - uc).abs();
                let table = (t.cdf(a_ok, want) - uc).abs();
                // At α' = 1 the cdf jumps to 1 at r_end (the lumped tail): one ulp of radius
                // there is a jump of 3e-4 in cdf, so equal radii also pass.
                let same = (out[i] - want).abs() <= 2e-6 * want;
                assert!(
                    same || mine <= table + 1e-4,
                    "α'={a} u={ui}: {mine:e} vs table {table:e}"
                );
            }
            assert_eq!(out[u.len()], 0.0, "beyond the inputs, out is untouched");
        }
    }
}
