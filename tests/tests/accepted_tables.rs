//! The runtime's totality promise for **any** table the loader accepts (issue 14 §1): tables
//! generated structurally — random legal header fields, random row records, grids random
//! within their bounds (monotone where the format requires it), not smooth, not physical —
//! written with the runtime's own `write_table`, then queried at random and special f32
//! inputs (the table, every eighth table also prepared as a `PreparedTable`). Every answer
//! must be finite and in its documented range.
//!
//! `ACCEPTED_TABLES=N cargo test --release -p bssrdf-tests --test accepted_tables -- --nocapture`
//! runs N accepted tables (default 2000 in CI, ≈ 5 s with the prepared ones; 4000 gave 20.3M answers, 0 out of range)
//! and prints the counts. This is the repository's fuzz target for the loader and the queries.

use bssrdf_runtime::axis::{AlbedoAxis, RadiusWarp};
use bssrdf_runtime::format::{Header, ModelKind, ROW_FIELDS, Sections, write_table};
use bssrdf_runtime::glam::{Vec2, Vec3};
use bssrdf_runtime::{Albedo, Frame, KernelTap, Material, Precision, PreparedTable, Table};
use bssrdf_tests::rng::Rng;

fn random_table(rng: &mut Rng) -> Vec<u8> {
    let precision = rng.pick(&[Precision::F16, Precision::F32]);
    let r0 = rng.edgy(1e-6, 1e3, true) as f32;
    let h = Header {
        model: rng.pick(&[
            ModelKind::Dipole,
            ModelKind::BetterDipole,
            ModelKind::PhotonBeam,
            ModelKind::Burley,
            ModelKind::MonteCarlo,
        ]),
        variant: (rng.next() % 4) as u8,
        precision,
        eta: rng.edgy(0.01, 100.0, true) as f32,
        g: rng.edgy(-0.9999, 0.9999, false) as f32,
        origin_order: (rng.next() % 2) as u8,
        n_albedo: rng.pick(&[4u16, 5, 7, 16, 33]),
        n_radius: rng.pick(&[4u16, 6, 17, 80, 130]),
        n_u: rng.pick(&[4u16, 5, 19, 72, 129]),
        // 129 and 300: above ROW_CAP, where the ρ_eff inverse reads its nodes in place.
        n_rho: rng.pick(&[4u16, 9, 128, 129, 300]),
        albedo_axis: AlbedoAxis {
            d: rng.edgy(1.0, 1e9, true) as f32,
            k: rng.edgy(0.0, 1e3, false) as f32,
            b: if rng.next().is_multiple_of(3) {
                0.0
            } else {
                rng.edgy(1e-3, 1e9, true) as f32
            },
        },
        radius_warp: RadiusWarp {
            r0,
            k: rng.edgy(0.0, 1e3, false) as f32,
        },
        origin_scale: rng.edgy(f64::from(r0), f64::from(1e3f32.min(1e4 * r0)), true) as f32,
        rho_max: rng.edgy(1e-6, 4.0, true) as f32,
        tail_factor: rng.edgy(1.0, 1e3, true) as f32,
        tau_top: rng.edgy(0.1, 120.0, true) as f32,
    };
    let (na, nr, nu, nrho) = (
        usize::from(h.n_albedo),
        usize::from(h.n_radius),
        usize::from(h.n_u),
        usize::from(h.n_rho),
    );
    let grid_max = match precision {
        Precision::F16 => 65504.0,
        Precision::F32 => 1e6,
    };
    let mut rows = Vec::with_capacity(na * ROW_FIELDS);
    for _ in 0..na {
        rows.push(rng.edgy(-10.0, 20.0, false));
        rows.push(rng.edgy(1e-30, 80.0, true));
        rows.push(rng.edgy(0.0, 4.0, false));
        rows.push(rng.edgy(0.0, 1e30, false));
        rows.push(rng.edgy(1e-30, 1e4, true));
    }
    let mut inverse_albedo: Vec<f64> = (0..nrho).map(|_| rng.unit()).collect();
    inverse_albedo.sort_by(|a, b| b.total_cmp(a));
    let mut profile = Vec::with_capacity(na * nr);
    let mut forward = Vec::with_capacity(na * nr);
    let mut inverse = Vec::with_capacity(na * nu);
    for _ in 0..na {
        for _ in 0..nr {
            profile.push(match rng.next() % 4 {
                0 => 0.0,
                1 => grid_max,
                _ => rng.log(1e-30, grid_max),
            });
        }
        let mut t: Vec<f64> = (0..nr).map(|_| rng.edgy(0.0, 80.0, false)).collect();
        t.sort_by(f64::total_cmp);
        forward.extend(t);
        let mut y: Vec<f64> = (0..nu).map(|_| rng.edgy(0.0, 32768.0, false)).collect();
        y.sort_by(f64::total_cmp);
        for (j, y) in y.into_iter().enumerate() {
            let nu_j = j as f64 / (nu - 1) as f64;
            inverse.push(if h.origin_order == 1 {
                y
            } else if j == 0 {
                rng.edgy(0.0, 32768.0 * ((nu - 1) * (nu - 1)) as f64, false)
            } else {
                y / (nu_j * nu_j)
            });
        }
    }
    write_table(
        &h,
        &Sections {
            rows: &rows,
            inverse_albedo: &inverse_albedo,
            profile: &profile,
            forward: &forward,
            inverse: &inverse,
        },
    )
}

fn random_f32(rng: &mut Rng) -> f32 {
    const SPECIAL: [f32; 12] = [
        0.0,
        -0.0,
        1.0,
        -1.0,
        f32::NAN,
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::MAX,
        f32::MIN_POSITIVE,
        1e-45,
        0.999_999_94,
        0.5,
    ];
    match rng.next() % 4 {
        0 => rng.pick(&SPECIAL),
        1 => rng.unit() as f32,
        2 => 1.0 - rng.log(1e-12, 1.0) as f32,
        _ => {
            (rng.log(1e-40, 1e38)
                * if rng.next().is_multiple_of(5) {
                    -1.0
                } else {
                    1.0
                }) as f32
        }
    }
}

fn check(
    t: &Table<'_>,
    rng: &mut Rng,
    queries: usize,
    prepare: Option<u64>,
) -> Result<usize, String> {
    let mut n = 0;
    let bad = |what: &str, a: Albedo, x: f32, v: f32| format!("{what}({a:?}, {x:e}) = {v}");
    for _ in 0..queries {
        let a = if rng.next().is_multiple_of(3) {
            Albedo::from_absorption(random_f32(rng))
        } else {
            Albedo::new(random_f32(rng))
        };
        let (r, u) = (random_f32(rng), random_f32(rng));
        let r_end = t.r_end(a);
        let checks = [
            ("pdf", t.pdf(a, r), r, 0.0, f32::MAX),
            ("profile", t.profile(a, r), r, 0.0, f32::MAX),
            ("cdf", t.cdf(a, r), r, 0.0, 1.0),
            ("sample", t.sample(a, u), u, 0.0, r_end),
            ("rho_eff", t.rho_eff(a), 0.0, 0.0, f32::MAX),
            ("r_max", t.r_max(a, 0.999), 0.999, 0.0, f32::MAX),
            ("r_max(q)", t.r_max(a, u), u, 0.0, r_end),
            ("r_end", r_end, 0.0, f32::MIN_POSITIVE, f32::MAX),
            ("albedo_from_rho_eff", t.albedo_from_rho_eff(r), r, 0.0, 1.0),
        ];
        for (what, v, x, lo, hi) in checks {
            if !(v >= lo && v <= hi) {
                return Err(bad(what, a, x, v));
            }
            n += 1;
        }
        if let Some(c) = t.channel(a) {
            for (what, v, x, hi) in [
                ("channel pdf", c.pdf(r), r, f32::MAX),
                ("channel cdf", c.cdf(r), r, 1.0),
                ("channel sample", c.sample(u), u, c.r_end()),
            ] {
                if !(v >= 0.0 && v <= hi) {
                    return Err(bad(what, a, x, v));
                }
                n += 1;
            }
        }
    }
    // The prepared table (for every eighth table: preparing costs ~10 ms; and when its storage
    // is modest), the same queries and ranges, and its slice sampler.
    if let Some(seed) = prepare.filter(|_| PreparedTable::storage_len(t) <= 1 << 21) {
        // Its own stream, so the table checks above see the same inputs as without it.
        let rng = &mut Rng(seed);
        let mut storage = vec![[0.0f32; 4]; PreparedTable::storage_len(t)];
        let p = t.prepare(&mut storage).map_err(|e| e.to_string())?;
        for _ in 0..queries {
            let a = if rng.next().is_multiple_of(3) {
                Albedo::from_absorption(random_f32(rng))
            } else {
                Albedo::new(random_f32(rng))
            };
            let (r, u) = (random_f32(rng), random_f32(rng));
            let r_end = p.r_end(a);
            let checks = [
                ("prepared pdf", p.pdf(a, r), r, 0.0, f32::MAX),
                ("prepared profile", p.profile(a, r), r, 0.0, f32::MAX),
                ("prepared cdf", p.cdf(a, r), r, 0.0, 1.0),
                ("prepared sample", p.sample(a, u), u, 0.0, r_end),
                ("prepared rho_eff", p.rho_eff(a), 0.0, 0.0, f32::MAX),
                ("prepared r_max", p.r_max(a, 0.999), 0.999, 0.0, f32::MAX),
                ("prepared r_max(q)", p.r_max(a, u), u, 0.0, r_end),
                ("prepared r_end", r_end, 0.0, f32::MIN_POSITIVE, f32::MAX),
                (
                    "prepared albedo_from_rho_eff",
                    p.albedo_from_rho_eff(r),
                    r,
                    0.0,
                    1.0,
                ),
            ];
            for (what, v, x, lo, hi) in checks {
                if !(v >= lo && v <= hi) {
                    return Err(bad(what, a, x, v));
                }
                n += 1;
            }
        }
        let us: Vec<f32> = (0..37).map(|_| random_f32(rng)).collect();
        let mut out = vec![0.0f32; us.len()];
        let a = Albedo::new(random_f32(rng));
        p.sample_many(a, &us, &mut out);
        let r_end = p.r_end(a);
        if let Some(v) = out.iter().find(|v| !(**v >= 0.0 && **v <= r_end)) {
            return Err(format!("prepared sample_many({a:?}) = {v} (r_end {r_end})"));
        }
        n += out.len();
    }
    // One material per table: its build and its queries.
    let m = Material::from_albedos(
        *t,
        [Albedo::ONE, Albedo::from_absorption(1e-9), Albedo::new(0.3)],
        Vec3::new(1e-10, 1.0, 1e10),
        1.33,
    );
    for _ in 0..queries / 4 {
        let (r, u) = (random_f32(rng), random_f32(rng));
        let (ch, radius) = m.sample_radius(u);
        let (ch_one, radius_one, pdf_one) = m.sample_radius_pdf(u);
        if (ch_one, radius_one.to_bits()) != (ch, radius.to_bits()) {
            return Err(format!(
                "material: sample_radius_pdf({u:e}) is not sample_radius's"
            ));
        }
        let vals = [
            m.pdf_radius(r),
            pdf_one,
            radius,
            m.sample(ch, u),
            m.pdf(r).max_element(),
            m.profile(r).max_element(),
            m.pdf_area(r).max_element(),
            m.r_max().max_element(),
        ];
        if let Some(v) = vals.iter().find(|v| !(v.is_finite() && **v >= 0.0)) {
            return Err(format!("material: {v} at r={r:e} u={u:e}"));
        }
        n += vals.len();
        // Probe rays and their pdf, from a frame at the origin.
        let frame = Frame::from_normal(Vec3::Z);
        let p = m.sample_probe(&frame, Vec3::ZERO, u, Vec2::new(random_f32(rng), u));
        let pdf = m.probe_pdf(&frame, p.origin + p.direction * (0.5 * p.length), Vec3::Z);
        let probe = [p.length, p.radius, pdf, m.disk_pdf(r).max_element()];
        let finite = p.origin.is_finite() && p.direction.is_finite();
        if !finite || probe.iter().any(|v| !(v.is_finite() && *v >= 0.0)) {
            return Err(format!("probe: {p:?}, pdf {pdf} at u={u:e}"));
        }
        n += probe.len() + 2;
    }
    // sample_many (the channel's 4-lane path) and kernel taps.
    let us: Vec<f32> = (0..37).map(|_| random_f32(rng)).collect();
    let mut out = vec![0.0f32; us.len()];
    let a = Albedo::new(random_f32(rng));
    t.sample_many(a, &us, &mut out);
    let r_end = t.r_end(a);
    if let Some(v) = out.iter().find(|v| !(**v >= 0.0 && **v <= r_end)) {
        return Err(format!("sample_many({a:?}) = {v} (r_end {r_end})"));
    }
    let mut taps = [KernelTap {
        radius: 0.0,
        weight: Vec3::ZERO,
    }; 9];
    m.kernel_taps(&mut taps);
    if let Some(k) = taps
        .iter()
        .find(|k| !(k.radius.is_finite() && k.radius >= 0.0 && k.weight.is_finite()))
    {
        return Err(format!("kernel tap {k:?}"));
    }
    Ok(n + out.len() + taps.len())
}

#[test]
fn every_accepted_table_answers_finite_values_in_range() {
    let want: usize = std::env::var("ACCEPTED_TABLES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(2000);
    let mut rng = Rng(0x0BAD_7AB1_E5EE_D001);
    let (mut generated, mut accepted, mut queries) = (0usize, 0usize, 0usize);
    let mut failures = Vec::new();
    while accepted < want && generated < 50 * want {
        generated += 1;
        let bytes = random_table(&mut rng);
        let Ok(t) = Table::from_bytes(&bytes) else {
            continue;
        };
        accepted += 1;
        let prepare = (accepted % 8 == 0).then_some(0x9E37_79B9_7F4A_7C15 ^ generated as u64);
        match check(&t, &mut rng, 400, prepare) {
            Ok(n) => queries += n,
            Err(e) => failures.push(format!("table {generated}: {e}")),
        }
    }
    eprintln!(
        "{generated} tables generated, {accepted} accepted, {queries} answers checked, {} failures",
        failures.len()
    );
    assert!(accepted >= want, "only {accepted} of {generated} accepted");
    assert!(
        failures.is_empty(),
        "{} of {accepted} accepted tables answered out of range, e.g.:\n{}",
        failures.len(),
        failures[..failures.len().min(12)].join("\n")
    );
}
