//! The pbrt-style baseline (`bssrdf_tests::pbrt_style`) is a faithful peer: built from the exact
//! photon beam diffusion model (η = 1.33, g = 0), its queries agree with that model to the
//! accuracy a 100 × 64 Catmull-Rom table of 2πr·R has — measured here at off-grid albedos and
//! radii spanning the exact model's quantiles 10⁻⁵ … 1 − 10⁻⁶, beside
//! `tables/pbd-eta1.33.bssrdf` on the same points.

use bssrdf_generator::accuracy::Plan;
use bssrdf_generator::models::{Model, PhotonBeamDiffusion};
use bssrdf_runtime::Table;
use bssrdf_tests::pbrt_style::{N_RADIUS, PbrtStyleTable};
use bssrdf_tests::read_table;
use rayon::prelude::*;
use std::sync::OnceLock;

/// The queries both tables answer (f32, optical units).
trait Queries: Sync {
    fn profile(&self, a: f32, r: f32) -> f32;
    fn pdf(&self, a: f32, r: f32) -> f32;
    fn sample(&self, a: f32, u: f32) -> f32;
    fn rho_eff(&self, a: f32) -> f32;
    fn albedo_from_rho_eff(&self, rho: f32) -> f32;
    fn r_max(&self, a: f32, q: f32) -> f32;
}

macro_rules! queries {
    ($t:ty) => {
        impl Queries for $t {
            fn profile(&self, a: f32, r: f32) -> f32 {
                <$t>::profile(self, a, r)
            }
            fn pdf(&self, a: f32, r: f32) -> f32 {
                <$t>::pdf(self, a, r)
            }
            fn sample(&self, a: f32, u: f32) -> f32 {
                <$t>::sample(self, a, u)
            }
            fn rho_eff(&self, a: f32) -> f32 {
                <$t>::rho_eff(self, a)
            }
            fn albedo_from_rho_eff(&self, rho: f32) -> f32 {
                <$t>::albedo_from_rho_eff(self, rho)
            }
            fn r_max(&self, a: f32, q: f32) -> f32 {
                <$t>::r_max(self, a, q)
            }
        }
    };
}
queries!(PbrtStyleTable);
queries!(Table<'_>);

/// A worst error and where (α', and r or u).
#[derive(Clone, Copy, Debug, Default)]
struct Worst {
    error: f64,
    albedo: f64,
    at: f64,
}

impl Worst {
    fn see(&mut self, error: f64, albedo: f64, at: f64) {
        if error > self.error || error.is_nan() {
            *self = Worst { error, albedo, at };
        }
    }
}

/// Radial regions by the exact cdf at the radius: origin u < 0.01, bulk 0.01 ≤ u ≤ 0.99, tail
/// u > 0.99 (out to 1 − 10⁻⁶).
const REGIONS: [&str; 3] = [
    "origin (u < 0.01)",
    "bulk (0.01 ≤ u ≤ 0.99)",
    "tail (u > 0.99)",
];

fn region(u: f64) -> usize {
    if u < 0.01 {
        0
    } else if u <= 0.99 {
        1
    } else {
        2
    }
}

/// Worst errors of one table against the exact model.
#[derive(Clone, Copy, Debug, Default)]
struct Errors {
    /// Relative profile error per region.
    profile: [Worst; 3],
    /// Relative pdf error per region.
    pdf: [Worst; 3],
    /// |cdf_exact(sample(u)) − u|, u ∈ (0, 0.999].
    sample: Worst,
    /// |ρ_eff − exact| (absolute).
    rho_eff: Worst,
    /// |ρ_eff/exact − 1|.
    rho_eff_rel: Worst,
    /// |albedo_from_rho_eff(ρ_exact(α')) − α'|.
    albedo_roundtrip: Worst,
    /// Relative error of r_max(α', 0.999).
    r_max: Worst,
    /// Relative profile error in the tail, only at radii inside the pbrt grid (r ≤ r₆₃).
    tail_in_grid: Worst,
    /// |ρ_eff − exact ∫₀^{r₆₃} 2πrR dr|: ρ_eff against the energy the pbrt grid can hold.
    rho_eff_in_grid: Worst,
    /// Relative error of r_max(α', 0.999) against the exact quantile of the distribution
    /// truncated at r₆₃ (what a table that drops the energy beyond r₆₃ should return).
    r_max_in_grid: Worst,
}

impl Errors {
    fn merge(mut self, o: Errors) -> Errors {
        for k in 0..3 {
            self.profile[k].see(o.profile[k].error, o.profile[k].albedo, o.profile[k].at);
            self.pdf[k].see(o.pdf[k].error, o.pdf[k].albedo, o.pdf[k].at);
        }
        for (a, b) in [
            (&mut self.sample, o.sample),
            (&mut self.rho_eff, o.rho_eff),
            (&mut self.rho_eff_rel, o.rho_eff_rel),
            (&mut self.albedo_roundtrip, o.albedo_roundtrip),
            (&mut self.r_max, o.r_max),
            (&mut self.tail_in_grid, o.tail_in_grid),
            (&mut self.rho_eff_in_grid, o.rho_eff_in_grid),
            (&mut self.r_max_in_grid, o.r_max_in_grid),
        ] {
            a.see(b.error, b.albedo, b.at);
        }
        self
    }

    fn lines(&self) -> Vec<(String, Worst)> {
        let mut v = Vec::new();
        for (k, name) in REGIONS.iter().enumerate() {
            v.push((format!("profile {name}"), self.profile[k]));
        }
        for (k, name) in REGIONS.iter().enumerate() {
            v.push((format!("pdf {name}"), self.pdf[k]));
        }
        v.push(("sample |cdf(sample(u)) − u|".into(), self.sample));
        v.push(("rho_eff (abs)".into(), self.rho_eff));
        v.push(("rho_eff (rel)".into(), self.rho_eff_rel));
        v.push(("albedo_from_rho_eff (abs)".into(), self.albedo_roundtrip));
        v.push(("r_max(0.999) (rel)".into(), self.r_max));
        v.push(("profile tail, r ≤ r₆₃".into(), self.tail_in_grid));
        v.push(("rho_eff vs ∫₀^r₆₃ (abs)".into(), self.rho_eff_in_grid));
        v.push(("r_max vs truncated (rel)".into(), self.r_max_in_grid));
        v
    }
}

/// The plan: 12 albedos stratified in √(1 − α') and 6 in [0.99, 0.9999] (the accuracy suite's
/// low-discrepancy points, off both tables' rows), plus α' = 0.05; per albedo 64 radii spaced
/// evenly in ln r from the exact quantile at u = 10⁻⁵ to the one at u = 1 − 10⁻⁶ (a ratio that
/// is not pbrt's 1.2, so they fall at every phase between its nodes), and 24 sampling points
/// u ∈ (0, 0.999].
const PLAN: Plan = Plan {
    albedos: 12,
    high_albedos: 6,
    radii: 64,
    us: 24,
};

fn model() -> &'static PhotonBeamDiffusion {
    static M: OnceLock<PhotonBeamDiffusion> = OnceLock::new();
    M.get_or_init(|| PhotonBeamDiffusion::new(1.33, 0.0))
}

/// Measures every table in `tables` at albedo `a` (one exact profile, its quantiles computed
/// once for all tables).
fn measure_albedo(tables: &[&dyn Queries], a: f64) -> Vec<Errors> {
    let p = model().at(a);
    let (lo, hi) = (p.sample(1e-5).ln(), p.sample(1.0 - 1e-6).ln());
    let radii: Vec<(f64, f64, f64, f64)> = (0..PLAN.radii)
        .map(|k| {
            let r = (lo + (hi - lo) * (k as f64 + 0.5) / PLAN.radii as f64).exp();
            (p.cdf(r), r, p.pdf(r), p.profile(r))
        })
        .collect();
    let (rho, r_max) = (p.rho_eff(), p.r_max(0.999));
    let r63 = f64::from(PbrtStyleTable::pbd().radii()[N_RADIUS - 1]);
    let kept = p.cdf(r63);
    let r_max_truncated = p.sample(0.999 * kept);
    let af = a as f32;
    let rel = |t: f32, x: f64| ((f64::from(t) - x) / x).abs();
    tables
        .iter()
        .map(|t| {
            let mut e = Errors::default();
            for &(u, r, pdf, profile) in &radii {
                let k = region(u);
                let prof = rel(t.profile(af, r as f32), profile);
                e.profile[k].see(prof, a, r);
                if k == 2 && r <= r63 {
                    e.tail_in_grid.see(prof, a, r);
                }
                e.pdf[k].see(rel(t.pdf(af, r as f32), pdf), a, r);
            }
            for k in 1..=PLAN.us {
                let u = k as f64 / PLAN.us as f64 * 0.999;
                let r = f64::from(t.sample(af, u as f32));
                e.sample.see((p.cdf(r) - u).abs(), a, u);
            }
            e.rho_eff
                .see((f64::from(t.rho_eff(af)) - rho).abs(), a, 0.0);
            e.rho_eff_rel.see(rel(t.rho_eff(af), rho), a, 0.0);
            e.albedo_roundtrip.see(
                (f64::from(t.albedo_from_rho_eff(rho as f32)) - a).abs(),
                a,
                rho,
            );
            e.r_max.see(rel(t.r_max(af, 0.999), r_max), a, 0.999);
            e.rho_eff_in_grid
                .see((f64::from(t.rho_eff(af)) - rho * kept).abs(), a, kept);
            e.r_max_in_grid
                .see(rel(t.r_max(af, 0.999), r_max_truncated), a, kept);
            e
        })
        .collect()
}

/// Albedo bands: the first albedo interval of the pbrt grid, [0, ρ₁ = 0.0777) (one-sided
/// Catmull-Rom end, next to the all-zero row α' = 0), and everything above it.
const BANDS: [&str; 2] = ["α' < 0.0777", "α' ≥ 0.0777"];

fn band(a: f64) -> usize {
    usize::from(a >= f64::from(PbrtStyleTable::pbd().albedos()[1]))
}

/// Errors of (pbrt-style, ours) per albedo band, on the same points, measured once per process.
fn measured() -> &'static [[Errors; 2]; 2] {
    static E: OnceLock<[[Errors; 2]; 2]> = OnceLock::new();
    E.get_or_init(|| {
        let pbrt = PbrtStyleTable::pbd();
        eprintln!(
            "pbrt-style table built in {:.2} s ({} bytes)",
            pbrt.build_time().as_secs_f64(),
            pbrt.size_bytes()
        );
        let bytes = read_table("pbd-eta1.33.bssrdf");
        let ours = Table::from_bytes(&bytes).unwrap();
        let tables: [&dyn Queries; 2] = [pbrt, &ours];
        // The peer's own domain: its albedo grid ends at 1 but its radial grid at r₆₃ ≈ 203,
        // so above α' = 0.9999 most of its answers are truncation (ours are measured there by
        // the accuracy suite's dense scans). The bounds below are for α' ≤ 0.9999.
        let mut albedos = PLAN.albedo_points();
        albedos.retain(|&a| a <= 0.9999);
        albedos.push(0.05);
        let per_albedo: Vec<(f64, Vec<Errors>)> = albedos
            .into_par_iter()
            .map(|a| (a, measure_albedo(&tables, a)))
            .collect();
        let mut out = [[Errors::default(); 2]; 2];
        for (a, e) in per_albedo {
            for (k, e) in e.into_iter().enumerate() {
                out[k][band(a)] = out[k][band(a)].merge(e);
            }
        }
        out
    })
}

fn print(name: &str, e: &Errors) {
    for (line, w) in e.lines() {
        eprintln!(
            "{name}: {line:32} {:.3e} (α'={:.6}, at {:.4e})",
            w.error, w.albedo, w.at
        );
    }
}

/// Asserts every (line, measured, bound), listing all misses.
fn assert_bounds(name: &str, bounds: &[(&str, Worst, f64)]) {
    let misses: Vec<String> = bounds
        .iter()
        .filter(|(_, w, bound)| !(w.error <= *bound))
        .map(|(line, w, bound)| {
            format!(
                "{line}: {:.3e} > {bound:.1e} (α'={:.6}, at {:.4e})",
                w.error, w.albedo, w.at
            )
        })
        .collect();
    assert!(
        misses.is_empty(),
        "{name} misses its bounds:\n{}",
        misses.join("\n")
    );
}

/// The baseline against the exact model, α' ≥ ρ₁ = 0.0777 (every albedo interval with a
/// centred Catmull-Rom derivative, and the top one). Measured with this plan (deterministic: the
/// table, the points and the exact model do not depend on the machine or thread count), with
/// `tables/pbd-eta1.33.bssrdf` on the same points in brackets:
///
/// | line | pbrt-style | ours |
/// |---|---|---|
/// | profile, origin (u < 0.01) | 1.97e-3 | 6.1e-4 |
/// | profile, bulk | 2.25e-3 | 5.3e-4 |
/// | profile, tail u > 0.99, r ≤ r₆₃ | 0.44 | 3.3e-3 |
/// | profile, tail beyond r₆₃ ≈ 203 | 1 (it is 0 there) | 6.1e-3 |
/// | sample \|cdf(sample(u)) − u\| | 4.06e-4 | 1.0e-4 |
/// | ρ_eff (abs) | 4.26e-4 | 3.2e-5 |
/// | ρ_eff − exact ∫₀^{r₆₃} (abs) | 3.5e-5 | – |
/// | albedo_from_rho_eff (abs) | 1.41e-5 | 6.8e-7 |
/// | r_max(0.999) (rel) | 8.7e-2 | 3.0e-4 |
/// | r_max against the exact quantile truncated at r₆₃ | 5.5e-3 | – |
///
/// Where the errors come from, and so the bounds: the bulk is cubic interpolation of linear
/// 2πrR on the ×1.2 radial grid and the albedo grid (worst at α' ≈ 0.997, r ≈ 24, where the
/// tail's decay rate changes fastest between rows); the origin is the first radial interval
/// [0, 2.5e-3] with its one-sided derivative (MS has an r ln r term there). In the tail the
/// linear values fall by a factor of several per node, which a cubic through them cannot follow (it is
/// clamped at 0 where it undershoots), so relative errors reach 44 % inside the grid; beyond
/// r₆₃ the table is 0. That truncation is also what ρ_eff and r_max miss at α' = 0.9999: the
/// exact model keeps 4.0e-4 of its energy beyond r₆₃, the table's ρ_eff matches the exact
/// ∫₀^{r₆₃} to 3.5e-5 (Catmull-Rom quadrature error), and its 0.999 quantile is that of the
/// truncated distribution (5.5e-3 from it) — 8.7 % short of the true r_max. The bounds are
/// ~2× the measured values (a regression guard: a wrong weight, node or inversion moves these
/// lines by orders of magnitude), except the in-grid tail, bounded by 1 (never negative, never
/// twice the exact value).
#[test]
fn accuracy_against_the_exact_model() {
    let [e, o] = measured();
    for b in 0..2 {
        print(&format!("pbrt-style {}", BANDS[b]), &e[b]);
        print(&format!("pbd-eta1.33.bssrdf {}", BANDS[b]), &o[b]);
    }
    let e = &e[1];
    assert_bounds(
        "pbrt-style, α' ≥ 0.0777",
        &[
            ("profile origin", e.profile[0], 4e-3),
            ("profile bulk", e.profile[1], 5e-3),
            ("pdf origin", e.pdf[0], 4e-3),
            ("pdf bulk", e.pdf[1], 5e-3),
            ("profile tail, r ≤ r₆₃", e.tail_in_grid, 1.0),
            ("sample", e.sample, 1e-3),
            ("rho_eff (abs)", e.rho_eff, 1e-3),
            ("rho_eff vs ∫₀^r₆₃ (abs)", e.rho_eff_in_grid, 1e-4),
            ("albedo_from_rho_eff (abs)", e.albedo_roundtrip, 3e-5),
            ("r_max(0.999) (rel)", e.r_max, 0.15),
            ("r_max vs truncated (rel)", e.r_max_in_grid, 1.2e-2),
        ],
    );
}

/// The baseline's first albedo interval, [0, ρ₁ = 0.0777): Catmull-Rom from the all-zero row
/// α' = 0 with a one-sided derivative, i.e. nearly linear in α', while the multiple-scattering
/// part of the profile grows like α'² and its tail decays at a rate that changes with α'. At
/// α' = 0.033 (measured; ours in brackets): profile bulk 0.21 (4.2e-4), tail 0.78 (7.0e-4),
/// origin 2.6e-3 (6.1e-4), pdf near u = 10⁻⁵ 3.1e-2 (6.1e-4), sample 1.4e-2 (5.6e-5), ρ_eff
/// 3.2 % relative (3.3e-6), albedo inversion 1.0e-3 (1.6e-6), r_max 10 % (3.2e-5). This is the
/// design's error, not a defect of the port (on that interval's own rows the values are exact,
/// see `nodes_hold_the_exact_model`); the bounds are ~2× the measured values.
#[test]
fn low_albedo_end_interval() {
    let e = &measured()[0][0];
    assert_bounds(
        "pbrt-style, α' < 0.0777",
        &[
            ("profile origin", e.profile[0], 5e-3),
            ("profile bulk", e.profile[1], 0.4),
            ("profile tail", e.profile[2], 1.6),
            ("pdf origin", e.pdf[0], 6e-2),
            ("pdf bulk", e.pdf[1], 0.35),
            ("sample", e.sample, 3e-2),
            ("rho_eff (rel)", e.rho_eff_rel, 6e-2),
            ("albedo_from_rho_eff (abs)", e.albedo_roundtrip, 2e-3),
            ("r_max(0.999) (rel)", e.r_max, 0.2),
        ],
    );
}

/// pbrt's table is the less accurate peer: on the same points, with α' ≥ 0.0777, this
/// project's f16 table (32 KB against the baseline's 52 KB of f32) is at least 2× closer to the
/// exact model near the origin, in the bulk, in the tail and in sampling (measured 3.2×, 4.2×,
/// 134× and 3.9×).
#[test]
fn ours_is_more_accurate_than_the_peer() {
    let [e, o] = measured();
    for (line, pbrt, ours) in [
        ("profile origin", e[1].profile[0], o[1].profile[0]),
        ("profile bulk", e[1].profile[1], o[1].profile[1]),
        (
            "profile tail, r ≤ r₆₃",
            e[1].tail_in_grid,
            o[1].tail_in_grid,
        ),
        ("sample", e[1].sample, o[1].sample),
    ] {
        assert!(
            2.0 * ours.error < pbrt.error,
            "{line}: ours {:.3e} vs pbrt-style {:.3e}",
            ours.error,
            pbrt.error
        );
    }
}

/// The grid is pbrt's, and on its nodes the queries return the exact model: Catmull-Rom
/// weights are (0, 1, 0, 0) there, so profile and pdf at (ρᵢ, rⱼ) are the exact values rounded
/// to f32 (pdf over the row's tabulated ρ_eff), and each row's ρ_eff is the exact energy inside
/// the grid, ∫₀^{r₆₃} 2πrR dr, up to the Catmull-Rom quadrature error.
#[test]
fn nodes_hold_the_exact_model() {
    let t = PbrtStyleTable::pbd();
    for (i, &a) in t.albedos().iter().enumerate() {
        let x = (1.0 - (-8.0 * i as f64 / 99.0).exp()) / (1.0 - (-8.0f64).exp());
        assert!(
            (f64::from(a) - x).abs() < 1e-7,
            "albedo node {i}: {a} vs {x}"
        );
    }
    for (j, &r) in t.radii().iter().enumerate().skip(1) {
        let x = 2.5e-3 * 1.2f64.powi(j as i32 - 1);
        assert!(
            (f64::from(r) / x - 1.0).abs() < 1e-5,
            "radius node {j}: {r} vs {x}"
        );
    }
    assert_eq!(t.radii()[0], 0.0);
    let m = model();
    let r63 = f64::from(t.radii()[N_RADIUS - 1]);
    for i in [1usize, 37, 80, 98, 99] {
        let a = t.albedos()[i];
        let p = m.at(f64::from(a));
        let row_rho = f64::from(t.row_rho_eff(i));
        for j in [1usize, 2, 10, 30, 50] {
            let r = t.radii()[j];
            let rf = f64::from(r);
            let exact = p.profile(rf);
            let got = f64::from(t.profile(a, r));
            assert!(
                (got / exact - 1.0).abs() < 2e-6,
                "profile at row {i}, node {j}: {got} vs {exact}"
            );
            let exact_pdf = p.rho_eff() * p.pdf(rf) / row_rho;
            let got = f64::from(t.pdf(a, r));
            assert!(
                (got / exact_pdf - 1.0).abs() < 2e-6,
                "pdf at row {i}, node {j}: {got} vs {exact_pdf}"
            );
        }
        let inside = p.rho_eff() * p.cdf(r63);
        assert!(
            (row_rho - inside).abs() < 1e-4 * inside.max(1e-3),
            "row {i}: ρ_eff {row_rho} vs ∫₀^r₆₃ {inside}"
        );
    }
}

/// The baseline's pdf is the density of its own sampler (both are the same blended spline, so
/// only the Newton–bisection tolerance and f32 separate them): ∫₀^{sample(u)} pdf = u. Measured:
/// ≤ 6.9e-6 at α' ≥ 0.31; 9.5e-5 at α' = 0.03, where the blend of the first albedo interval
/// (a negative weight on the α' = 0.149 row, whose tail is longer) goes negative in the tail:
/// `pdf` clamps it at 0, the sampler integrates it as it is.
#[test]
fn pdf_is_the_density_of_sample() {
    let t = PbrtStyleTable::pbd();
    for &(a, bound) in &[
        (0.03f32, 2e-4),
        (0.31, 3e-5),
        (0.87, 3e-5),
        (0.9902, 3e-5),
        (0.99931, 3e-5),
        (0.99987, 3e-5),
    ] {
        let (mut mass, mut r_prev, mut worst) = (0.0f64, 0.0f32, 0.0f64);
        for k in 1..=100 {
            let u = k as f32 / 100.0 * 0.999;
            let r = t.sample(a, u);
            // Simpson on 64 panels between consecutive samples.
            let n = 64;
            let h = (f64::from(r) - f64::from(r_prev)) / n as f64;
            let f = |x: f64| f64::from(t.pdf(a, x as f32));
            let mut s = f(f64::from(r_prev)) + f(f64::from(r));
            for i in 1..n {
                let w = if i % 2 == 1 { 4.0 } else { 2.0 };
                s += w * f(f64::from(r_prev) + i as f64 * h);
            }
            mass += s * h / 3.0;
            r_prev = r;
            worst = worst.max((mass - f64::from(u)).abs());
        }
        eprintln!("pbrt-style α'={a}: worst |∫₀^sample(u) pdf − u| = {worst:.2e}");
        assert!(
            worst < bound,
            "α'={a}: pdf and sample disagree by {worst:.2e}"
        );
    }
}
