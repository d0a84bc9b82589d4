//! The asymptotic decay constant of transport: far from a source in an infinite medium the
//! flux falls like e^{−κ d}, κ per unreduced mean free path the smallest decay rate the medium
//! supports (the discrete eigenvalue ν₀ = 1/κ of the transport equation). The Monte Carlo
//! model's smoothing reference decays at this rate, so the tallied ratio to it is flat in the
//! far tail (and what is extrapolated past the last reliable bin is a constant, not a slope).

/// κ of isotropic scattering with single-scattering albedo a: the root in [0, 1) of
/// a artanh(κ) = κ (Case & Zweifel), ≈ √(3(1 − a)) near a = 1 and → 1 as a → 0.
pub(crate) fn isotropic(a: f64) -> f64 {
    if a >= 1.0 {
        return 0.0;
    }
    // f(κ) = a artanh κ − κ is > 0 near 1 and < 0 just above 0 (for a < 1): bisect.
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid == lo || mid == hi {
            break;
        }
        if a * mid.atanh() > mid {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Legendre orders of the P_N system behind [`henyey_greenstein`]: HG's moments g^l are below
/// 1e-18 of the first by l = 400 for |g| ≤ 0.9, so the truncation does not move ν₀.
const ORDERS: usize = 400;

/// κ for Henyey–Greenstein scattering of anisotropy g and single-scattering albedo a.
///
/// With the phase function's Legendre moments f_l = g^l, a plane-wave solution
/// ψ(x, μ) = e^{−x/ν} Σ (2l+1)/2 g_l P_l(μ) needs (l+1) g_{l+1} + l g_{l−1} = ν h_l g_l with
/// h_l = (2l+1)(1 − a f_l): ν is an eigenvalue of that tridiagonal recurrence. Its largest
/// eigenvalue, once ν > 1, is the discrete one (the rest fill the continuum [−1, 1] as the
/// order grows). The recurrence is similar to the symmetric tridiagonal matrix with zero
/// diagonal and off-diagonals (l+1)/√(h_l h_{l+1}), whose largest eigenvalue a Sturm count
/// bisects. At g = 0 this is [`isotropic`] (a test checks both). When no eigenvalue lies
/// above 1 (a → 0, where ν₀ → 1 exponentially closely) κ is 1, the uncollided rate.
pub(crate) fn henyey_greenstein(a: f64, g: f64) -> f64 {
    if a >= 1.0 {
        return 0.0;
    }
    let a = a.max(0.0);
    let h: Vec<f64> = (0..=ORDERS)
        .map(|l| (2 * l + 1) as f64 * (1.0 - a * g.powi(l as i32)))
        .collect();
    let off2: Vec<f64> = (0..ORDERS)
        .map(|l| ((l + 1) as f64).powi(2) / (h[l] * h[l + 1]))
        .collect();
    // Eigenvalues below x: the negative pivots of the LDLᵀ of (T − x).
    let below = |x: f64| {
        let mut count = 0;
        let mut d = -x;
        for l in 0..=ORDERS {
            if l > 0 {
                let pivot = if d == 0.0 { f64::MIN_POSITIVE } else { d };
                d = -x - off2[l - 1] / pivot;
            }
            if d < 0.0 {
                count += 1;
            }
        }
        count
    };
    // Gershgorin bounds the spectrum; ν₀ > 1 when there is a discrete eigenvalue.
    let top = (0..=ORDERS)
        .map(|l| {
            let left = if l > 0 { off2[l - 1].sqrt() } else { 0.0 };
            let right = if l < ORDERS { off2[l].sqrt() } else { 0.0 };
            left + right
        })
        .fold(0.0, f64::max);
    if below(1.0) == ORDERS + 1 {
        return 1.0;
    }
    let (mut lo, mut hi) = (1.0f64, top.max(1.0) * 2.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid == lo || mid == hi {
            break;
        }
        if below(mid) == ORDERS + 1 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    1.0 / (0.5 * (lo + hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn isotropic_is_the_published_one() {
        // Case & Zweifel's ν₀ (also Bell & Glasstone, table 2.1), and the diffusion limit.
        for (albedo, nu) in [(0.5, 0.9575), (0.9, 0.5254), (0.99, 0.1725)] {
            let got = isotropic(albedo);
            assert!((got - nu).abs() < 1e-4, "α'={albedo}: {got}");
            assert!((albedo * got.atanh() - got).abs() < 1e-12);
        }
        let near = isotropic(0.9999);
        assert!((near / (3.0f64 * 1e-4).sqrt() - 1.0).abs() < 1e-3, "{near}");
        assert_eq!(isotropic(1.0), 0.0);
        assert!(isotropic(1e-3) > 0.999_999);
    }

    #[test]
    fn the_eigenvalue_route_is_case_s_relation_at_g_0() {
        for a in [0.3, 0.5, 0.7, 0.9, 0.99, 0.9999] {
            let (e, c) = (henyey_greenstein(a, 0.0), isotropic(a));
            assert!((e / c - 1.0).abs() < 1e-10, "a={a}: {e} vs {c}");
        }
    }

    #[test]
    fn forward_scattering_decays_slower_and_meets_diffusion_near_a_1() {
        for g in [0.5, 0.8, 0.9] {
            // Per reduced mean free path σ't = σt(1 − ag), κ/(1 − ag) → √(3(1 − a)/(1 − ag))
            // = √(3(1 − α')), the diffusion limit every g shares.
            for a in [0.9999, 0.99999] {
                let reduced = henyey_greenstein(a, g) / (1.0 - a * g);
                let diffusion = (3.0 * (1.0 - a) / (1.0 - a * g)).sqrt();
                assert!(
                    (reduced / diffusion - 1.0).abs() < 3e-3,
                    "g={g} a={a}: {reduced} vs {diffusion}"
                );
            }
            // Forward scattering carries light farther: slower decay per unreduced mfp, and
            // monotone in a.
            let mut last = 1.0;
            for a in [0.2, 0.5, 0.8, 0.95, 0.99] {
                let k = henyey_greenstein(a, g);
                assert!(k < isotropic(a) && k < last, "g={g} a={a}: {k}");
                last = k;
            }
        }
    }
}
