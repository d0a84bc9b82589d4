//! Measuring a baked table against its exact model at off-grid points.
//!
//! Albedos are stratified in x = √(1 − α') over α' ∈ [0, 0.9999] with extra points in
//! [0.99, 0.9999], each placed between table rows by a low-discrepancy offset; radii are the
//! exact model's quantiles on a t = −ln(1 − u) grid out to u = 1 − 1e-6 (where the energy is,
//! and the far tail), so every comparison is off the table's nodes.

use bssrdf_runtime::Table;
use rayon::prelude::*;
use serde::Serialize;

use crate::models::Model;

/// A worst error and where it happened.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct Worst {
    /// The error.
    pub error: f64,
    /// α' where it occurred.
    pub albedo: f64,
    /// Radius (or u, for sampling errors) where it occurred.
    pub at: f64,
}

impl Worst {
    fn see(&mut self, error: f64, albedo: f64, at: f64) {
        if error > self.error || error.is_nan() {
            *self = Worst { error, albedo, at };
        }
    }
    fn merge(mut self, o: Worst) -> Worst {
        self.see(o.error, o.albedo, o.at);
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
            rho_eff: self.rho_eff.merge(o.rho_eff),
            albedo_roundtrip: self.albedo_roundtrip.merge(o.albedo_roundtrip),
            r_max: self.r_max.merge(o.r_max),
        }
    }

    /// (name, worst) pairs in report order.
    pub fn lines(&self) -> [(&'static str, Worst); 9] {
        [
            ("profile (≥1e-3 peak)", self.profile_core),
            ("profile (≥1e-6 peak)", self.profile_tail),
            ("pdf (≥1e-3 peak)", self.pdf_core),
            ("pdf (≥1e-6 peak)", self.pdf_tail),
            ("cdf", self.cdf),
            ("sample |cdf(sample(u))−u|", self.sample),
            ("rho_eff (abs)", self.rho_eff),
            ("albedo_from_rho_eff (abs)", self.albedo_roundtrip),
            ("r_max(0.999) (rel)", self.r_max),
        ]
    }
}

/// How densely to measure.
#[derive(Clone, Copy, Debug)]
pub struct Plan {
    /// Albedos stratified over x ∈ [0.01, 1].
    pub albedos: usize,
    /// Extra albedos in [0.99, 0.9999].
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
            v.push(1.0 - 10f64.powf(-2.0 - 2.0 * s)); // α' ∈ [0.99, 0.9999], log-spaced in 1 − α'
        }
        v.retain(|a| (0.0..=0.9999).contains(a));
        v
    }
}

/// Measures `table` against `model` at the plan's albedos.
pub fn measure(model: &dyn Model, table: &Table<'_>, plan: &Plan) -> Errors {
    measure_at(model, table, plan, &plan.albedo_points())
}

/// Measures `table` against `model` at the given albedos (radii and u as in the plan).
pub fn measure_at(model: &dyn Model, table: &Table<'_>, plan: &Plan, albedos: &[f64]) -> Errors {
    albedos
        .par_iter()
        .map(|&a| measure_albedo(model, table, plan, a))
        .reduce(Errors::default, Errors::merge)
}

fn measure_albedo(model: &dyn Model, table: &Table<'_>, plan: &Plan, a: f64) -> Errors {
    let mut e = Errors::default();
    let p = model.at(a);
    let af = a as f32;
    // Radii at exact quantiles on a √t grid (t = −ln(1−u)) up to u = 1 − 1e-6, half-offset.
    let t_max = -(1e-6f64).ln();
    let radii: Vec<f64> = (0..plan.radii)
        .map(|k| {
            let s = (k as f64 + 0.5) / plan.radii as f64;
            let u = -(-(s * s * t_max)).exp_m1();
            p.sample(u)
        })
        .collect();
    let exact_pdf: Vec<f64> = radii.iter().map(|&r| p.pdf(r)).collect();
    let peak = exact_pdf.iter().cloned().fold(0.0, f64::max);
    let rho = p.rho_eff();
    for (&r, &pe) in radii.iter().zip(&exact_pdf) {
        let rel = |t: f64, x: f64| ((t - x) / x).abs();
        let pdf_err = rel(f64::from(table.pdf(af, r as f32)), pe);
        let prof_err = if a > 0.0 {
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
    for k in 0..plan.us {
        let u = (k as f64 + 0.5) / plan.us as f64 * 0.999;
        let r = f64::from(table.sample(af, u as f32));
        e.sample.see((p.cdf(r) - u).abs(), a, u);
    }
    e.rho_eff
        .see((f64::from(table.rho_eff(af)) - rho).abs(), a, 0.0);
    e.albedo_roundtrip.see(
        (f64::from(table.albedo_from_rho_eff(rho as f32)) - a).abs(),
        a,
        rho,
    );
    let rm = p.r_max(0.999);
    e.r_max.see(
        ((f64::from(table.r_max(af, 0.999)) - rm) / rm).abs(),
        a,
        0.999,
    );
    e
}
