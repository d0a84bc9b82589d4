//! Photon beam diffusion on fixed-order rules: the baker's fast path. It is the model of
//! [`super::pbd`] (the adaptive reference, which `exact`, the report and the accuracy suite
//! keep using), evaluated with Gauss–Legendre panels placed where the integrands have their
//! structure, and tested in this file against the reference to ≤ 1e-9 relative over the table
//! domain.
//!
//! - **Single scattering.** r·SS(r)/α' = (1/(1−g)) ∫₀^{θc} e^{−σt r cot(θ/2)} p(−cos θ)
//!   (1 − F(cos θ)) cos θ dθ is one sum over an angular node set fixed per (η, g) and shared
//!   by every radius and albedo (only the factor e^{−σt r cot(θ/2)} depends on them):
//!   θ = θc − s² on equal s-panels near the critical angle (1 − F has a square-root zero
//!   there, and for large r the decay concentrates there), geometric panels toward θ = 0 (the
//!   decay e^{−2σt r/θ} has its structure at θ ~ σt r: the 1/r peak of SS at the origin).
//!   Its radial integrals are closed forms of the same sum,
//!   ∫₀^R 2πr SS/α' dr = 2π/((1−g)σt) Σ w p(1 − F) cos θ tan(θ/2)(1 − e^{−σt R cot(θ/2)}), so
//!   single scattering needs no radial quadrature at all.
//! - **Multiple scattering.** MS(r)/α'² = ∫₀^∞ e^{−z} κ K dz: for z ≤ 1 through z = r sinh s
//!   (the peak of width r at z = 0 becomes a fixed shape whose nearest singularity sits at
//!   Im s = π/2 for every r) on equal s-panels; beyond z = 1 on depth panels shared by every
//!   radius of a row (e^{−z} in their weights, the virtual source's depth precomputed).
//! - **Radial sums** of the MS part: 20-point panels doubling from 2⁻²⁴ (its r ln r origin),
//!   at most 4/σ_tr wide (its e^{−σ_tr r} tail), each kept as the Legendre series of its interpolant,
//!   so the cdf anywhere inside a panel is a series evaluation (no new model evaluation) and
//!   `sample` is Newton on it.
//! - **ρ_eff** (what the albedo inversion calls): the MS energy with the integration order
//!   swapped, ∫dz e^{−z} ∫2πr κK dr. Without κ's e^{−2(d_r+z)} the radial integrals are the
//!   kernels' closed forms; with it, the real source's terms have closed forms too (in
//!   d = d_r, exponential integrals whose Laplace transforms in z are logarithms), and the
//!   virtual source's leave a smooth 2-D integral over (z, d − z) on a fixed tensor rule:
//!   ≈ 0.1 ms instead of building a profile (the adaptive model: ≈ 0.07 s).
//!
//! Measured (one core): a profile with its radial panels ≈ 5 ms (adaptive: ≈ 70 ms), `sample`
//! ≈ 6 µs (≈ 6 ms), so a PBD table bakes in ≈ 0.5 s instead of ≈ 2.5 min.

use super::better_dipole::{Boundary, diffusion_constants};
use super::single_scattering::{critical_angle, hg};
use super::{Model, Profile, clamp_albedo, one_minus_exp_over};
use crate::coefficients::unreduced;
use crate::fresnel::internal;
use crate::quad::{GaussLegendre, LegendreSeries, solve_increasing};
use core::cell::Cell;
use core::f64::consts::PI;

/// Gauss–Legendre points per depth panel.
const DEPTH_POINTS: usize = 10;
/// Depth where the sinh-substituted panels end and the shared depth panels begin.
const SINH_DEPTH: f64 = 1.0;
/// Widest sinh-substituted panel (in s).
const SINH_STEP: f64 = 1.5;
/// Knots of the shared depth panels: no wider than their distance from the origin (where K
/// has its branch points as r → 0), and narrow enough for e^{−z} at the weight it has there;
/// e^{−50} ends the integral.
const DEPTH_KNOTS: [f64; 12] = [
    1.0, 2.0, 3.5, 5.5, 8.0, 11.0, 15.0, 20.0, 26.0, 33.0, 41.0, 50.0,
];
/// Gauss–Legendre points per angular panel.
const ANGLE_POINTS: usize = 10;
/// Widest s-panel near the critical angle. For large r the decay there is ≈ e^{−a s²},
/// a = σt r/(2 sin²(θc/2)); 0.05 keeps it to a few e-foldings per panel up to a ≈ 300 (σt r ≈
/// 75 at η = 1.5), past the radii where single scattering still counts (a row's SS tail is
/// below 1e-16 by σt r ≈ 40).
const S_STEP: f64 = 0.05;
/// Geometric halvings of the angular panels from θc/2 toward 0 (down to θc·2⁻⁴⁵ ≈ 2e-14).
const ANGLE_HALVINGS: i32 = 44;
/// Angular nodes whose decay exceeds the critical angle's by this much are skipped
/// (e^{−60} ≈ 1e-26).
const DROP: f64 = 60.0;
/// Gauss–Legendre points per radial panel (and degree + 1 of its interpolant): 16 leave
/// 2e-10 in 1 − cdf at the far end of a tail panel 4/σ_tr wide (where 1 − cdf is e^{−4} of
/// the panel's values), 20 leave ≤ 2e-13.
const RADIAL_POINTS: usize = 20;
/// First radial knot after 0 (2⁻²⁴).
const FIRST_KNOT: f64 = 1.0 / 16_777_216.0;
/// Radial panels are at most this many e-foldings of e^{−σ_tr r} wide.
const RADIAL_DECAY: f64 = 4.0;
/// Depth knots of the ρ_eff tensor rule (weight e^{−5z}).
const RHO_Z_KNOTS: [f64; 9] = [0.0, 0.4, 0.9, 1.5, 2.3, 3.3, 4.6, 6.2, 9.0];
/// Knots in x = d_r − z of the ρ_eff tensor rule (weight e^{−2x}).
const RHO_X_KNOTS: [f64; 10] = [0.0, 0.5, 1.2, 2.1, 3.3, 5.0, 7.5, 11.0, 16.0, 23.0];

/// The angular node set of single scattering for one (η, g), ascending in θ.
#[derive(Clone, Debug)]
struct AngularRule {
    /// cot(θ/2), descending.
    cot: Vec<f64>,
    /// w p(−cos θ)(1 − F) cos θ/(1 − g): r·SS/α' = Σ w_ss e^{−σt r cot}.
    w_ss: Vec<f64>,
    /// 2π w_ss tan(θ/2): ∫₀^R 2πr SS/α' dr = Σ w_cdf (1 − e^{−σt R cot})/σt.
    w_cdf: Vec<f64>,
    /// Σ_{i<j} w_cdf, the part of the cdf sum from nodes that are skipped.
    cdf_prefix: Vec<f64>,
    /// cot(θc/2), the slowest decay.
    cot_c: f64,
}

impl AngularRule {
    fn new(eta: f64, g: f64) -> AngularRule {
        let theta_c = critical_angle(eta);
        let gl = GaussLegendre::new(ANGLE_POINTS);
        let mut nodes: Vec<(f64, f64)> = Vec::new();
        // Geometric panels toward θ = 0 below θc/2, the lowest one reaching 0.
        let theta_a = 0.5 * theta_c;
        let mut lo = 0.0;
        for k in (0..=ANGLE_HALVINGS).rev() {
            let hi = theta_a * 2f64.powi(-k);
            nodes.extend(gl.mapped(lo, hi));
            lo = hi;
        }
        // θ = θc − s² above θc/2, dθ = 2s ds.
        let s_a = (theta_c - theta_a).sqrt();
        let m = (s_a / S_STEP).ceil().max(1.0) as usize;
        for j in 0..m {
            let (a, b) = (s_a * j as f64 / m as f64, s_a * (j + 1) as f64 / m as f64);
            nodes.extend(gl.mapped(a, b).map(|(s, w)| (theta_c - s * s, 2.0 * s * w)));
        }
        nodes.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut rule = AngularRule {
            cot: Vec::with_capacity(nodes.len()),
            w_ss: Vec::with_capacity(nodes.len()),
            w_cdf: Vec::with_capacity(nodes.len()),
            cdf_prefix: Vec::with_capacity(nodes.len() + 1),
            cot_c: 1.0 / (0.5 * theta_c).tan(),
        };
        let mut prefix = 0.0;
        for (theta, w) in nodes {
            let c = theta.cos();
            let angular = hg(-c, g) * (1.0 - internal(c, eta)) * c;
            let half_tan = (0.5 * theta).tan();
            let w_ss = w * angular / (1.0 - g);
            rule.cot.push(1.0 / half_tan);
            rule.w_ss.push(w_ss);
            rule.w_cdf.push(2.0 * PI * w_ss * half_tan);
            rule.cdf_prefix.push(prefix);
            prefix += 2.0 * PI * w_ss * half_tan;
        }
        rule.cdf_prefix.push(prefix);
        rule
    }

    /// Σ w_cdf: the total single-scattering energy per α', times σt.
    fn cdf_total(&self) -> f64 {
        self.cdf_prefix[self.cot.len()]
    }

    /// (r·SS/α', ∫₀^r 2πr SS/α', ∫_r^∞ 2πr SS/α') at σt.
    fn sums(&self, sigma_t: f64, r: f64) -> (f64, f64, f64) {
        let x_c = sigma_t * r;
        // Nodes with σt r (cot − cot_c) > DROP contribute e^{−DROP} of the largest term.
        let first = if x_c > 0.0 {
            let limit = self.cot_c + DROP / x_c;
            self.cot.partition_point(|&c| c > limit)
        } else {
            0
        };
        let (mut r_ss, mut head, mut tail) = (0.0, 0.0, 0.0);
        for j in first..self.cot.len() {
            let x = x_c * self.cot[j];
            let e = (-x).exp();
            let one_minus = if x < 0.5 { -(-x).exp_m1() } else { 1.0 - e };
            r_ss += self.w_ss[j] * e;
            tail += self.w_cdf[j] * e;
            head += self.w_cdf[j] * one_minus;
        }
        (
            r_ss,
            (self.cdf_prefix[first] + head) / sigma_t,
            tail / sigma_t,
        )
    }
}

/// Photon beam diffusion for relative index η and anisotropy g on fixed-order rules (the
/// same model as [`PhotonBeamDiffusion`](super::PhotonBeamDiffusion), for baking).
#[derive(Clone, Debug)]
pub struct FastPhotonBeamDiffusion {
    g: f64,
    boundary: Boundary,
    angular: AngularRule,
    depth: GaussLegendre,
    /// Shared depth nodes beyond [`SINH_DEPTH`]: (z, w e^{−z}).
    far: Vec<(f64, f64)>,
    radial: LegendreSeries,
    /// ρ_eff tensor rule: (z, x, w e^{−5z − 2x}).
    rho_nodes: Vec<(f64, f64, f64)>,
}

impl FastPhotonBeamDiffusion {
    /// The fast PBD for relative index η and Henyey–Greenstein anisotropy g ∈ (−1, 1).
    pub fn new(eta: f64, g: f64) -> FastPhotonBeamDiffusion {
        let depth = GaussLegendre::new(DEPTH_POINTS);
        let far = DEPTH_KNOTS
            .windows(2)
            .flat_map(|k| depth.mapped(k[0], k[1]).collect::<Vec<_>>())
            .map(|(z, w)| (z, w * (-z).exp()))
            .collect();
        let mut rho_nodes = Vec::new();
        for kz in RHO_Z_KNOTS.windows(2) {
            for (z, wz) in depth.mapped(kz[0], kz[1]) {
                for kx in RHO_X_KNOTS.windows(2) {
                    for (x, wx) in depth.mapped(kx[0], kx[1]) {
                        rho_nodes.push((z, x, wz * wx * (-5.0 * z - 2.0 * x).exp()));
                    }
                }
            }
        }
        FastPhotonBeamDiffusion {
            g,
            boundary: Boundary::new(eta),
            angular: AngularRule::new(eta, g),
            depth,
            far,
            radial: LegendreSeries::new(RADIAL_POINTS),
            rho_nodes,
        }
    }

    /// The per-albedo constants of multiple scattering.
    fn constants(&self, albedo: f64) -> MsConstants {
        let (d, sigma) = diffusion_constants(albedo);
        MsConstants {
            sigma,
            zb: 2.0 * self.boundary.a * d,
            k_phi: self.boundary.c_phi / d,
            c_e: self.boundary.c_e,
        }
    }

    /// ∫₀^∞ 2πr MS/α'² dr with the integration order swapped (see the module docs).
    fn ms_energy(&self, k: &MsConstants) -> f64 {
        let (sigma, zb) = (k.sigma, k.zb);
        // ∫ e^{−z} ∫ 2πr K dr dz: the kernels' radial totals are exponentials in z.
        let plain = (0.5 * k.k_phi * one_minus_exp_over(sigma, 2.0 * zb)
            + 0.5 * k.c_e * (1.0 + (-2.0 * sigma * zb).exp()))
            / (1.0 + sigma);
        // ∫ e^{−3z} ∫ 2πr e^{−2d_r} (real-source part of K) dr dz, in d = d_r: the fluence
        // term is ½e^{−βz}/β, the flux term ½[E₂(βz) + σz E₁(βz)], β = σ + 2; their Laplace
        // transforms at p = 3 with L{E₁(βz)} = ln(1 + p/β)/p.
        let (beta, p) = (sigma + 2.0, 3.0);
        let l_z_e1 = (p / beta).ln_1p() / (p * p) - 1.0 / (p * (p + beta));
        let real = 0.5 * k.k_phi / (beta * (beta + p))
            + 0.5 * k.c_e * (1.0 / (p + beta) + (sigma - beta) * l_z_e1);
        // The virtual source's part: smooth in (z, x = d_r − z), d_v² = d_r² + 4z_b(z + z_b).
        let virt: f64 = self
            .rho_nodes
            .iter()
            .map(|&(z, x, w)| {
                let d = z + x;
                let zv = z + 2.0 * zb;
                let dv = (d * d + 4.0 * zb * (z + zb)).sqrt();
                let ev = (-sigma * dv).exp() / dv;
                let h = -k.k_phi * ev + k.c_e * zv * (1.0 + sigma * dv) * ev / (dv * dv);
                w * 0.5 * d * h
            })
            .sum();
        plain - real - virt
    }
}

/// The multiple-scattering constants at one albedo.
#[derive(Clone, Copy, Debug)]
struct MsConstants {
    sigma: f64,
    zb: f64,
    k_phi: f64,
    c_e: f64,
}

/// One shared depth node of a row: (z, w e^{−z}, z_v = z + 2z_b, z_v² − z²).
type DepthNode = (f64, f64, f64, f64);

/// Fast PBD at one albedo, with the radial panels of its multiple scattering.
#[derive(Clone, Debug)]
pub struct FastPbdProfile<'a> {
    model: &'a FastPhotonBeamDiffusion,
    albedo: f64,
    ms: MsConstants,
    sigma_t: f64,
    far: Vec<DepthNode>,
    /// Radial knots 0 = r₀ < r₁ < … of the MS panels.
    knots: Vec<f64>,
    /// Legendre coefficients of 2πr MS/α'² on each panel, [`RADIAL_POINTS`] per panel.
    series: Vec<f64>,
    /// ∫₀^{r_k} 2πr MS/α'² dr.
    head: Vec<f64>,
    /// ∫_{r_k}^∞ 2πr MS/α'² dr.
    tail: Vec<f64>,
    /// ∫₀^{r_k} 2πr R/α' dr (both orders).
    cum: Vec<f64>,
    /// ∫_{r_k}^∞ 2πr R/α' dr.
    rest: Vec<f64>,
    /// ρ_eff/α'.
    total: f64,
}

impl Model for FastPhotonBeamDiffusion {
    fn at(&self, albedo: f64) -> Box<dyn Profile + Send + '_> {
        Box::new(FastPbdProfile::new(self, albedo))
    }

    /// ρ_eff from the swapped-order MS energy and the angular SS total (no radial panels).
    fn rho_eff(&self, albedo: f64) -> f64 {
        let albedo = clamp_albedo(albedo);
        let (_, sigma_t) = unreduced(albedo, self.g);
        let ss = self.angular.cdf_total() / sigma_t;
        albedo * (ss + albedo * self.ms_energy(&self.constants(albedo)))
    }
}

impl<'a> FastPbdProfile<'a> {
    /// Builds the profile and the radial panels of its multiple scattering.
    pub fn new(model: &'a FastPhotonBeamDiffusion, albedo: f64) -> FastPbdProfile<'a> {
        let albedo = clamp_albedo(albedo);
        let ms = model.constants(albedo);
        let (_, sigma_t) = unreduced(albedo, model.g);
        let far = model
            .far
            .iter()
            .map(|&(z, w)| {
                let zv = z + 2.0 * ms.zb;
                (z, w, zv, 4.0 * ms.zb * (z + ms.zb))
            })
            .collect();
        let mut p = FastPbdProfile {
            model,
            albedo,
            ms,
            sigma_t,
            far,
            knots: vec![0.0],
            series: Vec::new(),
            head: vec![0.0],
            tail: Vec::new(),
            cum: Vec::new(),
            rest: Vec::new(),
            total: 0.0,
        };
        let widest = if ms.sigma > 0.0 {
            RADIAL_DECAY / ms.sigma
        } else {
            f64::INFINITY
        };
        let ss_total = model.angular.cdf_total() / sigma_t;
        let n = RADIAL_POINTS;
        let mut values = vec![0.0; n];
        let mut coefficients = vec![0.0; n];
        let mut parts = Vec::new();
        let (mut lo, mut hi) = (0.0, FIRST_KNOT);
        let (mut sum, mut quiet) = (0.0, 0);
        // Panels until two in a row add < 1e-16 of the MS energy and single scattering beyond
        // is below 1e-16 of its own (as the adaptive model does).
        while quiet < 2 && parts.len() < 400 {
            for (v, (r, _)) in values.iter_mut().zip(model.radial.rule().mapped(lo, hi)) {
                *v = 2.0 * PI * r * p.ms(r);
            }
            model.radial.coefficients(&values, &mut coefficients);
            p.series.extend_from_slice(&coefficients);
            let part = (hi - lo) * coefficients[0];
            sum += part;
            parts.push(part);
            p.knots.push(hi);
            p.head.push(sum);
            let ss_beyond = model.angular.sums(sigma_t, hi).2;
            quiet = if part <= 1e-16 * sum && ss_beyond <= 1e-16 * ss_total {
                quiet + 1
            } else {
                0
            };
            lo = hi;
            hi += hi.min(widest);
        }
        let mut t = 0.0;
        p.tail = vec![0.0; p.knots.len()];
        for k in (0..parts.len()).rev() {
            t += parts[k];
            p.tail[k] = t;
        }
        p.total = ss_total + albedo * sum;
        for k in 0..p.knots.len() {
            let (_, head_ss, tail_ss) = model.angular.sums(sigma_t, p.knots[k]);
            p.cum.push(head_ss + albedo * p.head[k]);
            p.rest.push(tail_ss + albedo * p.tail[k]);
        }
        p
    }

    /// MS(r)/α'² = ∫₀^∞ e^{−z} κ [C_φ φ + C_E E] dz on the fixed depth rule.
    fn ms(&self, r: f64) -> f64 {
        let mut sum = 0.0;
        if r > 0.0 {
            // z = r sinh s on [0, SINH_DEPTH]: dz = d_r ds, d_r = r cosh s, d_r + z = r e^s.
            let s_end = (SINH_DEPTH / r).asinh();
            let m = (s_end / SINH_STEP).ceil().max(1.0);
            let h = s_end / m;
            for j in 0..m as usize {
                let a = h * j as f64;
                for (s, w) in self.model.depth.mapped(a, a + h) {
                    let em = s.exp_m1();
                    let es = 1.0 + em;
                    let z = r * 0.5 * em * (1.0 + 1.0 / es);
                    let d = r * 0.5 * (es + 1.0 / es);
                    let zv = z + 2.0 * self.ms.zb;
                    let gap_num = 4.0 * self.ms.zb * (z + self.ms.zb);
                    sum += w * d * (-z).exp() * self.kernel(r, z, d, zv, gap_num);
                }
            }
        }
        for &(z, w, zv, gap_num) in &self.far {
            let d = (r * r + z * z).sqrt();
            sum += w * self.kernel(r, z, d, zv, gap_num);
        }
        sum
    }

    /// κ [C_φ φ + C_E E] for the real source at depth z (distance d) and the virtual one at
    /// z_v (z_v² − z² = `gap_num`), written as the reference's kernels are (no cancellation).
    #[inline]
    fn kernel(&self, r: f64, z: f64, d: f64, zv: f64, gap_num: f64) -> f64 {
        let sigma = self.ms.sigma;
        let dv = (r * r + zv * zv).sqrt();
        let gap = gap_num / (d + dv);
        let er = (-sigma * d).exp();
        let spread = -(-sigma * gap).exp_m1();
        let kappa = -(-2.0 * (d + z)).exp_m1();
        let phi = er * (gap / (d * dv) + spread / dv);
        let flux = z * (1.0 + sigma * d) * er / (d * d * d)
            + zv * (1.0 + sigma * dv) * er * (1.0 - spread) / (dv * dv * dv);
        kappa * (self.ms.k_phi * phi + self.ms.c_e * flux) / (4.0 * PI)
    }

    /// 2π r R/α' = 2π(α' r MS/α'² + r SS/α'), finite at r = 0, and the SS cumulative sums.
    fn density(&self, r: f64) -> f64 {
        let (r_ss, _, _) = self.model.angular.sums(self.sigma_t, r);
        let ms = if r > 0.0 {
            2.0 * PI * r * self.ms(r)
        } else {
            0.0
        };
        2.0 * PI * r_ss + self.albedo * ms
    }

    /// Index k of the panel [r_k, r_{k+1}) holding r (None past the last knot, or for NaN).
    fn panel(&self, r: f64) -> Option<usize> {
        let k = self.knots.partition_point(|&x| x <= r);
        (k >= 1 && k < self.knots.len()).then(|| k - 1)
    }

    /// (2πr MS/α'², ∫_{r_k}^r, ∫_r^{r_{k+1}}) from panel k's series.
    fn in_panel(&self, k: usize, r: f64) -> (f64, f64, f64) {
        let (a, b) = (self.knots[k], self.knots[k + 1]);
        let half = 0.5 * (b - a);
        let x = ((r - a) / half - 1.0).clamp(-1.0, 1.0);
        let c = &self.series[k * RADIAL_POINTS..(k + 1) * RADIAL_POINTS];
        let (v, head, tail) = LegendreSeries::eval(c, x);
        (v, half * head, half * tail)
    }

    /// ∫_r^∞ 2πr MS/α'² dr past the last knot: panels on as the knots would go.
    fn ms_tail_beyond(&self, r: f64) -> f64 {
        let widest = if self.ms.sigma > 0.0 {
            RADIAL_DECAY / self.ms.sigma
        } else {
            f64::INFINITY
        };
        let (mut lo, mut sum, mut quiet) = (r, 0.0, 0);
        for _ in 0..400 {
            let hi = lo + lo.min(widest);
            let part = self
                .model
                .radial
                .rule()
                .integrate(|x| 2.0 * PI * x * self.ms(x), lo, hi);
            sum += part;
            quiet = if part <= 1e-16 * sum { quiet + 1 } else { 0 };
            if quiet >= 2 || !hi.is_finite() {
                break;
            }
            lo = hi;
        }
        sum
    }
}

impl Profile for FastPbdProfile<'_> {
    fn albedo(&self) -> f64 {
        self.albedo
    }
    fn profile(&self, r: f64) -> f64 {
        if !(r > 0.0) {
            return f64::INFINITY;
        }
        self.albedo * self.density(r) / (2.0 * PI * r)
    }
    fn rho_eff_per_albedo(&self) -> f64 {
        self.total
    }
    fn pdf(&self, r: f64) -> f64 {
        if !(r >= 0.0) {
            return 0.0;
        }
        self.density(r) / self.total
    }
    fn cdf(&self, r: f64) -> f64 {
        if !(r > 0.0) {
            return 0.0;
        }
        match self.panel(r) {
            Some(k) => {
                let (_, head_ss, _) = self.model.angular.sums(self.sigma_t, r);
                let (_, head, _) = self.in_panel(k, r);
                (head_ss + self.albedo * (self.head[k] + head)) / self.total
            }
            None => 1.0 - self.ccdf(r),
        }
    }
    fn ccdf(&self, r: f64) -> f64 {
        if !(r > 0.0) {
            return 1.0;
        }
        let (_, _, tail_ss) = self.model.angular.sums(self.sigma_t, r);
        let ms = match self.panel(r) {
            Some(k) => self.in_panel(k, r).2 + self.tail[k + 1],
            None => self.ms_tail_beyond(r),
        };
        (tail_ss + self.albedo * ms) / self.total
    }
    fn length_scale(&self) -> f64 {
        1.0 + 2.0 * self.ms.zb
    }
    /// Newton on the panel of the cumulative sums that holds u, the MS part from the panel's
    /// series (no new depth integrals).
    fn sample(&self, u: f64) -> f64 {
        if !(u > 0.0) {
            return 0.0;
        }
        if u >= 1.0 {
            return f64::INFINITY;
        }
        let last = self.knots.len() - 1;
        // The density at the last point g was evaluated at (Newton asks for it right after).
        let slope = Cell::new((f64::NAN, 0.0));
        let dg = |r: f64| {
            let (at, d) = slope.get();
            if at == r { d } else { self.pdf(r) }
        };
        let angular = &self.model.angular;
        if u <= 0.5 {
            let target = u * self.total;
            let k = self.cum.partition_point(|&c| c < target).clamp(1, last) - 1;
            let (lo, hi) = (self.knots[k], self.knots[k + 1]);
            let span = (self.cum[k + 1] - self.cum[k]).max(f64::MIN_POSITIVE);
            let x0 = lo + (hi - lo) * ((target - self.cum[k]) / span).clamp(0.0, 1.0);
            let g = |r: f64| {
                let (r_ss, head_ss, _) = angular.sums(self.sigma_t, r);
                let (v, head, _) = self.in_panel(k, r);
                let density = 2.0 * PI * r_ss + self.albedo * v;
                slope.set((r, density / self.total));
                (head_ss + self.albedo * (self.head[k] + head)) / self.total - u
            };
            solve_increasing(g, dg, lo, hi, x0, 1e-14, 1e-300)
        } else {
            let tail = 1.0 - u;
            let target = tail * self.total;
            let k = self.rest.partition_point(|&t| t >= target).clamp(1, last) - 1;
            let (lo, hi) = (self.knots[k], self.knots[k + 1]);
            let span = (self.rest[k] - self.rest[k + 1]).max(f64::MIN_POSITIVE);
            let x0 = lo + (hi - lo) * ((self.rest[k] - target) / span).clamp(0.0, 1.0);
            let g = |r: f64| {
                let (r_ss, _, tail_ss) = angular.sums(self.sigma_t, r);
                let (v, _, rest) = self.in_panel(k, r);
                let density = 2.0 * PI * r_ss + self.albedo * v;
                slope.set((r, density / self.total));
                tail - (tail_ss + self.albedo * (rest + self.tail[k + 1])) / self.total
            };
            solve_increasing(g, dg, lo, hi, x0, 1e-14, 1e-300)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::PhotonBeamDiffusion;
    use crate::models::checks;
    use crate::models::pbd::PbdProfile;

    /// Bound of every comparison against the adaptive model.
    const TOL: f64 = 1e-9;
    /// Albedos checked at every η: both ends of the axis and next to them.
    const ENDS: [f64; 5] = [0.0, 1e-8, 1.0 - 1e-8, 1.0 - 1e-11, 1.0];
    /// Quantiles checked by `sample` (r_max(0.999) among them).
    const US: [f64; 4] = [1e-6, 0.3, 0.999, 1.0 - 1e-6];

    fn rel(a: f64, b: f64) -> f64 {
        if a == b {
            0.0
        } else {
            (a - b).abs() / a.abs().max(b.abs())
        }
    }

    /// Worst relative difference per quantity, with where it was.
    #[derive(Default)]
    struct Worst(Vec<(&'static str, f64, String)>);

    impl Worst {
        fn see(&mut self, what: &'static str, e: f64, at: impl FnOnce() -> String) {
            match self.0.iter_mut().find(|w| w.0 == what) {
                Some(w) if !(e <= w.1) => *w = (what, e, at()),
                Some(_) => {}
                None => self.0.push((what, e, at())),
            }
        }
    }

    /// The fast model against the adaptive one at η, g: ρ_eff (the profile's radial sum and
    /// the model's swapped-order integral), and over `radii` radii log-spaced from 1e-6 to
    /// the row's r_end (3 r_max(0.999), the baker's) the profile, pdf and the cdf — relative
    /// on its small side (cdf where cdf ≤ ½, else 1 − cdf, which bounds the other side's
    /// relative error too) — and `sample` at `us`. Prints the worst of each, with where.
    fn against_adaptive(eta: f64, g: f64, albedos: &[f64], radii: usize, us: &[f64]) {
        let fast = FastPhotonBeamDiffusion::new(eta, g);
        let exact = PhotonBeamDiffusion::new(eta, g);
        let mut worst = Worst::default();
        for &a in albedos {
            let f = FastPbdProfile::new(&fast, a);
            let e = PbdProfile::new(&exact, a);
            let at = |what: &str| format!("α'={a:e} {what}");
            worst.see("rho_eff (radial)", rel(f.rho_eff(), e.rho_eff()), || at(""));
            worst.see(
                "rho_eff (swapped)",
                rel(fast.rho_eff(a), e.rho_eff()),
                || at(""),
            );
            let r_end = 3.0 * e.r_max(0.999);
            for i in 0..radii {
                let r = 1e-6 * (r_end / 1e-6).powf(i as f64 / (radii - 1) as f64);
                let loc = || at(&format!("r={r:.4e} (r_end {r_end:.3e})"));
                worst.see("profile", rel(f.profile(r), e.profile(r)), loc);
                worst.see("pdf", rel(f.pdf(r), e.pdf(r)), loc);
                if f.cdf(r) <= 0.5 {
                    worst.see("cdf (≤ ½)", rel(f.cdf(r), e.cdf(r)), loc);
                } else {
                    worst.see("1 − cdf (< ½)", rel(f.ccdf(r), e.ccdf(r)), loc);
                }
            }
            for &u in us {
                worst.see("sample", rel(f.sample(u), e.sample(u)), || {
                    at(&format!("u={u}"))
                });
            }
        }
        let mut failed = false;
        for (what, err, wh) in &worst.0 {
            eprintln!("η={eta} g={g}: {what:<18} worst {err:.2e} at {wh}");
            failed |= !(*err <= TOL);
        }
        assert!(
            !failed,
            "η={eta} g={g}: fast PBD off the adaptive model by > {TOL:e}"
        );
    }

    /// [`ENDS`] and `inner`.
    fn with_ends(inner: &[f64]) -> Vec<f64> {
        ENDS.iter().chain(inner).copied().collect()
    }

    // One test per η (they run in parallel), each at the ends of the albedo axis and a share
    // of its inside; together they cover it.
    #[test]
    fn matches_adaptive_eta_1_33() {
        against_adaptive(1.33, 0.0, &with_ends(&[0.03, 0.7, 0.999, 0.99993]), 10, &US);
    }
    #[test]
    fn matches_adaptive_eta_1_3() {
        against_adaptive(1.3, 0.0, &with_ends(&[1e-4, 0.93, 0.9999]), 10, &US);
    }
    #[test]
    fn matches_adaptive_eta_1_5() {
        against_adaptive(1.5, 0.0, &with_ends(&[0.3, 0.99, 1.0 - 1e-6]), 10, &US);
    }
    #[test]
    fn matches_adaptive_eta_1() {
        against_adaptive(1.0, 0.0, &with_ends(&[0.5, 0.999]), 10, &US);
    }

    // The tables are isotropic (g = 0); the rules hold for g ≠ 0 too (measured for g from
    // −0.9 to 0.95: ≤ 1.5e-11).
    #[test]
    fn matches_adaptive_backward_scattering() {
        against_adaptive(1.33, -0.5, &[0.0, 0.9, 1.0], 8, &US);
    }
    #[test]
    fn matches_adaptive_forward_scattering() {
        against_adaptive(1.5, 0.6, &[0.0, 0.999, 1.0], 8, &US);
    }

    /// The same comparison on a dense plan (≈ 2 min): 56 albedos per η (stratified in
    /// (1 − α')^¼ and α'^¼, ends included), 40 radii, 9 quantiles. Measured worst: 3.2e-11
    /// (sample at u = 1e-9), except the profile at η = 1, α' = 0.044, r = 8.2e-6: 1.5e-10, which
    /// is the adaptive reference's own error there (its angular integral misses the decay's
    /// sharp turn at θ ≈ 1.6e-5; this rule agrees with a geometrically split adaptive
    /// integration to the last bit).
    /// `cargo test --release -p bssrdf-generator --lib -- --ignored matches_adaptive_densely`
    #[test]
    #[ignore]
    fn matches_adaptive_densely() {
        let mut albedos = with_ends(&[]);
        albedos.extend((0..40).map(|i| 1.0 - ((i as f64 + 0.5) / 40.0).powi(4)));
        albedos.extend((0..12).map(|i| ((i as f64 + 0.5) / 12.0).powi(4)));
        let us = [
            1e-9,
            1e-6,
            1e-3,
            0.1,
            0.5,
            0.9,
            0.999,
            1.0 - 1e-6,
            1.0 - 1e-9,
        ];
        for eta in [1.0, 1.3, 1.33, 1.5] {
            against_adaptive(eta, 0.0, &albedos, 40, &us);
        }
    }

    #[test]
    fn consistency_and_limits() {
        checks::all_checks(&FastPhotonBeamDiffusion::new(1.33, 0.0), 1e-10);
    }
}
