//! `Table::from_bytes` against corrupt, truncated and random input: always an error (or a
//! valid table), never a panic; and every query total on any f32.

use bssrdf_runtime::format::{HEADER_LEN, checksum};
use bssrdf_runtime::{FormatError, Table};
use bssrdf_tests::read_table;
use bssrdf_tests::rng::Rng;

fn reseal(b: &mut [u8]) {
    let c = checksum(b);
    b[88..96].copy_from_slice(&c.to_le_bytes());
}

const TABLE: &str = "dipole-eta1.33.bssrdf";

#[test]
fn every_flipped_byte_is_rejected() {
    let good = read_table(TABLE);
    assert!(Table::from_bytes(&good).is_ok());
    let mut b = good.clone();
    for i in 0..b.len() {
        for mask in [0x01u8, 0xff] {
            b[i] ^= mask;
            assert!(
                Table::from_bytes(&b).is_err(),
                "byte {i} ^ {mask:#x} accepted"
            );
            b[i] ^= mask;
        }
    }
}

#[test]
fn every_truncation_is_rejected() {
    let good = read_table(TABLE);
    for n in 0..good.len() {
        assert!(
            Table::from_bytes(&good[..n]).is_err(),
            "truncated to {n} accepted"
        );
    }
    let mut long = good.clone();
    long.push(0);
    assert!(matches!(
        Table::from_bytes(&long),
        Err(FormatError::BadLength { .. })
    ));
}

#[test]
fn random_buffers_are_rejected_without_panic() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let good = read_table(TABLE);
    for k in 0..100_000 {
        let len = rng.below(if k % 10 == 0 { good.len() + 64 } else { 512 });
        let mut b: Vec<u8> = (0..len).map(|_| rng.next() as u8).collect();
        if k % 2 == 0 && len >= 8 {
            b[..8].copy_from_slice(b"BSSRDFtb"); // get past the magic now and then
        }
        assert!(Table::from_bytes(&b).is_err());
    }
}

#[test]
fn resealed_corruptions_never_panic_and_survivors_answer_finitely() {
    // Random edits with a recomputed checksum reach the header-range and value checks.
    let mut rng = Rng(42);
    let good = read_table(TABLE);
    let mut accepted = 0;
    for _ in 0..20_000 {
        let mut b = good.clone();
        for _ in 0..1 + rng.below(4) {
            let i = rng.below(b.len());
            b[i] = rng.next() as u8;
        }
        reseal(&mut b);
        if let Ok(t) = Table::from_bytes(&b) {
            accepted += 1;
            for _ in 0..8 {
                let (a, r, u) = (rng.next() as u32, rng.next() as u32, rng.next() as u32);
                let (a, r, u) = (f32::from_bits(a), f32::from_bits(r), f32::from_bits(u));
                for v in [
                    t.profile(a, r),
                    t.pdf(a, r),
                    t.cdf(a, r),
                    t.sample(a, u),
                    t.rho_eff(a),
                    t.albedo_from_rho_eff(u),
                ] {
                    assert!(v.is_finite() && v >= 0.0, "{v}");
                }
            }
        }
    }
    // Payload edits that keep values finite and monotone are legitimately accepted.
    assert!(accepted > 0);
}

#[test]
fn specific_checks_report_what_failed() {
    let good = read_table(TABLE);
    let t = Table::from_bytes(&good).unwrap();
    let l = t.header().layout();
    let mut b = good.clone();
    b[0] = b'X';
    assert_eq!(Table::from_bytes(&b).unwrap_err(), FormatError::BadMagic);
    let mut b = good.clone();
    b[8] = 9;
    assert_eq!(
        Table::from_bytes(&b).unwrap_err(),
        FormatError::UnsupportedVersion { found: 9 }
    );
    let mut b = good.clone();
    b[l.profile + 10] ^= 0x40;
    assert!(matches!(
        Table::from_bytes(&b),
        Err(FormatError::ChecksumMismatch { .. })
    ));
    // NaN (f16 0x7e00) in the profile grid, checksum resealed.
    let mut b = good.clone();
    b[l.profile + 20..l.profile + 22].copy_from_slice(&0x7e00u16.to_le_bytes());
    reseal(&mut b);
    assert!(matches!(
        Table::from_bytes(&b),
        Err(FormatError::BadValue {
            section: "profile",
            ..
        })
    ));
    // A decreasing forward CDF.
    let mut b = good.clone();
    let at = l.forward + 2 * 30;
    b[at..at + 2].copy_from_slice(&half::f16::from_f32(0.0).to_le_bytes());
    reseal(&mut b);
    assert!(matches!(
        Table::from_bytes(&b),
        Err(FormatError::NotMonotone {
            section: "forward",
            ..
        })
    ));
    // Header fields.
    let mut b = good.clone();
    b[16..20].copy_from_slice(&f32::NAN.to_le_bytes());
    reseal(&mut b);
    assert_eq!(
        Table::from_bytes(&b).unwrap_err(),
        FormatError::BadHeaderField { field: "eta" }
    );
    assert!(format!("{}", FormatError::BadHeaderField { field: "eta" }).contains("eta"));
    assert!(HEADER_LEN == l.rows);
}

#[test]
fn any_alignment_reads_the_same() {
    let good = read_table(TABLE);
    let mut shifted = vec![0u8; good.len() + 3];
    shifted[3..].copy_from_slice(&good);
    let (a, b) = (
        Table::from_bytes(&good).unwrap(),
        Table::from_bytes(&shifted[3..]).unwrap(),
    );
    for (al, r) in [(0.5, 1.0), (0.99, 3.0), (0.9999, 20.0)] {
        assert_eq!(a.pdf(al, r).to_bits(), b.pdf(al, r).to_bits());
        assert_eq!(a.sample(al, 0.4).to_bits(), b.sample(al, 0.4).to_bits());
    }
}

#[test]
fn queries_are_total_on_special_values() {
    let good = read_table(TABLE);
    let t = Table::from_bytes(&good).unwrap();
    let specials = [
        f32::NAN,
        f32::INFINITY,
        f32::NEG_INFINITY,
        -1.0,
        -0.0,
        0.0,
        1e-45,
        0.5,
        1.0,
        2.0,
        1e30,
        f32::MAX,
    ];
    for &a in &specials {
        for &x in &specials {
            for v in [
                t.profile(a, x),
                t.pdf(a, x),
                t.cdf(a, x),
                t.sample(a, x),
                t.r_max(a, x),
                t.rho_eff(a),
                t.albedo_from_rho_eff(x),
            ] {
                assert!(v.is_finite() && v >= 0.0, "a={a} x={x}: {v}");
            }
        }
    }
    assert_eq!(t.pdf(0.5, -1.0), 0.0);
    assert_eq!(t.cdf(0.5, f32::INFINITY), 1.0);
    assert_eq!(t.albedo_from_rho_eff(f32::NAN), 0.0);
    assert_eq!(t.albedo_from_rho_eff(5.0), 1.0);
}

/// The minimal hostile tables of issue 14 §1: one legal-looking edit of a real table, checksum
/// recomputed. Each made a query answer inf or NaN before the loader bounded stored magnitudes;
/// each is now refused with a named error.
#[test]
fn extreme_but_finite_stored_values_are_rejected() {
    let f32_at = |b: &[u8], at: usize| f32::from_le_bytes([b[at], b[at + 1], b[at + 2], b[at + 3]]);
    let edit = |name: &str, at: fn(&Table<'_>) -> usize, value: f32| {
        let mut b = read_table(name);
        let at = at(&Table::from_bytes(&b).unwrap());
        b[at..at + 4].copy_from_slice(&value.to_le_bytes());
        reseal(&mut b);
        b
    };
    let rows = |t: &Table<'_>| t.header().layout().rows;
    let cases: [(&str, Vec<u8>); 4] = [
        // Row 0's ρ_eff/α' = 1e38: profile(1, 0) was inf.
        (
            "rho_eff/albedo 1e38",
            edit("burley.bssrdf", |t| t.header().layout().rows + 8, 1e38),
        ),
        // Row 0's ln r_end = −100 (with any k): k/r_end overflowed, pdf(1, 0) was NaN.
        ("ln r_end -100", edit("dipole-eta1.33.bssrdf", rows, -100.0)),
        // ln r_end = 79.999 (was legal, < 80): a material's r_max was inf.
        ("ln r_end 79.999", edit("burley.bssrdf", rows, 79.999)),
        // 1/w(r_end) = 1e30.
        (
            "1/w_end 1e30",
            edit(
                "dipole-eta1.33.bssrdf",
                |t| t.header().layout().rows + 16,
                1e30,
            ),
        ),
    ];
    for (what, b) in &cases {
        match Table::from_bytes(b) {
            Err(FormatError::BadValue { section, .. }) => assert_eq!(section, "rows", "{what}"),
            other => panic!("{what}: {other:?}"),
        }
    }
    // The originals are what was edited (the offsets above are the right fields).
    let good = read_table("burley.bssrdf");
    let t = Table::from_bytes(&good).unwrap();
    let rho0 = f32_at(&good, t.header().layout().rows + 8);
    assert!((f64::from(rho0) - f64::from(t.rho_eff(1.0f32))).abs() < 1e-3);
}

/// An f32 table whose inverse-CDF rows hold f32::MAX (monotone, finite): sample was NaN.
#[test]
fn inverse_grid_values_beyond_two_to_the_fifteen_are_rejected() {
    use bssrdf_generator::bake::{BakeSpec, GridSpec, bake};
    use bssrdf_generator::models::{ModelKind, ModelSpec};
    let spec = BakeSpec {
        model: ModelSpec::new(ModelKind::Dipole),
        grid: GridSpec {
            n_albedo: 8,
            ..GridSpec::default()
        },
    };
    let mut b = bake(&spec, &|| {}).encode(bssrdf_runtime::Precision::F32);
    let t = Table::from_bytes(&b).unwrap();
    let (inv, nu) = (t.header().layout().inverse, usize::from(t.header().n_u));
    assert!(t.sample(0.99999f32, 0.5).is_finite());
    for i in 0..4 * nu {
        b[inv + 4 * i..inv + 4 * i + 4].copy_from_slice(&f32::MAX.to_le_bytes());
    }
    reseal(&mut b);
    assert!(matches!(
        Table::from_bytes(&b),
        Err(FormatError::BadValue {
            section: "inverse",
            ..
        })
    ));
}
