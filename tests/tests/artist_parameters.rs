//! glTF's and Unreal's subsurface parameters against their own definitions: the extinction
//! `KHR_materials_volume` states (σt = −ln c / d), the single-scatter albedo the glTF scatter
//! drafts derive from the multi-scatter colour (Kulla & Conty's closed form), and Unreal's
//! normalized-diffusion kernel in closed form (d = 0.6 ℓ / s(A)). Each reference is written here
//! from the published formula, not from the code under test.

use bssrdf_generator::bake::{BakeSpec, GridSpec, bake};
use bssrdf_generator::models::{BurleyFit, ModelKind, ModelSpec};
use bssrdf_runtime::material::{SIGMA_T_MAX, SIGMA_T_MIN};
use bssrdf_runtime::{Material, Precision, Table};
use glam::Vec3;

static PBD: &[u8] = include_bytes!("../../tables/pbd-eta1.33.bssrdf");
static DIPOLE_15: &[u8] = include_bytes!("../../tables/dipole-eta1.5.bssrdf");
static BURLEY: &[u8] = include_bytes!("../../tables/burley.bssrdf");

fn tables() -> [(&'static str, Table<'static>); 3] {
    [
        ("pbd-eta1.33", Table::from_bytes(PBD).unwrap()),
        ("dipole-eta1.5", Table::from_bytes(DIPOLE_15).unwrap()),
        ("burley", Table::from_bytes(BURLEY).unwrap()),
    ]
}

/// The glTF drafts' single-scatter albedo of a multi-scatter albedo ρ (Kulla & Conty 2017, as
/// written in `KHR_materials_scatter`, g = 0).
fn kulla_conty(rho: f64) -> f64 {
    1.0 - (4.09712 + 4.20863 * rho - (9.59217 + 41.6808 * rho + 17.7126 * rho * rho).sqrt()).powi(2)
}

/// van de Hulst's A(α') (the normalized-diffusion tables' albedo axis) and its derivative.
fn van_de_hulst(a: f64) -> (f64, f64) {
    let f = |a: f64| {
        let s = (1.0 - a).sqrt();
        (1.0 - s) * (1.0 - 0.139 * s) / (1.0 + 1.17 * s)
    };
    let h = 1e-7;
    (f(a), (f(a + h) - f(a - h)) / (2.0 * h))
}

#[test]
fn gltf_extinction_and_colour_round_trip() {
    // With the scatter extension, attenuation colour c and distance d give the extinction
    // σt = σa + σs = −ln(c)/d; the multiscatter colour is what the medium shows (ρ_eff).
    for (name, t) in tables() {
        for &g in &[0.0f32, 0.3, 0.8, -0.5] {
            for (color, c, d) in [
                (
                    Vec3::new(0.8, 0.5, 0.3),
                    Vec3::new(0.5, 0.25, 0.1),
                    0.002f32,
                ),
                (Vec3::new(0.95, 0.9, 0.7), Vec3::new(0.9, 0.8, 0.7), 1.0),
                (
                    Vec3::new(0.2, 0.05, 0.01),
                    Vec3::new(0.999, 0.5, 1e-6),
                    0.05,
                ),
            ] {
                let m = Material::from_gltf(t, color, c, d, g, 1.33);
                let rho = m.rho_eff();
                assert!(
                    (rho - color).abs().max_element() < 2e-4,
                    "{name} g={g}: ρ_eff {rho} vs multiscatter colour {color}"
                );
                let sigma_t = m.sigma_a() + m.sigma_s_prime() / (1.0 - g);
                for ch in 0..3 {
                    let want = -f64::from(c[ch]).ln() / f64::from(d);
                    let rel = (f64::from(sigma_t[ch]) - want).abs() / want;
                    assert!(
                        rel < 1e-5,
                        "{name} g={g} c={c} d={d}: σt[{ch}] = {} vs −ln(c)/d = {want}",
                        sigma_t[ch]
                    );
                }
            }
        }
    }
}

#[test]
fn gltf_edges_are_the_documented_limits() {
    let t = Table::from_bytes(PBD).unwrap();
    let color = Vec3::splat(0.6);
    let none = Vec3::splat(SIGMA_T_MIN);
    let most = Vec3::splat(SIGMA_T_MAX);
    let cases = [
        (Vec3::ONE, 1.0f32, none),               // white attenuation: no extinction
        (Vec3::splat(1.5), 1.0, none),           // above 1 reads as 1
        (Vec3::splat(f32::NAN), 1.0, none),      // NaN colour reads as 1
        (Vec3::splat(0.5), f32::INFINITY, none), // glTF's default distance
        (Vec3::splat(0.5), f32::NAN, none),
        (Vec3::ZERO, 1.0, most), // black: the strongest
        (Vec3::splat(0.5), 0.0, most),
        (Vec3::splat(0.5), -1.0, most),
    ];
    for (c, d, want) in cases {
        let m = Material::from_gltf(t, color, c, d, 0.0, 1.5);
        assert_eq!(m.sigma_t_prime(), want, "c={c} d={d}");
        let (ch, r) = m.sample_radius(0.37);
        assert!(
            ch < 3 && r.is_finite() && r >= 0.0,
            "c={c} d={d}: sample {r}"
        );
        assert!(m.pdf_radius(r).is_finite() && m.profile(r).is_finite());
    }
    // Non-finite colours and anisotropy are clamped, never NaN.
    let m = Material::from_gltf(t, Vec3::NAN, Vec3::splat(0.5), 1.0, f32::NAN, f32::NAN);
    assert!(m.rho_eff().is_finite() && m.sigma_t_prime().is_finite());
}

#[test]
fn gltf_albedo_is_the_drafts_closed_form_on_a_van_de_hulst_table() {
    // The normalized-diffusion table's albedo axis is van de Hulst's A(α'), whose inverse is the
    // drafts' Kulla–Conty ρss(ρms): there the table's inversion must land on the closed form,
    // within what the inversion's ρ_eff target (2e-4) allows through dA/dα'.
    let t = Table::from_bytes(BURLEY).unwrap();
    for rho in [0.02f64, 0.1, 0.3, 0.5, 0.7, 0.8, 0.9, 0.95] {
        let m = Material::from_gltf(t, Vec3::splat(rho as f32), Vec3::splat(0.5), 1.0, 0.0, 1.5);
        let want = kulla_conty(rho);
        let got = f64::from(m.albedo().x);
        let bound = 2e-4 / van_de_hulst(want).1 + 1e-5;
        assert!(
            (got - want).abs() <= bound,
            "ρms={rho}: α' {got} vs Kulla–Conty {want} (bound {bound:.2e})"
        );
    }
    // On a physical table the inversion follows that model at its η instead; how far the
    // closed form is from it (printed, not asserted: the two describe different boundaries).
    let pbd = Table::from_bytes(PBD).unwrap();
    for rho in [0.2f64, 0.5, 0.8, 0.95] {
        let a = pbd.albedo_for_rho_eff(rho as f32).albedo();
        println!(
            "pbd η=1.33: ρms {rho}: α' {a:.5}, Kulla–Conty {:.5}",
            kulla_conty(rho)
        );
    }
}

#[test]
fn unreal_profile_is_unreals_burley_kernel() {
    // Unreal's Burley kernel: R(r) = A (e^{−r/d} + e^{−r/3d}) / (8π d r) with
    // d = 0.6 ℓ / s(A), s(A) = 1.85 − A + 7|A − 0.8|³, ℓ = MeanFreePathColor × Distance. On a
    // normalized-diffusion table with that s(A) fit the material must be that kernel.
    let mut model = ModelSpec::new(ModelKind::Burley);
    model.burley_fit = BurleyFit::Searchlight;
    let spec = BakeSpec {
        model,
        grid: GridSpec::for_model(ModelKind::Burley),
    };
    let bytes = bake(&spec, &|| {}).encode(Precision::F16);
    let t = Table::from_bytes(&bytes).unwrap();
    let s = |a: f64| 1.85 - a + 7.0 * (a - 0.8).abs().powi(3);
    let (mut core, mut tail) = (0.0f64, 0.0f64);
    for (albedo, mfp_color, distance) in [
        (Vec3::new(0.8, 0.5, 0.2), Vec3::new(1.0, 0.5, 0.25), 1.2f32),
        (Vec3::new(0.95, 0.9, 0.6), Vec3::new(0.3, 0.2, 0.1), 0.05),
    ] {
        let m = Material::from_unreal(t, albedo, mfp_color, distance, 1.4);
        for c in 0..3 {
            let a = f64::from(albedo[c]);
            let l = f64::from(mfp_color[c]) * f64::from(distance);
            let d = 0.6 * l / s(a);
            let kernel = |r: f64| {
                a * ((-r / d).exp() + (-r / (3.0 * d)).exp()) / (8.0 * std::f64::consts::PI * d * r)
            };
            // 0.01 d to 30 d: the kernel falls by 2e-6 of its value at 0.01 d over it.
            let top = kernel(0.01 * d);
            for i in 0..=200 {
                let r = 0.01 * d * 3000f64.powf(f64::from(i) / 200.0);
                let got = f64::from(m.profile_channel(c, r as f32));
                let want = kernel(r);
                let e = (got - want).abs() / want;
                if want >= 1e-3 * top {
                    core = core.max(e);
                } else {
                    tail = tail.max(e);
                }
            }
        }
    }
    // The tables' profile targets (2e-3 where ≥ 1e-3 of the peak, 2e-2 down to 1e-6 of it),
    // plus the colour inversion's share (2e-4 of ρ_eff: ≤ 1e-3 relative at A = 0.2).
    println!("relative difference from Unreal's kernel: core {core:.2e}, tail {tail:.2e}");
    assert!(core < 3e-3, "core {core:.3e}");
    assert!(tail < 2.1e-2, "tail {tail:.3e}");
}

#[test]
fn unreal_round_trip_on_physical_tables() {
    // The surface albedo comes back as ρ_eff and σ't = 1/(0.6 ℓ) (g = 0: σt = σ't).
    for (name, t) in tables() {
        let (albedo, color, distance) = (Vec3::new(0.8, 0.5, 0.2), Vec3::new(1.0, 0.5, 0.25), 1.2);
        let m = Material::from_unreal(t, albedo, color, distance, 1.4);
        assert!(
            (m.rho_eff() - albedo).abs().max_element() < 2e-4,
            "{name}: ρ_eff {} vs {albedo}",
            m.rho_eff()
        );
        let want = Vec3::ONE / (color * distance * 0.6);
        let rel = ((m.sigma_t_prime() - want) / want).abs().max_element();
        assert!(rel < 1e-6, "{name}: σ't {} vs {want}", m.sigma_t_prime());
    }
}
