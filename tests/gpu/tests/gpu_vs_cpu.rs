//! The runtime's WGSL shader on a real Vulkan device (wgpu; Mesa's lavapipe on a machine
//! without a GPU) against the CPU runtime and against the exact models.
//!
//! **Device.** Under `CI=true` the test fails when no adapter can be created; elsewhere it
//! prints a loud notice and returns.
//!
//! **Inputs.** For each of the nine tables in `tables/` and each query of the batch kernel
//! (rho_eff, pdf, profile, cdf, sample, r_max, albedo_from_rho_eff, r_end, the RGB
//! sample_radius and pdf_radius, probe sampling — origin, direction, chord, radius, channel,
//! axis — and the probe pdf), 2¹⁷ random inputs — albedos uniform in α', log-uniform in
//! 1 − α' down to 1e-7 as f32 α' and down to 1e-12 as absorption fractions; radii uniform to
//! 1.05 r_end and log-uniform down to 1e-7 r_end; u uniform, log-uniform to 1e-9 and within
//! 1e-7 of 1; q = 0.999 half the time — plus every combination of the edges (α' = 0, −0, 1,
//! 0.9999, 1 − 2⁻²⁴, 1e-30, a subnormal, out of range, NaN, ±∞; r = 0, −0, r_end and its
//! neighbours, beyond, 1e30, f32::MAX, NaN, ±∞; u = 0, tiny, 0.5, 1 − 1e-5, 1 − 2⁻²⁴, 1,
//! beyond, NaN, ±∞; ρ = 0, ρ_max and its neighbours, beyond, NaN, ±∞; σ't = 0, 1e-12, 1e12,
//! NaN, ±∞).
//!
//! **Tolerance against the CPU**, |gpu − cpu| ≤ rel · |cpu| + abs, derived from what WGSL
//! leaves to the implementation (everything else — + − ×, comparisons, bit casts, `round`,
//! the f16 decode — is exact in WGSL, and the shader reproduces the CPU's own exp, expm1 and
//! reciprocals operation for operation):
//!
//! - `sqrt` is "inherited from 1/inverseSqrt(x)": 2 ulp for inverseSqrt plus 2.5 ulp for the
//!   division, ≤ 4.5 ulp (ε = 2⁻²³ relative per ulp at worst);
//! - `/` on the query path (pdf's (r + r₁), profile's 2πr, pdf_radius's 3, expm1's inner
//!   quotient): 2.5 ulp each;
//! - a·b + c may be fused (one rounding instead of two): ½ ulp per multiply-add.
//!
//! A query's relative error is the sum of these relative perturbations times how strongly the
//! result depends on each. sqrt enters three places: δ = √(1 − α') (the row position; its
//! influence on the result is damped by the pseudo-logarithm, |∂ln W/∂ln δ| ≤ 1, and by the
//! row spacing), ν = √(τ/τ_top) (sample: the column position; radius ∝ ν near 0, and where
//! the inverse CDF is steep, |∂ln r/∂ln ν| reaches ~4 on the default tables' last intervals)
//! and the final √(Y/2¹⁵) (relative error halved by the square root, then ×1). Adding the
//! divisions and ~20 possibly fused multiply-adds on a query's dependency chain bounds the
//! relative error by ≈ 4·4.5 + 2·2.5 + 20·½ ≈ 33 ulp. We test at rel = 48 ε (a margin for
//! the Catmull-Rom weights' sensitivity, |∂w/∂t| ≤ 1.5 per node unit), and an absolute floor
//! of 1e-6 × the query's natural scale (cdf, u-like results: 1e-6; radii: 1e-6 · r_end; pdf and
//! profile: 1e-6 of their value at the same albedo's peak is far below a renderer's noise and
//! covers the subnormal results a GPU may flush to zero). The measured worst per query is
//! printed (README, "On the GPU"); on lavapipe it is a few ulp.
//!
//! Probe sampling adds sin and cos of the disk angle, which the CPU takes from libm's sinf/cosf
//! and the shader from Cephes' f32 polynomials (a few ulp apart, WGSL's own sin/cos promise
//! only 2⁻¹¹ absolute): its coordinates are held to 48 ulp of (1 + |p| + r_max), the scale of
//! the point (the origin p + r(cos φ a₁ + sin φ a₂) − ½ chord a₃ cancels towards 0 where the
//! offset cancels p). The channel and axis must be equal. The probe pdf sums positive terms
//! (no cancellation): 48 ulp relative. The CPU reference for the material and probe queries is
//! probe.rs / material.rs evaluated with the table's queries; `Material` itself answers through
//! interval tables fitted to those within 5e-5.
//!
//! **Against the exact models** (the eight default tables; the Monte Carlo table tabulates a
//! noisy estimate and is held to its own terms in `tests/accuracy.rs`): the GPU's answers, on
//! `Plan::QUICK` of the generator's accuracy module, meet the same targets as the CPU's
//! (`bssrdf_tests::targets`).

use bssrdf_generator::accuracy::{Errors, Plan, Worst};
use bssrdf_generator::bake::spec_from_header;
use bssrdf_gpu_tests::gpu::{ABSORPTION, Gpu, Query, op};
use bssrdf_runtime::glam::{Vec2, Vec3};
use bssrdf_runtime::probe::{axis_probability, select_axis};
use bssrdf_runtime::{Albedo, Frame, MIN_PROFILE_RADIUS, Material, Table};
use bssrdf_tests::rng::Rng;
use bssrdf_tests::{DEFAULT_TABLES, MONTE_CARLO_TABLE, assert_targets, read_table};
use std::time::Instant;

/// Random inputs per query and table.
const N_RANDOM: usize = 1 << 17;
/// f32 machine epsilon (one ulp relative at worst).
const EPS: f32 = f32::EPSILON;
/// Relative tolerance (module docs).
const REL: f32 = 48.0 * EPS;
/// Absolute floor relative to each query's scale (module docs).
const ABS: f32 = 1e-6;

/// The GPU, or `None` (outside CI only) with a loud notice.
fn device() -> Option<Gpu> {
    match Gpu::new() {
        Ok(g) => Some(g),
        Err(e) => {
            if std::env::var("CI").as_deref() == Ok("true") {
                panic!("CI=true and no GPU adapter: {e} (install mesa-vulkan-drivers)");
            }
            eprintln!("!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!");
            eprintln!("!!! SKIPPED: no Vulkan adapter ({e})");
            eprintln!("!!! the WGSL shader was NOT checked; apt-get install mesa-vulkan-drivers");
            eprintln!("!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!");
            None
        }
    }
}

/// The CPU's `clamp_or` (material.rs: σ't NaN → 1, clamped into [1e-10, 1e10]).
fn sigma_t(s: f32) -> f32 {
    if s.is_nan() {
        1.0
    } else {
        s.clamp(
            bssrdf_runtime::material::SIGMA_T_MIN,
            bssrdf_runtime::material::SIGMA_T_MAX,
        )
    }
}

fn arg(q: &Query, i: usize) -> f32 {
    f32::from_bits(q.args[i])
}

fn albedo_arg(q: &Query) -> Albedo {
    if q.op & ABSORPTION != 0 {
        Albedo::from_absorption(arg(q, 0))
    } else {
        Albedo::new(arg(q, 0))
    }
}

/// The CPU runtime's answer to a query record.
fn cpu(t: &Table<'_>, q: &Query) -> [f32; 8] {
    let mut out = [0.0f32; 8];
    let two = cpu2(t, q);
    out[..2].copy_from_slice(&two);
    if (op::SAMPLE_PROBE..=op::PROBE_PDF).contains(&(q.op & 0xff)) {
        return cpu_probe(t, q);
    }
    out
}

fn cpu2(t: &Table<'_>, q: &Query) -> [f32; 2] {
    let a = albedo_arg(q);
    let y = arg(q, 1);
    match q.op & 0xff {
        op::RHO_EFF => [t.rho_eff(a), 0.0],
        op::PDF => [t.pdf(a, y), 0.0],
        op::PROFILE => [t.profile(a, y), 0.0],
        op::CDF => [t.cdf(a, y), 0.0],
        op::SAMPLE => [t.sample(a, y), 0.0],
        op::R_MAX => [t.r_max(a, y), 0.0],
        op::ALBEDO_FROM_RHO_EFF => {
            let b = t.albedo_for_rho_eff(arg(q, 0));
            [b.albedo(), b.absorption()]
        }
        op::R_END => [t.r_end(a), 0.0],
        op::SAMPLE_RADIUS | op::PDF_RADIUS => {
            // Material's definitions (material.rs) answered by the table: pdf = σ't ·
            // pdf(α', r σ't), sample = sample(α', u)/σ't (Material itself answers through
            // interval tables fitted to these within 5e-5, so it is not the reference here).
            let albedo: [Albedo; 3] = std::array::from_fn(|c| Albedo::new(arg(q, c)));
            let s: [f32; 3] = std::array::from_fn(|c| sigma_t(arg(q, 3 + c)));
            if q.op & 0xff == op::SAMPLE_RADIUS {
                let (c, u) = Material::select_channel(arg(q, 6));
                [t.sample(albedo[c], u) * (1.0 / s[c]), c as f32]
            } else {
                let r = arg(q, 6);
                let p: [f32; 3] = std::array::from_fn(|c| s[c] * t.pdf(albedo[c], r * s[c]));
                [(p[0] + p[1] + p[2]) / 3.0, 0.0]
            }
        }
        _ => [0.0, 0.0],
    }
}

fn arg3(q: &Query, i: usize) -> Vec3 {
    Vec3::new(arg(q, i), arg(q, i + 1), arg(q, i + 2))
}

/// probe.rs's definitions answered by the table (Material's own pdf and sample go through its
/// fitted interval tables, within 5e-5 of these): per channel r_max = r_max(α', 0.999)/σ't,
/// kept = max(cdf(α', r_max(α', 0.999)), ½), truncated sampling and the disk pdf.
struct ProbeRef {
    albedo: [Albedo; 3],
    s: [f32; 3],
    inv: [f32; 3],
    r_max: [f32; 3],
    kept: [f32; 3],
    frame: Frame,
}

impl ProbeRef {
    fn new(t: &Table<'_>, q: &Query) -> ProbeRef {
        let albedo: [Albedo; 3] = std::array::from_fn(|c| Albedo::new(arg(q, c)));
        let s: [f32; 3] = std::array::from_fn(|c| sigma_t(arg(q, 3 + c)));
        let r_opt: [f32; 3] = std::array::from_fn(|c| t.r_max(albedo[c], 0.999));
        ProbeRef {
            albedo,
            s,
            inv: std::array::from_fn(|c| 1.0 / s[c]),
            r_max: std::array::from_fn(|c| r_opt[c] / s[c]),
            kept: std::array::from_fn(|c| t.cdf(albedo[c], r_opt[c]).max(0.5)),
            frame: Frame::from_normal(arg3(q, 6)),
        }
    }

    fn disk_pdf(&self, t: &Table<'_>, r: f32) -> [f32; 3] {
        std::array::from_fn(|c| {
            if !(r < self.r_max[c]) {
                return 0.0;
            }
            let s = self.s[c];
            let r = (r * s).max(MIN_PROFILE_RADIUS) * self.inv[c];
            let pdf = s * t.pdf(self.albedo[c], r * s);
            ((pdf / (std::f32::consts::TAU * r)).min(f32::MAX) / self.kept[c]).min(f32::MAX)
        })
    }
}

fn cpu_probe(t: &Table<'_>, q: &Query) -> [f32; 8] {
    let m = ProbeRef::new(t, q);
    let mut out = [0.0f32; 8];
    if q.op & 0xff == op::PROBE_PDF {
        let (offset, normal) = (arg3(q, 9), arg3(q, 12));
        if !(offset.is_finite() && normal.is_finite()) {
            return out;
        }
        let d = m.frame.to_local(offset);
        let big = normal.abs().max_element();
        let unit = if big > 0.0 && big.is_finite() {
            (normal / big).normalize_or_zero()
        } else {
            Vec3::ZERO
        };
        let n = m.frame.to_local(unit);
        let projected = [
            Vec2::new(d.y, d.z).length(),
            Vec2::new(d.z, d.x).length(),
            Vec2::new(d.x, d.y).length(),
        ];
        let cosines = [n.x.abs(), n.y.abs(), n.z.abs()];
        let mut pdf = 0.0;
        for axis in 0..3 {
            if cosines[axis] == 0.0 {
                continue;
            }
            let disk = m.disk_pdf(t, projected[axis]);
            pdf += axis_probability(axis) * cosines[axis] * (disk[0] + disk[1] + disk[2]) / 3.0;
        }
        out[0] = if pdf.is_finite() { pdf } else { 0.0 };
        return out;
    }
    let (axis, _) = select_axis(arg(q, 12));
    let (c, u_r) = Material::select_channel(arg(q, 13));
    let u = if u_r.is_nan() {
        0.0
    } else {
        u_r.clamp(0.0, 1.0)
    } * m.kept[c];
    let r = (t.sample(m.albedo[c], u) * m.inv[c]).min(m.r_max[c]);
    let uy = arg(q, 14);
    let phi = std::f32::consts::TAU * if uy.is_nan() { 0.0 } else { uy.clamp(0.0, 1.0) };
    let (sn, cs) = (libm::sinf(phi), libm::cosf(phi));
    let f = &m.frame;
    let (a1, a2, a3) = match axis {
        0 => (f.bitangent, f.normal, f.tangent),
        1 => (f.normal, f.tangent, f.bitangent),
        _ => (f.tangent, f.bitangent, f.normal),
    };
    let half = (m.r_max[c] * m.r_max[c] - r * r).max(0.0).sqrt();
    let p = arg3(q, 9);
    let p = if p.is_finite() { p } else { Vec3::ZERO };
    let origin = p + r * (cs * a1 + sn * a2) - half * a3;
    if q.op & 0xff == op::PROBE_INDICES {
        return [c as f32, axis as f32, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    }
    [
        origin.x,
        origin.y,
        origin.z,
        a3.x,
        a3.y,
        a3.z,
        2.0 * half,
        r,
    ]
}

/// The kinds of query, with their names.
const KINDS: [(u32, &str); 13] = [
    (op::RHO_EFF, "rho_eff"),
    (op::PDF, "pdf"),
    (op::PROFILE, "profile"),
    (op::CDF, "cdf"),
    (op::SAMPLE, "sample"),
    (op::R_MAX, "r_max"),
    (op::ALBEDO_FROM_RHO_EFF, "albedo_from_rho_eff"),
    (op::R_END, "r_end"),
    (op::SAMPLE_RADIUS, "sample_radius"),
    (op::PDF_RADIUS, "pdf_radius"),
    (op::SAMPLE_PROBE, "sample_probe"),
    (op::PROBE_INDICES, "sample_probe (channel, axis)"),
    (op::PROBE_PDF, "probe_pdf"),
];

/// A random albedo argument: (op flag, value).
fn random_albedo(rng: &mut Rng) -> (u32, f32) {
    match rng.below(5) {
        0 | 1 => (0, rng.unit() as f32),
        2 => (0, (1.0 - rng.log(1e-7, 1.0)) as f32),
        _ => (ABSORPTION, rng.log(1e-12, 1.0) as f32),
    }
}

fn random_u(rng: &mut Rng) -> f32 {
    match rng.below(3) {
        0 => rng.unit() as f32,
        1 => rng.log(1e-9, 1.0) as f32,
        _ => (1.0 - rng.log(1e-7, 1.0)) as f32,
    }
}

fn random_radius(rng: &mut Rng, r_end: f32) -> f32 {
    if rng.below(2) == 0 {
        r_end * rng.range(0.0, 1.05) as f32
    } else {
        r_end * rng.log(1e-7, 1.0) as f32
    }
}

const EDGE_ALBEDOS: [f32; 14] = [
    0.0,
    -0.0,
    1.0,
    0.9999,
    0.5,
    0.999_999_94,
    1e-30,
    1e-45,
    -1.0,
    2.0,
    f32::NAN,
    f32::INFINITY,
    f32::NEG_INFINITY,
    0.999,
];
const EDGE_ABSORPTIONS: [f32; 8] = [
    0.0,
    1e-12,
    1e-9,
    1.0,
    -1.0,
    f32::NAN,
    f32::INFINITY,
    f32::NEG_INFINITY,
];
const EDGE_US: [f32; 16] = [
    0.0,
    -0.0,
    1e-45,
    1e-30,
    1e-7,
    0.5,
    0.999,
    0.99999,
    0.999_999_94,
    1.0,
    2.0,
    -1.0,
    f32::NAN,
    f32::INFINITY,
    f32::NEG_INFINITY,
    0.333_333_34,
];
const EDGE_SIGMAS: [f32; 8] = [
    0.0,
    1e-12,
    1.0,
    1e12,
    f32::NAN,
    f32::INFINITY,
    f32::NEG_INFINITY,
    -1.0,
];

/// The radius edges at one albedo (r_end and its float neighbours among them).
fn edge_radii(r_end: f32) -> Vec<f32> {
    let below = f32::from_bits(r_end.to_bits() - 1);
    let above = f32::from_bits(r_end.to_bits() + 1);
    vec![
        0.0,
        -0.0,
        1e-45,
        1e-7,
        1e-6,
        0.5 * r_end,
        below,
        r_end,
        above,
        1.0001 * r_end,
        1e30,
        f32::MAX,
        -1.0,
        f32::NAN,
        f32::INFINITY,
        f32::NEG_INFINITY,
    ]
}

/// Every query of one table: `N_RANDOM` random ones per kind, then the edges.
fn queries(t: &Table<'_>, seed: u64, n_random: usize) -> Vec<Query> {
    let mut rng = Rng(seed);
    let mut v = Vec::new();
    let rho_max = t.header().rho_max;
    let albedo_edges: Vec<(u32, f32)> = EDGE_ALBEDOS
        .iter()
        .map(|&a| (0, a))
        .chain(EDGE_ABSORPTIONS.iter().map(|&a| (ABSORPTION, a)))
        .collect();
    let cpu_albedo = |flag: u32, a: f32| {
        if flag != 0 {
            Albedo::from_absorption(a)
        } else {
            Albedo::new(a)
        }
    };
    for (kind, _) in KINDS {
        for _ in 0..n_random {
            let (flag, a) = random_albedo(&mut rng);
            let al = cpu_albedo(flag, a);
            let q = match kind {
                op::RHO_EFF | op::R_END => Query::new(kind | flag, &[a]),
                op::PDF | op::PROFILE | op::CDF => {
                    Query::new(kind | flag, &[a, random_radius(&mut rng, t.r_end(al))])
                }
                op::SAMPLE => Query::new(kind | flag, &[a, random_u(&mut rng)]),
                op::R_MAX => {
                    let q = if rng.below(2) == 0 {
                        0.999
                    } else {
                        random_u(&mut rng)
                    };
                    Query::new(kind | flag, &[a, q])
                }
                op::ALBEDO_FROM_RHO_EFF => {
                    let rho = if rng.below(4) == 0 {
                        rho_max * rng.log(1e-8, 1.0) as f32
                    } else {
                        rho_max * rng.range(0.0, 1.05) as f32
                    };
                    Query::new(kind, &[rho])
                }
                op::SAMPLE_PROBE | op::PROBE_INDICES | op::PROBE_PDF => {
                    let albedo: [f32; 3] = std::array::from_fn(|_| match rng.below(3) {
                        0 => rng.unit() as f32,
                        _ => (1.0 - rng.log(1e-7, 1.0)) as f32,
                    });
                    let s: [f32; 3] = std::array::from_fn(|_| rng.log(1e-3, 1e3) as f32);
                    fn v3(rng: &mut Rng, scale: f64) -> [f32; 3] {
                        std::array::from_fn(|_| (scale * rng.range(-1.0, 1.0)) as f32)
                    }
                    let normal = v3(&mut rng, 1.0);
                    let mut a = vec![
                        albedo[0], albedo[1], albedo[2], s[0], s[1], s[2], normal[0], normal[1],
                        normal[2],
                    ];
                    if kind == op::PROBE_PDF {
                        let ends = (0..3)
                            .map(|c| t.r_max(Albedo::new(albedo[c]), 0.999) / s[c])
                            .fold(0.0f32, f32::max);
                        let scale = f64::from(ends) * rng.log(1e-4, 1.2);
                        a.extend(v3(&mut rng, scale));
                        a.extend(v3(&mut rng, 1.0));
                    } else {
                        a.extend(v3(&mut rng, 10.0));
                        a.push(rng.unit() as f32);
                        a.push(rng.unit() as f32);
                        a.push(rng.unit() as f32);
                    }
                    Query::new(kind, &a)
                }
                _ => {
                    let albedo: [f32; 3] = std::array::from_fn(|_| match rng.below(3) {
                        0 => rng.unit() as f32,
                        _ => (1.0 - rng.log(1e-7, 1.0)) as f32,
                    });
                    let s: [f32; 3] = std::array::from_fn(|_| rng.log(1e-3, 1e3) as f32);
                    let last = if kind == op::SAMPLE_RADIUS {
                        random_u(&mut rng)
                    } else {
                        let ends = (0..3)
                            .map(|c| t.r_end(Albedo::new(albedo[c])) / s[c])
                            .fold(0.0f32, f32::max);
                        random_radius(&mut rng, ends)
                    };
                    Query::new(
                        kind,
                        &[albedo[0], albedo[1], albedo[2], s[0], s[1], s[2], last],
                    )
                }
            };
            v.push(q);
        }
        // Edges.
        match kind {
            op::ALBEDO_FROM_RHO_EFF => {
                let below = f32::from_bits(rho_max.to_bits() - 1);
                let above = f32::from_bits(rho_max.to_bits() + 1);
                for rho in [
                    0.0,
                    -0.0,
                    1e-45,
                    1e-30,
                    0.5 * rho_max,
                    below,
                    rho_max,
                    above,
                    1.0001 * rho_max,
                    1.0,
                    4.0,
                    1e30,
                    f32::MAX,
                    -1.0,
                    f32::NAN,
                    f32::INFINITY,
                    f32::NEG_INFINITY,
                ] {
                    v.push(Query::new(kind, &[rho]));
                }
            }
            op::SAMPLE_PROBE | op::PROBE_INDICES | op::PROBE_PDF => {
                let n = f32::NAN;
                let inf = f32::INFINITY;
                let vectors: [[f32; 3]; 9] = [
                    [0.0, 0.0, 1.0],
                    [0.0, 0.0, -1.0],
                    [0.0, 0.0, -0.0],
                    [1.0, 0.0, 0.0],
                    [0.0, 0.0, 0.0],
                    [n, 0.0, 1.0],
                    [inf, 1.0, 0.0],
                    [1e-30, -1e-30, 1e-38],
                    [3e38, 3e38, -3e38],
                ];
                for &a in &[0.0f32, 0.9999, 1.0, n] {
                    for &sg in &[1.0f32, 0.0, n, inf, 1e12] {
                        for normal in vectors {
                            for second in vectors {
                                let head = [a, 0.9, 0.99, sg, 1.0, 2.0];
                                let mut args: Vec<f32> = head.to_vec();
                                args.extend(normal);
                                args.extend(second.map(|x| 0.01 * x));
                                if kind == op::PROBE_PDF {
                                    args.extend([0.0, 0.0, 1.0]);
                                    v.push(Query::new(kind, &args));
                                    args.truncate(12);
                                    args.extend(second);
                                    v.push(Query::new(kind, &args));
                                } else {
                                    for &u in &[0.0f32, 0.3, 0.6, 0.9, 1.0, n, inf, -1.0] {
                                        args.truncate(12);
                                        args.extend([u, 1.0 - u, u]);
                                        v.push(Query::new(kind, &args));
                                    }
                                }
                            }
                        }
                    }
                }
            }
            op::SAMPLE_RADIUS | op::PDF_RADIUS => {
                for &a in &EDGE_ALBEDOS {
                    for &s in &EDGE_SIGMAS {
                        let lasts: Vec<f32> = if kind == op::SAMPLE_RADIUS {
                            EDGE_US.to_vec()
                        } else {
                            edge_radii(t.r_end(Albedo::new(a)) / sigma_t(s))
                        };
                        for &x in &lasts {
                            // One channel at the edge, the others ordinary.
                            v.push(Query::new(kind, &[a, 0.9, 0.99, s, 1.0, 2.0, x]));
                            v.push(Query::new(kind, &[0.5, a, a, 0.5, s, s, x]));
                        }
                    }
                }
            }
            _ => {
                for &(flag, a) in &albedo_edges {
                    let r_end = t.r_end(cpu_albedo(flag, a));
                    let seconds: Vec<f32> = match kind {
                        op::PDF | op::PROFILE | op::CDF => edge_radii(r_end),
                        op::SAMPLE | op::R_MAX => EDGE_US.to_vec(),
                        _ => vec![0.0],
                    };
                    for &x in &seconds {
                        v.push(Query::new(kind | flag, &[a, x]));
                    }
                }
            }
        }
    }
    v
}

/// The worst difference of one query kind.
#[derive(Default)]
struct Worst32 {
    /// Largest |gpu − cpu| / |cpu| in ulps (ε), over results with |cpu| above the floor.
    ulps: f64,
    /// Largest |gpu − cpu|.
    abs: f64,
    /// Largest |gpu − cpu| as a fraction of its tolerance (≤ 1 passes).
    of_tolerance: f64,
    /// Queries counted.
    n: usize,
    /// Results bit-identical to the CPU's.
    identical: usize,
}

/// The absolute floor of a query's result: ABS × its natural scale at that input.
fn floor(t: &Table<'_>, q: &Query) -> f32 {
    let a = albedo_arg(q);
    match q.op & 0xff {
        op::RHO_EFF | op::CDF | op::ALBEDO_FROM_RHO_EFF => ABS,
        op::SAMPLE | op::R_MAX | op::R_END => ABS * t.r_end(a),
        op::PDF => ABS * peak_pdf(t, a),
        op::PROFILE => {
            // 2πr R = ρ_eff pdf: the profile's scale at r is ρ_eff · peak pdf / (2πr).
            let r = arg(q, 1).max(bssrdf_runtime::MIN_PROFILE_RADIUS);
            let r = if r.is_finite() {
                r
            } else {
                bssrdf_runtime::MIN_PROFILE_RADIUS
            };
            ABS * t.rho_eff(a) * peak_pdf(t, a) / (std::f32::consts::TAU * r)
        }
        op::SAMPLE_PROBE => {
            // Coordinates: 48 ulp of |p| + r_max (the sin/cos and sqrt of the chord), unit
            // direction components: 48 ulp.
            let m = ProbeRef::new(t, q);
            let p = arg3(q, 9);
            let p = if p.is_finite() {
                p.abs().max_element()
            } else {
                0.0
            };
            REL * (1.0 + p + m.r_max.iter().fold(0.0, |a: f32, &b| a.max(b)))
        }
        op::PROBE_INDICES => 0.0,
        op::PROBE_PDF => f32::MIN_POSITIVE,
        op::SAMPLE_RADIUS => {
            let s = (3..6).map(|c| sigma_t(arg(q, c))).fold(f32::MAX, f32::min);
            let e = (0..3)
                .map(|c| t.r_end(Albedo::new(arg(q, c))))
                .fold(0.0, f32::max);
            ABS * e / s
        }
        _ => {
            let p = (0..3)
                .map(|c| {
                    let s = sigma_t(arg(q, 3 + c));
                    s * peak_pdf(t, Albedo::new(arg(q, c)))
                })
                .fold(0.0, f32::max);
            ABS * p
        }
    }
}

/// The largest pdf of the row at `a` (on a dense log grid of radii), cached per albedo.
fn peak_pdf(t: &Table<'_>, a: Albedo) -> f32 {
    thread_local! {
        static PEAKS: std::cell::RefCell<std::collections::HashMap<[u32; 5], f32>> =
            Default::default();
    }
    let h = t.header();
    let key = [
        h.model as u32,
        h.eta.to_bits(),
        h.rho_max.to_bits(),
        a.albedo().to_bits(),
        a.absorption().to_bits(),
    ];
    if let Some(p) = PEAKS.with(|m| m.borrow().get(&key).copied()) {
        return p;
    }
    let p = peak_pdf_uncached(t, a);
    PEAKS.with(|m| m.borrow_mut().insert(key, p));
    p
}

fn peak_pdf_uncached(t: &Table<'_>, a: Albedo) -> f32 {
    let e = t.r_end(a);
    (0..200)
        .map(|k| t.pdf(a, e * 10f32.powf(-6.0 * k as f32 / 200.0)))
        .fold(0.0, f32::max)
}

/// What a comparison found.
struct Report {
    worst: Vec<Worst32>,
    failures: Vec<String>,
    queries: usize,
    seconds: f64,
}

/// Every query of `queries` (n_random per kind + edges) on each table, GPU against CPU.
fn compare(gpu: &Gpu, tables: &[(String, Vec<u8>)], n_random: usize) -> Report {
    let mut r = Report {
        worst: KINDS.iter().map(|_| Worst32::default()).collect(),
        failures: Vec::new(),
        queries: 0,
        seconds: 0.0,
    };
    for (k, (name, bytes)) in tables.iter().enumerate() {
        let t = Table::from_bytes(bytes).expect("valid table");
        let qs = queries(&t, 0x9e37_79b9_7f4a_7c15 ^ k as u64, n_random);
        let answers = gpu.run(bytes, &qs).expect("GPU run");
        r.queries += qs.len();
        r.seconds += answers.gpu_time.as_secs_f64();
        assert_eq!(answers.values.len(), qs.len());
        for (q, g) in qs.iter().zip(&answers.values) {
            let c = cpu(&t, q);
            let g: [f32; 8] = std::array::from_fn(|k| f32::from_bits(g[k]));
            let kind = (q.op & 0xff) as usize;
            let w = &mut r.worst[kind];
            w.n += 1;
            if (0..8).all(|k| g[k].to_bits() == c[k].to_bits()) {
                w.identical += 1;
                continue;
            }
            // Which outputs carry values, and which must be exact (channel and axis indices).
            let (values, exact): (usize, &[usize]) = match q.op & 0xff {
                op::SAMPLE_RADIUS => (1, &[1]),
                op::ALBEDO_FROM_RHO_EFF => (2, &[]),
                op::SAMPLE_PROBE => (8, &[]),
                op::PROBE_INDICES => (0, &[0, 1]),
                _ => (1, &[]),
            };
            // Totality: every GPU answer finite (the CPU's are, by its own tests).
            let mut ok = g.iter().all(|x| x.is_finite());
            ok &= exact.iter().all(|&k| g[k] == c[k]);
            let used = |k: usize| k < values || exact.contains(&k);
            ok &= (0..8).filter(|&k| !used(k)).all(|k| g[k] == 0.0);
            let fl = floor(&t, q);
            for k in 0..values {
                let (gv, cv) = (g[k], c[k]);
                let d = (f64::from(gv) - f64::from(cv)).abs();
                w.abs = w.abs.max(d);
                if cv.abs() > fl {
                    w.ulps = w.ulps.max(d / f64::from(cv.abs()) / f64::from(EPS));
                }
                let tol = f64::from(REL) * f64::from(cv.abs()) + f64::from(fl);
                ok &= d <= tol;
                if tol > 0.0 {
                    w.of_tolerance = w.of_tolerance.max(d / tol);
                }
            }
            if !ok && r.failures.len() < 40 {
                r.failures.push(format!(
                    "{name} {}: op {:#x} args {:?} gpu {g:?} cpu {c:?} (floor {fl:e})",
                    KINDS[kind].1,
                    q.op,
                    (0..15).map(|i| arg(q, i)).collect::<Vec<_>>()
                ));
            }
        }
    }
    r
}

/// Prints the report's figures and asserts it: every kind seen, no failure.
fn assert_report(label: &str, r: &Report, min_per_kind: usize) {
    eprintln!("== {label}");
    for (w, (_, name)) in r.worst.iter().zip(KINDS) {
        eprintln!(
            "{name:28} {:>8} queries, {:>6.2}% bit-identical, worst {:.2} ulp rel, {:.3e} abs, {:.3} of the tolerance",
            w.n,
            100.0 * w.identical as f64 / w.n.max(1) as f64,
            w.ulps,
            w.abs,
            w.of_tolerance
        );
        assert!(w.n >= min_per_kind, "{label} {name}: too few queries");
    }
    eprintln!(
        "{} queries, {:.2} s on the device ({:.3e} queries/s, all kinds mixed)",
        r.queries,
        r.seconds,
        r.queries as f64 / r.seconds
    );
    assert!(
        r.failures.is_empty(),
        "{label}: GPU differs from CPU beyond rel {REL:e} + abs floor:\n{}",
        r.failures.join("\n")
    );
}

/// The nine tables in `tables/`.
fn default_tables() -> Vec<(String, Vec<u8>)> {
    let mut names: Vec<&str> = DEFAULT_TABLES.to_vec();
    names.push(MONTE_CARLO_TABLE);
    names
        .iter()
        .map(|n| (n.to_string(), read_table(n)))
        .collect()
}

#[test]
fn gpu_matches_cpu_on_every_table_and_query() {
    let Some(gpu) = device() else { return };
    eprintln!(
        "adapter: {} ({:?}, {}, {})",
        gpu.info.name, gpu.info.device_type, gpu.info.driver, gpu.info.driver_info
    );
    let tables = default_tables();
    assert_eq!(tables.len(), 9);
    let r = compare(&gpu, &tables, N_RANDOM);
    assert_report(
        "WGSL, the nine tables in tables/",
        &r,
        N_RANDOM * tables.len(),
    );
}

/// The f32 payload path: the default dipole (origin order 1) and Burley (order 0) grids
/// re-baked at f32 precision (the default tables are all f16).
#[test]
fn gpu_matches_cpu_on_f32_tables() {
    use bssrdf_generator::bake::{BakeSpec, GridSpec, bake};
    use bssrdf_runtime::Precision;
    let Some(gpu) = device() else { return };
    let tables: Vec<(String, Vec<u8>)> = ["dipole-eta1.33.bssrdf", "burley.bssrdf"]
        .iter()
        .map(|name| {
            let f16 = read_table(name);
            let t = Table::from_bytes(&f16).expect("valid table");
            let model = spec_from_header(t.header());
            let grid = GridSpec::for_model(model.kind);
            let bytes = bake(&BakeSpec { model, grid }, &|| {}).encode(Precision::F32);
            let t32 = Table::from_bytes(&bytes).expect("valid f32 table");
            assert_eq!(t32.precision(), Precision::F32);
            assert_eq!(t32.header().origin_order, t.header().origin_order);
            (format!("{name} at f32"), bytes)
        })
        .collect();
    let r = compare(&gpu, &tables, 1 << 15);
    assert_report("WGSL, f32 tables", &r, (1 << 15) * tables.len());
}

/// The committed translations run on the device and answer as the CPU does: naga's SPIR-V,
/// and the GLSL translation compiled to SPIR-V by glslang (glslangValidator; under CI=true it
/// must be installed). The HLSL translation is compiled by glslang's HLSL front end (which must
/// accept it) but not run: wgpu reads SPIR-V through naga, whose SPIR-V front end rejects the
/// mixed-signedness integer adds glslang emits for it (valid SPIR-V: CI runs spirv-val on it).
#[test]
fn translations_match_cpu_on_the_gpu() {
    let dir = bssrdf_gpu_tests::generated_dir();
    let mut modules = vec![(
        "naga SPIR-V (generated/bssrdf.spv)".to_string(),
        std::fs::read(dir.join("bssrdf.spv")).expect("generated/bssrdf.spv"),
    )];
    let tmp = std::env::temp_dir().join(format!("bssrdf-gpu-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).expect("temp dir");
    for (label, file, args) in [
        (
            "GLSL 450 via glslang",
            "bssrdf.comp.glsl",
            &["-V", "-S", "comp"][..],
        ),
        (
            "HLSL SM 6 via glslang",
            "bssrdf.hlsl",
            &["-D", "-V", "-S", "comp", "-e", "bssrdf_batch"][..],
        ),
    ] {
        let out = tmp.join(format!("{file}.spv"));
        let run = std::process::Command::new("glslangValidator")
            .args(args)
            .arg("-o")
            .arg(&out)
            .arg(dir.join(file))
            .output();
        match run {
            Ok(o) if o.status.success() => {
                let spv = std::fs::read(&out).expect("glslang output");
                assert!(spv.len() > 1000, "{label}: empty SPIR-V");
                if file.ends_with(".glsl") {
                    modules.push((label.to_string(), spv));
                }
            }
            Ok(o) => panic!(
                "glslangValidator rejects {file}: {}{}",
                String::from_utf8_lossy(&o.stdout),
                String::from_utf8_lossy(&o.stderr)
            ),
            Err(e) => {
                assert!(
                    std::env::var("CI").as_deref() != Ok("true"),
                    "CI=true and no glslangValidator: {e}"
                );
                eprintln!(
                    "!!! SKIPPED {label}: no glslangValidator ({e}; apt-get install glslang-tools)"
                );
            }
        }
    }
    let _ = std::fs::remove_dir_all(&tmp);
    if device().is_none() {
        return;
    }
    let tables: Vec<(String, Vec<u8>)> = ["dipole-eta1.3.bssrdf", "pbd-eta1.3.bssrdf"]
        .iter()
        .map(|n| (n.to_string(), read_table(n)))
        .collect();
    for (label, spv) in modules {
        let gpu = Gpu::with_spirv(&spv, &label).unwrap_or_else(|e| panic!("{label}: {e}"));
        let r = compare(&gpu, &tables, 1 << 14);
        assert_report(&label, &r, (1 << 14) * tables.len());
    }
}

/// A buffer that is not a version-4 table makes every query answer 0 (albedo_from_rho_eff:
/// α' = 0), and never reads out of bounds: a wrong magic, a wrong version, a header whose
/// sizes promise more than the buffer holds, and a buffer of one word.
#[test]
fn gpu_answers_zero_for_a_buffer_that_is_not_a_table() {
    let Some(gpu) = device() else { return };
    let good = read_table("dipole-eta1.3.bssrdf");
    let mut bad_magic = good.clone();
    bad_magic[0] ^= 1;
    let mut bad_version = good.clone();
    bad_version[8] = 3;
    let truncated = good[..good.len() - 64].to_vec();
    let mut huge = good.clone();
    huge[24..26].copy_from_slice(&4096u16.to_le_bytes());
    let tiny = vec![0x42u8, 0x53, 0x53, 0x52];
    let qs: Vec<Query> = KINDS[..10]
        .iter()
        .flat_map(|&(kind, _)| {
            [0.5f32, 0.99, f32::NAN].map(|a| Query::new(kind, &[a, 0.5, 0.9, 1.0, 1.0, 1.0, 0.5]))
        })
        .collect();
    for (label, bytes) in [
        ("bad magic", bad_magic),
        ("bad version", bad_version),
        ("truncated", truncated),
        ("sizes beyond the buffer", huge),
        ("one word", tiny),
    ] {
        let a = gpu.run(&bytes, &qs).expect("GPU run");
        for (q, v) in qs.iter().zip(&a.values) {
            // albedo_from_rho_eff: α' = 0 with absorption 1; sample_radius: radius 0 in the
            // channel u = 0.5 selects (1); everything else 0.
            let want = match q.op {
                op::ALBEDO_FROM_RHO_EFF | op::SAMPLE_RADIUS => [0.0f32, 1.0],
                _ => [0.0, 0.0],
            };
            assert_eq!(
                [f32::from_bits(v[0]), f32::from_bits(v[1])],
                want,
                "{label}: op {}",
                q.op
            );
        }
    }
    // Probes on a non-table: radius 0, chord 0, pdf 0.
    let probe = |kind: u32| {
        Query::new(
            kind,
            &[
                0.5, 0.9, 0.99, 1.0, 1.0, 1.0, 0.0, 0.0, 1.0, 0.1, 0.1, 0.0, 0.5, 0.5, 0.5,
            ],
        )
    };
    let pq = [probe(op::SAMPLE_PROBE), probe(op::PROBE_PDF)];
    let a = gpu
        .run(&good[..good.len() - 64], &pq)
        .expect("GPU run")
        .values;
    assert_eq!(
        (a[0][6], a[0][7], a[1][0]),
        (0, 0, 0),
        "probe on a non-table"
    );
    let a = gpu.run(&good, &pq).expect("GPU run").values;
    assert!(a[0][6] != 0 && a[0][7] != 0 && a[1][0] != 0);
    // The same queries on the intact table are not all zero (the check above can fail).
    let a = gpu.run(&good, &qs).expect("GPU run");
    assert!(a.values.iter().filter(|v| v[0] != 0).count() > qs.len() / 2);
}

/// Samples per second of the shader's `bssrdf_sample` and `bssrdf_sample_radius` on this
/// adapter (printed for the README; lavapipe is a CPU rasteriser, so this measures the CPU).
#[test]
fn gpu_throughput() {
    let Some(gpu) = device() else { return };
    let bytes = read_table("pbd-eta1.3.bssrdf");
    let mut rng = Rng(7);
    let n = 1 << 21;
    for (kind, label) in [(op::SAMPLE, "sample"), (op::SAMPLE_RADIUS, "sample_radius")] {
        let qs: Vec<Query> = (0..n)
            .map(|_| {
                let u = rng.unit() as f32;
                if kind == op::SAMPLE {
                    Query::new(kind, &[(1.0 - rng.log(1e-4, 1.0)) as f32, u])
                } else {
                    Query::new(kind, &[0.99, 0.9, 0.7, 1.0, 2.0, 4.0, u])
                }
            })
            .collect();
        // Warm-up run (pipeline caches), then the timed one.
        gpu.run(&bytes, &qs[..1 << 16]).expect("GPU run");
        let wall = Instant::now();
        let a = gpu.run(&bytes, &qs).expect("GPU run");
        let wall = wall.elapsed().as_secs_f64();
        let s = a.gpu_time.as_secs_f64();
        eprintln!(
            "{label}: {n} on {} ({:?}): {:.3e} samples/s (submit→readback {s:.3} s; with upload {wall:.3} s)",
            gpu.info.name,
            gpu.info.device_type,
            n as f64 / s
        );
        assert!(a.values.iter().all(|v| f32::from_bits(v[0]).is_finite()));
    }
}

fn worst(error: f64, albedo: Albedo, at: f64) -> Worst {
    Worst {
        error,
        albedo: f64::from(albedo.albedo()),
        absorption: f64::from(albedo.absorption()),
        at,
    }
}

fn see(w: &mut Worst, error: f64, albedo: Albedo, at: f64) {
    if !(error <= w.error) {
        *w = worst(error, albedo, at);
    }
}

#[test]
fn gpu_meets_the_accuracy_targets_against_the_exact_models() {
    let Some(gpu) = device() else { return };
    let plan = Plan::QUICK;
    for name in DEFAULT_TABLES {
        let bytes = read_table(name);
        let t = Table::from_bytes(&bytes).expect("valid table");
        let model = spec_from_header(t.header()).build_for_bake();
        // What the generator's `measure_at` evaluates, batched: per albedo, pdf / profile /
        // cdf at exact quantile radii, sample at u ≤ 0.999, rho_eff, the ρ_eff round trip and
        // r_max(0.999).
        struct Point {
            albedo: Albedo,
            exact_albedo: f64,
            radii: Vec<f64>,
            pdf: Vec<f64>,
            profile: Vec<f64>,
            cdf: Vec<f64>,
            us: Vec<f64>,
            rho: f64,
            r_max: f64,
            first: usize,
        }
        let mut points = Vec::new();
        let mut qs = Vec::new();
        for a in plan.albedo_points() {
            let albedo = Albedo::new(a as f32);
            let exact_albedo = if albedo.absorption() < 0.5 {
                1.0 - f64::from(albedo.absorption())
            } else {
                f64::from(albedo.albedo())
            };
            let p = model.at(exact_albedo);
            let t_max = -(1e-6f64).ln();
            let radii: Vec<f64> = (0..plan.radii)
                .map(|k| {
                    let s = (k as f64 + 0.5) / plan.radii as f64;
                    p.sample(-(-(s * s * t_max)).exp_m1())
                })
                .collect();
            let us: Vec<f64> = (0..plan.us)
                .map(|k| (k as f64 + 0.5) / plan.us as f64 * 0.999)
                .collect();
            let first = qs.len();
            let af = albedo.albedo();
            for &r in &radii {
                for kind in [op::PDF, op::PROFILE, op::CDF] {
                    qs.push(Query::new(kind, &[af, r as f32]));
                }
            }
            for &u in &us {
                qs.push(Query::new(op::SAMPLE, &[af, u as f32]));
            }
            let rho = p.rho_eff();
            qs.push(Query::new(op::RHO_EFF, &[af]));
            qs.push(Query::new(op::ALBEDO_FROM_RHO_EFF, &[rho as f32]));
            qs.push(Query::new(op::R_MAX, &[af, 0.999]));
            points.push(Point {
                albedo,
                exact_albedo,
                pdf: radii.iter().map(|&r| p.pdf(r)).collect(),
                profile: radii.iter().map(|&r| p.profile(r)).collect(),
                cdf: radii.iter().map(|&r| p.cdf(r)).collect(),
                radii,
                us,
                rho,
                r_max: p.r_max(0.999),
                first,
            });
        }
        let ans = gpu.run(&bytes, &qs).expect("GPU run").values;
        let v = |i: usize| f64::from(f32::from_bits(ans[i][0]));
        let mut e = Errors::default();
        for pt in &points {
            let a = pt.albedo;
            let peak = pt.pdf.iter().cloned().fold(0.0, f64::max);
            let rel = |t: f64, x: f64| ((t - x) / x).abs();
            let mut i = pt.first;
            let exact = model.at(pt.exact_albedo);
            for (k, &r) in pt.radii.iter().enumerate() {
                let (pdf, prof, cdf) = (v(i), v(i + 1), v(i + 2));
                i += 3;
                let pe = pt.pdf[k];
                let pdf_err = rel(pdf, pe);
                let prof_err = if pt.exact_albedo > 0.0 {
                    rel(prof, pt.profile[k])
                } else {
                    0.0
                };
                if pe >= 1e-3 * peak {
                    see(&mut e.pdf_core, pdf_err, a, r);
                    see(&mut e.profile_core, prof_err, a, r);
                }
                if pe >= 1e-6 * peak {
                    see(&mut e.pdf_tail, pdf_err, a, r);
                    see(&mut e.profile_tail, prof_err, a, r);
                }
                see(&mut e.cdf, (cdf - pt.cdf[k]).abs(), a, r);
            }
            for &u in &pt.us {
                let r = v(i);
                i += 1;
                let uf = f64::from(u as f32);
                see(&mut e.sample, (exact.cdf(r) - uf).abs(), a, uf);
            }
            see(&mut e.rho_eff, (v(i) - pt.rho).abs(), a, 0.0);
            see(
                &mut e.albedo_roundtrip,
                (v(i + 1) - pt.exact_albedo).abs(),
                a,
                pt.rho,
            );
            see(&mut e.r_max, rel(v(i + 2), pt.r_max), a, 0.999);
        }
        assert_targets(&format!("{name} on the GPU"), &e);
    }
}
