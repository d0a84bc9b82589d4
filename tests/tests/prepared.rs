//! `PreparedTable` answers as its `Table` does, on every default table.
//!
//! The prepared form stores the grids' Catmull-Rom interpolation as bicubic patches, the
//! albedo's row values and the radial warp as cubic fits on the bits of 1 − α' (or α') and of
//! r, and the u position on the bits of u (fits of the exact f64 functions), so it rounds
//! differently and places positions within the fits' error (≤ 1e-6 of a node). The bounds
//! below are a small fraction of the tables' accuracy targets (tests/src/lib.rs: 2e-3 relative
//! on the profile and pdf, 3e-4 on the sample's u, 2e-4 on ρ_eff and the albedo round trip),
//! so every accuracy line measured on the `Table` holds for the `PreparedTable` too. Measured
//! worst over the nine tables (`cargo test --release -p bssrdf-tests --test prepared --
//! --nocapture`): pdf 1.6e-5 and profile 1.7e-5 relative (in the far tail, where values are
//! sums of cancelling terms), cdf 7.8e-7, ρ_eff 3.6e-7, r_max 2.5e-6, the albedo inversion 7.2e-7 (its
//! absorption fraction 3.4e-5 relative next to ρ_eff(1), where √(1 − α') is a small difference
//! of interpolated values), and every sampled radius within 4e-6 of the table's.

use bssrdf_runtime::{Albedo, PreparedTable, Table};
use bssrdf_tests::{DEFAULT_TABLES, MONTE_CARLO_TABLE, read_table, rng::Rng};

/// Worst of one comparison and where it occurred.
#[derive(Default)]
struct Worst {
    value: f64,
    at: String,
}

impl Worst {
    fn see(&mut self, d: f64, at: impl FnOnce() -> String) {
        if !(d <= self.value) {
            self.value = d;
            self.at = at();
        }
    }
}

/// Albedos: f32 α' spread towards 1, absorption fractions down to 1e-12, and the edges.
fn albedos(rng: &mut Rng, n: usize) -> Vec<Albedo> {
    let mut out: Vec<Albedo> = (0..n)
        .map(|i| {
            let x = rng.unit();
            if i % 2 == 0 {
                Albedo::new(1.0 - (x * x * x) as f32)
            } else {
                Albedo::from_absorption(10f64.powf(-12.0 * x) as f32)
            }
        })
        .collect();
    out.extend(
        [
            0.0f32,
            1.0,
            0.5,
            0.9999,
            1.0 - f32::EPSILON,
            f32::NAN,
            -1.0,
            2.0,
        ]
        .map(Albedo::new),
    );
    out.extend([1e-30f32, 1e-12, 1e-7, f32::MIN_POSITIVE, 1e-40].map(Albedo::from_absorption));
    out
}

/// Random numbers: uniform, log-spaced towards 0 and towards 1, and the edges.
fn unit_numbers(rng: &mut Rng, n: usize) -> Vec<f32> {
    let mut out: Vec<f32> = (0..n)
        .map(|i| {
            let x = rng.unit();
            match i % 3 {
                0 => x as f32,
                1 => 10f64.powf(-20.0 * x) as f32,
                _ => (1.0 - 10f64.powf(-7.5 * x)) as f32,
            }
        })
        .collect();
    out.extend([
        0.0,
        1.0,
        0.5,
        0.999,
        1.0 - f32::EPSILON / 2.0,
        1e-45,
        f32::NAN,
        -0.5,
        1.5,
        f32::INFINITY,
        f32::NEG_INFINITY,
    ]);
    out
}

#[test]
fn prepared_answers_as_the_table() {
    let mut names: Vec<&str> = DEFAULT_TABLES.to_vec();
    names.push(MONTE_CARLO_TABLE);
    let mut rng = Rng(0x5eed_0f7a_b1e5);
    for name in names {
        let bytes = read_table(name);
        let t = Table::from_bytes(&bytes).unwrap();
        let mut storage = vec![[0.0f32; 4]; PreparedTable::storage_len(&t)];
        let p = t.prepare(&mut storage).unwrap();
        let (mut sample, mut pdf, mut profile, mut cdf): (Worst, Worst, Worst, Worst) =
            Default::default();
        let (mut rho, mut r_max, mut inv, mut inv_abs): (Worst, Worst, Worst, Worst) =
            Default::default();
        let mut r_end_rel = Worst::default();
        let mut answers = 0usize;
        for a in albedos(&mut rng, 400) {
            let r_end = t.r_end(a);
            rho.see(f64::from((p.rho_eff(a) - t.rho_eff(a)).abs()), || {
                format!("{a:?}")
            });
            let (rp, rt) = (p.r_max(a, 0.999), t.r_max(a, 0.999));
            r_max.see(f64::from((rp / rt - 1.0).abs()), || format!("{a:?}"));
            r_end_rel.see(f64::from((p.r_end(a) / r_end - 1.0).abs()), || {
                format!("{a:?}")
            });
            // The peak of the radial density, for the "≥ 1e-6 of the peak" range below.
            let peak = (0..=600)
                .map(|k| t.pdf(a, r_end * 10f32.powf(-6.0 * k as f32 / 600.0)))
                .fold(0.0f32, f32::max);
            for u in unit_numbers(&mut rng, 120) {
                let (rp, rt) = (p.sample(a, u), t.sample(a, u));
                assert!(
                    rp.is_finite() && (0.0..=p.r_end(a)).contains(&rp),
                    "{name} {a:?} u={u}"
                );
                // In the table's own terms: how far apart the two radii are in cdf.
                let d = f64::from((t.cdf(a, rp) - t.cdf(a, rt)).abs());
                // Radii this close are the same answer (r_end itself may differ by 2e-6, and
                // at α' → 1 the cdf jumps there by the lumped tail, ~3e-4).
                let same = (rp - rt).abs() <= 4e-6 * rt;
                sample.see(if same { 0.0 } else { d }, || {
                    format!("{a:?} u={u}: {rp} vs {rt}")
                });
                answers += 1;
            }
            let mut radii: Vec<f32> = (0..160).map(|_| rng.unit() as f32 * 1.2 * r_end).collect();
            radii.extend((0..40).map(|_| 10f64.powf(-6.0 * rng.unit()) as f32 * r_end));
            radii.extend([0.0, -1.0, r_end, f32::NAN, f32::INFINITY, 1e-30, 1e-7]);
            for r in radii {
                let (pp, pt) = (p.pdf(a, r), t.pdf(a, r));
                assert!(pp.is_finite() && pp >= 0.0, "{name} {a:?} r={r}: pdf {pp}");
                if pt >= 1e-6 * peak {
                    let d = f64::from((pp / pt - 1.0).abs());
                    pdf.see(d, || format!("{a:?} r={r}: {pp} vs {pt}"));
                } else {
                    // Below the accuracy suite's range: no more than that floor apart.
                    assert!(pp <= 2e-6 * peak, "{name} {a:?} r={r}: {pp} vs {pt}");
                }
                let (fp, ft) = (p.profile(a, r), t.profile(a, r));
                assert!(
                    fp.is_finite() && fp >= 0.0,
                    "{name} {a:?} r={r}: profile {fp}"
                );
                if ft > 0.0 && pt >= 1e-6 * peak {
                    profile.see(f64::from((fp / ft - 1.0).abs()), || format!("{a:?} r={r}"));
                }
                // Not between the two r_end (≤ 2e-6 apart), where the cdf jumps to 1.
                if !((r / r_end - 1.0).abs() < 4e-6) {
                    let (cp, ct) = (p.cdf(a, r), t.cdf(a, r));
                    cdf.see(f64::from((cp - ct).abs()), || format!("{a:?} r={r}"));
                }
                answers += 3;
            }
        }
        // Uniform in ρ, then uniform in σ = √(ρ/ρ_max) (the nodes' spacing), so that every
        // interval of the inverse is visited, the first ones (ρ ≲ 1e-4 ρ_max) included.
        let rho_max = t.header().rho_max;
        let cubic_inverse = usize::from(t.header().n_rho) <= bssrdf_runtime::ROW_CAP;
        for k in 0..=8001 {
            let rho_in = if k <= 4000 {
                k as f32 / 4000.0 * 1.05 * t.rho_eff(1.0f32)
            } else {
                let sigma = (k - 4001) as f32 / 4000.0;
                sigma * sigma * rho_max
            };
            let (ap, at) = (p.albedo_for_rho_eff(rho_in), t.albedo_for_rho_eff(rho_in));
            // Both hold the nodes' interval cubics (end ghosts folded in) and evaluate them the
            // same way, so they agree to the bit (N_ρ ≤ ROW_CAP: every default table).
            if cubic_inverse {
                assert_eq!(
                    ap.absorption().to_bits(),
                    at.absorption().to_bits(),
                    "{name}: ρ = {rho_in}"
                );
            }
            inv.see(f64::from((ap.albedo() - at.albedo()).abs()), || {
                format!("ρ={rho_in}")
            });
            if at.absorption() > 0.0 {
                let d = f64::from((ap.absorption() / at.absorption() - 1.0).abs());
                inv_abs.see(d, || format!("ρ={rho_in}"));
            }
        }
        for rho_in in [f32::NAN, -1.0, 0.0, 5.0, f32::INFINITY] {
            assert_eq!(p.albedo_for_rho_eff(rho_in), t.albedo_for_rho_eff(rho_in));
        }
        let lines = [
            ("sample: |cdf(r_prepared) − cdf(r_table)|", &sample, 1e-5),
            ("pdf where ≥ 1e-6 peak (rel)", &pdf, 3e-5),
            ("profile where pdf ≥ 1e-6 peak (rel)", &profile, 3e-5),
            ("cdf (abs)", &cdf, 2e-6),
            ("rho_eff (abs)", &rho, 1e-6),
            ("r_max(0.999) (rel)", &r_max, 4e-6),
            ("r_end (rel)", &r_end_rel, 4e-6),
            ("albedo_from_rho_eff (abs)", &inv, 2e-6),
            ("albedo_for_rho_eff absorption (rel)", &inv_abs, 1e-4),
        ];
        eprintln!("{name}: {answers} answers");
        for (line, w, _) in &lines {
            eprintln!("{name}: {line:44} {:.3e} ({})", w.value, w.at);
        }
        for (line, w, bound) in lines {
            assert!(
                w.value <= bound,
                "{name}: {line} {:.3e} > {bound:e} at {}",
                w.value,
                w.at
            );
        }
    }
}

#[test]
fn prepare_needs_its_storage() {
    let bytes = read_table("pbd-eta1.33.bssrdf");
    let t = Table::from_bytes(&bytes).unwrap();
    let need = PreparedTable::storage_len(&t);
    let mut short = vec![[0.0f32; 4]; need - 1];
    let e = t.prepare(&mut short).unwrap_err();
    assert_eq!((e.needed, e.found), (need, need - 1));
    assert!(e.to_string().contains(&need.to_string()));
    let mut long = vec![[7.0f32; 4]; need + 3];
    assert!(t.prepare(&mut long).is_ok());
    assert_eq!(
        long[need], [7.0; 4],
        "storage beyond storage_len is left as is"
    );
}

#[test]
fn sample_many_is_the_scalar_sample() {
    // One albedo's rows blended once, then every u: the same arithmetic as `sample`, so the
    // same bits, at every albedo edge and for every kind of u.
    let mut rng = Rng(0x51_1ce5);
    for name in DEFAULT_TABLES {
        let bytes = read_table(name);
        let t = Table::from_bytes(&bytes).unwrap();
        let mut storage = vec![[0.0f32; 4]; PreparedTable::storage_len(&t)];
        let p = t.prepare(&mut storage).unwrap();
        for a in albedos(&mut rng, 20) {
            let u = unit_numbers(&mut rng, 600);
            let mut out = vec![-1.0f32; u.len() + 2];
            p.sample_many(a, &u, &mut out);
            for (i, &ui) in u.iter().enumerate() {
                assert_eq!(
                    out[i].to_bits(),
                    p.sample(a, ui).to_bits(),
                    "{name} {a:?} u={ui}"
                );
            }
            assert_eq!(
                out[u.len()..],
                [-1.0, -1.0],
                "beyond the inputs, out is untouched"
            );
        }
    }
}
