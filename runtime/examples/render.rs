//! The smallest complete use of the runtime in an engine: embed a table, make a material from a
//! measured preset, and render subsurface light transport with probe sampling.
//!
//! Scene (units: mm): a block of skin, 60 × 60 mm wide and 12 mm deep, top face at z = 0, lit
//! by a narrow spot from above and to the left; an orthographic camera looks straight down.
//! Light enters the block where the spot hits it and leaves it everywhere around: the red
//! channel spreads furthest (skin's red mean free path is the longest).
//!
//! ```text
//! cargo run --release -p bssrdf-runtime --example render [-- out.ppm]
//! ```
//!
//! Writes a binary PPM (default `slab.ppm`) and prints a check: under uniform light the same
//! estimator returns each channel's effective albedo.

use bssrdf_runtime::probe::Frame;
use bssrdf_runtime::{Material, Preset, Table};
use glam::{Vec2, Vec3};

static TABLE: &[u8] = include_bytes!("../data/pbd-eta1.3.bssrdf");

const HALF_WIDTH: f32 = 30.0;
const DEPTH: f32 = 12.0;

/// xorshift64*: tiny, deterministic, good enough for an example.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f32 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        ((self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 40) as f32) / (1u64 << 24) as f32
    }
}

/// Up to two hits of the segment with the block (slab test), each with its outward normal.
fn hits(origin: Vec3, dir: Vec3, len: f32) -> impl Iterator<Item = (Vec3, Vec3)> {
    let lo = Vec3::new(-HALF_WIDTH, -HALF_WIDTH, -DEPTH);
    let hi = Vec3::new(HALF_WIDTH, HALF_WIDTH, 0.0);
    let (mut t0, mut t1) = (f32::NEG_INFINITY, f32::INFINITY);
    let (mut n0, mut n1) = (Vec3::ZERO, Vec3::ZERO);
    for k in 0..3 {
        let axis = Vec3::AXES[k];
        let (o, d) = (origin[k], dir[k]);
        if d.abs() < 1e-12 {
            if o < lo[k] || o > hi[k] {
                return [None, None].into_iter().flatten();
            }
            continue;
        }
        let (mut a, mut b) = ((lo[k] - o) / d, (hi[k] - o) / d);
        let (mut na, mut nb) = (-axis, axis);
        if a > b {
            std::mem::swap(&mut a, &mut b);
            std::mem::swap(&mut na, &mut nb);
        }
        if a > t0 {
            (t0, n0) = (a, na);
        }
        if b < t1 {
            (t1, n1) = (b, nb);
        }
    }
    let at =
        |t: f32, n: Vec3| (t0 <= t1 && (0.0..=len).contains(&t)).then(|| (origin + t * dir, n));
    [at(t0, n0), at(t1, n1)].into_iter().flatten()
}

/// Light arriving at `p` (normal `n`) weighted by the material's exit lobe Sw:
/// ∫ Sw(ω) L(ω) cos θ dω, from a spot at `SPOT` aimed at `SPOT_TARGET`. A point light turns the
/// integral into Sw(ω_light) · E.
fn spot(m: &Material<'_>, p: Vec3, n: Vec3) -> f32 {
    let pos = Vec3::new(-25.0, 0.0, 40.0);
    let axis = (Vec3::new(-6.0, 0.0, 0.0) - pos).normalize();
    let to_p = p - pos;
    let d2 = to_p.length_squared();
    let l = to_p / d2.sqrt();
    let (inner, outer) = (9f32.to_radians().cos(), 13f32.to_radians().cos());
    let falloff = ((l.dot(axis) - outer) / (inner - outer)).clamp(0.0, 1.0);
    let cos_surface = (-l).dot(n).max(0.0);
    let irradiance = 1.2e4 * falloff * falloff * cos_surface / d2;
    m.directional().eval(cos_surface) * irradiance
}

/// Radiance leaving the top face at `po` towards the camera: the separable BSSRDF
/// T(θo) · Sp(|pi − po|) · Sw(ωi), integrated over entry points pi found by `n` probes.
fn shade(
    m: &Material<'_>,
    po: Vec3,
    light: impl Fn(&Material<'_>, Vec3, Vec3) -> f32,
    n: usize,
    rng: &mut Rng,
) -> Vec3 {
    let frame = Frame::from_normal(Vec3::Z);
    let mut sum = Vec3::ZERO;
    for _ in 0..n {
        let probe = m.sample_probe(&frame, po, rng.next(), Vec2::new(rng.next(), rng.next()));
        // Every hit counts, each divided by its own density (probe_pdf sums axes and channels).
        for (pi, ni) in hits(probe.origin, probe.direction, probe.length) {
            let e = light(m, pi, ni);
            let pdf = m.probe_pdf(&frame, pi - po, ni);
            if e > 0.0 && pdf > 0.0 {
                sum += m.profile((pi - po).length()) * (e / pdf);
            }
        }
    }
    // Exit transmission towards the camera (normal view).
    sum / n as f32 * bssrdf_runtime::fresnel::transmittance(1.0, m.eta())
}

fn main() -> std::io::Result<()> {
    let out = std::env::args().nth(1).unwrap_or_else(|| "slab.ppm".into());
    let table = Table::from_bytes(TABLE).expect("embedded table is valid");
    let skin = Material::from_preset(table, Preset::by_name("skin1").expect("preset"));
    let mut rng = Rng(0x5EED);

    // Check: uniform diffuse light of unit irradiance on the top face (the lobe is normalised,
    // so ∫ Sw L cos dω = 1). Far from the edges Σ Sp/pdf estimates ∫ R dA = ρ_eff.
    let uniform = |_: &Material<'_>, _: Vec3, n: Vec3| if n.z > 0.5 { 1.0 } else { 0.0 };
    let t_exit = bssrdf_runtime::fresnel::transmittance(1.0, skin.eta());
    let est = shade(&skin, Vec3::ZERO, uniform, 200_000, &mut rng) / t_exit;
    let rho = skin.rho_eff();
    println!("uniform-light check at the block centre (2e5 probes; the block edges clip red)");
    println!("  estimated rho_eff {:.4} {:.4} {:.4}", est.x, est.y, est.z);
    println!("  table rho_eff     {:.4} {:.4} {:.4}", rho.x, rho.y, rho.z);

    let (w, h, spp) = (160usize, 160usize, 64usize);
    let view = 36.0f32;
    let start = std::time::Instant::now();
    let mut img = Vec::with_capacity(w * h * 3);
    for j in 0..h {
        for i in 0..w {
            let x = ((i as f32 + 0.5) / w as f32 * 2.0 - 1.0) * view;
            let y = (1.0 - (j as f32 + 0.5) / h as f32 * 2.0) * view;
            let c = if x.abs() <= HALF_WIDTH && y.abs() <= HALF_WIDTH {
                shade(&skin, Vec3::new(x, y, 0.0), spot, spp, &mut rng)
            } else {
                Vec3::splat(0.02) // background
            };
            for v in c.to_array() {
                let mapped = (v / (1.0 + v)).powf(1.0 / 2.2); // Reinhard, then display gamma
                img.push((mapped * 255.0 + 0.5).clamp(0.0, 255.0) as u8);
            }
        }
    }
    let secs = start.elapsed().as_secs_f64();
    let mut file = format!("P6\n{w} {h}\n255\n").into_bytes();
    file.extend_from_slice(&img);
    std::fs::write(&out, file)?;
    println!(
        "wrote {out} ({w}x{h}, {spp} probes per pixel, {:.2} s, {:.0} ns per probe)",
        secs,
        secs * 1e9 / (w * h * spp) as f64
    );
    Ok(())
}
