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
    // sample_many blends the albedo's inverse-CDF row once (Table::channel's sampler alone)
    // and answers every u from it: bit for bit the channel's scalar sample, and as good an inverse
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

/// Inputs for the material slice calls: a dense sweep plus every edge (0, 1, NaN, ±∞, negative,
/// subnormal, beyond the support), in a length that is not a multiple of the lane count.
fn hostile(scale: f32) -> Vec<f32> {
    (0..=4099)
        .map(|i| scale * (i as f32 / 4099.0).powi(3))
        .chain([
            0.0,
            -0.0,
            1.0,
            0.5,
            0.499_999_97,
            0.500_000_06,
            1e-7,
            1e-30,
            f32::from_bits(1),
            1.0 - f32::EPSILON,
            f32::NAN,
            -f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            -1.0,
            2.0,
            1e30 * scale,
        ])
        .collect()
}

#[test]
fn material_slices_are_the_scalar_calls() {
    use bssrdf_runtime::material::LANES;
    use bssrdf_runtime::{Material, glam::Vec3};
    for bytes in TABLES {
        let t = Table::from_bytes(bytes).unwrap();
        for (albedo, sigma_t) in [
            (Vec3::new(0.99, 0.999, 0.9999), Vec3::ONE),
            (Vec3::new(0.3, 0.8, 1.0), Vec3::new(0.01, 1.0, 100.0)),
            (Vec3::new(0.0, 0.5, 0.95), Vec3::new(1e3, 2.0, 0.5)),
        ] {
            let m = Material::from_albedo(t, albedo, sigma_t, 1.33);
            let u = hostile(1.0);
            let r = hostile(30.0 / sigma_t.min_element());
            assert_ne!(u.len() % LANES, 0, "the remainder path is exercised too");
            for c in 0..4 {
                let mut out = vec![-1.0f32; u.len() + 5];
                m.sample_many(c, &u, &mut out);
                for (i, &ui) in u.iter().enumerate() {
                    assert_eq!(out[i].to_bits(), m.sample(c, ui).to_bits(), "c={c} u={ui}");
                }
                assert!(out[u.len()..].iter().all(|&o| o == -1.0));
                let mut out = vec![-1.0f32; r.len()];
                m.pdf_many(c, &r, &mut out);
                for (i, &ri) in r.iter().enumerate() {
                    let want = m.pdf_channel(c, ri);
                    assert_eq!(out[i].to_bits(), want.to_bits(), "pdf c={c} r={ri}");
                    assert!(want.is_finite());
                    // The three-channel pdf (one 4-wide lookup) is each channel's, bit for bit.
                    let rgb = m.pdf(ri).to_array();
                    assert_eq!(rgb[c.min(2)].to_bits(), want.to_bits(), "pdf3 c={c} r={ri}");
                }
                m.profile_many(c, &r, &mut out);
                for (i, &ri) in r.iter().enumerate() {
                    let want = m.profile_channel(c, ri);
                    assert_eq!(out[i].to_bits(), want.to_bits(), "profile c={c} r={ri}");
                    assert!(want.is_finite());
                }
            }
            // Shorter output than input: only what fits is written.
            let mut out = vec![0.0f32; 3];
            m.sample_many(0, &u, &mut out);
            assert_eq!(out[2].to_bits(), m.sample(0, u[2]).to_bits());
        }
    }
}

#[test]
fn rgb_step_slice_is_the_scalar_calls() {
    use bssrdf_runtime::{Material, glam::Vec3};
    for bytes in TABLES {
        let t = Table::from_bytes(bytes).unwrap();
        let m = Material::from_albedo(
            t,
            Vec3::new(0.3, 0.9, 0.999),
            Vec3::new(0.02, 1.0, 50.0),
            1.33,
        );
        let u = hostile(1.0);
        let (mut r, mut p) = (vec![-1.0f32; u.len()], vec![-1.0f32; u.len() + 2]);
        m.sample_radius_many(&u, &mut r, &mut p);
        for (i, &ui) in u.iter().enumerate() {
            let (_, want, want_pdf) = m.sample_radius_pdf(ui);
            assert_eq!(r[i].to_bits(), want.to_bits(), "u={ui}");
            assert_eq!(r[i].to_bits(), m.sample_radius(ui).1.to_bits(), "u={ui}");
            assert_eq!(p[i].to_bits(), want_pdf.to_bits(), "u={ui}");
            assert!(p[i].is_finite() && p[i] >= 0.0);
        }
        assert!(p[u.len()..].iter().all(|&x| x == -1.0));
    }
}
