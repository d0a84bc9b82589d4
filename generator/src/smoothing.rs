//! Whittaker–Henderson smoothing of noisy tallies, with the smoothing strength chosen by the
//! discrepancy principle.
//!
//! Given values y_i with weights w_i = 1/σ_i², the smooth z minimises
//! Σ w_i (y_i − z_i)² + λ Σ (Δ³z)_i²: a penalised least-squares fit whose null space is the
//! quadratics. λ is the largest value for which the fit still agrees with the data to within
//! their noise, Σ w_i (y_i − z_i)² = m (the number of weighted points, the expected χ² of the
//! true curve): the smoothest curve the data cannot reject, without a tuning constant.

/// Solves the symmetric positive definite system `a x = b` (dense Cholesky, n ≲ 200).
fn cholesky_solve(a: &mut [f64], b: &mut [f64], n: usize) -> bool {
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= a[j * n + k] * a[j * n + k];
        }
        if !(d > 0.0) {
            return false;
        }
        let d = d.sqrt();
        a[j * n + j] = d;
        for i in j + 1..n {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= a[i * n + k] * a[j * n + k];
            }
            a[i * n + j] = s / d;
        }
    }
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= a[i * n + k] * b[k];
        }
        b[i] = s / a[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= a[k * n + i] * b[k];
        }
        b[i] = s / a[i * n + i];
    }
    true
}

/// The penalised fit for one λ.
fn fit(y: &[f64], w: &[f64], lambda: f64) -> Option<Vec<f64>> {
    let n = y.len();
    let mut a = vec![0.0; n * n];
    for i in 0..n {
        a[i * n + i] = w[i];
    }
    // Rows of the third-difference operator: (−1, 3, −3, 1) at i..i+3.
    const D: [f64; 4] = [-1.0, 3.0, -3.0, 1.0];
    for r in 0..n.saturating_sub(3) {
        for p in 0..4 {
            for q in 0..4 {
                a[(r + p) * n + r + q] += lambda * D[p] * D[q];
            }
        }
    }
    let mut b: Vec<f64> = (0..n).map(|i| w[i] * y[i]).collect();
    cholesky_solve(&mut a, &mut b, n).then_some(b)
}

/// The Whittaker–Henderson smooth of `y` (weights `w` = 1/σ², 0 for missing points), λ by the
/// discrepancy principle. Returns the data unchanged when there are fewer than five weighted
/// points (nothing to smooth) and the least-squares quadratic's values when even the
/// smoothest fit stays within the noise.
#[cfg(test)]
pub(crate) fn smooth(y: &[f64], w: &[f64]) -> Vec<f64> {
    let m = w.iter().filter(|&&x| x > 0.0).count();
    smooth_to(y, w, m as f64)
}

/// [`smooth`] with the χ² the fit may reach given explicitly (Σ over points of the expected
/// χ² contribution: 1 for a fully weighted point, less for down-weighted ones).
pub(crate) fn smooth_to(y: &[f64], w: &[f64], target: f64) -> Vec<f64> {
    match discrepancy_ln_lambda(y, w, target) {
        Some(ln_lambda) => smooth_with(y, w, ln_lambda),
        None => y.to_vec(),
    }
}

/// Bounds of ln λ (relative to the mean weight) where the normal equations stay well
/// conditioned (κ ≲ 1e9).
const LN_LAMBDA_RANGE: (f64, f64) = (-10.0, 16.0);

/// The discrepancy principle's ln λ (relative to the mean weight) for [`smooth_to`]: the
/// largest in [`LN_LAMBDA_RANGE`] whose fit keeps χ² ≤ `target`. None when there are fewer
/// than five weighted points (nothing to smooth).
pub(crate) fn discrepancy_ln_lambda(y: &[f64], w: &[f64], target: f64) -> Option<f64> {
    let m = w.iter().filter(|&&x| x > 0.0).count();
    if m < 5 || y.len() != w.len() {
        return None;
    }
    let chi2 = |z: &[f64]| -> f64 {
        y.iter()
            .zip(z)
            .zip(w)
            .map(|((a, b), w)| w * (a - b) * (a - b))
            .sum()
    };
    // χ²(λ) increases with λ: bisect ln λ.
    let within = |ln_lambda: f64| fit_relative(y, w, ln_lambda).is_some_and(|z| chi2(&z) <= target);
    let (mut lo, mut hi) = LN_LAMBDA_RANGE;
    if within(hi) {
        return Some(hi);
    }
    for _ in 0..50 {
        let mid = 0.5 * (lo + hi);
        if within(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(lo)
}

/// The Whittaker–Henderson fit at a given ln λ (relative to the mean weight, clamped to
/// [`LN_LAMBDA_RANGE`]); the data unchanged when there are fewer than five weighted points
/// or the system is singular.
pub(crate) fn smooth_with(y: &[f64], w: &[f64], ln_lambda: f64) -> Vec<f64> {
    let m = w.iter().filter(|&&x| x > 0.0).count();
    if m < 5 || y.len() != w.len() {
        return y.to_vec();
    }
    let ln_lambda = ln_lambda.clamp(LN_LAMBDA_RANGE.0, LN_LAMBDA_RANGE.1);
    fit_relative(y, w, ln_lambda).unwrap_or_else(|| y.to_vec())
}

/// [`fit`] with λ = e^ln_lambda times the mean positive weight.
fn fit_relative(y: &[f64], w: &[f64], ln_lambda: f64) -> Option<Vec<f64>> {
    let m = w.iter().filter(|&&x| x > 0.0).count();
    let mean_w = w.iter().sum::<f64>() / m as f64;
    fit(y, w, ln_lambda.exp() * mean_w)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix;

    fn gauss(rng: &mut SplitMix) -> f64 {
        // Box–Muller from two uniforms.
        let u1 = ((rng.next_u64() >> 11) as f64 + 1.0) / (1u64 << 53) as f64;
        let u2 = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    #[test]
    fn quadratics_pass_through_and_noise_is_reduced() {
        let n = 100;
        let truth: Vec<f64> = (0..n)
            .map(|i| {
                let x = i as f64 / n as f64;
                -3.0 * x + (6.0 * x).sin()
            })
            .collect();
        let sigma = 0.05;
        let mut rng = SplitMix(5);
        let y: Vec<f64> = truth.iter().map(|t| t + sigma * gauss(&mut rng)).collect();
        let w = vec![1.0 / (sigma * sigma); n];
        let z = smooth(&y, &w);
        let rms = |a: &[f64]| {
            (a.iter()
                .zip(&truth)
                .map(|(a, t)| (a - t) * (a - t))
                .sum::<f64>()
                / n as f64)
                .sqrt()
        };
        // Noise-free data cannot be rejected by the fit: smoothing reduces error ≥ 2×.
        assert!(rms(&z) < 0.5 * rms(&y), "{} vs {}", rms(&z), rms(&y));
        // An exact quadratic is in the null space: returned unchanged.
        let q: Vec<f64> = (0..n)
            .map(|i| 1.0 + 0.1 * i as f64 - 0.01 * (i * i) as f64)
            .collect();
        let zq = smooth(&q, &vec![1.0; n]);
        for (a, b) in q.iter().zip(&zq) {
            assert!((a - b).abs() < 1e-6 * (1.0 + a.abs()));
        }
    }

    #[test]
    fn missing_points_are_interpolated() {
        let n = 40;
        let y: Vec<f64> = (0..n).map(|i| (i as f64 * 0.1).powi(2)).collect();
        let mut w = vec![1e4; n];
        w[20] = 0.0;
        let mut y2 = y.clone();
        y2[20] = 1e6;
        let z = smooth(&y2, &w);
        assert!((z[20] - y[20]).abs() < 1e-3, "{}", z[20]);
    }
}
