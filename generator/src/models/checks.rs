//! Property checks every exact model must pass (used by each model's unit tests).
//!
//! They compare the model's closed forms (or its own quadrature bookkeeping) with fresh,
//! independent adaptive quadrature of its profile, and check the inverse CDF and albedo
//! inversion as round trips.

use super::Model;
use crate::quad::{integrate, integrate_to_infinity};
use core::f64::consts::PI;

/// Albedos covering both ends of the axis.
pub(crate) const ALBEDOS: [f64; 9] = [0.0, 0.01, 0.3, 0.7, 0.9, 0.99, 0.999, 0.9999, 1.0];

fn rel(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / a.abs().max(b.abs())
    }
}

/// Runs every check with relative tolerance `tol` on the quadrature comparisons.
pub(crate) fn all_checks(m: &dyn Model, tol: f64) {
    for &a in &ALBEDOS {
        let p = m.at(a);
        let scale = p.length_scale();
        // ρ_eff against quadrature of the profile.
        if a > 0.0 {
            let q = integrate_to_infinity(|r| 2.0 * PI * r * p.profile(r), 0.0, 0.25, 1e-13);
            assert!(
                rel(q, p.rho_eff()) < tol,
                "α'={a}: ρ_eff {} vs quadrature {q}",
                p.rho_eff()
            );
        }
        let total = integrate_to_infinity(|r| p.pdf(r), 0.0, 0.25, 1e-13);
        assert!(rel(total, 1.0) < tol, "α'={a}: ∫pdf = {total}");
        for &r in &[1e-4, 0.01, 0.3, 1.0, 3.0, 10.0 * scale, 100.0 * scale] {
            if p.ccdf(r) < 1e-10 {
                continue; // too far out for the finite-difference and round-trip checks
            }
            let head = integrate(|x| p.pdf(x), 0.0, r, 1e-13, 0.0);
            let tail = integrate_to_infinity(|x| p.pdf(x), r, r.max(0.25), 1e-13);
            assert!(
                rel(head, p.cdf(r)) < tol,
                "α'={a} r={r}: cdf {} vs {head}",
                p.cdf(r)
            );
            assert!(
                rel(tail, p.ccdf(r)) < tol,
                "α'={a} r={r}: ccdf {} vs {tail}",
                p.ccdf(r)
            );
            assert!((p.cdf(r) + p.ccdf(r) - 1.0).abs() < 1e-13);
            // cdf′ = pdf (central difference, step small against the local scale).
            let h = 1e-5 * r;
            let fd = if p.cdf(r) <= 0.5 {
                (p.cdf(r + h) - p.cdf(r - h)) / (2.0 * h)
            } else {
                (p.ccdf(r - h) - p.ccdf(r + h)) / (2.0 * h)
            };
            assert!(
                rel(fd, p.pdf(r)) < 1e-6,
                "α'={a} r={r}: cdf′ {fd} vs pdf {}",
                p.pdf(r)
            );
            // The inverse CDF undoes the CDF, on whichever side is accurate.
            let u = p.cdf(r);
            let back = if u <= 0.5 {
                p.sample(u)
            } else {
                p.sample(1.0 - p.ccdf(r))
            };
            let slack = if u > 0.5 {
                1e-16 / (p.pdf(r) * r).max(1e-300)
            } else {
                0.0
            };
            assert!(
                rel(back, r) < 1e-12 + slack,
                "α'={a} r={r}: sample(cdf) = {back}"
            );
        }
        assert_eq!(p.sample(0.0), 0.0);
        assert_eq!(p.sample(1.0), f64::INFINITY);
        for u in [1e-6, 0.1, 0.5, 0.9, 0.999] {
            let r = p.sample(u);
            assert!(
                (p.cdf(r) - u).abs() < 1e-13 * u.max(1e-3),
                "α'={a} u={u}: {}",
                p.cdf(r)
            );
        }
        assert!((p.r_max(0.999) - p.sample(0.999)).abs() == 0.0);
    }
    // The albedo inversion round-trips across the axis.
    for &a in &[0.05, 0.5, 0.9, 0.99, 0.9999] {
        let back = m.albedo_from_rho_eff(m.rho_eff(a));
        assert!((back - a).abs() < 1e-11, "albedo {a} → {back}");
    }
    assert_eq!(m.albedo_from_rho_eff(-1.0), 0.0);
    assert_eq!(m.albedo_from_rho_eff(2.0), 1.0);
}
