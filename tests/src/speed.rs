//! What the speed harness shares (`benches/queries.rs`, `examples/throughput.rs`): the
//! pre-generated query inputs and the closed-form baselines.

use bssrdf_runtime::Table;

/// Inputs per query set (the benches answer this many queries per iteration).
pub const N: usize = 4096;

/// Pre-generated query inputs, generated outside any timed loop.
#[derive(Clone, Debug)]
pub struct Inputs {
    /// Reduced albedos 1 − x³, x uniform: denser near 1, where real materials are.
    pub albedo: Vec<f32>,
    /// Uniform random numbers in [0, 1).
    pub u: Vec<f32>,
    /// Optical radii `t.sample(albedo[i], u[i])`: distributed as the profile, as a renderer's
    /// queries are.
    pub r: Vec<f32>,
    /// Effective albedos uniform in [0, 0.9) for the albedo inversion.
    pub rho: Vec<f32>,
}

/// A fixed xorshift stream of f32 in [0, 1) (24 random bits).
fn stream() -> impl FnMut() -> f32 {
    let mut s = 0x1234_5678_9abc_def0u64;
    move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 40) as f32 / (1u64 << 24) as f32
    }
}

/// `n` inputs from a fixed seed, radii sampled from `t` (the same inputs on every run).
pub fn inputs(t: &Table<'_>, n: usize) -> Inputs {
    let mut next = stream();
    let albedo: Vec<f32> = (0..n).map(|_| 1.0 - next().powi(3)).collect();
    let u: Vec<f32> = (0..n).map(|_| next()).collect();
    let r: Vec<f32> = albedo
        .iter()
        .zip(&u)
        .map(|(&a, &u)| t.sample(a, u))
        .collect();
    let rho: Vec<f32> = (0..n).map(|_| next() * 0.9).collect();
    Inputs { albedo, u, r, rho }
}

/// Burley's inverse CDF in f32 for a profile of shape d = 1/s: with x = e^{−r/(3d)},
/// 1 − u = (x³ + 3x)/4, so x = 2 sinh(asinh(2(1 − u))/3) and r = −3d ln x.
#[inline]
pub fn burley_sample_f32(d: f32, u: f32) -> f32 {
    let x = 2.0 * libm::sinhf(libm::asinhf(2.0 * (1.0 - u)) / 3.0);
    -3.0 * d * libm::logf(x)
}

/// Burley's d = 1/s (optical units) at reduced albedo `albedo`, as `tables/burley.bssrdf` bakes
/// it: van de Hulst's surface albedo A = (1 − s′)(1 − 0.139s′)/(1 + 1.17s′), s′ = √(1 − α'),
/// then the diffuse-transmission s(A) fit.
pub fn burley_d(albedo: f32) -> f32 {
    use bssrdf_generator::models::BurleyFit;
    let sp = (1.0 - f64::from(albedo)).max(0.0).sqrt();
    let a = (1.0 - sp) * (1.0 - 0.139 * sp) / (1.0 + 1.17 * sp);
    (1.0 / BurleyFit::Transmission.s(a)) as f32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_form_matches_the_burley_table() {
        let bytes = crate::read_table("burley.bssrdf");
        let t = Table::from_bytes(&bytes).unwrap();
        for &a in &[0.3f32, 0.9, 0.99, 0.999] {
            for &u in &[0.1f32, 0.5, 0.9, 0.99] {
                let (table, closed) = (t.sample(a, u), burley_sample_f32(burley_d(a), u));
                assert!(
                    (table / closed - 1.0).abs() < 2e-3,
                    "α'={a} u={u}: table {table} vs closed form {closed}"
                );
            }
        }
    }
}
