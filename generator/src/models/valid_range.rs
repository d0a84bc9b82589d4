//! Where each model's formulas stay physical and finite: the η and g a model accepts.
//!
//! The ranges were measured with `bssrdf-bake exact` over α' ∈ {0, 0.001, …, 0.9999, 1} and
//! r ∈ [0, 100] (issue 14): inside them ρ_eff ≤ 1 (photon beam diffusion: ≤ 1.1, see below),
//! r_max > 0, profiles ≥ 0, 0 ≤ cdf ≤ 1 and every value finite; the limits keep a margin from
//! where that first failed.
//!
//! - dipole: the Egan–Hilgeman fit of the diffuse Fresnel reflectance goes wrong outside
//!   η ≈ [0.26, 3.8] (η = 0.25: cdf 1.14, r_max < 0; η = 3.85: ρ_eff 8e158), so η ∈ [0.3, 3.5].
//! - better dipole: exact Fresnel moments; clean over the table header's whole η range
//!   [0.01, 100] (η = 1e10 gives non-finite r_max).
//! - normalized diffusion (Burley): η is not used by the profile (recorded only).
//! - photon beam diffusion: its single-scattering term plus the diffusion term can exceed the
//!   energy that enters. ρ_eff(α' = 1) is 1.03 at η = 1.33, g = 0 but 1.09 at η = 1, 1.11 at
//!   η = 1.33, g = −0.3 and 1.43 at g = −0.95; a spec is accepted only if ρ_eff(1) ≤ 1.1
//!   (checked on the model, ≈ 0.1 s). Cost: η = 100 takes 14 s per albedo (3.5: 0.2 s) and
//!   g = −0.9999 27 s per albedo (−0.95: 0.2 s), so η ∈ [0.5, 3.5], g ∈ [−0.95, 0.95].
//! - Monte Carlo: exact transport for any η and g, but the collisions per photon grow like
//!   1/(1 − g) (702 per photon at α' = 0.99, g = 0.95 against 7 at α' = 0.9, g = 0), so
//!   η ∈ [0.5, 3.5], g ∈ [−0.9, 0.9].
//!
//! Where a model does not use g, g is recorded in the table header only and may be anything
//! the header holds: [−0.9999, 0.9999].

use super::{Model, ModelKind, ModelSpec};

/// `v` for a message: plain decimal for ordinary magnitudes, scientific for the others (so
/// `1e300` is not printed as 301 digits).
pub fn show_number(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e15).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// A closed interval of accepted values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// Smallest accepted value.
    pub min: f64,
    /// Largest accepted value.
    pub max: f64,
}

impl Range {
    /// Whether `v` is finite and inside the interval.
    pub fn contains(&self, v: f64) -> bool {
        v.is_finite() && v >= self.min && v <= self.max
    }
}

impl std::fmt::Display for Range {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "[{}, {}]", self.min, self.max)
    }
}

/// The table header's η range (FORMAT.md): every model's η must also fit there.
pub const HEADER_ETA: Range = Range {
    min: 0.01,
    max: 100.0,
};

/// The table header's g range.
pub const HEADER_G: Range = Range {
    min: -0.9999,
    max: 0.9999,
};

/// The largest ρ_eff(α' = 1) accepted from photon beam diffusion (its approximation puts out
/// more energy than enters for strongly backward-scattering media).
pub const PBD_MAX_WHITE_RHO_EFF: f64 = 1.1;

/// Why a model spec was refused.
#[derive(Clone, Debug, PartialEq)]
pub enum RangeError {
    /// η outside the model's range.
    Eta {
        /// The model.
        model: ModelKind,
        /// The value given.
        value: f64,
        /// The accepted range.
        range: Range,
    },
    /// g outside the model's range.
    G {
        /// The model.
        model: ModelKind,
        /// The value given.
        value: f64,
        /// The accepted range.
        range: Range,
    },
    /// Photon beam diffusion returns more energy than enters.
    Energy {
        /// η.
        eta: f64,
        /// g.
        g: f64,
        /// ρ_eff(α' = 1) of the model.
        white_rho_eff: f64,
    },
}

impl std::fmt::Display for RangeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RangeError::Eta {
                model,
                value,
                range,
            } => write!(
                f,
                "--eta {} is outside the {} model's valid range {range}",
                show_number(*value),
                model.name()
            ),
            RangeError::G {
                model,
                value,
                range,
            } => write!(
                f,
                "--g {} is outside the {} model's valid range {range}",
                show_number(*value),
                model.name()
            ),
            RangeError::Energy {
                eta,
                g,
                white_rho_eff,
            } => write!(
                f,
                "--eta {eta} --g {g}: photon beam diffusion gives rho_eff(1) = {white_rho_eff:.4} > \
                 {PBD_MAX_WHITE_RHO_EFF} (more energy out than in; use g closer to 0 or η further from 1)"
            ),
        }
    }
}

impl std::error::Error for RangeError {}

/// The η `kind` accepts.
pub fn eta_range(kind: ModelKind) -> Range {
    match kind {
        ModelKind::Dipole => Range { min: 0.3, max: 3.5 },
        ModelKind::BetterDipole | ModelKind::Burley => HEADER_ETA,
        ModelKind::PhotonBeam | ModelKind::MonteCarlo => Range { min: 0.5, max: 3.5 },
    }
}

/// The g `kind` accepts.
pub fn g_range(kind: ModelKind) -> Range {
    match kind {
        ModelKind::PhotonBeam => Range {
            min: -0.95,
            max: 0.95,
        },
        ModelKind::MonteCarlo => Range {
            min: -0.9,
            max: 0.9,
        },
        ModelKind::Dipole | ModelKind::BetterDipole | ModelKind::Burley => HEADER_G,
    }
}

impl ModelSpec {
    /// Checks η and g against the model's ranges (and photon beam diffusion's energy bound,
    /// which evaluates ρ_eff(1) once), before any work.
    pub fn check_range(&self) -> Result<(), RangeError> {
        let (eta, g) = (eta_range(self.kind), g_range(self.kind));
        if !eta.contains(self.eta) {
            return Err(RangeError::Eta {
                model: self.kind,
                value: self.eta,
                range: eta,
            });
        }
        if !g.contains(self.g) {
            return Err(RangeError::G {
                model: self.kind,
                value: self.g,
                range: g,
            });
        }
        if self.kind == ModelKind::PhotonBeam {
            let white = super::FastPhotonBeamDiffusion::new(self.eta, self.g).rho_eff(1.0);
            if !(white <= PBD_MAX_WHITE_RHO_EFF) {
                return Err(RangeError::Energy {
                    eta: self.eta,
                    g: self.g,
                    white_rho_eff: white,
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// At both ends of every range the model is physical: ρ_eff within its bound, r_max > 0,
    /// profile ≥ 0 and 0 ≤ cdf ≤ 1 (the cheap closed-form models; PBD and MC are covered by
    /// the CLI tests of the refusals).
    #[test]
    fn closed_form_models_are_physical_at_the_range_ends() {
        for kind in [
            ModelKind::Dipole,
            ModelKind::BetterDipole,
            ModelKind::Burley,
        ] {
            let r = eta_range(kind);
            for eta in [r.min, r.max] {
                let mut spec = ModelSpec::new(kind);
                spec.eta = eta;
                spec.check_range().unwrap();
                let m = spec.build();
                for a in [0.0, 0.001, 0.01, 0.3, 0.9, 0.999, 1.0] {
                    let p = m.at(a);
                    let rho = p.rho_eff();
                    assert!(
                        rho.is_finite() && (0.0..=1.0 + 1e-9).contains(&rho),
                        "{kind:?} η={eta} α'={a}: {rho}"
                    );
                    if a > 0.0 {
                        let rm = p.r_max(0.999);
                        assert!(
                            rm.is_finite() && rm > 0.0,
                            "{kind:?} η={eta} α'={a}: r_max {rm}"
                        );
                    }
                    for x in [1e-4, 0.01, 0.3, 1.0, 10.0, 100.0] {
                        let (pr, c) = (p.profile(x), p.cdf(x));
                        assert!(
                            pr.is_finite() && pr >= 0.0,
                            "{kind:?} η={eta} α'={a} r={x}: {pr}"
                        );
                        assert!(
                            (0.0..=1.0 + 1e-12).contains(&c),
                            "{kind:?} η={eta} α'={a} r={x}: cdf {c}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn dipole_fails_just_outside_its_range() {
        // What the range protects against: the fit's ρ_eff explodes above η ≈ 3.8.
        let m = ModelSpec {
            eta: 3.9,
            ..ModelSpec::new(ModelKind::Dipole)
        }
        .build();
        let worst = [0.0, 0.001, 0.01, 0.1, 0.5]
            .iter()
            .map(|&a| m.at(a).rho_eff())
            .fold(0.0, |w: f64, r| {
                if r.is_finite() {
                    w.max(r)
                } else {
                    f64::INFINITY
                }
            });
        assert!(worst > 1.0, "{worst}");
    }

    /// The header ranges here are the runtime's `ETA_RANGE` and `G_RANGE` (kept in f64
    /// decimals for the messages; the f32 bounds are the same numbers).
    #[test]
    fn header_ranges_are_the_runtimes() {
        use bssrdf_runtime::format::{ETA_RANGE, G_RANGE};
        assert_eq!(
            (HEADER_ETA.min as f32, HEADER_ETA.max as f32),
            (ETA_RANGE.min, ETA_RANGE.max)
        );
        assert_eq!(
            (HEADER_G.min as f32, HEADER_G.max as f32),
            (G_RANGE.min, G_RANGE.max)
        );
    }

    #[test]
    fn pbd_energy_bound_refuses_backward_scattering() {
        let ok = ModelSpec::new(ModelKind::PhotonBeam);
        ok.check_range().unwrap();
        let bad = ModelSpec { g: -0.5, ..ok };
        assert!(matches!(bad.check_range(), Err(RangeError::Energy { .. })));
        let nan = ModelSpec {
            eta: f64::NAN,
            ..ok
        };
        assert!(matches!(nan.check_range(), Err(RangeError::Eta { .. })));
    }
}
