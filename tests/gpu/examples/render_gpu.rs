//! The runtime's skin-block render (`runtime/examples/render.rs`) as a compute shader: the WGSL
//! sampler's probe sampling, probe pdf and profile on a wgpu device, written to a PNG and
//! checked against the CPU render of the same scene within Monte Carlo noise.
//!
//! ```text
//! cargo run --release -p bssrdf-gpu-tests --example render_gpu [-- gpu.png [cpu.png]]
//! ```
//!
//! Scene (mm): a block of skin (preset `skin1`, table `pbd-eta1.3`), 60 × 60 × 12 mm, top
//! face at z = 0, lit by a spot from above and to the left; orthographic camera looking down.
//! Each pixel averages `SPP` probes; every hit counts, divided by its probe pdf.
//!
//! **Check.** The CPU render (the runtime's `Material`, its own random numbers) and the GPU
//! render are averaged over 16 × 16-pixel blocks, each with its variance from the per-pixel
//! spread of the probe estimates. The example fails when χ² of the 64 block differences per
//! channel exceeds twice its degrees of freedom (a Gaussian χ²/dof has spread ≈ 0.18 there), or
//! when the image totals differ by more than 4 standard errors.

use bssrdf_gpu_tests::gpu::open_device;
use bssrdf_runtime::glam::{Vec2, Vec3};
use bssrdf_runtime::probe::Frame;
use bssrdf_runtime::{Material, Preset, Table};
use std::process::ExitCode;

const W: usize = 128;
const H: usize = 128;
/// Probes per pixel (`BSSRDF_SPP` overrides).
fn spp() -> u32 {
    std::env::var("BSSRDF_SPP")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(32)
}
const VIEW: f32 = 36.0;
const HALF_WIDTH: f32 = 30.0;
const DEPTH: f32 = 12.0;
const BACKGROUND: f32 = 0.02;

/// The scene, appended to the runtime's WGSL (which it calls).
const SCENE_WGSL: &str = r#"
struct RenderParams {
    size: vec4<u32>,      // width, height, spp, seed
    scene: vec4<f32>,     // view, half width, depth, exit transmittance T(normal)
    lobe: vec4<f32>,      // eta, 1/(c π) of the exit lobe, background, 0
    albedo: vec4<f32>,    // α' per channel
    sigma_t: vec4<f32>,   // σ't per channel (mm⁻¹)
}
@group(0) @binding(3) var<uniform> params: RenderParams;
@group(0) @binding(4) var<storage, read_write> image: array<vec4<f32>>;

fn pcg(v: u32) -> u32 {
    let state = v * 747796405u + 2891336453u;
    let word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

fn rand(s: ptr<function, u32>) -> f32 {
    *s = pcg(*s);
    return f32(*s >> 8u) * (1.0 / 16777216.0);
}

/// Fresnel reflectance (runtime fresnel::reflectance) for 0 < cos ≤ 1, η ≠ 1.
fn reflectance(cos_theta: f32, eta: f32) -> f32 {
    let ci = clamp(abs(cos_theta), 0.0, 1.0);
    let ct2 = ((eta - 1.0) * (eta + 1.0) + ci * ci) / (eta * eta);
    if !(ct2 > 0.0) {
        return 1.0;
    }
    let ct = sqrt(min(ct2, 1.0));
    let rs = (ci - eta * ct) / (ci + eta * ct);
    let rp = (eta * ci - ct) / (eta * ci + ct);
    return clamp(0.5 * (rs * rs + rp * rp), 0.0, 1.0);
}

/// The spot's light at p (normal n) through the exit lobe (render.rs `spot`).
fn spot(p: vec3<f32>, n: vec3<f32>) -> f32 {
    let pos = vec3<f32>(-25.0, 0.0, 40.0);
    let axis = normalize(vec3<f32>(-6.0, 0.0, 0.0) - pos);
    let to_p = p - pos;
    let d2 = dot(to_p, to_p);
    let l = to_p / sqrt(d2);
    let inner = cos(radians(9.0));
    let outer = cos(radians(13.0));
    let falloff = clamp((dot(l, axis) - outer) / (inner - outer), 0.0, 1.0);
    let cos_surface = max(dot(-l, n), 0.0);
    let irradiance = 1.2e4 * falloff * falloff * cos_surface / d2;
    return (1.0 - reflectance(cos_surface, params.lobe.x)) * params.lobe.y * irradiance;
}

struct Hits {
    count: u32,
    p: array<vec3<f32>, 2>,
    n: array<vec3<f32>, 2>,
}

/// Up to two hits of the segment with the block, with outward normals (render.rs `hits`).
fn block_hits(origin: vec3<f32>, dir: vec3<f32>, len: f32) -> Hits {
    var h: Hits;
    h.count = 0u;
    let lo = vec3<f32>(-params.scene.y, -params.scene.y, -params.scene.z);
    let hi = vec3<f32>(params.scene.y, params.scene.y, 0.0);
    var t0 = -3.4e38;
    var t1 = 3.4e38;
    var n0 = vec3<f32>(0.0);
    var n1 = vec3<f32>(0.0);
    for (var k = 0u; k < 3u; k++) {
        var axis = vec3<f32>(0.0);
        axis[k] = 1.0;
        let o = origin[k];
        let d = dir[k];
        if abs(d) < 1e-12 {
            if o < lo[k] || o > hi[k] {
                return h;
            }
            continue;
        }
        var a = (lo[k] - o) / d;
        var b = (hi[k] - o) / d;
        var na = -axis;
        var nb = axis;
        if a > b {
            let ta = a; a = b; b = ta;
            let tn = na; na = nb; nb = tn;
        }
        if a > t0 { t0 = a; n0 = na; }
        if b < t1 { t1 = b; n1 = nb; }
    }
    if t0 <= t1 {
        if t0 >= 0.0 && t0 <= len { h.p[h.count] = origin + t0 * dir; h.n[h.count] = n0; h.count += 1u; }
        if t1 >= 0.0 && t1 <= len { h.p[h.count] = origin + t1 * dir; h.n[h.count] = n1; h.count += 1u; }
    }
    return h;
}

/// R(r) per channel in physical units (Material::profile): ρ_eff · pdf / (2π r).
fn profile_rgb(t: BssrdfTable, m: BssrdfMaterial, rho: vec3<f32>, r: f32) -> vec3<f32> {
    var out = vec3<f32>(0.0);
    for (var c = 0u; c < 3u; c++) {
        let s = m.sigma_t[c];
        let rr = max(r * s, BSSRDF_MIN_PROFILE_RADIUS) * m.inv_sigma_t[c];
        let pdf = s * bssrdf_pdf(t, bssrdf_material_albedo(m, c), rr * s);
        out[c] = rho[c] * pdf / (BSSRDF_TWO_PI * rr);
    }
    return out;
}

@compute @workgroup_size(8, 8)
fn render(@builtin(global_invocation_id) gid: vec3<u32>) {
    let w = params.size.x;
    let hgt = params.size.y;
    if gid.x >= w || gid.y >= hgt {
        return;
    }
    let view = params.scene.x;
    let x = ((f32(gid.x) + 0.5) / f32(w) * 2.0 - 1.0) * view;
    let y = (1.0 - (f32(gid.y) + 0.5) / f32(hgt) * 2.0) * view;
    let idx = gid.y * w + gid.x;
    if abs(x) > params.scene.y || abs(y) > params.scene.y {
        image[2u * idx] = vec4<f32>(vec3<f32>(params.lobe.z), 1.0);
        image[2u * idx + 1u] = vec4<f32>(vec3<f32>(params.lobe.z * params.lobe.z), 1.0);
        return;
    }
    let t = bssrdf_load();
    let m = bssrdf_material(params.albedo.xyz, params.sigma_t.xyz);
    let pm = bssrdf_probe_material(t, m);
    var rho: vec3<f32>;
    for (var c = 0u; c < 3u; c++) {
        rho[c] = bssrdf_rho_eff(t, bssrdf_material_albedo(m, c));
    }
    let f = bssrdf_frame(vec3<f32>(0.0, 0.0, 1.0));
    let po = vec3<f32>(x, y, 0.0);
    var s = pcg(idx ^ pcg(params.size.w));
    var sum = vec3<f32>(0.0);
    var sum2 = vec3<f32>(0.0);
    for (var i = 0u; i < params.size.z; i++) {
        var one = vec3<f32>(0.0);
        let u0 = rand(&s);
        let u1 = rand(&s);
        let u2 = rand(&s);
        let probe = bssrdf_sample_probe(t, pm, f, po, u0, vec2<f32>(u1, u2));
        let hits = block_hits(probe.origin, probe.direction, probe.length);
        for (var k = 0u; k < hits.count; k++) {
            let pi = hits.p[k];
            let ni = hits.n[k];
            let e = spot(pi, ni);
            let pdf = bssrdf_probe_pdf(t, pm, f, pi - po, ni);
            if e > 0.0 && pdf > 0.0 {
                one += profile_rgb(t, m, rho, length(pi - po)) * (e / pdf);
            }
        }
        one *= params.scene.w;
        sum += one;
        sum2 += one * one;
    }
    let n = f32(params.size.z);
    image[2u * idx] = vec4<f32>(sum / n, 1.0);
    image[2u * idx + 1u] = vec4<f32>(sum2 / n, 1.0);
}
"#;

/// xorshift64* (as render.rs).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f32 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        ((self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 40) as f32) / (1u64 << 24) as f32
    }
}

/// render.rs `hits`.
fn hits(origin: Vec3, dir: Vec3, len: f32) -> Vec<(Vec3, Vec3)> {
    let lo = Vec3::new(-HALF_WIDTH, -HALF_WIDTH, -DEPTH);
    let hi = Vec3::new(HALF_WIDTH, HALF_WIDTH, 0.0);
    let (mut t0, mut t1) = (f32::NEG_INFINITY, f32::INFINITY);
    let (mut n0, mut n1) = (Vec3::ZERO, Vec3::ZERO);
    for k in 0..3 {
        let axis = Vec3::AXES[k];
        let (o, d) = (origin[k], dir[k]);
        if d.abs() < 1e-12 {
            if o < lo[k] || o > hi[k] {
                return Vec::new();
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
    [at(t0, n0), at(t1, n1)].into_iter().flatten().collect()
}

/// render.rs `spot`.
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

/// The CPU render (render.rs `shade` per pixel), linear RGB: per pixel the mean of the probes'
/// estimates and the mean of their squares.
fn render_cpu(m: &Material<'_>, seed: u64) -> Vec<[Vec3; 2]> {
    let mut rng = Rng(seed);
    let frame = Frame::from_normal(Vec3::Z);
    let t_exit = bssrdf_runtime::fresnel::transmittance(1.0, m.eta());
    let mut img = Vec::with_capacity(W * H);
    for j in 0..H {
        for i in 0..W {
            let x = ((i as f32 + 0.5) / W as f32 * 2.0 - 1.0) * VIEW;
            let y = (1.0 - (j as f32 + 0.5) / H as f32 * 2.0) * VIEW;
            if x.abs() > HALF_WIDTH || y.abs() > HALF_WIDTH {
                img.push([
                    Vec3::splat(BACKGROUND),
                    Vec3::splat(BACKGROUND * BACKGROUND),
                ]);
                continue;
            }
            let po = Vec3::new(x, y, 0.0);
            let (mut sum, mut sum2) = (Vec3::ZERO, Vec3::ZERO);
            for _ in 0..spp() {
                let mut one = Vec3::ZERO;
                let probe =
                    m.sample_probe(&frame, po, rng.next(), Vec2::new(rng.next(), rng.next()));
                for (pi, ni) in hits(probe.origin, probe.direction, probe.length) {
                    let e = spot(m, pi, ni);
                    let pdf = m.probe_pdf(&frame, pi - po, ni);
                    if e > 0.0 && pdf > 0.0 {
                        one += m.profile((pi - po).length()) * (e / pdf);
                    }
                }
                one *= t_exit;
                sum += one;
                sum2 += one * one;
            }
            let n = spp() as f32;
            img.push([sum / n, sum2 / n]);
        }
    }
    img
}

fn render_gpu(
    bytes: &[u8],
    m: &Material<'_>,
    seed: u32,
) -> Result<(Vec<[Vec3; 2]>, f64, String), String> {
    use wgpu::util::DeviceExt;
    let (device, queue, info, _) = open_device()?;
    let source = format!("{}\n{SCENE_WGSL}", bssrdf_runtime::shader::WGSL);
    let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("render"),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some("render"),
        layout: None,
        module: &module,
        entry_point: Some("render"),
        compilation_options: Default::default(),
        cache: None,
    });
    if let Some(e) = pollster::block_on(scope.pop()) {
        return Err(format!("pipeline: {e}"));
    }
    let mut words = bytes.to_vec();
    words.resize(bytes.len().div_ceil(4) * 4, 0);
    let table = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("table"),
        contents: &words,
        usage: wgpu::BufferUsages::STORAGE,
    });
    let (a, s) = (m.albedo(), m.sigma_t_prime());
    let lobe_inv_c_pi =
        m.directional().eval(1.0) / bssrdf_runtime::fresnel::transmittance(1.0, m.eta());
    let mut p = Vec::new();
    for v in [W as u32, H as u32, spp(), seed] {
        p.extend_from_slice(&v.to_le_bytes());
    }
    let t_exit = bssrdf_runtime::fresnel::transmittance(1.0, m.eta());
    for v in [
        VIEW,
        HALF_WIDTH,
        DEPTH,
        t_exit,
        m.eta(),
        lobe_inv_c_pi,
        BACKGROUND,
        0.0,
        a.x,
        a.y,
        a.z,
        0.0,
        s.x,
        s.y,
        s.z,
        0.0,
    ] {
        p.extend_from_slice(&v.to_le_bytes());
    }
    let params = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("params"),
        contents: &p,
        usage: wgpu::BufferUsages::UNIFORM,
    });
    let size = (W * H * 32) as u64;
    let out = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("image"),
        size,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let read = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: table.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 3,
                resource: params.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 4,
                resource: out.as_entire_binding(),
            },
        ],
    });
    let mut enc = device.create_command_encoder(&Default::default());
    {
        let mut pass = enc.begin_compute_pass(&Default::default());
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &bind, &[]);
        pass.dispatch_workgroups((W as u32).div_ceil(8), (H as u32).div_ceil(8), 1);
    }
    enc.copy_buffer_to_buffer(&out, 0, &read, 0, size);
    let start = std::time::Instant::now();
    queue.submit([enc.finish()]);
    let slice = read.slice(..);
    let (tx, rx) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        let _ = tx.send(r);
    });
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| format!("poll: {e}"))?;
    rx.recv()
        .map_err(|e| e.to_string())?
        .map_err(|e| format!("map: {e}"))?;
    let secs = start.elapsed().as_secs_f64();
    let data = slice.get_mapped_range().map_err(|e| e.to_string())?;
    let f: &[f32] = bytemuck::cast_slice(&data);
    let img = f
        .chunks_exact(8)
        .map(|c| [Vec3::new(c[0], c[1], c[2]), Vec3::new(c[4], c[5], c[6])])
        .collect();
    Ok((img, secs, info.name))
}

fn write_png(path: &str, img: &[[Vec3; 2]]) -> Result<(), String> {
    let file = std::fs::File::create(path).map_err(|e| format!("{path}: {e}"))?;
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), W as u32, H as u32);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    let mut w = enc.write_header().map_err(|e| e.to_string())?;
    let px: Vec<u8> = img
        .iter()
        .flat_map(|c| c[0].to_array())
        .map(|v| {
            let mapped = (v / (1.0 + v)).powf(1.0 / 2.2); // Reinhard, then display gamma
            (mapped * 255.0 + 0.5).clamp(0.0, 255.0) as u8
        })
        .collect();
    w.write_image_data(&px).map_err(|e| e.to_string())
}

/// 16 × 16-pixel block means per channel and the variance of each mean (from the per-pixel
/// spread of the probe estimates: pixels are independent, the probes of one pixel too).
fn blocks(img: &[[Vec3; 2]]) -> Vec<[Vec3; 2]> {
    let n = spp() as f32;
    let mut out = Vec::new();
    for by in (0..H).step_by(16) {
        for bx in (0..W).step_by(16) {
            let (mut s, mut v) = (Vec3::ZERO, Vec3::ZERO);
            for y in by..by + 16 {
                for x in bx..bx + 16 {
                    let [mean, square] = img[y * W + x];
                    s += mean;
                    // Variance of the pixel's mean: (E[x²] − E[x]²)/(n − 1).
                    v += (square - mean * mean).max(Vec3::ZERO) / (n - 1.0);
                }
            }
            out.push([s / 256.0, v / (256.0 * 256.0)]);
        }
    }
    out
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let gpu_png = args.first().cloned().unwrap_or_else(|| "gpu.png".into());
    let cpu_png = args.get(1).cloned().unwrap_or_else(|| "cpu.png".into());
    let bytes = std::fs::read(bssrdf_gpu_tests::tables_dir().join("pbd-eta1.3.bssrdf"))
        .expect("tables/pbd-eta1.3.bssrdf");
    let table = Table::from_bytes(&bytes).expect("valid table");
    let skin = Material::from_preset(table, Preset::by_name("skin1").expect("preset"));
    let start = std::time::Instant::now();
    let cpu1 = render_cpu(&skin, 0x5EED);
    let cpu_secs = start.elapsed().as_secs_f64();
    let (gpu, gpu_secs, adapter) = match render_gpu(&bytes, &skin, 0x1234_5678) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("no GPU render: {e}");
            return ExitCode::FAILURE;
        }
    };
    let probes = (W * H) as f64 * f64::from(spp());
    println!(
        "GPU ({adapter}): {W}x{H}, {} probes per pixel, {gpu_secs:.2} s ({:.0} ns per probe)",
        spp(),
        gpu_secs * 1e9 / probes
    );
    println!(
        "CPU (Material, one thread): {cpu_secs:.2} s ({:.0} ns per probe)",
        cpu_secs * 1e9 / probes
    );
    if let Err(e) = write_png(&gpu_png, &gpu).and_then(|_| write_png(&cpu_png, &cpu1)) {
        eprintln!("{e}");
        return ExitCode::FAILURE;
    }
    println!("wrote {gpu_png} and {cpu_png}");
    let (bc, bg) = (blocks(&cpu1), blocks(&gpu));
    let mut ok = true;
    for c in 0..3 {
        // χ² of the block differences with both renders' variances, and the image totals.
        let chi2: f64 = bc
            .iter()
            .zip(&bg)
            .filter(|(a, b)| a[1][c] + b[1][c] > 0.0)
            .map(|(a, b)| f64::from(a[0][c] - b[0][c]).powi(2) / f64::from(a[1][c] + b[1][c]))
            .sum();
        let dof = bc
            .iter()
            .zip(&bg)
            .filter(|(a, b)| a[1][c] + b[1][c] > 0.0)
            .count();
        let total = |v: &[[Vec3; 2]]| -> (f64, f64) {
            (
                v.iter().map(|x| f64::from(x[0][c])).sum(),
                v.iter().map(|x| f64::from(x[1][c])).sum(),
            )
        };
        let ((tc, vc), (tg, vg)) = (total(&bc), total(&bg));
        let z = (tg - tc) / (vc + vg).sqrt();
        println!(
            "channel {c}: χ²/dof of {dof} blocks {:.3}; totals GPU {tg:.4}, CPU {tc:.4} ({z:+.2} σ)",
            chi2 / dof as f64
        );
        ok &= chi2 / (dof as f64) < 2.0 && z.abs() < 4.0;
    }
    if ok {
        println!("GPU render agrees with the CPU render within Monte Carlo noise");
        ExitCode::SUCCESS
    } else {
        println!("GPU render DIFFERS from the CPU render beyond Monte Carlo noise");
        ExitCode::FAILURE
    }
}
