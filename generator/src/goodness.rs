//! Goodness of fit of a table's `sample` against its own `pdf`: Pearson's chi-square over
//! equal-probability bins, with its p-value, and the rms bin-mass discrepancy it implies.
//!
//! Bin edges come from the table's pdf alone (fine quadrature of `pdf`, then inversion of that
//! cumulative sum), never from `sample`, so the test can fail. Samples use fixed-seed SplitMix64
//! streams, one per chunk, and counts are summed, so the result is identical on any number of
//! threads.

use crate::rng::SplitMix;
use bssrdf_runtime::Table;
use rayon::prelude::*;

/// Outcome of one chi-square test.
#[derive(Clone, Debug)]
pub struct ChiSquare {
    /// Albedo tested.
    pub albedo: f32,
    /// Number of samples drawn.
    pub samples: u64,
    /// Number of equal-probability bins.
    pub bins: usize,
    /// Pearson's statistic Σ (O − E)² / E.
    pub statistic: f64,
    /// Degrees of freedom (bins − 1).
    pub dof: usize,
    /// P(χ²_dof ≥ statistic).
    pub p_value: f64,
    /// √(max(0, χ² − dof) / samples): the rms relative discrepancy between the bins' sampled
    /// and pdf masses that the excess of χ² over its mean implies (0 for a perfect sampler, up
    /// to noise of order √(2·dof)/samples inside the root).
    pub rms_relative_discrepancy: f64,
    /// Largest |O − E| / √E over the bins, and that bin.
    pub worst: (f64, usize),
    /// Observed counts per bin.
    pub observed: Vec<u64>,
    /// The bin edges (radii), `bins + 1` of them, the last +∞.
    pub edges: Vec<f64>,
}

/// ∫₀^r pdf on a fine grid r = r_end s² (Simpson per cell), as (radii, cumulative mass).
pub fn pdf_cumulative(t: &Table<'_>, albedo: f32, cells: usize) -> (Vec<f64>, Vec<f64>) {
    let r_end = f64::from(t.r_end(albedo));
    let f = |s: f64| {
        let r = r_end * s * s;
        f64::from(t.pdf(albedo, r as f32)) * 2.0 * s * r_end
    };
    let mut radii = vec![0.0; cells + 1];
    let mut cum = vec![0.0; cells + 1];
    for i in 0..cells {
        let (s0, s1) = (i as f64 / cells as f64, (i + 1) as f64 / cells as f64);
        let h = s1 - s0;
        cum[i + 1] = cum[i] + h / 6.0 * (f(s0) + 4.0 * f(0.5 * (s0 + s1)) + f(s1));
        radii[i + 1] = r_end * s1 * s1;
    }
    (radii, cum)
}

/// Runs the test: `samples` draws of `t.sample(albedo, u)` with seed `seed`, `bins`
/// equal-probability bins under `t.pdf(albedo, ·)`.
pub fn chi_square(t: &Table<'_>, albedo: f32, samples: u64, bins: usize, seed: u64) -> ChiSquare {
    let bins = bins.max(2);
    let (radii, cum) = pdf_cumulative(t, albedo, 200_000);
    let total = *cum.last().unwrap_or(&1.0);
    let mut edges = vec![0.0];
    let mut j = 0;
    for k in 1..bins {
        let target = total * k as f64 / bins as f64;
        while j + 1 < cum.len() - 1 && cum[j + 1] < target {
            j += 1;
        }
        let span = (cum[j + 1] - cum[j]).max(f64::MIN_POSITIVE);
        let fr = ((target - cum[j]) / span).clamp(0.0, 1.0);
        edges.push(radii[j] + fr * (radii[j + 1] - radii[j]));
    }
    edges.push(f64::INFINITY);
    const CHUNK: u64 = 1 << 20;
    let chunks = samples.div_ceil(CHUNK);
    let observed = (0..chunks)
        .into_par_iter()
        .map(|c| {
            let mut rng = SplitMix(seed ^ (c.wrapping_mul(0xD1B5_4A32_D192_ED03)));
            let n = CHUNK.min(samples - c * CHUNK);
            let mut counts = vec![0u64; bins];
            for _ in 0..n {
                let r = f64::from(t.sample(albedo, rng.next_f32()));
                let k = edges.partition_point(|&e| e <= r).saturating_sub(1);
                counts[k.min(bins - 1)] += 1;
            }
            counts
        })
        .reduce(
            || vec![0u64; bins],
            |mut a, b| {
                a.iter_mut().zip(&b).for_each(|(x, y)| *x += y);
                a
            },
        );
    let e = samples as f64 / bins as f64;
    let mut statistic = 0.0;
    let mut worst = (0.0f64, 0usize);
    for (k, &o) in observed.iter().enumerate() {
        let d = o as f64 - e;
        statistic += d * d / e;
        let z = d / e.sqrt();
        if z.abs() > worst.0.abs() {
            worst = (z, k);
        }
    }
    let dof = bins - 1;
    ChiSquare {
        albedo,
        samples,
        bins,
        statistic,
        dof,
        p_value: chi_square_survival(statistic, dof as f64),
        rms_relative_discrepancy: ((statistic - dof as f64).max(0.0) / samples as f64).sqrt(),
        worst,
        observed,
        edges,
    }
}

/// P(χ²_k ≥ x) = Q(k/2, x/2), the regularised upper incomplete gamma function (series below
/// a + 1, Lentz continued fraction above; relative accuracy ~1e-14).
pub fn chi_square_survival(x: f64, k: f64) -> f64 {
    if !(x > 0.0) {
        return 1.0;
    }
    let (a, x) = (0.5 * k, 0.5 * x);
    let ln_pre = a * x.ln() - x - ln_gamma(a);
    if x < a + 1.0 {
        // P(a, x) by its series; Q = 1 − P.
        let (mut term, mut sum, mut n) = (1.0 / a, 1.0 / a, a);
        for _ in 0..10_000 {
            n += 1.0;
            term *= x / n;
            sum += term;
            if term < sum * 1e-16 {
                break;
            }
        }
        (1.0 - sum * ln_pre.exp()).clamp(0.0, 1.0)
    } else {
        let tiny = 1e-300;
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / tiny;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..10_000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < tiny {
                d = tiny;
            }
            c = b + an / c;
            if c.abs() < tiny {
                c = tiny;
            }
            d = 1.0 / d;
            let delta = d * c;
            h *= delta;
            if (delta - 1.0).abs() < 1e-16 {
                break;
            }
        }
        (ln_pre.exp() * h).clamp(0.0, 1.0)
    }
}

/// ln Γ(x) for x > 0 (Lanczos, g = 7, 9 terms; ~1e-15).
fn ln_gamma(x: f64) -> f64 {
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut s = C[0];
    for (i, &c) in C.iter().enumerate().skip(1) {
        s += c / (x + i as f64);
    }
    let t = x + 7.5;
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + s.ln()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn survival_matches_published_critical_values() {
        // Upper-tail critical values (NIST/SEMATECH e-Handbook, table 1.3.6.7.4).
        for (x, k, p) in [
            (3.841, 1.0, 0.05),
            (6.635, 1.0, 0.01),
            (18.307, 10.0, 0.05),
            (23.209, 10.0, 0.01),
            (124.342, 100.0, 0.05),
            (135.807, 100.0, 0.01),
            (149.449, 100.0, 0.001),
        ] {
            let got = chi_square_survival(x, k);
            assert!(
                (got - p).abs() < 2e-3 * p + 1e-5,
                "χ²({k}) ≥ {x}: {got} vs {p}"
            );
        }
        // Exact closed form for k = 2: e^{−x/2}.
        for x in [0.1, 1.0, 7.0, 40.0] {
            assert!((chi_square_survival(x, 2.0) - (-0.5f64 * x).exp()).abs() < 1e-13);
        }
    }

    #[test]
    fn ln_gamma_known_values() {
        assert!(ln_gamma(1.0).abs() < 1e-14);
        assert!((ln_gamma(0.5) - 0.5 * std::f64::consts::PI.ln()).abs() < 1e-14);
        assert!((ln_gamma(10.0) - 362_880f64.ln()).abs() < 1e-12);
    }
}
