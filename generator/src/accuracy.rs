//! Measuring a baked table against its exact model at off-grid points.
//!
//! Two plans. [`Plan`]: albedos stratified in x = √(1 − α') over α' ∈ [0, 1] with extra points
//! log-spaced in 1 − α' from 1e-2 to 1e-7 and α' = 1 itself, radii at the exact model's
//! quantiles on a t = −ln(1 − u) grid out to u = 1 − 1e-6 (where the energy is, and the far
//! tail). [`DensePlan`]: what a quantile plan cannot see — every radius on a fixed log grid
//! from 1e-5 to r_end (cdf down to ~1e-10), albedos between every pair of table rows, 1 − α'
//! down to 1e-12 as absorption fractions, and u up to 1 − 1e-6.

use bssrdf_runtime::{Albedo, R_MAX_QUANTILE, R_MAX_QUANTILE_F64, Table};
use rayon::prelude::*;
use serde::Serialize;

use crate::models::{Model, Profile};

/// A worst error and where it happened.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct Worst {
    /// The error.
    pub error: f64,
    /// α' where it occurred.
    pub albedo: f64,
    /// 1 − α' there (precise where α' rounds to 1).
    pub absorption: f64,
    /// Radius (or u, for sampling errors) where it occurred.
    pub at: f64,
}

impl Worst {
    fn see(&mut self, error: f64, at_albedo: Exact, at: f64) {
        if error > self.error || error.is_nan() {
            *self = Worst {
                error,
                albedo: at_albedo.albedo(),
                absorption: at_albedo.absorption,
                at,
            };
        }
    }
    fn merge(mut self, o: Worst) -> Worst {
        if o.error > self.error || o.error.is_nan() {
            self = o;
        }
        self
    }
}

/// Worst errors of a table against its exact model.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct Errors {
    /// Relative profile error where 2πrR ≥ 1e-3 × the row's peak.
    pub profile_core: Worst,
    /// Relative profile error where 2πrR ≥ 1e-6 × the row's peak.
    pub profile_tail: Worst,
    /// Relative pdf error where pdf ≥ 1e-3 × peak.
    pub pdf_core: Worst,
    /// Relative pdf error where pdf ≥ 1e-6 × peak.
    pub pdf_tail: Worst,
    /// |cdf_table(r) − cdf_exact(r)| at the same radii.
    pub cdf: Worst,
    /// |cdf_exact(sample(u)) − u| for u ∈ [0, 0.999].
    pub sample: Worst,
    /// |cdf_exact(sample(u)) − u| for u ∈ (0.999, 1) (where the energy beyond r_end is).
    pub sample_top: Worst,
    /// |ρ_eff table − exact|.
    pub rho_eff: Worst,
    /// |albedo_from_rho_eff(ρ_exact(α')) − α'|.
    pub albedo_roundtrip: Worst,
    /// Relative error of r_max(α', 0.999).
    pub r_max: Worst,
}

impl Errors {
    fn merge(self, o: Errors) -> Errors {
        Errors {
            profile_core: self.profile_core.merge(o.profile_core),
            profile_tail: self.profile_tail.merge(o.profile_tail),
            pdf_core: self.pdf_core.merge(o.pdf_core),
            pdf_tail: self.pdf_tail.merge(o.pdf_tail),
            cdf: self.cdf.merge(o.cdf),
            sample: self.sample.merge(o.sample),
            sample_top: self.sample_top.merge(o.sample_top),
            rho_eff: self.rho_eff.merge(o.rho_eff),
            albedo_roundtrip: self.albedo_roundtrip.merge(o.albedo_roundtrip),
            r_max: self.r_max.merge(o.r_max),
        }
    }

    /// (name, worst) pairs in report order.
    pub fn lines(&self) -> [(&'static str, Worst); 10] {
        [
            ("profile (≥1e-3 peak)", self.profile_core),
            ("profile (≥1e-6 peak)", self.profile_tail),
            ("pdf (≥1e-3 peak)", self.pdf_core),
            ("pdf (≥1e-6 peak)", self.pdf_tail),
            ("cdf", self.cdf),
            ("sample |cdf(sample(u))−u|", self.sample),
            ("sample, u > 0.999", self.sample_top),
            ("rho_eff (abs)", self.rho_eff),
            ("albedo_from_rho_eff (abs)", self.albedo_roundtrip),
            ("r_max(0.999) (rel)", self.r_max),
        ]
    }
}

/// The accuracy targets of a default f16 table (issue 3): one bound per line of [`Errors`], in
/// the same units. The one definition the test suite asserts (`bssrdf_tests::targets`), the
/// report draws and the README's accuracy section quotes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Targets {
    /// Relative profile error where 2πrR ≥ 1e-3 × the row's peak.
    pub profile_core: f64,
    /// Relative profile error where 2πrR ≥ 1e-6 × the row's peak.
    pub profile_tail: f64,
    /// Relative pdf error where pdf ≥ 1e-3 × peak.
    pub pdf_core: f64,
    /// Relative pdf error where pdf ≥ 1e-6 × peak.
    pub pdf_tail: f64,
    /// |cdf_table(r) − cdf_exact(r)|.
    pub cdf: f64,
    /// |cdf_exact(sample(u)) − u| for u ∈ [0, 0.999].
    pub sample: f64,
    /// |cdf_exact(sample(u)) − u| for u ∈ (0.999, 1).
    pub sample_top: f64,
    /// |ρ_eff table − exact|.
    pub rho_eff: f64,
    /// |albedo_from_rho_eff(ρ_exact(α')) − α'|.
    pub albedo_roundtrip: f64,
    /// Relative error of r_max(α', 0.999).
    pub r_max: f64,
}

impl Targets {
    /// What every default table in `tables/` meets (f16, off-grid points, α' ∈ [0, 0.9999]).
    pub const DEFAULT_TABLE: Targets = Targets {
        profile_core: 2e-3,
        profile_tail: 2e-2,
        pdf_core: 2e-3,
        pdf_tail: 2e-2,
        cdf: 5e-4,
        sample: 3e-4,
        sample_top: 3e-4,
        rho_eff: 2e-4,
        albedo_roundtrip: 2e-4,
        r_max: 2e-3,
    };

    /// (name, bound) pairs, with the names and in the order of [`Errors::lines`].
    pub fn lines(&self) -> [(&'static str, f64); 10] {
        let e = Errors::default().lines();
        let b = [
            self.profile_core,
            self.profile_tail,
            self.pdf_core,
            self.pdf_tail,
            self.cdf,
            self.sample,
            self.sample_top,
            self.rho_eff,
            self.albedo_roundtrip,
            self.r_max,
        ];
        core::array::from_fn(|i| (e[i].0, b[i]))
    }
}

impl Errors {
    /// (name, measured worst error, bound) per line, against `targets`.
    pub fn against(&self, targets: &Targets) -> [(&'static str, f64, f64); 10] {
        let (e, t) = (self.lines(), targets.lines());
        core::array::from_fn(|i| (e[i].0, e[i].1.error, t[i].1))
    }
}

/// How densely to measure.
#[derive(Clone, Copy, Debug)]
pub struct Plan {
    /// Albedos stratified over x ∈ [0.01, 1].
    pub albedos: usize,
    /// Extra albedos in [0.99, 1 − 1e-7] (and α' = 1).
    pub high_albedos: usize,
    /// Radii per albedo.
    pub radii: usize,
    /// Random numbers per albedo for the sampling check.
    pub us: usize,
}

impl Plan {
    /// What `bake` prints: quick enough for photon beam diffusion.
    pub const QUICK: Plan = Plan {
        albedos: 24,
        high_albedos: 8,
        radii: 96,
        us: 48,
    };
    /// What the accuracy suite asserts in CI: dense and off-grid, ~2.5× cheaper than
    /// [`THOROUGH`](Self::THOROUGH) (photon beam diffusion's exact quantiles dominate).
    pub const SUITE: Plan = Plan {
        albedos: 40,
        high_albedos: 16,
        radii: 112,
        us: 96,
    };
    /// The full sweep (reports, README figures, the suite's `--ignored` test).
    pub const THOROUGH: Plan = Plan {
        albedos: 64,
        high_albedos: 24,
        radii: 160,
        us: 128,
    };

    /// The albedos measured (low-discrepancy, so off any regular row grid).
    pub fn albedo_points(&self) -> Vec<f64> {
        let golden = 0.618_033_988_749_895;
        let mut v = Vec::new();
        for i in 0..self.albedos {
            let x = 0.01 + 0.99 * ((i as f64 + (i as f64 * golden).fract()) / self.albedos as f64);
            v.push(1.0 - x * x);
        }
        for i in 0..self.high_albedos {
            let s = (i as f64 + 0.5 + 0.3 * (i as f64 * golden).fract()) / self.high_albedos as f64;
            v.push(1.0 - 10f64.powf(-2.0 - 5.0 * s)); // α' ∈ [0.99, 1 − 1e-7], log-spaced in 1 − α'
        }
        v.push(1.0);
        v.retain(|a| (0.0..=1.0).contains(a));
        v
    }
}

/// Measures `table` against `model` at the plan's albedos.
pub fn measure(model: &dyn Model, table: &Table<'_>, plan: &Plan) -> Errors {
    measure_at(model, table, plan, &plan.albedo_points())
}

/// [`measure`], calling `done(1)` as each of the plan's albedos
/// ([`Plan::albedo_points`]) is finished (a progress bar's tick; from any thread).
pub fn measure_with_progress(
    model: &dyn Model,
    table: &Table<'_>,
    plan: &Plan,
    done: &(dyn Fn(u64) + Sync),
) -> Errors {
    measure_points(model, table, plan, &plan.albedo_points(), done)
}

/// Measures `table` against `model` at the given albedos (radii and u as in the plan).
pub fn measure_at(model: &dyn Model, table: &Table<'_>, plan: &Plan, albedos: &[f64]) -> Errors {
    measure_points(model, table, plan, albedos, &|_| {})
}

fn measure_points(
    model: &dyn Model,
    table: &Table<'_>,
    plan: &Plan,
    albedos: &[f64],
    done: &(dyn Fn(u64) + Sync),
) -> Errors {
    albedos
        .par_iter()
        .map(|&a| {
            let albedo = Albedo::new(a as f32);
            let at = Exact::of(albedo);
            let p = model.at(at.albedo());
            // Radii at exact quantiles on a √t grid (t = −ln(1−u)) up to u = 1 − 1e-6,
            // half-offset.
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
            let e = measure_point(p.as_ref(), table, albedo, at, &radii, &us);
            done(1);
            e
        })
        .reduce(Errors::default, Errors::merge)
}

/// The dense scans: every albedo region (including α' = 1 exactly and the intervals between
/// the last rows), every radius on a fixed log grid, and u all the way to 1.
#[derive(Clone, Copy, Debug)]
pub struct DensePlan {
    /// Radii per decade, log-spaced from [`r_min`](Self::r_min) to the row's r_end.
    pub per_decade: usize,
    /// Smallest radius scanned (mean free paths).
    pub r_min: f64,
    /// Albedos per table row interval, evenly spaced in the table's own albedo coordinate.
    pub per_row_interval: usize,
    /// Albedos per decade of 1 − α', from the smallest f32 step below 1 up to 1.
    pub absorption_per_decade: usize,
    /// u values spread over [0, 1): uniform, plus log-spaced towards 0 and towards 1.
    pub us: usize,
}

impl DensePlan {
    /// What the accuracy suite asserts and the report shows.
    pub const SUITE: DensePlan = DensePlan {
        per_decade: 64,
        r_min: 1e-5,
        per_row_interval: 2,
        absorption_per_decade: 8,
        us: 256,
    };
    /// A quick look (unit tests).
    pub const QUICK: DensePlan = DensePlan {
        per_decade: 16,
        r_min: 1e-5,
        per_row_interval: 1,
        absorption_per_decade: 2,
        us: 64,
    };

    /// The albedos scanned for `table`: α' = 0 and 1; 1 − α' log-spaced from 1e-12 to 1 (as
    /// absorption fractions: an f32 α' cannot come closer to 1 than 2⁻²⁴); f32 α' log-spaced in
    /// 1 − α' from 2⁻²⁴ to 1; and `per_row_interval` points inside every row interval of the
    /// table's own axis (none on a row).
    pub fn albedo_points(&self, table: &Table<'_>) -> Vec<Albedo> {
        let h = table.header();
        let mut v = vec![Albedo::ZERO, Albedo::ONE];
        let log_points = |lo: f64| {
            let n = (-lo.log10() * self.absorption_per_decade as f64).ceil() as usize;
            (0..=n).map(move |i| lo * (1.0 / lo).powf(i as f64 / n as f64))
        };
        v.extend(log_points(1e-12).map(|a| Albedo::from_absorption(a as f32)));
        v.extend(log_points(2f64.powi(-24)).map(|a| Albedo::new((1.0 - a) as f32)));
        let rows = usize::from(h.n_albedo);
        for i in 0..rows - 1 {
            for j in 0..self.per_row_interval {
                let f = (j as f64 + 0.5) / self.per_row_interval as f64;
                let x = (i as f64 + f) / (rows - 1) as f64;
                let a = h.albedo_axis.absorption_f64(x);
                v.push(if a < 0.5 {
                    Albedo::from_absorption(a as f32)
                } else {
                    Albedo::new((1.0 - a) as f32)
                });
            }
        }
        v
    }

    /// The radii scanned at albedo `albedo`: log-spaced from `r_min` to just below r_end.
    pub fn radii(&self, table: &Table<'_>, albedo: Albedo) -> Vec<f64> {
        let r_end = f64::from(table.r_end(albedo));
        let n = ((r_end / self.r_min).log10() * self.per_decade as f64).ceil() as usize;
        (0..n)
            .map(|k| self.r_min * (r_end / self.r_min).powf((k as f64 + 0.5) / n as f64))
            .filter(|&r| r < r_end)
            .collect()
    }

    /// The u values scanned: a third uniform on (0, 1), a third log-spaced from 1e-7 to ½, a
    /// third log-spaced in 1 − u from 1e-6 to ½.
    pub fn us(&self) -> Vec<f64> {
        let third = self.us / 3;
        let mut v = Vec::new();
        for k in 0..third {
            let s = (k as f64 + 0.5) / third as f64;
            v.push(s);
            let low = 1e-7 * (0.5f64 / 1e-7).powf(s);
            v.push(low);
            v.push(1.0 - 1e-6 * (0.5f64 / 1e-6).powf(s));
        }
        v
    }
}

/// Measures `table` against `model` on the dense scans of `plan` (see [`DensePlan`]).
pub fn measure_dense(model: &dyn Model, table: &Table<'_>, plan: &DensePlan) -> Errors {
    let us = plan.us();
    plan.albedo_points(table)
        .par_iter()
        .map(|&albedo| {
            let at = Exact::of(albedo);
            let p = model.at(at.albedo());
            measure_point(
                p.as_ref(),
                table,
                albedo,
                at,
                &plan.radii(table, albedo),
                &us,
            )
        })
        .reduce(Errors::default, Errors::merge)
}

/// The exact (f64) albedo a table query's [`Albedo`] stands for.
#[derive(Clone, Copy, Debug)]
struct Exact {
    absorption: f64,
}

impl Exact {
    /// The more precise of the two halves decides (both are exact f32 values).
    fn of(a: Albedo) -> Exact {
        Exact {
            absorption: if a.absorption() < 0.5 {
                f64::from(a.absorption())
            } else {
                1.0 - f64::from(a.albedo())
            },
        }
    }
    fn albedo(self) -> f64 {
        1.0 - self.absorption
    }
}

/// Every error line at one albedo (the model `p` built at exactly `a`), at the given radii
/// and u values. The sample line counts u ≤ 0.999; u above it goes to [`Errors::sample_top`].
fn measure_point(
    p: &dyn Profile,
    table: &Table<'_>,
    af: Albedo,
    a: Exact,
    radii: &[f64],
    us: &[f64],
) -> Errors {
    let mut e = Errors::default();
    let exact_pdf: Vec<f64> = radii.iter().map(|&r| p.pdf(r)).collect();
    let peak = exact_pdf.iter().cloned().fold(0.0, f64::max);
    let rho = p.rho_eff();
    for (&r, &pe) in radii.iter().zip(&exact_pdf) {
        let rel = |t: f64, x: f64| ((t - x) / x).abs();
        let pdf_err = rel(f64::from(table.pdf(af, r as f32)), pe);
        let prof_err = if a.albedo() > 0.0 {
            rel(f64::from(table.profile(af, r as f32)), p.profile(r))
        } else {
            0.0
        };
        if pe >= 1e-3 * peak {
            e.pdf_core.see(pdf_err, a, r);
            e.profile_core.see(prof_err, a, r);
        }
        if pe >= 1e-6 * peak {
            e.pdf_tail.see(pdf_err, a, r);
            e.profile_tail.see(prof_err, a, r);
        }
        e.cdf
            .see((f64::from(table.cdf(af, r as f32)) - p.cdf(r)).abs(), a, r);
    }
    for &u in us {
        let r = f64::from(table.sample(af, u as f32));
        // The u the table was asked for is the f32 one.
        let uf = f64::from(u as f32);
        let err = (p.cdf(r) - uf).abs();
        if uf <= 0.999 {
            e.sample.see(err, a, uf);
        } else {
            e.sample_top.see(err, a, uf);
        }
    }
    e.rho_eff
        .see((f64::from(table.rho_eff(af)) - rho).abs(), a, 0.0);
    e.albedo_roundtrip.see(
        (f64::from(table.albedo_from_rho_eff(rho as f32)) - a.albedo()).abs(),
        a,
        rho,
    );
    let rm = p.r_max(R_MAX_QUANTILE_F64);
    e.r_max.see(
        ((f64::from(table.r_max(af, R_MAX_QUANTILE)) - rm) / rm).abs(),
        a,
        0.999,
    );
    e
}
