//! The engine layer against its definitions: physical scaling, MIS densities, probe densities
//! (by quadrature over planes and by Monte Carlo against the sampler), presets and colour round
//! trips, kernel taps. Each reference is computed independently of the code under test
//! (quadrature of the table's own pdf, closed-form areas, the colour that went in).

use bssrdf_generator::rng::SplitMix;
use bssrdf_runtime::probe::{Frame, axis_probability, select_axis};
use bssrdf_runtime::{KernelTap, Material, PRESETS, Preset, Table};
use glam::{Vec2, Vec3};

static BETTER_DIPOLE: &[u8] = include_bytes!("../../tables/better-dipole-eta1.33.bssrdf");
static PBD: &[u8] = include_bytes!("../../tables/pbd-eta1.33.bssrdf");
static DIPOLE_13: &[u8] = include_bytes!("../../tables/dipole-eta1.3.bssrdf");

fn tables() -> [(&'static str, Table<'static>); 2] {
    [
        ("better-dipole", Table::from_bytes(BETTER_DIPOLE).unwrap()),
        ("pbd", Table::from_bytes(PBD).unwrap()),
    ]
}

/// The generator's SplitMix64 stream, so the Monte Carlo tests are reproducible.
struct Rng(SplitMix);
impl Rng {
    fn new(seed: u64) -> Rng {
        Rng(SplitMix(seed))
    }
    fn next(&mut self) -> f32 {
        self.0.next_f32()
    }
}

fn skin(t: Table<'static>) -> Material<'static> {
    Material::from_preset(t, Preset::by_name("skin1").unwrap())
}

/// ∫₀^∞ f(r) dr by Simpson's rule in s = ln r over [ln lo, ln hi] (f(r)·r ds).
fn log_simpson(lo: f64, hi: f64, n: usize, f: impl Fn(f64) -> f64) -> f64 {
    let (a, b) = (lo.ln(), hi.ln());
    let h = (b - a) / n as f64;
    let mut s = 0.0;
    for i in 0..=n {
        let r = (a + i as f64 * h).exp();
        let w = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        s += w * f(r) * r;
    }
    s * h / 3.0
}

/// Relative error allowed between a material's pdf/profile/sample (bit-indexed cubic
/// resampling of the channel, `RadialLut` / `SampleLut`) and the channel's, where the pdf is
/// ≥ 1e-3 of its peak (and for every u ≥ 1e-7).
const RESAMPLED: f32 = 1e-4;

/// Random albedos (uniform, or with `uniform` false spread toward 1 down to absorption
/// fractions of 1e-5) and σ't (1e-2 … 1e2, the channels up to 100× apart) for three channels.
fn random_channels(rng: &mut Rng, uniform: bool) -> ([f32; 3], [f32; 3]) {
    let mut albedo = || {
        let a = if uniform {
            rng.next()
        } else {
            1.0 - 1e-5 * rng.next() - rng.next().powi(4)
        };
        a.clamp(0.0, 1.0)
    };
    let a3 = [albedo(), albedo(), albedo()];
    let s = 10f32.powf(-2.0 + 4.0 * rng.next());
    let s3 = [
        s,
        s * 10f32.powf(2.0 * rng.next() - 1.0),
        s * 10f32.powf(-rng.next()),
    ];
    (a3, s3)
}

#[test]
fn material_pdf_is_the_channel_resampled() {
    // Dense log-radius scans (64 per decade from 1e-6 to r_end) at random albedos and σ't,
    // different per channel (σ't up to 100× apart: the three channels share one set of
    // intervals, RadialLut): each channel's material pdf against its channel's (which equals
    // the table's to rounding), read one channel at a time and all three at once.
    let mut rng = Rng::new(23);
    for (name, t) in tables() {
        let (mut worst_core, mut worst_tail, mut worst_sample) = (0.0f32, 0.0f32, 0.0f32);
        let mut worst_profile = 0.0f32;
        for k in 0..120 {
            let (a3, s3) = random_channels(&mut rng, k < 60);
            let m = Material::from_albedo(t, Vec3::from_array(a3), Vec3::from_array(s3), 1.33);
            for c in 0..3 {
                let (a, s) = (a3[c], s3[c]);
                let ch = t.channel(a).unwrap();
                let decades = (ch.r_end() / 1e-6).log10();
                let n = (64.0 * decades) as usize;
                let want: Vec<f32> = (0..n)
                    .map(|i| s * ch.pdf(1e-6 * 10f32.powf(i as f32 / 64.0)))
                    .collect();
                let peak = want.iter().fold(0.0f32, |p, &x| p.max(x));
                for (i, &w) in want.iter().enumerate() {
                    let r = 1e-6 * 10f32.powf(i as f32 / 64.0) / s;
                    let got = m.pdf_channel(c, r);
                    assert_eq!(got.to_bits(), m.pdf(r)[c].to_bits(), "one lookup or three");
                    let rel = (got - w).abs() / w.max(1e-30);
                    if w >= 1e-3 * peak {
                        worst_core = worst_core.max(rel);
                    } else if w >= 1e-6 * peak {
                        worst_tail = worst_tail.max(rel);
                    }
                    assert!(
                        (got - w).abs() <= RESAMPLED * w.max(1e-3 * peak) || w < 1e-6 * peak,
                        "{name} channel {c} α'={a3:?} σ't={s3:?} r={r}: {got} vs {w}"
                    );
                    // The profile (its own interval lanes): σ't² R(α', r σ't), where the pdf
                    // is ≥ 1e-3 of its peak (R itself peaks at the origin).
                    let want_r = s * s * ch.profile(1e-6 * 10f32.powf(i as f32 / 64.0));
                    let got_r = m.profile_channel(c, r);
                    assert!(got_r.is_finite() && got_r >= 0.0);
                    if w >= 1e-3 * peak {
                        let rel = (got_r - want_r).abs() / want_r.max(1e-30);
                        worst_profile = worst_profile.max(rel);
                        assert!(
                            rel <= RESAMPLED,
                            "{name} channel {c} α'={a3:?} σ't={s3:?} r={r}: profile {got_r} vs {want_r}"
                        );
                    }
                }
                // Below the smallest profile radius (1e-6/σ't), NaN included: R there.
                let at_min = m.profile_channel(c, 1e-6 / s);
                for r in [0.0, 1e-9 / s, -1.0, f32::NAN] {
                    let p = m.profile_channel(c, r);
                    assert!(
                        (p - at_min).abs() <= 1e-6 * at_min,
                        "{name} channel {c} r={r}: {p} vs {at_min}"
                    );
                }
                assert_eq!(m.profile_channel(c, ch.r_end() / s * 1.0001), 0.0);
                assert_eq!(m.profile_channel(c, f32::INFINITY), 0.0);
                // Outside [0, r_end): 0, also for NaN and ∞.
                for r in [-1.0, ch.r_end() / s * 1.0001, f32::NAN, f32::INFINITY, -0.0] {
                    let p = m.pdf_channel(c, r);
                    assert!(p == 0.0 || (r == 0.0 && p.is_finite()), "{name} r={r}: {p}");
                }
            }
            let (a, s) = (a3[0], s3[0]);
            let ch = t.channel(a).unwrap();
            // Sampling: the material's radius (bit-indexed resampling over τ(u)) against the
            // channel's, over u dense near both ends.
            for i in 0..=2000 {
                let v = i as f32 / 2000.0;
                for u in [v, v * v * v * 1e-3, 1.0 - 1e-5 * v] {
                    let want = ch.sample(u);
                    let got = m.sample(0, u) * s;
                    let rel = (got - want).abs() / want.max(1e-30);
                    worst_sample = worst_sample.max(if u >= 1e-7 { rel } else { 0.0 });
                    assert!(
                        rel <= RESAMPLED || u < 1e-7,
                        "{name} α'={a} σ't={s} u={u}: {got} vs {want}"
                    );
                    assert!(got.is_finite() && got >= 0.0);
                }
            }
        }
        println!(
            "{name}: material vs channel: pdf ≥1e-3 peak {worst_core:e}, ≥1e-6 peak \
             {worst_tail:e}; profile (pdf ≥1e-3 peak) {worst_profile:e}; sample (u ≥ 1e-7) \
             {worst_sample:e}"
        );
    }
}

#[test]
fn prepared_channels_answer_like_the_table() {
    // A channel is the table's rows blended once at one albedo: pdf, profile and cdf equal the
    // table's to f32 rounding; sample interpolates the radius instead of Y between the same
    // nodes, so it is held to the sampling target against the table's cdf (where the table
    // claims it, α' ≤ 0.9999), and to within 1e-4 of the table's own sample error everywhere.
    let mut rng = Rng::new(17);
    for (name, t) in tables() {
        let (mut worst_pdf, mut worst_sample) = (0.0f32, 0.0f32);
        for k in 0..400 {
            let a = if k < 200 {
                rng.next()
            } else {
                1.0 - rng.next().powi(4)
            };
            let ch = t.channel(a).unwrap();
            assert_eq!(ch.rho_eff(), t.rho_eff(a));
            for _ in 0..50 {
                let u = rng.next();
                let r = t.sample(a, u);
                let (p, q) = (ch.pdf(r), t.pdf(a, r));
                let rel = (p - q).abs() / q.max(1e-30);
                worst_pdf = worst_pdf.max(if q > 1e-30 { rel } else { 0.0 });
                assert!(
                    (p - q).abs() <= 2e-5 * q + 1e-30,
                    "{name} α'={a} r={r}: pdf {p} {q}"
                );
                let (p, q) = (ch.profile(r), t.profile(a, r));
                assert!((p - q).abs() <= 2e-5 * q + 1e-30, "{name} profile {p} {q}");
                assert!((ch.cdf(r) - t.cdf(a, r)).abs() <= 2e-6, "{name} cdf");
                let mine = (t.cdf(a, ch.sample(u)) - u).abs();
                let table = (t.cdf(a, r) - u).abs();
                worst_sample = worst_sample.max(mine);
                // 3e-4 is the target inside the claimed domain α' ≤ 0.9999.
                assert!(
                    (a > 0.9999 || mine <= 3e-4) && mine <= table + 1e-4,
                    "{name} α'={a} u={u}: channel {mine:e}, table {table:e}"
                );
            }
        }
        println!("{name}: channel pdf vs table {worst_pdf:e}, |cdf(sample) − u| {worst_sample:e}");
    }
}

#[test]
fn physical_queries_are_the_optical_ones_scaled() {
    for (name, t) in tables() {
        for s in [0.01f32, 0.37, 1.0, 8.0, 100.0] {
            let albedo = Vec3::new(0.3, 0.97, 0.9995);
            let m = Material::from_albedo(t, albedo, Vec3::splat(s), 1.33);
            for c in 0..3 {
                let a = albedo[c];
                // Radius integral of the physical profile = ρ_eff, whatever σ't (the optical
                // profile's own integral; the table lumps ≤ 3e-4 of it at r_end).
                let rho = log_simpson(1e-7 / f64::from(s), 1e4 / f64::from(s), 6000, |r| {
                    2.0 * std::f64::consts::PI * r * f64::from(m.profile(r as f32)[c])
                });
                let want = f64::from(t.rho_eff(a));
                assert!(
                    (rho - want).abs() <= 1e-3 * want + 1e-6,
                    "{name} σ't={s} α'={a}: ∫2πrR = {rho} vs ρ_eff {want}"
                );
                let mass = log_simpson(1e-7 / f64::from(s), 1e4 / f64::from(s), 6000, |r| {
                    f64::from(m.pdf(r as f32)[c])
                });
                assert!((mass - 1.0).abs() < 1e-3, "{name} σ't={s}: ∫pdf = {mass}");
                // Pointwise: the scaling law, to f32 rounding.
                // The material samples from its prepared channel (which interpolates the radius
                // itself between the table's inverse-CDF nodes): the scaling law holds to f32
                // rounding against that channel, and the channel is as good an inverse of the
                // table's cdf as the table's own sample (target 3e-4).
                let ch = t.channel(a).expect("default tables fit a channel");
                for u in [0.05f32, 0.5, 0.9, 0.999] {
                    let r = m.sample(c, u);
                    let r_opt = ch.sample(u);
                    assert!((r * s - r_opt).abs() <= 2e-6 * r_opt, "{name} sample");
                    let (mine, table) = (t.cdf(a, r_opt) - u, t.cdf(a, t.sample(a, u)) - u);
                    assert!(
                        mine.abs() <= 3e-4 && mine.abs() <= table.abs() + 1e-4,
                        "{name} α'={a} u={u}: channel {mine:e}, table {table:e}"
                    );
                    let p = m.profile(r)[c];
                    let p_opt = t.profile(a, r_opt) * s * s;
                    // The material's profile is its resampled pdf (see
                    // `material_pdf_is_the_channel_resampled` for the measured error).
                    assert!(
                        (p - p_opt).abs() <= RESAMPLED * p_opt,
                        "{name} profile {p} {p_opt}"
                    );
                    assert!((m.cdf(r)[c] - t.cdf(a, r_opt)).abs() < 1e-5);
                }
                let rm = m.r_max()[c] * s;
                assert!((rm - t.r_max(a, 0.999)).abs() <= 1e-6 * rm);
            }
        }
    }
}

#[test]
fn channel_selection_reuses_the_random_number() {
    let m = skin(tables()[0].1);
    for i in 0..3000 {
        let u = i as f32 / 3000.0;
        let (c, r) = m.sample_radius(u);
        let expect_c = ((u * 3.0) as usize).min(2);
        assert_eq!(c, expect_c, "u={u}");
        assert_eq!(r, m.sample(c, u * 3.0 - c as f32), "u={u}");
    }
    assert_eq!(Material::select_channel(1.0), (2, 1.0));
}

#[test]
fn sample_radius_pdf_is_the_sample_and_its_mixture_density() {
    // The RGB step from one lookup: the channel and radius bit for bit `sample_radius`'s, the
    // density the one-sample MIS density at that radius, the mean of the three channels' pdfs,
    // against the table's own channels (not the material's interval tables), at random albedos
    // and σ't up to 100× apart per channel, u dense near both ends.
    let mut rng = Rng::new(31);
    for (name, t) in tables() {
        let (mut worst, mut worst_vs_lookup) = (0.0f32, 0.0f32);
        for k in 0..60 {
            let (a3, s3) = random_channels(&mut rng, k < 30);
            let m = Material::from_albedo(t, Vec3::from_array(a3), Vec3::from_array(s3), 1.33);
            let ch = a3.map(|a| t.channel(a).unwrap());
            let density = |r: f32| (0..3).map(|c| s3[c] * ch[c].pdf(r * s3[c])).sum::<f32>() / 3.0;
            let mut steps = Vec::new();
            for i in 0..=3000 {
                let v = i as f32 / 3000.0;
                for u in [
                    v,
                    v * v * v * 1e-3,
                    1.0 - 1e-5 * v,
                    (2.0 + v) / 3.0 - 1e-6 * v,
                ] {
                    let (c, r, pdf) = m.sample_radius_pdf(u);
                    assert_eq!((c, r.to_bits()), {
                        let (c, r) = m.sample_radius(u);
                        (c, r.to_bits())
                    });
                    assert!(pdf.is_finite() && pdf >= 0.0, "{name} u={u}: {pdf}");
                    steps.push((u, r, pdf, density(r), m.pdf_radius(r)));
                }
            }
            let peak = steps.iter().fold(0.0f32, |p, s| p.max(s.3));
            for &(u, r, pdf, want, lookup) in &steps {
                if want >= 1e-3 * peak {
                    worst = worst.max((pdf - want).abs() / want);
                    worst_vs_lookup = worst_vs_lookup.max((pdf - lookup).abs() / lookup);
                }
                assert!(
                    (pdf - want).abs() <= RESAMPLED * want.max(1e-3 * peak) || want < 1e-6 * peak,
                    "{name} α'={a3:?} σ't={s3:?} u={u} r={r}: {pdf} vs {want}"
                );
            }
        }
        eprintln!(
            "{name}: sample_radius_pdf's density vs the channels' mean {worst:.2e}, vs pdf_radius {worst_vs_lookup:.2e} (where ≥ 1e-3 of the peak)"
        );
    }
}

#[test]
fn mis_radius_estimator_recovers_each_channel_energy() {
    // E[2πr R_c(r) / pdf_radius(r)] = ρ_eff,c when r ~ sample_radius: checks that pdf_radius is
    // the density of sample_radius (one-sample MIS across channels).
    for (name, t) in tables() {
        let m = skin(t);
        let mut rng = Rng::new(7);
        let n = 400_000;
        let mut sum = [0.0f64; 3];
        let mut sq = [0.0f64; 3];
        for _ in 0..n {
            let u = rng.next();
            let (_, r) = m.sample_radius(u);
            assert!(
                m.pdf_radius(r) > 0.0,
                "{name}: u={u} r={r} {:?}",
                m.sample_radius(u)
            );
            let f = m.profile(r) * (2.0 * std::f32::consts::PI * r) / m.pdf_radius(r);
            for c in 0..3 {
                sum[c] += f64::from(f[c]);
                sq[c] += f64::from(f[c]).powi(2);
            }
        }
        for c in 0..3 {
            let mean = sum[c] / n as f64;
            let se = ((sq[c] / n as f64 - mean * mean) / n as f64).sqrt();
            let want = f64::from(m.rho_eff()[c]);
            assert!(
                (mean - want).abs() < 4.0 * se + 1e-3 * want,
                "{name} channel {c}: {mean} ± {se} vs {want}"
            );
        }
    }
}

fn identity_frame() -> Frame {
    Frame {
        tangent: Vec3::X,
        bitangent: Vec3::Y,
        normal: Vec3::Z,
    }
}

/// ∫ probe_pdf over the plane through the origin with unit normal `m` (polar quadrature).
fn plane_integral(mat: &Material<'_>, frame: &Frame, m: Vec3) -> f64 {
    let e1 = m.any_orthonormal_vector();
    let e2 = m.cross(e1);
    // The plane point whose projection reaches r_max on the most oblique axis is r_max/|m·a|
    // away.
    let tilt = m
        .abs()
        .to_array()
        .into_iter()
        .filter(|&c| c > 1e-6)
        .fold(1.0f32, f32::min);
    let r_hi = f64::from(mat.r_max().max_element() / tilt) * 1.01;
    let n_theta = 192;
    let mut total = 0.0;
    for k in 0..n_theta {
        let th = (k as f64 + 0.5) / n_theta as f64 * std::f64::consts::TAU;
        let dir = (th.cos() as f32) * e1 + (th.sin() as f32) * e2;
        // ∫ pdf(ρ) ρ dρ in ln ρ: pdf · ρ².
        total += log_simpson(1e-6, r_hi, 4000, |rho| {
            f64::from(mat.probe_pdf(frame, dir * rho as f32, m)) * rho
        });
    }
    total * std::f64::consts::TAU / n_theta as f64
}

#[test]
fn probe_density_integrates_to_the_axis_probabilities_over_planes() {
    // A plane perpendicular to frame axis a is seen only through axis a (the others are
    // parallel to it): ∫ pdf dA = P(a). A plane oblique to all three is seen through every axis,
    // each projecting the plane onto its disk one to one: ∫ pdf dA = 1.
    let frame = identity_frame();
    for (name, t) in tables() {
        let mat = skin(t);
        for (m, want) in [
            (Vec3::Z, axis_probability(2)),
            (Vec3::X, axis_probability(0)),
            (Vec3::Y, axis_probability(1)),
            (Vec3::new(1.0, 2.0, 3.0).normalize(), 1.0),
            (Vec3::new(-0.3, 0.9, -0.2).normalize(), 1.0),
        ] {
            let got = plane_integral(&mat, &frame, m);
            assert!(
                (got - f64::from(want)).abs() < 2e-3,
                "{name} plane {m}: ∫pdf = {got}, want {want}"
            );
        }
    }
}

#[test]
fn probe_pdf_is_the_density_of_the_probe_hits() {
    // Sample probes, intersect with a tilted plane through the exit point, and estimate the
    // area of a disk and of an annulus on the plane as Σ 1/pdf: only right if probe_pdf is the
    // density of sample_probe's hits (axis choice, channel reuse, radius, angle, projection).
    for (name, t) in tables() {
        let mat = skin(t);
        let frame = Frame::from_normal(Vec3::new(0.2, -0.1, 1.0));
        let m = Vec3::new(0.5, 0.4, 0.77).normalize();
        let scale = mat.r_max().min_element();
        let regions = [(0.0, 0.3 * scale), (0.3 * scale, 0.9 * scale)];
        let mut rng = Rng::new(42);
        let n = 600_000;
        let mut sum = [0.0f64; 2];
        let mut sq = [0.0f64; 2];
        for _ in 0..n {
            let probe = mat.sample_probe(
                &frame,
                Vec3::ZERO,
                rng.next(),
                Vec2::new(rng.next(), rng.next()),
            );
            let denom = probe.direction.dot(m);
            if denom.abs() < 1e-12 {
                continue;
            }
            let tt = -probe.origin.dot(m) / denom;
            if !(0.0..=probe.length).contains(&tt) {
                continue;
            }
            let hit = probe.origin + tt * probe.direction;
            let rho = hit.length();
            let pdf = f64::from(mat.probe_pdf(&frame, hit, m));
            for (k, (lo, hi)) in regions.iter().enumerate() {
                if rho >= *lo && rho < *hi {
                    sum[k] += 1.0 / pdf;
                    sq[k] += 1.0 / (pdf * pdf);
                }
            }
        }
        for (k, (lo, hi)) in regions.iter().enumerate() {
            let mean = sum[k] / n as f64;
            let se = ((sq[k] / n as f64 - mean * mean) / n as f64).sqrt();
            let area = std::f64::consts::PI * f64::from(hi * hi - lo * lo);
            assert!(
                (mean - area).abs() < 4.0 * se + 2e-3 * area,
                "{name} region {k}: {mean} ± {se} vs {area}"
            );
        }
    }
}

#[test]
fn probe_segments_are_chords_of_the_r_max_sphere() {
    let mat = skin(tables()[1].1);
    let frame = Frame::from_normal(Vec3::new(1.0, 1.0, 1.0));
    let p = Vec3::new(3.0, -2.0, 0.5);
    let mut rng = Rng::new(3);
    for _ in 0..10_000 {
        let probe = mat.sample_probe(&frame, p, rng.next(), Vec2::new(rng.next(), rng.next()));
        let r_max = mat.r_max()[probe.channel];
        let (a, b) = (
            probe.origin - p,
            probe.origin + probe.length * probe.direction - p,
        );
        assert!((a.length() - r_max).abs() < 1e-4 * r_max);
        assert!((b.length() - r_max).abs() < 1e-4 * r_max);
        assert!((probe.direction - frame.axis(probe.axis)).length() < 1e-6);
        assert!(probe.radius < r_max && probe.radius >= 0.0);
        // The chord's midpoint lies on the disk at the sampled radius.
        let mid = probe.origin + 0.5 * probe.length * probe.direction - p;
        assert!((mid.length() - probe.radius).abs() < 1e-4 * r_max);
        assert!(mid.dot(probe.direction).abs() < 1e-4 * r_max);
    }
}

#[test]
fn axis_selection_matches_its_probabilities() {
    let n = 100_000;
    let mut count = [0usize; 3];
    for i in 0..n {
        let (a, u) = select_axis((i as f32 + 0.5) / n as f32);
        assert!((0.0..=1.0).contains(&u));
        count[a] += 1;
    }
    for (a, &k) in count.iter().enumerate() {
        let p = k as f32 / n as f32;
        assert!((p - axis_probability(a)).abs() < 1e-4, "axis {a}: {p}");
    }
}

#[test]
fn colour_in_is_colour_out() {
    // colour → coefficients (the table's own inversion) → ρ_eff, within the table's inversion
    // and ρ_eff errors (2e-4 each on the default tables).
    for (name, t) in tables() {
        // PBD's ρ_eff(1) exceeds 1 (the model does not conserve energy); colours stop at 1.
        let top = t.rho_eff(1.0).min(1.0);
        for i in 0..40 {
            let rho = 0.01 + (top - 0.02) * i as f32 / 39.0;
            let colour = Vec3::new(rho, 0.5 * rho, (rho * 1.7).min(top * 0.999));
            let m = Material::from_color(t, colour, Vec3::new(1.0, 0.5, 2.0), 1.33);
            let back = m.rho_eff();
            assert!(
                (back - colour).abs().max_element() < 4e-4,
                "{name}: {colour} → {back}"
            );
            assert!(
                (m.sigma_t_prime() - Vec3::new(1.0, 2.0, 0.5))
                    .abs()
                    .max_element()
                    < 1e-6
            );
        }
    }
}

#[test]
fn presets_round_trip_through_their_colour() {
    // preset → ρ_eff (its colour) → from_color with the preset's mean free path → the same
    // colour and the same coefficients. The albedo comes back to the inversion's accuracy, so
    // σ's is tight; σa = (1 − α')σ't is a small difference near α' = 1 and is checked through
    // the colour it produces instead.
    let t = Table::from_bytes(DIPOLE_13).unwrap();
    for p in &PRESETS {
        let m = Material::from_preset(t, p);
        let st = Vec3::from_array(p.sigma_t_prime());
        assert!((m.sigma_t_prime() - st).abs().max_element() <= 1e-6 * st.max_element());
        assert!(
            (m.albedo() - Vec3::from_array(p.albedo()))
                .abs()
                .max_element()
                < 1e-6
        );
        assert_eq!(m.eta(), p.eta);
        let colour = m.rho_eff();
        let again = Material::from_color(t, colour, Vec3::ONE / st, p.eta);
        assert!(
            (again.rho_eff() - colour).abs().max_element() < 4e-4,
            "{}: {} vs {}",
            p.name,
            again.rho_eff(),
            colour
        );
        let ss = Vec3::from_array(p.sigma_s_prime);
        assert!(
            ((again.sigma_s_prime() - ss) / ss).abs().max_element() < 2e-3,
            "{}: σ's {} vs {ss}",
            p.name,
            again.sigma_s_prime()
        );
    }
}

#[test]
fn length_scale_moves_radii_not_colour() {
    let t = tables()[0].1;
    let mm = skin(t);
    let m = mm.with_length_scale(1e-3); // mm → m
    assert!((m.r_max() - mm.r_max() * 1e-3).abs().max_element() < 1e-6 * mm.r_max().max_element());
    assert_eq!(m.rho_eff(), mm.rho_eff());
    assert_eq!(
        mm.with_length_scale(f32::NAN).sigma_t_prime(),
        mm.sigma_t_prime()
    );
}

/// ∫₀^{r_max} f(r) p_c(r) dr / ∫₀^{r_max} p_c(r) dr by quadrature of the table pdf.
fn truncated_mean(m: &Material<'_>, c: usize, f: impl Fn(f64) -> f64) -> f64 {
    let hi = f64::from(m.r_max()[c]) * (1.0 - 1e-7);
    let num = log_simpson(1e-7, hi, 20_000, |r| f(r) * f64::from(m.pdf(r as f32)[c]));
    let den = log_simpson(1e-7, hi, 20_000, |r| f64::from(m.pdf(r as f32)[c]));
    num / den
}

#[test]
fn kernel_taps_integrate_smooth_functions() {
    for (name, t) in tables() {
        let m = skin(t);
        let mut errors = Vec::new();
        for n in [12usize, 48, 192] {
            let mut taps = vec![KernelTap::default(); n];
            m.kernel_taps(&mut taps);
            let total: Vec3 = taps.iter().map(|t| t.weight).sum();
            assert!(
                (total - Vec3::ONE).abs().max_element() < 1e-5,
                "{name} n={n}"
            );
            assert!(taps.iter().all(|t| t.weight.min_element() >= 0.0));
            let mut worst = 0.0f64;
            for c in 0..3 {
                let ell = f64::from(m.r_max()[c]) / 6.0;
                let f = |r: f64| (-r / ell).exp() * (1.0 + (r / ell).sin());
                let got: f64 = taps
                    .iter()
                    .map(|t| f64::from(t.weight[c]) * f(f64::from(t.radius)))
                    .sum();
                let want = truncated_mean(&m, c, f);
                worst = worst.max((got - want).abs() / want);
            }
            errors.push(worst);
        }
        // Converges, and 48 taps are within 1 %.
        assert!(errors[1] < 1e-2, "{name}: {errors:?}");
        assert!(errors[2] < errors[0] / 4.0, "{name}: {errors:?}");
        let mut empty: [KernelTap; 0] = [];
        m.kernel_taps(&mut empty);
    }
}

#[test]
fn openpbr_parameters_round_trip() {
    // OpenPBR's subsurface: colour = the multiple-scattering albedo (ρ_eff), radius × scale =
    // the mean free path 1/σt of the unreduced extinction, g the phase function's anisotropy.
    // The material must show the colour back, and its σa + σs (σs = σ's/(1 − g)) must be 1/ℓ.
    for (name, t) in tables() {
        for &g in &[0.0f32, 0.3, 0.8, 0.9, -0.5] {
            for color in [
                Vec3::new(0.8, 0.5, 0.3),
                Vec3::new(0.95, 0.9, 0.7),
                Vec3::new(0.2, 0.05, 0.01),
            ] {
                let (radius, scale) = (2.5f32, Vec3::new(1.0, 0.5, 0.25));
                let m = Material::from_openpbr(t, color, radius, scale, g, 1.33);
                let rho = m.rho_eff();
                assert!(
                    (rho - color).abs().max_element() < 2e-4,
                    "{name} g={g}: ρ_eff {rho} vs colour {color}"
                );
                let sigma_t = m.sigma_a() + m.sigma_s_prime() / (1.0 - g);
                let want = Vec3::ONE / (scale * radius);
                let rel = ((sigma_t - want) / want).abs().max_element();
                assert!(
                    rel < 1e-5,
                    "{name} g={g} {color}: σt {sigma_t} vs 1/ℓ {want}"
                );
                if g == 0.0 {
                    let c = Material::from_color(t, color, scale * radius, 1.33);
                    assert_eq!(c.sigma_t_prime(), m.sigma_t_prime());
                    assert_eq!(c.albedo(), m.albedo());
                }
            }
        }
    }
}
