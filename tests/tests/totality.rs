//! Every public query is total: arbitrary f32 bit patterns (NaN, ±∞, subnormals, negatives,
//! huge values) give finite results in the documented ranges, never a panic.

use bssrdf_runtime::fresnel::{Directional, first_moment, reflectance, transmittance};
use bssrdf_runtime::probe::{Frame, select_axis};
use bssrdf_runtime::{KernelTap, Material, Table};
use glam::{Vec2, Vec3};
use proptest::prelude::*;

static TABLES: [&[u8]; 3] = [
    include_bytes!("../../tables/dipole-eta1.33.bssrdf"),
    include_bytes!("../../tables/pbd-eta1.33.bssrdf"),
    include_bytes!("../../tables/burley.bssrdf"),
];

/// Any f32: uniformly random bit patterns, mixed with the special values bit patterns rarely
/// hit.
fn any_f32() -> impl Strategy<Value = f32> {
    prop_oneof![
        4 => any::<u32>().prop_map(f32::from_bits),
        1 => prop::sample::select(vec![
            f32::NAN,
            -f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            0.0,
            -0.0,
            f32::MIN_POSITIVE,
            1e-45,
            f32::MAX,
            f32::MIN,
            1.0,
            1.0 - f32::EPSILON,
            0.999,
        ]),
        2 => 0.0f32..1.0,
        1 => -10.0f32..100.0,
    ]
}

fn any_vec3() -> impl Strategy<Value = Vec3> {
    (any_f32(), any_f32(), any_f32()).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

fn table(i: usize) -> Table<'static> {
    Table::from_bytes(TABLES[i % TABLES.len()]).unwrap()
}

fn finite_nonneg(x: f32) -> bool {
    x.is_finite() && x >= 0.0
}

fn finite_nonneg3(v: Vec3) -> bool {
    v.is_finite() && v.min_element() >= 0.0
}

/// Some material for table `i`, built by one of the four constructors from arbitrary floats.
fn material(i: usize, k: u8, a: Vec3, b: Vec3, g: f32, eta: f32) -> Material<'static> {
    let t = table(i);
    match k % 4 {
        0 => Material::from_albedo(t, a, b, eta),
        1 => Material::from_reduced(t, a, b, eta),
        2 => Material::from_coefficients(t, a, b, g, eta),
        _ => Material::from_color(t, a, b, eta),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 4000, ..ProptestConfig::default() })]

    #[test]
    fn table_queries_are_total(i in 0usize..3, a in any_f32(), x in any_f32(), q in any_f32()) {
        let t = table(i);
        prop_assert!(finite_nonneg(t.profile(a, x)));
        let p = t.pdf(a, x);
        prop_assert!(finite_nonneg(p));
        let c = t.cdf(a, x);
        prop_assert!(c.is_finite() && (0.0..=1.0).contains(&c));
        let s = t.sample(a, x);
        prop_assert!(finite_nonneg(s) && s <= t.r_end(a));
        prop_assert!(finite_nonneg(t.r_max(a, q)));
        prop_assert!(finite_nonneg(t.r_end(a)));
        let rho = t.rho_eff(a);
        prop_assert!(finite_nonneg(rho));
        let back = t.albedo_from_rho_eff(x);
        prop_assert!(back.is_finite() && (0.0..=1.0).contains(&back));
    }

    #[test]
    fn materials_are_total(
        i in 0usize..3, k in any::<u8>(), a in any_vec3(), b in any_vec3(), g in any_f32(),
        eta in any_f32(), r in any_f32(), u in any_f32(), scale in any_f32(),
    ) {
        let m = material(i, k, a, b, g, eta).with_length_scale(scale);
        prop_assert!(finite_nonneg3(m.sigma_t_prime()) && m.sigma_t_prime().min_element() > 0.0);
        let al = m.albedo();
        prop_assert!(al.is_finite() && al.min_element() >= 0.0 && al.max_element() <= 1.0);
        prop_assert!(finite_nonneg3(m.sigma_a()) && finite_nonneg3(m.sigma_s_prime()));
        prop_assert!(finite_nonneg3(m.rho_eff()) && finite_nonneg3(m.r_max()));
        prop_assert!(m.eta().is_finite() && m.eta() > 0.0);
        prop_assert!(finite_nonneg3(m.profile(r)));
        prop_assert!(finite_nonneg3(m.pdf(r)));
        prop_assert!(finite_nonneg3(m.pdf_area(r)));
        prop_assert!(finite_nonneg3(m.cdf(r)) && m.cdf(r).max_element() <= 1.0);
        prop_assert!(finite_nonneg3(m.disk_pdf(r)));
        let (c, rr) = m.sample_radius(u);
        prop_assert!(c < 3 && finite_nonneg(rr));
        let (c1, r1, p1) = m.sample_radius_pdf(u);
        prop_assert!((c1, r1.to_bits()) == (c, rr.to_bits()) && finite_nonneg(p1));
        prop_assert!(finite_nonneg(m.sample(k as usize, u)));
        prop_assert!(finite_nonneg(m.pdf_radius(r)));
        let (c, v) = Material::select_channel(u);
        prop_assert!(c < 3 && (0.0..=1.0).contains(&v));
        prop_assert!(finite_nonneg(m.directional().eval(u)));
    }

    #[test]
    fn probes_are_total(
        i in 0usize..3, k in any::<u8>(), a in any_vec3(), b in any_vec3(), eta in any_f32(),
        n in any_vec3(), p in any_vec3(), off in any_vec3(), hit_n in any_vec3(),
        u1 in any_f32(), u2 in any_f32(), u3 in any_f32(),
    ) {
        let m = material(i, k, a, b, 0.0, eta);
        let frame = Frame::from_normal(n);
        prop_assert!((frame.normal.length() - 1.0).abs() < 1e-4);
        prop_assert!(frame.tangent.dot(frame.normal).abs() < 1e-4);
        let probe = m.sample_probe(&frame, p, u1, Vec2::new(u2, u3));
        prop_assert!(probe.origin.is_finite() && probe.direction.is_finite());
        prop_assert!(finite_nonneg(probe.length) && finite_nonneg(probe.radius));
        prop_assert!(probe.channel < 3 && probe.axis < 3);
        prop_assert!(finite_nonneg(m.probe_pdf(&frame, off, hit_n)));
        let (ax, v) = select_axis(u1);
        prop_assert!(ax < 3 && (0.0..=1.0).contains(&v));
    }

    #[test]
    fn kernels_are_total(
        i in 0usize..3, k in any::<u8>(), a in any_vec3(), b in any_vec3(), len in 0usize..40,
    ) {
        let m = material(i, k, a, b, 0.0, 1.3);
        let mut taps = vec![KernelTap::default(); len];
        m.kernel_taps(&mut taps);
        for t in &taps {
            prop_assert!(finite_nonneg(t.radius) && finite_nonneg3(t.weight));
        }
        if len > 0 {
            let total: Vec3 = taps.iter().map(|t| t.weight).sum();
            prop_assert!((total - Vec3::ONE).abs().max_element() < 1e-4, "{total}");
        }
    }

    #[test]
    fn fresnel_is_total(c in any_f32(), eta in any_f32()) {
        let r = reflectance(c, eta);
        prop_assert!(r.is_finite() && (0.0..=1.0).contains(&r));
        let t = transmittance(c, eta);
        prop_assert!(t.is_finite() && (0.0..=1.0).contains(&t));
        let m = first_moment(eta);
        prop_assert!(m.is_finite() && (0.0..=0.5).contains(&m));
        prop_assert!(finite_nonneg(Directional::new(eta).eval(c)));
    }
}
