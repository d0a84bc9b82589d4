//! Tabulating an exact model: the f64 master grid (archivable) and its encoding through the
//! runtime's own format types.
//!
//! Each albedo row is independent and computed sequentially inside, so the rayon map over
//! rows (collected in order) is bit-identical for any thread count.

use bssrdf_runtime::R_MAX_QUANTILE_F64;
use bssrdf_runtime::axis::{AlbedoAxis, RadiusWarp, UAxis};
use bssrdf_runtime::encoding::{encode_forward, encode_inverse, encode_profile, encode_t_end};
use bssrdf_runtime::format::{Header, Precision, ROW_FIELDS, Sections, write_table};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::models::{Model, ModelKind, ModelSpec, Profile};
use crate::quad::{illinois, solve_increasing};

/// Grid sizes and warps.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GridSpec {
    /// Albedo rows (uniform in the albedo axis coordinate, [`AlbedoAxis`]).
    pub n_albedo: u16,
    /// Radial nodes per row.
    pub n_radius: u16,
    /// Inverse-CDF nodes per row.
    pub n_u: u16,
    /// Entries of the ρ_eff → albedo inverse.
    pub n_rho: u16,
    /// Albedo axis d: 1/√(1 − α') where its log part takes over from the linear one.
    pub albedo_d: f32,
    /// Albedo axis k: weight of the term linear in √(1 − α').
    pub albedo_k: f32,
    /// Albedo axis b: 1/α' where its log part in α' takes over (0: none).
    pub albedo_b: f32,
    /// Radial warp: log/linear crossover r₀ (mean free paths).
    pub r0: f32,
    /// Radial warp: weight k of the linear far-tail term.
    pub k: f32,
    /// Origin factor scale r₁ ≥ r₀ (the profile grid stores the density times
    /// (r + r₁)/(r + r₀) · ((r + r₀)/r)^m).
    pub r1: f32,
    /// Each row ends at r_end = `tail_factor` × r_max(α', 0.999). A fixed multiple of a
    /// moderate quantile keeps r_end(α') smooth; a far quantile such as 1 − 1e-6 is not (for
    /// photon beam diffusion it jumps as soon as α' > 0, where the slower multiple-scattering
    /// tail takes over from single scattering).
    pub tail_factor: f64,
    /// The inverse-CDF axis covers τ(u) ∈ [0, tau_top] ([`UAxis`], a pseudo −log₂(1 − u);
    /// the same u range on every row, so nothing row-specific and possibly jumpy enters the
    /// axis).
    pub tau_top: f64,
}

impl GridSpec {
    /// The default grid for a model: the measured best within 32 KiB at f16 (see FORMAT.md).
    ///
    /// Measured on the dense scans (`tests/examples/tune_grid.rs`). The dipoles and Burley:
    /// r₀ = 0.2 with the origin factor at r₁ = 1 (the dipoles' R(r) is flat out to the source
    /// depth, 1 mean free path; with r₁ = r₀ the stored function grew like 4^w there and
    /// Catmull-Rom missed it by 6e-3 at α' = 1), albedo axis d = 3e4, k = 4, b = 0. Photon beam
    /// diffusion (and Monte Carlo) gets r₀ = r₁ = 0.01 (its pdf has r·ln r terms at the origin
    /// from both scattering orders) and b = 300, k = 2, which crowd rows towards α' = 0, where
    /// multiple scattering (∝ α'²) overtakes single scattering (∝ α'): η = 1.5 tail error
    /// 6.9e-3 (b = 100: 2.2e-2 at α' = 7e-4, off the target) for a sampling error of 2.3e-4
    /// at 1 − α' ≈ 1e-5 (b = 100: 1.9e-4).
    /// Every row ends at 4 × r_max(0.999): the energy lumped at r_end, ≈ 1e-3/tail factor at
    /// α' = 1 (power-law tail), is then 2.5e-4, under the sampling target for every u.
    pub fn for_model(kind: ModelKind) -> GridSpec {
        match kind {
            // Monte Carlo has the same single-scattering origin and low-albedo shape change.
            ModelKind::PhotonBeam | ModelKind::MonteCarlo => GridSpec {
                r0: 0.01,
                r1: 0.01,
                albedo_k: 2.0,
                albedo_b: 300.0,
                ..GridSpec::default()
            },
            _ => GridSpec::default(),
        }
    }

    /// The default grid for a model spec: [`for_model`](Self::for_model), except that photon
    /// beam diffusion and Monte Carlo in forward-scattering media (g ≠ 0) get
    /// r₀ = r₁ = [`R0_FORWARD`] and k = [`K_FORWARD`].
    ///
    /// Why: at g = 0.8 single scattering's pdf dips by ≈ 0.7 % between r ≈ 1e-4 and 2e-3 (an
    /// r·ln r term that forward scattering makes visible), and with r₀ = 0.01 all of it lay
    /// inside the first radial node (r ≈ 2.2e-3): the PBD tables missed the dense scan's core
    /// line by 2.45e-3 / 2.89e-3 (η = 1.33 / 1.4) at r ≈ 4e-4, at their own rows. A smaller
    /// r₀ moves nodes from the far core to the origin, and a larger k gives some back; on the
    /// 88-node PBD g = 0.8 tables (suite plan / dense scan, core profile line):
    ///
    /// | r₀, k | η = 1.33 | η = 1.4 |
    /// |---|---:|---:|
    /// | 0.01, 5.77 (g = 0's) | 1.98e-3 / 2.45e-3 | 1.71e-3 / 2.89e-3 |
    /// | 3e-3, 5.77 | 2.12e-3 / 1.95e-3 | |
    /// | 3e-3, 8.5 | 1.76e-3 / 1.90e-3 | 1.85e-3 / 1.95e-3 |
    /// | 5e-3, 6 | 1.81e-3 / 1.87e-3 | |
    /// | **5e-3, 7** | 1.85e-3 / 1.79e-3 | 1.72e-3 / 1.64e-3 |
    /// | 7e-3, 7 | 1.75e-3 / 1.79e-3 | |
    pub fn for_spec(model: &ModelSpec) -> GridSpec {
        let grid = GridSpec::for_model(model.kind);
        match model.kind {
            ModelKind::PhotonBeam | ModelKind::MonteCarlo if model.g != 0.0 => GridSpec {
                r0: R0_FORWARD,
                r1: R0_FORWARD,
                k: K_FORWARD,
                ..grid
            },
            _ => grid,
        }
    }
}

/// The radial warp's r₀ (and the origin factor's r₁) of forward-scattering photon beam
/// diffusion and Monte Carlo tables ([`GridSpec::for_spec`]).
pub const R0_FORWARD: f32 = 5e-3;
/// The radial warp's k of those tables ([`GridSpec::for_spec`]).
pub const K_FORWARD: f32 = 7.0;

impl Default for GridSpec {
    fn default() -> Self {
        GridSpec {
            n_albedo: 62,
            n_radius: 80,
            n_u: 72,
            n_rho: 128,
            albedo_d: 3e4,
            albedo_k: 4.0,
            albedo_b: 0.0,
            r0: 0.2,
            k: K_DEFAULT,
            r1: 1.0,
            tail_factor: 4.0,
            tau_top: UAxis::tau_f64(1.0 - 1e-5),
        }
    }
}

/// Default weight of the radial warp's linear term: 4/ln 2, so that with λ ≈ log₂ in place of
/// ln (format v3) the log and linear parts keep the balance k = 4 gave them in v2.
pub const K_DEFAULT: f32 = 5.770_78;

/// What to bake.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BakeSpec {
    /// The model.
    pub model: ModelSpec,
    /// The grid.
    pub grid: GridSpec,
}

/// The full-precision tabulation, before rounding to the file's precision.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Master {
    /// What was baked.
    pub spec: BakeSpec,
    /// ρ_eff(α' = 1).
    pub rho_max: f64,
    /// Row records (ln r_end, t_end, ρ_eff/α', r_max(0.999), 1/w(r_end)) × n_albedo.
    pub rows: Vec<f64>,
    /// √(1 − α') at ρ_eff = ρ_max σ², σ = k/(n_rho − 1).
    pub inverse_albedo: Vec<f64>,
    /// Density in the normalised radial coordinate ŵ, n_albedo × n_radius.
    pub profile: Vec<f64>,
    /// −ln(1 − cdf) at the radial nodes, n_albedo × n_radius.
    pub forward: Vec<f64>,
    /// 2¹⁵ (r/r_end)² at the inverse-CDF nodes (divided by ν² when the origin order is 0),
    /// n_albedo × n_u.
    pub inverse: Vec<f64>,
}

/// One tabulated row.
struct Row {
    record: [f64; ROW_FIELDS],
    profile: Vec<f64>,
    forward: Vec<f64>,
    inverse: Vec<f64>,
}

impl GridSpec {
    /// The runtime's albedo axis for this grid.
    pub fn albedo_axis(&self) -> AlbedoAxis {
        AlbedoAxis {
            d: self.albedo_d,
            k: self.albedo_k,
            b: self.albedo_b,
        }
    }
    /// The runtime's radial warp for this grid.
    pub fn radius_warp(&self) -> RadiusWarp {
        RadiusWarp {
            r0: self.r0,
            k: self.k,
        }
    }
    /// α' of row i.
    pub fn row_albedo(&self, i: usize) -> f64 {
        1.0 - self.row_absorption(i)
    }
    /// 1 − α' of row i.
    pub fn row_absorption(&self, i: usize) -> f64 {
        let x = i as f64 / f64::from(self.n_albedo - 1);
        self.albedo_axis().absorption_f64(x)
    }
}

/// The origin order m of a model (see [`Header::origin_order`]).
pub fn origin_order(kind: ModelKind) -> u8 {
    match kind {
        ModelKind::Dipole | ModelKind::BetterDipole => 1,
        ModelKind::PhotonBeam | ModelKind::Burley | ModelKind::MonteCarlo => 0,
    }
}

fn bake_row(p: &dyn Profile, g: &GridSpec, m: u8) -> Row {
    let warp = g.radius_warp();
    let r999 = p.r_max(R_MAX_QUANTILE_F64);
    let r_end = g.tail_factor * r999;
    let t_end = encode_t_end(p.ccdf(r_end));
    let total_w = warp.w_f64(r_end, r_end);
    let nr = usize::from(g.n_radius);
    let mut profile = Vec::with_capacity(nr);
    let mut forward = Vec::with_capacity(nr);
    for j in 0..nr {
        let target = j as f64 / (nr - 1) as f64 * total_w;
        let r = if j + 1 == nr {
            r_end
        } else {
            solve_increasing(
                |r| warp.w_f64(r, r_end) - target,
                |r| warp.dw_dr_f64(r, r_end),
                0.0,
                r_end,
                0.5 * r_end,
                1e-15,
                1e-300,
            )
        };
        let (r0, r1) = (f64::from(g.r0), f64::from(g.r1));
        let dw_dr = warp.dw_dr_f64(r, r_end);
        profile.push(encode_profile(|r| p.pdf(r), r, r0, r1, m, total_w, dw_dr));
        forward.push(encode_forward(p.cdf(r), || p.ccdf(r)));
    }
    let nu = usize::from(g.n_u);
    let inverse = (0..nu)
        .map(|j| {
            let nu_j = j as f64 / (nu - 1) as f64;
            let u = UAxis::u_of_tau_f64(nu_j * nu_j * g.tau_top);
            let rho = (p.sample(u) / r_end).min(1.0);
            encode_inverse(rho, nu_j, m)
        })
        .collect();
    Row {
        record: [
            r_end.ln(),
            t_end,
            p.rho_eff_per_albedo(),
            r999,
            1.0 / total_w,
        ],
        profile,
        forward,
        inverse,
    }
}

/// Tabulates `spec`; `tick` is called once per finished unit of work (rows, then inverse
/// entries), from any thread.
pub fn bake(spec: &BakeSpec, tick: &(dyn Fn() + Sync)) -> Master {
    // Photon beam diffusion on its fixed-order rules (within 1e-9 of the adaptive model).
    let model = spec.model.build_for_bake();
    bake_model(spec, model.as_ref(), tick)
}

/// [`bake`] with the model given: `model` must be the one `spec.model` describes (`merge`
/// passes the Monte Carlo model rebuilt from shard tallies; the spec is what the header
/// records).
pub fn bake_model(spec: &BakeSpec, model: &dyn Model, tick: &(dyn Fn() + Sync)) -> Master {
    let g = spec.grid;
    let rows: Vec<Row> = (0..usize::from(g.n_albedo))
        .into_par_iter()
        .map(|i| {
            let row = bake_row(
                model.at(g.row_albedo(i)).as_ref(),
                &g,
                origin_order(spec.model.kind),
            );
            tick();
            row
        })
        .collect();
    let rho_max = model.rho_eff(1.0);
    let inverse_albedo = inverse_albedo(model, &g, &rows, rho_max, tick);
    let mut m = Master {
        spec: *spec,
        rho_max,
        rows: Vec::new(),
        inverse_albedo,
        profile: Vec::new(),
        forward: Vec::new(),
        inverse: Vec::new(),
    };
    for r in rows {
        m.rows.extend_from_slice(&r.record);
        m.profile.extend(r.profile);
        m.forward.extend(r.forward);
        m.inverse.extend(r.inverse);
    }
    m
}

/// √(1 − α') at ρ_eff = ρ_max σ², σ uniform: a bracket from the exact row values, then
/// Illinois regula falsi on the exact ρ_eff to 1e-13 in x (a few model evaluations per entry,
/// which matters for photon beam diffusion).
fn inverse_albedo(
    model: &dyn Model,
    g: &GridSpec,
    rows: &[Row],
    rho_max: f64,
    tick: &(dyn Fn() + Sync),
) -> Vec<f64> {
    let axis = g.albedo_axis();
    let na = rows.len();
    let row_x = |i: usize| i as f64 / (na - 1) as f64;
    let row_rho: Vec<f64> = rows
        .iter()
        .enumerate()
        .map(|(i, r)| (1.0 - axis.absorption_f64(row_x(i))) * r.record[2])
        .collect();
    let rho_at = |x: f64| model.rho_eff(1.0 - axis.absorption_f64(x));
    let n = usize::from(g.n_rho);
    (0..n)
        .into_par_iter()
        .map(|k| {
            let sigma = k as f64 / (n - 1) as f64;
            let target = rho_max * sigma * sigma;
            let x = if k == 0 {
                1.0
            } else if k + 1 == n {
                0.0
            } else {
                // ρ decreases with x: rows j−1, j bracket the target.
                let j = row_rho
                    .iter()
                    .position(|&rho| rho <= target)
                    .unwrap_or(na - 1)
                    .max(1);
                // Increasing in x as target − ρ(x).
                illinois(
                    |x| target - rho_at(x),
                    row_x(j - 1),
                    row_x(j),
                    target - row_rho[j - 1],
                    target - row_rho[j],
                    1e-13,
                )
            };
            tick();
            axis.absorption_f64(x).sqrt()
        })
        .collect()
}

/// The exact model a table header describes (η and g as stored, in f32): every header names
/// one ([`ModelSpec::from_header`]).
pub fn spec_from_header(h: &Header) -> ModelSpec {
    ModelSpec::from_header(h)
}

impl Master {
    /// Units of work [`bake`] reports through `tick`.
    pub fn work(spec: &BakeSpec) -> u64 {
        u64::from(spec.grid.n_albedo) + u64::from(spec.grid.n_rho)
    }

    /// The file header for `precision`.
    pub fn header(&self, precision: Precision) -> Header {
        let s = &self.spec;
        Header {
            model: s.model.kind,
            variant: s.model.header_variant(),
            precision,
            eta: s.model.eta as f32,
            g: s.model.g as f32,
            origin_order: origin_order(s.model.kind),
            n_albedo: s.grid.n_albedo,
            n_radius: s.grid.n_radius,
            n_u: s.grid.n_u,
            n_rho: s.grid.n_rho,
            albedo_axis: s.grid.albedo_axis(),
            radius_warp: s.grid.radius_warp(),
            origin_scale: s.grid.r1,
            rho_max: self.rho_max as f32,
            tail_factor: s.grid.tail_factor as f32,
            tau_top: s.grid.tau_top as f32,
        }
    }

    /// The table file for `precision`.
    pub fn encode(&self, precision: Precision) -> Vec<u8> {
        write_table(
            &self.header(precision),
            &Sections {
                rows: &self.rows,
                inverse_albedo: &self.inverse_albedo,
                profile: &self.profile,
                forward: &self.forward,
                inverse: &self.inverse,
            },
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forward_scattering_gets_its_own_radial_warp_and_nothing_else_changes() {
        for kind in [
            ModelKind::Dipole,
            ModelKind::BetterDipole,
            ModelKind::PhotonBeam,
            ModelKind::Burley,
            ModelKind::MonteCarlo,
        ] {
            let isotropic = ModelSpec::new(kind);
            assert_eq!(GridSpec::for_spec(&isotropic), GridSpec::for_model(kind));
            let forward = ModelSpec {
                g: 0.8,
                ..isotropic
            };
            let grid = GridSpec::for_spec(&forward);
            let base = GridSpec::for_model(kind);
            if matches!(kind, ModelKind::PhotonBeam | ModelKind::MonteCarlo) {
                assert_eq!(
                    (grid.r0, grid.r1, grid.k),
                    (R0_FORWARD, R0_FORWARD, K_FORWARD)
                );
                assert_eq!(
                    GridSpec {
                        r0: base.r0,
                        r1: base.r1,
                        k: base.k,
                        ..grid
                    },
                    base,
                    "{kind:?}: only the radial warp differs"
                );
            } else {
                assert_eq!(grid, base, "{kind:?}");
            }
        }
    }
}
