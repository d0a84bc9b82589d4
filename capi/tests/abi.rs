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

#[test]
fn prepared_tables_are_the_runtimes() {
    let t = Table::from_bytes(BYTES).unwrap();
    let mut storage = vec![[0.0f32; 4]; bssrdf_runtime::PreparedTable::storage_len(&t)];
    let want = t.prepare(&mut storage).unwrap();
    let (mut h, mut p): (*mut BssrdfTable, *mut BssrdfPreparedTable) =
        (std::ptr::null_mut(), std::ptr::null_mut());
    // SAFETY: BYTES is 'static; `h` and `p` are valid out-pointers.
    unsafe {
        assert_eq!(
            bssrdf_table_load(BYTES.as_ptr(), BYTES.len(), &mut h),
            BSSRDF_OK
        );
        assert_eq!(bssrdf_prepared_new(h, &mut p), BSSRDF_OK);
        // The prepared table outlives its table handle (it keeps its own decoded copy).
        bssrdf_table_free(h);
    }
    for i in 0..=300 {
        let a = 1.0 - (i as f32 / 300.0).powi(3);
        let (x, u) = (i as f32 * 0.041, i as f32 / 300.0);
        let mut v = [f32::NAN; 7];
        // SAFETY: `p` is live; the out-pointers are valid floats.
        unsafe {
            assert_eq!(bssrdf_prepared_pdf(p, a, x, &mut v[0]), BSSRDF_OK);
            assert_eq!(bssrdf_prepared_profile(p, a, x, &mut v[1]), BSSRDF_OK);
            assert_eq!(bssrdf_prepared_cdf(p, a, x, &mut v[2]), BSSRDF_OK);
            assert_eq!(bssrdf_prepared_sample(p, a, u, &mut v[3]), BSSRDF_OK);
            assert_eq!(bssrdf_prepared_rho_eff(p, a, &mut v[4]), BSSRDF_OK);
            assert_eq!(bssrdf_prepared_r_max(p, a, 0.999, &mut v[5]), BSSRDF_OK);
            assert_eq!(
                bssrdf_prepared_albedo_from_rho_eff(p, u, &mut v[6]),
                BSSRDF_OK
            );
        }
        let r = [
            want.pdf(a, x),
            want.profile(a, x),
            want.cdf(a, x),
            want.sample(a, u),
            want.rho_eff(a),
            want.r_max(a, 0.999),
            want.albedo_from_rho_eff(u),
        ];
        for (got, want) in v.iter().zip(r) {
            assert_eq!(got.to_bits(), want.to_bits(), "α'={a} x={x} u={u}");
        }
    }
    // Slices, in place (u and out the same array), longer than the internal chunk.
    let mut buf: Vec<f32> = (0..1000).map(|i| i as f32 / 1000.0).collect();
    let u = buf.clone();
    // SAFETY: `p` live; `buf` holds 1000 floats, read and written.
    let st = unsafe { bssrdf_prepared_sample_many(p, 0.93, buf.as_ptr(), buf.as_mut_ptr(), 1000) };
    assert_eq!(st, BSSRDF_OK);
    for (got, &u) in buf.iter().zip(&u) {
        assert_eq!(got.to_bits(), want.sample(0.93f32, u).to_bits());
    }
    // Error paths: NULL handle, NULL out, NULL slice with a count.
    let mut out = 0.0f32;
    // SAFETY: NULL pointers are reported, never dereferenced.
    unsafe {
        assert_eq!(
            bssrdf_prepared_sample(std::ptr::null(), 0.5, 0.5, &mut out),
            BSSRDF_NULL_POINTER
        );
        assert_eq!(
            bssrdf_prepared_sample(p, 0.5, 0.5, std::ptr::null_mut()),
            BSSRDF_NULL_POINTER
        );
        let st = bssrdf_prepared_sample_many(p, 0.5, std::ptr::null(), &mut out, 1);
        assert_eq!(st, BSSRDF_NULL_POINTER);
        assert_eq!(
            bssrdf_prepared_new(std::ptr::null(), &mut std::ptr::null_mut()),
            BSSRDF_NULL_POINTER
        );
        bssrdf_prepared_free(p);
        bssrdf_prepared_free(std::ptr::null_mut());
    }
}

/// The C constructor `make` (on a live table handle) builds the runtime's `want`: sampled radii
/// agree bit for bit.
fn same_material(
    want: bssrdf_runtime::Material<'_>,
    make: impl Fn(*const BssrdfTable, *mut *mut BssrdfMaterial) -> i32,
) {
    let (mut h, mut m): (*mut BssrdfTable, *mut BssrdfMaterial) =
        (std::ptr::null_mut(), std::ptr::null_mut());
    // SAFETY: BYTES is 'static; out-pointers valid; handles freed once.
    unsafe {
        assert_eq!(
            bssrdf_table_load(BYTES.as_ptr(), BYTES.len(), &mut h),
            BSSRDF_OK
        );
        assert_eq!(make(h, &mut m), BSSRDF_OK);
        let mut r = 0.0f32;
        for c in 0..3 {
            for i in 0..50 {
                let u = i as f32 / 50.0;
                assert_eq!(bssrdf_material_sample(m, c, u, &mut r), BSSRDF_OK);
                assert_eq!(r.to_bits(), want.sample(c as usize, u).to_bits());
            }
        }
        bssrdf_material_free(m);
        bssrdf_table_free(h);
        assert_eq!(make(std::ptr::null(), &mut m), BSSRDF_NULL_POINTER);
    }
}

#[test]
fn artist_parameter_materials_are_the_runtimes() {
    use bssrdf_runtime::glam::Vec3;
    let t = Table::from_bytes(BYTES).unwrap();
    let v = |x: f32, y: f32, z: f32| BssrdfVec3 { x, y, z };
    same_material(
        bssrdf_runtime::Material::from_openpbr(
            t,
            Vec3::new(0.8, 0.5, 0.3),
            2.0,
            Vec3::new(1.0, 0.5, 0.25),
            0.7,
            1.3,
        ),
        // SAFETY: forwarded from same_material's valid handles and out-pointer.
        |h, out| unsafe {
            bssrdf_material_from_openpbr(h, v(0.8, 0.5, 0.3), 2.0, v(1.0, 0.5, 0.25), 0.7, 1.3, out)
        },
    );
    same_material(
        bssrdf_runtime::Material::from_gltf(
            t,
            Vec3::new(0.8, 0.5, 0.3),
            Vec3::new(0.5, 0.25, 0.1),
            0.002,
            0.4,
            1.5,
        ),
        // SAFETY: as above.
        |h, out| unsafe {
            bssrdf_material_from_gltf(h, v(0.8, 0.5, 0.3), v(0.5, 0.25, 0.1), 0.002, 0.4, 1.5, out)
        },
    );
    same_material(
        bssrdf_runtime::Material::from_unreal(
            t,
            Vec3::new(0.8, 0.5, 0.2),
            Vec3::new(1.0, 0.5, 0.25),
            1.2,
            1.4,
        ),
        // SAFETY: as above.
        |h, out| unsafe {
            bssrdf_material_from_unreal(h, v(0.8, 0.5, 0.2), v(1.0, 0.5, 0.25), 1.2, 1.4, out)
        },
    );
}
