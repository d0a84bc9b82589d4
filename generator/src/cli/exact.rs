//! `bssrdf-bake exact`: the exact model's values, single or batch.

use super::answer::{Answer, Answerer, Query};
use crate::models::{Model, Profile};

/// Answers queries from the exact model, keeping the last albedo's profile (PBD's costs a 2-D
/// integral to build).
pub struct ExactAnswerer<'m> {
    model: &'m dyn Model,
    cached: Option<(f64, Box<dyn Profile + Send + 'm>)>,
}

impl std::fmt::Debug for ExactAnswerer<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ExactAnswerer")
            .field("cached_albedo", &self.cached.as_ref().map(|c| c.0))
            .finish_non_exhaustive()
    }
}

impl<'m> ExactAnswerer<'m> {
    /// Wraps a model.
    pub fn new(model: &'m dyn Model) -> Self {
        ExactAnswerer {
            model,
            cached: None,
        }
    }
}

impl Answerer for ExactAnswerer<'_> {
    fn answer(&mut self, q: &Query) -> Answer {
        let stale = !matches!(&self.cached, Some((a, _)) if *a == q.albedo);
        if stale {
            self.cached = Some((q.albedo, self.model.at(q.albedo)));
        }
        let p = &self.cached.as_ref().expect("cached above").1;
        Answer {
            albedo: q.albedo,
            rho_eff: p.rho_eff(),
            r_max: p.r_max(0.999),
            profile: q.radius.map(|r| p.profile(r)),
            pdf: q.radius.map(|r| p.pdf(r)),
            cdf: q.radius.map(|r| p.cdf(r)),
            sample: q.u.map(|u| p.sample(u)),
            albedo_from_rho_eff: q.rho_eff.map(|x| self.model.albedo_from_rho_eff(x)),
        }
    }
}
