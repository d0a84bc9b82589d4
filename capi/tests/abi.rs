//! The C ABI called from Rust as C would call it: damaged tables never get past validation with
//! `BSSRDF_OK` unless the runtime itself accepts them, every status has a distinct name, and a
//! loaded table answers exactly what the runtime answers.

use bssrdf::*;
use bssrdf_runtime::Table;
use std::ffi::CStr;

static BYTES: &[u8] = include_bytes!("../../runtime/data/pbd-eta1.3.bssrdf");

/// SplitMix64, for reproducible damage.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
}

fn validate(b: &[u8]) -> BssrdfStatus {
    // SAFETY: `b` is a live slice of `b.len()` bytes for the whole call.
    unsafe { bssrdf_table_validate(b.as_ptr(), b.len()) }
}

#[test]
fn damaged_tables_get_the_runtimes_verdict() {
    let mut rng = Rng(17);
    assert_eq!(validate(BYTES), BSSRDF_OK);
    for i in 0..3000 {
        let mut b = BYTES.to_vec();
        match i % 3 {
            0 => {
                let at = (rng.next() % b.len() as u64) as usize;
                b[at] ^= 1 << (rng.next() % 8);
            }
            1 => b.truncate((rng.next() % b.len() as u64) as usize),
            _ => {
                // Header only: random bytes in the first 96.
                let at = (rng.next() % 96) as usize;
                b[at] = rng.next() as u8;
            }
        }
        let status = validate(&b);
        let runtime_ok = Table::from_bytes(&b).is_ok();
        assert_eq!(status == BSSRDF_OK, runtime_ok, "case {i}: {status}");
        assert!((0..=BSSRDF_INTERNAL_ERROR).contains(&status) && status != BSSRDF_INTERNAL_ERROR);
    }
}

#[test]
fn every_status_has_its_own_name() {
    let names: Vec<String> = (BSSRDF_OK..=BSSRDF_INTERNAL_ERROR)
        // SAFETY: bssrdf_status_name returns a static NUL-terminated string.
        .map(|s| {
            unsafe { CStr::from_ptr(bssrdf_status_name(s)) }
                .to_str()
                .unwrap()
                .to_owned()
        })
        .collect();
    for (i, n) in names.iter().enumerate() {
        assert!(
            n.starts_with("BSSRDF_") && n != "BSSRDF_UNKNOWN_STATUS",
            "{n}"
        );
        assert_eq!(
            names.iter().filter(|m| *m == n).count(),
            1,
            "{n} twice (code {i})"
        );
    }
}

#[test]
fn queries_are_the_runtimes() {
    let t = Table::from_bytes(BYTES).unwrap();
    let mut h: *mut BssrdfTable = std::ptr::null_mut();
    // SAFETY: BYTES is 'static; `h` is a valid out-pointer.
    assert_eq!(
        unsafe { bssrdf_table_load(BYTES.as_ptr(), BYTES.len(), &mut h) },
        BSSRDF_OK
    );
    for i in 0..=200 {
        let a = 1.0 - (i as f32 / 200.0).powi(2);
        let x = i as f32 * 0.037;
        let (mut p, mut s) = (f32::NAN, f32::NAN);
        // SAFETY: `h` is a live handle; the out-pointers are valid floats.
        unsafe {
            assert_eq!(bssrdf_table_pdf(h, a, x, &mut p), BSSRDF_OK);
            assert_eq!(
                bssrdf_table_sample(h, a, (x / 8.0).min(1.0), &mut s),
                BSSRDF_OK
            );
        }
        assert_eq!(p.to_bits(), t.pdf(a, x).to_bits());
        assert_eq!(s.to_bits(), t.sample(a, (x / 8.0).min(1.0)).to_bits());
    }
    let u: Vec<f32> = (0..100).map(|i| i as f32 / 100.0).collect();
    let (mut ours, mut theirs) = (vec![0.0f32; 100], vec![0.0f32; 100]);
    t.sample_many(0.97, &u, &mut theirs);
    // SAFETY: `h` live; `u` and `ours` hold 100 floats.
    let st = unsafe { bssrdf_table_sample_many(h, 0.97, u.as_ptr(), ours.as_mut_ptr(), 100) };
    assert_eq!(st, BSSRDF_OK);
    for (a, b) in ours.iter().zip(&theirs) {
        assert!((a - b).abs() <= 1e-6 * b.abs(), "{a} vs {b}");
    }
    // SAFETY: `h` came from bssrdf_table_load and is freed once.
    unsafe { bssrdf_table_free(h) };
}
