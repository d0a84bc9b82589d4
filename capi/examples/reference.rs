//! Prints reference values computed by the Rust runtime directly (not through the C ABI), one
//! `key value` per line, for the C and C++ programs in `capi/tests/c` to check their results
//! against in the same CI run:
//!
//! ```text
//! cargo run --release -p bssrdf-capi --example reference -- tables/pbd-eta1.3.bssrdf > ref.txt
//! ```
//!
//! Floats are printed with Rust's shortest round-trip formatting, so `strtof` recovers the bits.

use bssrdf_runtime::glam::{Vec2, Vec3};
use bssrdf_runtime::probe::Frame;
use bssrdf_runtime::{KernelTap, Material, Preset, Table, fresnel};

fn main() {
    let path = std::env::args().nth(1).unwrap_or_else(|| {
        eprintln!("usage: reference TABLE.bssrdf");
        std::process::exit(2)
    });
    let bytes = std::fs::read(&path).unwrap_or_else(|e| {
        eprintln!("cannot read {path}: {e}");
        std::process::exit(2)
    });
    let t = Table::from_bytes(&bytes).unwrap_or_else(|e| {
        eprintln!("{path}: {e}");
        std::process::exit(2)
    });
    let p = |k: &str, v: f32| println!("{k} {v}");
    let v3 = |k: &str, v: Vec3| {
        println!("{k}.x {}", v.x);
        println!("{k}.y {}", v.y);
        println!("{k}.z {}", v.z);
    };

    let h = t.header();
    println!("table.model {}", h.model as u32);
    println!("table.n_albedo {}", h.n_albedo);
    println!("table.byte_len {}", bytes.len());
    p("table.eta", h.eta);
    for a in [0.5f32, 0.9, 0.99, 0.999] {
        p(&format!("table.rho_eff({a})"), t.rho_eff(a));
        p(&format!("table.profile({a},0.5)"), t.profile(a, 0.5));
        p(&format!("table.pdf({a},0.5)"), t.pdf(a, 0.5));
        p(&format!("table.cdf({a},2)"), t.cdf(a, 2.0));
        p(&format!("table.sample({a},0.5)"), t.sample(a, 0.5));
        p(&format!("table.r_max({a},0.999)"), t.r_max(a, 0.999));
        p(&format!("table.r_end({a})"), t.r_end(a));
    }
    p("table.albedo_from_rho_eff(0.5)", t.albedo_from_rho_eff(0.5));
    let u = [0.1f32, 0.5, 0.9, 0.99, 0.3];
    let mut r = [0.0f32; 5];
    t.sample_many(0.95, &u, &mut r);
    for (i, r) in r.iter().enumerate() {
        p(&format!("table.sample_many(0.95)[{i}]"), *r);
    }

    let c = t.channel(0.97f32).expect("default rows fit ROW_CAP");
    p("channel(0.97).rho_eff", c.rho_eff());
    p("channel(0.97).r_end", c.r_end());
    p("channel(0.97).pdf(1)", c.pdf(1.0));
    p("channel(0.97).profile(1)", c.profile(1.0));
    p("channel(0.97).cdf(1)", c.cdf(1.0));
    p("channel(0.97).sample(0.5)", c.sample(0.5));

    let m = Material::from_preset(t, Preset::by_name("skin1").expect("skin1 preset"));
    v3("skin1.rho_eff", m.rho_eff());
    v3("skin1.r_max", m.r_max());
    v3("skin1.sigma_t_prime", m.sigma_t_prime());
    v3("skin1.profile(1)", m.profile(1.0));
    v3("skin1.pdf(1)", m.pdf(1.0));
    v3("skin1.cdf(1)", m.cdf(1.0));
    p("skin1.sample(0,0.5)", m.sample(0, 0.5));
    let (c, radius) = m.sample_radius(0.42);
    println!("skin1.sample_radius(0.42).channel {c}");
    p("skin1.sample_radius(0.42).radius", radius);
    p("skin1.pdf_radius(0.5)", m.pdf_radius(0.5));
    p(
        "skin1.sample_radius_pdf(0.42).pdf",
        m.sample_radius_pdf(0.42).2,
    );
    p("skin1.directional(0.7)", m.directional().eval(0.7));

    let frame = Frame::from_normal(Vec3::Z);
    let probe = m.sample_probe(&frame, Vec3::ZERO, 0.3, Vec2::new(0.6, 0.1));
    v3("skin1.probe.origin", probe.origin);
    v3("skin1.probe.direction", probe.direction);
    p("skin1.probe.length", probe.length);
    p("skin1.probe.radius", probe.radius);
    let hit = probe.origin + 0.5 * probe.length * probe.direction;
    p("skin1.probe_pdf", m.probe_pdf(&frame, hit, Vec3::Z));

    let mut taps = [KernelTap::default(); 24];
    m.kernel_taps(&mut taps);
    for i in [0usize, 1, 2, 23] {
        p(&format!("skin1.taps[{i}].radius"), taps[i].radius);
        v3(&format!("skin1.taps[{i}].weight"), taps[i].weight);
    }

    let paint = Material::from_color(t, Vec3::new(0.8, 0.5, 0.3), Vec3::ONE, 1.3);
    v3("paint.albedo", paint.albedo());
    v3("paint.rho_eff", paint.rho_eff());

    p(
        "fresnel.reflectance(0.5,1.3)",
        fresnel::reflectance(0.5, 1.3),
    );
    p("fresnel.first_moment(1.3)", fresnel::first_moment(1.3));
}
