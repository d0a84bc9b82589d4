//! Adaptive Gauss–Kronrod quadrature (G10/K21, global bisection), a semi-infinite driver, and
//! fixed-order Gauss–Legendre rules with the Legendre series of their interpolants.
//!
//! The exact models need integrals converged to ~1e-12 relative, including integrands with
//! integrable peaks of width `r` near the origin (photon beam diffusion as r → 0). The driver
//! [`integrate_to_infinity`] therefore splits `[a, ∞)` into geometrically growing panels that
//! start at the caller's length scale, and integrates each adaptively.

/// Kronrod abscissae on [-1, 1] (positive half, descending; the last is the centre).
const XGK: [f64; 11] = [
    0.995_657_163_025_808_1,
    0.973_906_528_517_171_7,
    0.930_157_491_355_708_2,
    0.865_063_366_688_984_5,
    0.780_817_726_586_416_9,
    0.679_409_568_299_024_4,
    0.562_757_134_668_604_7,
    0.433_395_394_129_247_2,
    0.294_392_862_701_460_2,
    0.148_874_338_981_631_2,
    0.0,
];
/// Kronrod weights matching [`XGK`].
const WGK: [f64; 11] = [
    0.011_694_638_867_371_874,
    0.032_558_162_307_964_73,
    0.054_755_896_574_351_996,
    0.075_039_674_810_919_95,
    0.093_125_454_583_697_6,
    0.109_387_158_802_297_64,
    0.123_491_976_262_065_85,
    0.134_709_217_311_473_33,
    0.142_775_938_577_060_08,
    0.147_739_104_901_338_49,
    0.149_445_554_002_916_9,
];
/// Gauss weights for the odd-indexed Kronrod abscissae `XGK[1], XGK[3], …, XGK[9]`.
const WG: [f64; 5] = [
    0.066_671_344_308_688_14,
    0.149_451_349_150_580_6,
    0.219_086_362_515_982_04,
    0.269_266_719_309_996_36,
    0.295_524_224_714_752_87,
];

/// One 21-point Kronrod panel: (estimate, error estimate), QUADPACK's error heuristic.
fn kronrod21(f: &mut impl FnMut(f64) -> f64, a: f64, b: f64) -> (f64, f64) {
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let fc = f(c);
    let mut k = WGK[10] * fc;
    let mut g = 0.0;
    let mut fv = [0.0f64; 20];
    for i in 0..10 {
        let dx = h * XGK[i];
        let f1 = f(c - dx);
        let f2 = f(c + dx);
        fv[2 * i] = f1;
        fv[2 * i + 1] = f2;
        k += WGK[i] * (f1 + f2);
        if i % 2 == 1 {
            g += WG[i / 2] * (f1 + f2);
        }
    }
    let mean = 0.5 * k;
    let mut asc = WGK[10] * (fc - mean).abs();
    for i in 0..10 {
        asc += WGK[i] * ((fv[2 * i] - mean).abs() + (fv[2 * i + 1] - mean).abs());
    }
    let resasc = asc * h.abs();
    let mut err = ((k - g) * h).abs();
    if resasc != 0.0 && err != 0.0 {
        err = resasc * (1.0f64).min((200.0 * err / resasc).powf(1.5));
    }
    (k * h, err.max(50.0 * f64::EPSILON * (k * h).abs()))
}

/// ∫ₐᵇ f with global adaptive bisection until the summed error estimate is at most
/// `max(abs_tol, rel_tol·|I|)` (or 4000 panels, whichever comes first).
pub fn integrate(mut f: impl FnMut(f64) -> f64, a: f64, b: f64, rel_tol: f64, abs_tol: f64) -> f64 {
    if a == b {
        return 0.0;
    }
    let mut panels: Vec<(f64, f64, f64, f64)> = Vec::with_capacity(64);
    let (v, e) = kronrod21(&mut f, a, b);
    panels.push((a, b, v, e));
    let (mut total, mut err) = (v, e);
    while err > abs_tol.max(rel_tol * total.abs()) && panels.len() < 4000 {
        // Split the panel with the largest error estimate.
        let (idx, _) =
            panels.iter().enumerate().fold(
                (0, -1.0),
                |best, (i, p)| if p.3 > best.1 { (i, p.3) } else { best },
            );
        let (pa, pb, pv, pe) = panels.swap_remove(idx);
        let m = 0.5 * (pa + pb);
        if m <= pa || m >= pb {
            panels.push((pa, pb, pv, 0.0)); // cannot split further: accept
            err -= pe;
            continue;
        }
        let (v1, e1) = kronrod21(&mut f, pa, m);
        let (v2, e2) = kronrod21(&mut f, m, pb);
        panels.push((pa, m, v1, e1));
        panels.push((m, pb, v2, e2));
        total += v1 + v2 - pv;
        err += e1 + e2 - pe;
        if panels.len().is_multiple_of(64) {
            // Re-sum now and then so cancellation in the running totals cannot drift.
            total = panels.iter().map(|p| p.2).sum();
            err = panels.iter().map(|p| p.3).sum();
        }
    }
    panels.iter().map(|p| p.2).sum()
}

/// ∫ₐ^∞ f for a non-negative integrand that decays at least like 1/x² far out.
///
/// Panels `[a, a+s], [a+s, a+3s], …` double in width starting from the length scale `s`
/// (where the integrand has structure), each integrated to `rel_tol`; the walk stops once two
/// consecutive panels add less than `rel_tol/16` of the running total. With panels doubling, a
/// 1/x² tail beyond the last panel is at most that panel's own contribution.
pub fn integrate_to_infinity(mut f: impl FnMut(f64) -> f64, a: f64, s: f64, rel_tol: f64) -> f64 {
    let mut total = 0.0;
    let mut lo = a;
    let mut width = s.max(1e-300);
    let mut quiet = 0;
    for _ in 0..2000 {
        let hi = lo + width;
        let part = integrate(&mut f, lo, hi, rel_tol, 0.0);
        total += part;
        if part.abs() <= rel_tol / 16.0 * total.abs() {
            quiet += 1;
            if quiet >= 2 {
                break;
            }
        } else {
            quiet = 0;
        }
        lo = hi;
        width *= 2.0;
        if !lo.is_finite() {
            break;
        }
    }
    total
}

/// Solves `g(x) = 0` for increasing `g` on `[lo, hi]` (with `g(lo) ≤ 0 ≤ g(hi)`) by Newton
/// steps safeguarded by bisection; `dg` is g′ (may be approximate). Stops when the bracket or
/// the step is below `rel_tol·|x|` (or `abs_floor`).
pub fn solve_increasing(
    mut g: impl FnMut(f64) -> f64,
    mut dg: impl FnMut(f64) -> f64,
    mut lo: f64,
    mut hi: f64,
    x0: f64,
    rel_tol: f64,
    abs_floor: f64,
) -> f64 {
    let mut x = if x0 > lo && x0 < hi {
        x0
    } else {
        0.5 * (lo + hi)
    };
    for _ in 0..200 {
        let gx = g(x);
        if gx == 0.0 {
            return x;
        }
        if gx < 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        let tol = (rel_tol * x.abs()).max(abs_floor);
        if hi - lo <= tol {
            return 0.5 * (lo + hi);
        }
        let d = dg(x);
        let newton = x - gx / d;
        let next = if d > 0.0 && newton.is_finite() && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if (next - x).abs() <= 0.25 * tol {
            return next;
        }
        x = next;
    }
    x
}

/// Root of an increasing `g` on `[a, b]` from the bracket values `ga = g(a) ≤ 0 ≤ g(b) = gb`,
/// by Illinois regula falsi (superlinear, no derivative; for the expensive monotone ρ_eff).
/// Returns the last evaluated point once the bracket is narrower than `tol` (or an exact zero).
pub fn illinois(
    mut g: impl FnMut(f64) -> f64,
    mut a: f64,
    mut b: f64,
    mut ga: f64,
    mut gb: f64,
    tol: f64,
) -> f64 {
    let mut x = a;
    let mut side = 0;
    for _ in 0..200 {
        let c = (a * gb - b * ga) / (gb - ga);
        x = if c > a && c < b { c } else { 0.5 * (a + b) };
        let gx = g(x);
        if gx == 0.0 {
            break;
        }
        // Halve the stale end's value when the same end moves twice (the Illinois step).
        if gx < 0.0 {
            a = x;
            ga = gx;
            if side == -1 {
                gb *= 0.5;
            }
            side = -1;
        } else {
            b = x;
            gb = gx;
            if side == 1 {
                ga *= 0.5;
            }
            side = 1;
        }
        if b - a < tol {
            break;
        }
    }
    x
}

/// P_n(x) and P_n′(x) by the three-term recurrence (P_n′ from P_n and P_{n−1}; |x| < 1).
fn legendre_and_derivative(n: usize, x: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, x);
    for k in 2..=n {
        let k = k as f64;
        let p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
    }
    let nf = n as f64;
    (p1, nf * (x * p1 - p0) / (x * x - 1.0))
}

/// An n-point Gauss–Legendre rule on [−1, 1] (nodes ascending), exact for polynomials of
/// degree 2n − 1. Nodes by Newton's method on the recurrence, to the last bit or two.
///
/// ```
/// # use bssrdf_generator::quad::GaussLegendre;
/// let g = GaussLegendre::new(10);
/// let v = g.integrate(|x| x.powi(19) + x.powi(18), 0.0, 1.0);
/// assert!((v - (1.0 / 20.0 + 1.0 / 19.0)).abs() < 1e-15);
/// ```
#[derive(Clone, Debug)]
pub struct GaussLegendre {
    nodes: Vec<f64>,
    weights: Vec<f64>,
}

impl GaussLegendre {
    /// The rule with `n ≥ 1` points.
    pub fn new(n: usize) -> GaussLegendre {
        assert!(n >= 1, "a Gauss–Legendre rule needs a point");
        let mut nodes = vec![0.0; n];
        let mut weights = vec![0.0; n];
        for i in 0..n.div_ceil(2) {
            // The i-th largest root, from the asymptotic first guess.
            let mut x = (core::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            if 2 * i + 1 == n {
                x = 0.0; // the middle root of an odd rule
            } else {
                for _ in 0..100 {
                    let (p, dp) = legendre_and_derivative(n, x);
                    let dx = p / dp;
                    x -= dx;
                    if dx.abs() <= 1e-17 {
                        break;
                    }
                }
            }
            let (_, dp) = legendre_and_derivative(n, x);
            let w = 2.0 / ((1.0 - x * x) * dp * dp);
            nodes[n - 1 - i] = x;
            nodes[i] = -x;
            weights[n - 1 - i] = w;
            weights[i] = w;
        }
        GaussLegendre { nodes, weights }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Always false (a rule has at least one point).
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// Nodes on [−1, 1], ascending.
    pub fn nodes(&self) -> &[f64] {
        &self.nodes
    }

    /// Weights matching [`nodes`](Self::nodes) (they sum to 2).
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// The nodes and weights mapped to [a, b]: (x, w) pairs in ascending x.
    pub fn mapped(&self, a: f64, b: f64) -> impl Iterator<Item = (f64, f64)> + '_ {
        let (c, h) = (0.5 * (a + b), 0.5 * (b - a));
        self.nodes
            .iter()
            .zip(&self.weights)
            .map(move |(&x, &w)| (c + h * x, h * w))
    }

    /// ∫ₐᵇ f by this rule mapped to [a, b].
    pub fn integrate(&self, mut f: impl FnMut(f64) -> f64, a: f64, b: f64) -> f64 {
        self.mapped(a, b).map(|(x, w)| w * f(x)).sum()
    }
}

/// The Legendre series of the polynomial that interpolates values at the nodes of an n-point
/// Gauss–Legendre rule, with its exact partial integrals: a panel's values at the rule's nodes
/// give its integral (the rule) and, from the same values, its cumulative integral at any
/// point inside (spectral accuracy, about the square root of the rule's own error).
#[derive(Clone, Debug)]
pub struct LegendreSeries {
    rule: GaussLegendre,
    /// `transform[m·n + i]` = (2m + 1)/2 · wᵢ Pₘ(xᵢ): values → coefficients.
    transform: Vec<f64>,
}

impl LegendreSeries {
    /// The series for an `n`-point rule.
    pub fn new(n: usize) -> LegendreSeries {
        let rule = GaussLegendre::new(n);
        let mut transform = vec![0.0; n * n];
        for (i, (&x, &w)) in rule.nodes.iter().zip(&rule.weights).enumerate() {
            // P₀ … P_{n−1} at x: (m + 1)P_{m+1} = (2m + 1)x Pₘ − m P_{m−1}.
            let (mut prev, mut cur) = (0.0, 1.0);
            for m in 0..n {
                let mf = m as f64;
                transform[m * n + i] = (2.0 * mf + 1.0) * 0.5 * w * cur;
                let next = ((2.0 * mf + 1.0) * x * cur - mf * prev) / (mf + 1.0);
                prev = cur;
                cur = next;
            }
        }
        LegendreSeries { rule, transform }
    }

    /// The underlying rule (sample the function at its nodes).
    pub fn rule(&self) -> &GaussLegendre {
        &self.rule
    }

    /// Legendre coefficients `out[m]` of the interpolant of `values` (at the rule's nodes).
    pub fn coefficients(&self, values: &[f64], out: &mut [f64]) {
        let n = self.rule.len();
        for (m, c) in out.iter_mut().enumerate().take(n) {
            *c = self.transform[m * n..(m + 1) * n]
                .iter()
                .zip(values)
                .map(|(t, v)| t * v)
                .sum();
        }
    }

    /// The series at x ∈ [−1, 1]: (value, ∫₋₁ˣ, ∫ₓ¹), the two partial integrals summed
    /// separately so each keeps its accuracy near its own end of the panel.
    pub fn eval(coefficients: &[f64], x: f64) -> (f64, f64, f64) {
        let c = coefficients;
        let mut value = c[0];
        let mut head = c[0] * (x + 1.0);
        let mut tail = c[0] * (1.0 - x);
        // P_{m−1}, P_m, then P_{m+1} by the recurrence; ∫₋₁ˣ Pₘ = (P_{m+1} − P_{m−1})/(2m + 1).
        let (mut prev, mut cur) = (1.0, x);
        for (m, &cm) in c.iter().enumerate().skip(1) {
            let mf = m as f64;
            let next = ((2.0 * mf + 1.0) * x * cur - mf * prev) / (mf + 1.0);
            let part = cm * (next - prev) / (2.0 * mf + 1.0);
            value += cm * cur;
            head += part;
            tail -= part;
            prev = cur;
            cur = next;
        }
        (value, head, tail)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polynomials_and_exponentials_are_exact() {
        let v = integrate(|x| x.powi(7) - 3.0 * x * x, 0.0, 2.0, 1e-14, 0.0);
        assert!((v - (32.0 - 8.0)).abs() < 1e-12, "{v}");
        let v = integrate(f64::exp, -1.0, 3.0, 1e-14, 0.0);
        let exact = 3f64.exp() - (-1f64).exp();
        assert!(((v - exact) / exact).abs() < 1e-14);
    }

    #[test]
    fn peaked_and_infinite_integrands() {
        // ∫₀^∞ ε/(x²+ε²) dx = π/2 for any ε: a peak of width ε at the origin, 1/x² tail.
        for eps in [1e-6, 1e-3, 1.0] {
            let v = integrate_to_infinity(|x| eps / (x * x + eps * eps), 0.0, eps, 1e-12);
            assert!(
                (v / core::f64::consts::FRAC_PI_2 - 1.0).abs() < 1e-10,
                "{eps}: {v}"
            );
        }
        let v = integrate_to_infinity(|x| (-x).exp() * x.sqrt(), 0.0, 1.0, 1e-12);
        let exact = 0.886_226_925_452_758; // Γ(3/2)
        assert!((v / exact - 1.0).abs() < 1e-10, "{v}");
    }

    #[test]
    fn solver_finds_roots() {
        let x = solve_increasing(
            |x| x * x * x - 2.0,
            |x| 3.0 * x * x,
            0.0,
            2.0,
            1.0,
            1e-14,
            0.0,
        );
        assert!((x - 2f64.cbrt()).abs() < 1e-13);
        // A derivative that lies still converges through bisection.
        let x = solve_increasing(|x| x - 0.3, |_| -1.0, 0.0, 1.0, 0.9, 1e-14, 0.0);
        assert!((x - 0.3).abs() < 1e-13);
        let g = |x: f64| x.exp() - 2.0;
        let x = illinois(g, 0.0, 1.0, g(0.0), g(1.0), 1e-14);
        assert!((x - 2f64.ln()).abs() < 1e-13, "{x}");
    }

    #[test]
    fn gauss_legendre_rules() {
        for n in [1, 2, 5, 10, 16, 21] {
            let g = GaussLegendre::new(n);
            assert!((g.weights().iter().sum::<f64>() - 2.0).abs() < 1e-14, "{n}");
            // Exact up to degree 2n − 1.
            let d = 2 * n - 1;
            let v = g.integrate(|x| x.powi(d as i32 - 1), -1.0, 1.0);
            let exact = if (d - 1) % 2 == 0 {
                2.0 / d as f64
            } else {
                0.0
            };
            assert!((v - exact).abs() < 1e-14, "{n}: {v} vs {exact}");
        }
        let kr = integrate(f64::cos, 0.0, 1.0, 1e-15, 0.0);
        let gl = GaussLegendre::new(16).integrate(f64::cos, 0.0, 1.0);
        assert!((kr - gl).abs() < 1e-15);
    }

    #[test]
    fn legendre_series_integrates_inside_a_panel() {
        let s = LegendreSeries::new(16);
        let vals: Vec<f64> = s.rule().nodes().iter().map(|&x| (x * 1.3).exp()).collect();
        let mut c = vec![0.0; 16];
        s.coefficients(&vals, &mut c);
        for x in [-1.0, -0.7, 0.0, 0.31, 1.0] {
            let (v, head, tail) = LegendreSeries::eval(&c, x);
            let e = |t: f64| (1.3 * t).exp() / 1.3;
            assert!((v - (1.3 * x).exp()).abs() < 1e-14, "{x}");
            assert!((head - (e(x) - e(-1.0))).abs() < 1e-14, "{x}");
            assert!((tail - (e(1.0) - e(x))).abs() < 1e-14, "{x}");
        }
    }
}
