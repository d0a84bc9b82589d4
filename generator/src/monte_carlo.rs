//! Monte Carlo ground truth: radiative transport in a semi-infinite homogeneous medium, by
//! random walk, in optical units (σ't = 1).
//!
//! The medium fills z < 0 below a smooth dielectric boundary of relative index η
//! (n_inside/n_outside). A pencil beam arrives along −z at the origin; the specularly reflected
//! fraction F(1) is excluded, the rest enters with weight 1 − F(1). Photons fly exponential free
//! paths of the unreduced extinction σt = (1 − α') + α'/(1 − g), scatter with the
//! Henyey–Greenstein phase function, and lose the factor a = σs/σt of their weight at every
//! collision (implicit capture; Russian roulette below 1e-4 keeps it unbiased). At every
//! boundary crossing the Fresnel reflectance of light leaving the medium, including total
//! internal reflection, decides between reflection (mirror direction, fresh free path) and exit;
//! exits are tallied by radius.
//!
//! Determinism: photons are simulated in fixed chunks, each with its own SplitMix64 stream
//! seeded from (seed, chunk index); chunk tallies are summed in chunk order, so the result is
//! bit-identical for any number of threads.

use rayon::prelude::*;

use crate::fresnel::dielectric;
use crate::rng::SplitMix;

/// Photons per deterministic chunk.
pub const CHUNK: u64 = 1 << 14;

/// Walks longer than this many collisions are stopped and counted in `truncated` (reachable
/// only near α' = 1, where a walk in a non-absorbing half-space has a heavy-tailed length).
pub const MAX_COLLISIONS: u32 = 1_000_000;

/// Collision cap of the short walks that can supplement a white run ([`RunPlan::short`]).
/// A walk is the same random process whatever its cap until the cap is reached, so the exits
/// of short walks after fewer than this many collisions sample exactly the white run's
/// stratum k < SHORT_CAP, at a cost of at most SHORT_CAP collisions each (a white walk at
/// g = 0.8 makes ≈ 4000 on average). At forward scattering that stratum holds nearly all of
/// ρ_eff and of its variance for α' ≲ 0.97, where the white run alone is noisiest.
pub const SHORT_CAP: u32 = 256;

/// The chunks of a run: the white run's `photons`, then `short` photons walking at most
/// [`SHORT_CAP`] collisions. Chunk c < [`chunk_count`]`(photons)` is a white chunk; the short
/// chunks follow, numbered on, so every chunk has its own random stream and `--shard` splits
/// both parts alike.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RunPlan {
    /// Photons of the white run (walks capped at the run's collision cap).
    pub photons: u64,
    /// Photons of the short walks (0: none).
    pub short: u64,
}

impl RunPlan {
    /// A white run of `photons` and no short walks.
    pub fn white(photons: u64) -> RunPlan {
        RunPlan { photons, short: 0 }
    }

    /// Chunks in all.
    pub fn chunk_count(&self) -> u64 {
        chunk_count(self.photons) + chunk_count(self.short)
    }

    /// Whether chunk `index` is one of the short walks'.
    pub fn is_short(&self, index: u64) -> bool {
        index >= chunk_count(self.photons)
    }

    /// Photons of chunk `index` (0 past the last chunk).
    pub fn chunk_photons(&self, index: u64) -> u64 {
        if self.is_short(index) {
            chunk_photons(self.short, index - chunk_count(self.photons))
        } else {
            chunk_photons(self.photons, index)
        }
    }
}

/// What to simulate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Setup {
    /// Reduced albedo α' = σ's/σ't ∈ [0, 1].
    pub albedo: f64,
    /// Relative index of refraction η = n_inside/n_outside.
    pub eta: f64,
    /// Henyey–Greenstein anisotropy g ∈ (−1, 1).
    pub g: f64,
    /// Number of photons entering (before specular reflection is removed).
    pub photons: u64,
    /// Seed of the random streams.
    pub seed: u64,
    /// Analog absorption (true) or implicit capture with Russian roulette (false).
    pub analog: bool,
}

/// Radial bins: edges r_k (optical radius), tallies are per bin [r_k, r_{k+1}).
#[derive(Clone, Debug, PartialEq)]
pub struct Bins {
    /// Increasing edges, starting at 0.
    pub edges: Vec<f64>,
}

impl Bins {
    /// `n` bins with edges uniform in ln(1 + r/r0) up to `r_max`.
    pub fn log_linear(n: usize, r0: f64, r_max: f64) -> Bins {
        let top = (r_max / r0).ln_1p();
        Bins {
            edges: (0..=n)
                .map(|k| r0 * (top * k as f64 / n as f64).exp_m1())
                .collect(),
        }
    }

    fn index(&self, r: f64) -> Option<usize> {
        let k = self.edges.partition_point(|&e| e <= r);
        (k >= 1 && k < self.edges.len()).then(|| k - 1)
    }
}

/// The estimates of one run.
#[derive(Clone, Debug)]
pub struct Tally {
    /// What was simulated.
    pub setup: Setup,
    /// Total diffuse reflectance (specular excluded) per incident photon.
    pub reflectance: f64,
    /// Its standard error.
    pub stderr: f64,
    /// The bins of `radial`.
    pub bins: Bins,
    /// Exiting weight per incident photon in each radial bin, and its standard error.
    pub radial: Vec<(f64, f64)>,
    /// Weight that left beyond the last bin, per incident photon.
    pub beyond: f64,
    /// Photons stopped at [`MAX_COLLISIONS`].
    pub truncated: u64,
    /// Collisions simulated in all.
    pub collisions: u64,
}

impl Tally {
    /// The same estimates per unit power entering the medium (divided by 1 − F(1)), the
    /// convention of the models and tables; a [`Tally`] itself is per incident photon.
    pub fn per_entering(mut self) -> Tally {
        let w0 = 1.0 - dielectric(1.0, self.setup.eta);
        if w0 > 0.0 {
            self.reflectance /= w0;
            self.stderr /= w0;
            for b in &mut self.radial {
                b.0 /= w0;
                b.1 /= w0;
            }
            self.beyond /= w0;
        }
        self
    }

    /// Radial profile R(r) per unit area at the centre of bin k: bin weight / bin area.
    pub fn profile(&self, k: usize) -> (f64, f64) {
        let (a, b) = (self.bins.edges[k], self.bins.edges[k + 1]);
        let area = std::f64::consts::PI * (b * b - a * a);
        (self.radial[k].0 / area, self.radial[k].1 / area)
    }
}

/// Per-chunk sums (weights and squared per-photon weights).
#[derive(Clone, Debug)]
struct Sums {
    total: f64,
    total_sq: f64,
    bins: Vec<f64>,
    bins_sq: Vec<f64>,
    beyond: f64,
    truncated: u64,
    collisions: u64,
}

impl Sums {
    fn new(n: usize) -> Sums {
        Sums {
            total: 0.0,
            total_sq: 0.0,
            bins: vec![0.0; n],
            bins_sq: vec![0.0; n],
            beyond: 0.0,
            truncated: 0,
            collisions: 0,
        }
    }
    fn add(mut self, o: &Sums) -> Sums {
        self.total += o.total;
        self.total_sq += o.total_sq;
        for k in 0..self.bins.len() {
            self.bins[k] += o.bins[k];
            self.bins_sq[k] += o.bins_sq[k];
        }
        self.beyond += o.beyond;
        self.truncated += o.truncated;
        self.collisions += o.collisions;
        self
    }
}

/// |g| below which scattering is treated as isotropic (the HG inversion cancels there).
const ISOTROPIC_G: f64 = 1e-6;

/// Henyey–Greenstein: cos θ for random ξ ∈ [0, 1).
#[inline]
fn hg_cos(g: f64, xi: f64) -> f64 {
    if g.abs() < ISOTROPIC_G {
        return 1.0 - 2.0 * xi;
    }
    let s = (1.0 - g * g) / (1.0 - g + 2.0 * g * xi);
    ((1.0 + g * g - s * s) / (2.0 * g)).clamp(-1.0, 1.0)
}

/// (cos φ, sin φ) of a uniform azimuth, by rejection from the unit disk (no trigonometry;
/// 4/π tries on average).
#[inline]
fn azimuth(rng: &mut SplitMix) -> (f64, f64) {
    loop {
        let x = 2.0 * open01(rng) - 1.0;
        let y = 2.0 * open01(rng) - 1.0;
        let r2 = x * x + y * y;
        if r2 <= 1.0 && r2 > 1e-300 {
            let inv = 1.0 / r2.sqrt();
            return (x * inv, y * inv);
        }
    }
}

/// Rotates unit direction `d` by polar cosine `cos_t` and azimuth (cos φ, sin φ).
#[inline]
fn scatter(d: [f64; 3], cos_t: f64, (cp, sp): (f64, f64)) -> [f64; 3] {
    let sin_t = (1.0 - cos_t * cos_t).max(0.0).sqrt();
    let [ux, uy, uz] = d;
    if uz.abs() > 0.99999 {
        let s = uz.signum();
        return [sin_t * cp, sin_t * sp, s * cos_t];
    }
    let den = (1.0 - uz * uz).sqrt();
    [
        sin_t * (ux * uz * cp - uy * sp) / den + ux * cos_t,
        sin_t * (uy * uz * cp + ux * sp) / den + uy * cos_t,
        -sin_t * cp * den + uz * cos_t,
    ]
}

/// Uniform f64 in (0, 1].
#[inline]
fn open01(rng: &mut SplitMix) -> f64 {
    ((rng.next_u64() >> 11) as f64 + 1.0) / (1u64 << 53) as f64
}

/// The fixed parameters of one photon walk.
struct Walker {
    sigma_t: f64,
    /// Single-scattering albedo σs/σt.
    a: f64,
    g: f64,
    /// Weight that enters (1 − F(1)).
    w0: f64,
    inv_eta: f64,
    analog: bool,
    /// Walks are stopped here.
    max_collisions: u32,
    /// |g| < [`ISOTROPIC_G`]: `hg_cos` samples the isotropic cosine.
    isotropic: bool,
}

/// How one photon ended.
struct Fate {
    /// Exit radius and weight, if it left through the boundary.
    exit: Option<(f64, f64)>,
    /// Collisions.
    collisions: u32,
    /// Stopped at [`MAX_COLLISIONS`].
    truncated: bool,
}

impl Walker {
    fn new(setup: &Setup) -> Walker {
        let alpha = setup.albedo.clamp(0.0, 1.0);
        let g = setup.g;
        let sigma_s = alpha / (1.0 - g);
        let sigma_t = (1.0 - alpha) + sigma_s;
        Walker {
            sigma_t,
            a: if sigma_t > 0.0 {
                sigma_s / sigma_t
            } else {
                0.0
            },
            g,
            w0: 1.0 - dielectric(1.0, setup.eta),
            inv_eta: 1.0 / setup.eta,
            analog: setup.analog,
            max_collisions: MAX_COLLISIONS,
            isotropic: g.abs() < ISOTROPIC_G,
        }
    }

    fn walk(&self, rng: &mut SplitMix) -> Fate {
        let mut p = [0.0f64; 3];
        let mut d = [0.0, 0.0, -1.0];
        let mut w = self.w0;
        let mut n = 0u32;
        loop {
            let step = -open01(rng).ln() / self.sigma_t;
            let z = p[2] + step * d[2];
            if z >= 0.0 {
                // Reaches the boundary (d[2] > 0): move there, then Fresnel decides.
                let t = -p[2] / d[2];
                p = [p[0] + t * d[0], p[1] + t * d[1], 0.0];
                if open01(rng) > dielectric(d[2], self.inv_eta) {
                    let r = (p[0] * p[0] + p[1] * p[1]).sqrt();
                    return Fate {
                        exit: Some((r, w)),
                        collisions: n,
                        truncated: false,
                    };
                }
                d[2] = -d[2];
                continue;
            }
            p = [p[0] + step * d[0], p[1] + step * d[1], z];
            n += 1;
            let dead = if self.analog {
                open01(rng) > self.a
            } else {
                w *= self.a;
                // Russian roulette: survive with probability 1/10 at ten times the weight.
                if w < 1e-6 * self.w0 {
                    if open01(rng) <= 0.1 {
                        w *= 10.0;
                        false
                    } else {
                        true
                    }
                } else {
                    false
                }
            };
            if dead || n >= self.max_collisions {
                return Fate {
                    exit: None,
                    collisions: n,
                    truncated: !dead,
                };
            }
            let cos_t = hg_cos(self.g, open01(rng));
            d = if self.isotropic {
                // The new direction does not depend on the old one: no rotation needed.
                let (cp, sp) = azimuth(rng);
                let sin_t = (1.0 - cos_t * cos_t).max(0.0).sqrt();
                [sin_t * cp, sin_t * sp, cos_t]
            } else {
                scatter(d, cos_t, azimuth(rng))
            };
        }
    }
}

fn stream(seed: u64, index: u64) -> SplitMix {
    SplitMix(seed ^ index.wrapping_mul(0xA076_1D64_78BD_642F))
}

fn chunk(setup: &Setup, bins: &Bins, index: u64, photons: u64) -> Sums {
    let mut s = Sums::new(bins.edges.len() - 1);
    let mut rng = stream(setup.seed, index);
    let walker = Walker::new(setup);
    for _ in 0..photons {
        let fate = walker.walk(&mut rng);
        s.collisions += u64::from(fate.collisions);
        s.truncated += u64::from(fate.truncated);
        if let Some((r, w)) = fate.exit {
            s.total += w;
            s.total_sq += w * w;
            match bins.index(r) {
                Some(k) => {
                    s.bins[k] += w;
                    s.bins_sq[k] += w * w;
                }
                None => s.beyond += w,
            }
        }
    }
    s
}

/// Every exit of a run without absorption (α' = 1), from which any albedo follows by weights:
/// in units of the unreduced mean free path the walk does not depend on α', only the weight
/// a^k a path with k collisions keeps does (a = σs/σt). So ρ_eff(α') = (1/N) Σ_exits a^k per
/// unit power entering, and the radial profile is the same sum binned by radius — one set of
/// paths for every albedo, smooth and monotone in α' (the noise is shared, not independent per
/// albedo).
#[derive(Clone, Debug)]
pub struct WhiteRun {
    /// Relative index of refraction η.
    pub eta: f64,
    /// Henyey–Greenstein anisotropy g.
    pub g: f64,
    /// Photons that entered.
    pub photons: u64,
    /// Exits as (collisions, exit radius in unreduced mean free paths), sorted.
    pub exits: Vec<(u32, f32)>,
    /// Walks stopped at the collision cap (left out; see [`white_run_capped`]).
    pub truncated: u64,
    /// Collisions simulated in all (short walks included).
    pub collisions: u64,
    /// Photons of the short walks ([`RunPlan::short`]; 0: none).
    pub short_photons: u64,
    /// The short walks' cap: min([`SHORT_CAP`], the run's cap). Their exits are the stratum
    /// k < short_cap, which the white run's exits with k < short_cap sample too.
    pub short_cap: u32,
    /// The short walks' exits (all with k < short_cap), sorted like `exits`.
    pub short_exits: Vec<(u32, f32)>,
}

impl WhiteRun {
    /// (collision count, exits with that count) of the white walks, increasing in the count.
    pub fn counts(&self) -> Vec<(u32, u64)> {
        counts_of(&self.exits)
    }

    /// [`counts`](Self::counts) of the short walks.
    pub fn short_counts(&self) -> Vec<(u32, u64)> {
        counts_of(&self.short_exits)
    }

    /// The run's plan.
    pub fn plan(&self) -> RunPlan {
        RunPlan {
            photons: self.photons,
            short: self.short_photons,
        }
    }
}

fn counts_of(exits: &[(u32, f32)]) -> Vec<(u32, u64)> {
    let mut out: Vec<(u32, u64)> = Vec::new();
    for &(k, _) in exits {
        match out.last_mut() {
            Some((last, n)) if *last == k => *n += 1,
            _ => out.push((k, 1)),
        }
    }
    out
}

/// Runs `photons` walks without absorption (parallel on rayon; the same bits for any thread
/// count). `progress` gets the photons of each finished chunk.
pub fn white_run(
    eta: f64,
    g: f64,
    photons: u64,
    seed: u64,
    progress: &(dyn Fn(u64) + Sync),
) -> WhiteRun {
    white_run_capped(eta, g, photons, seed, MAX_COLLISIONS, progress)
}

/// [`white_run`] with walks stopped at `cap` collisions. In a non-absorbing half-space the
/// number of collisions before exit has a k^(−3/2) tail, so the work per photon grows like
/// √cap and the walks beyond the cap carry weight ≤ e^(−(1 − a)·cap) at albedo a.
///
/// The same as [`white_chunks`] over every chunk, assembled by [`WhiteRun::from_chunks`]: a
/// run pieced together from chunks simulated anywhere (`bake --shard`, `merge`) has these
/// bits.
pub fn white_run_capped(
    eta: f64,
    g: f64,
    photons: u64,
    seed: u64,
    cap: u32,
    progress: &(dyn Fn(u64) + Sync),
) -> WhiteRun {
    planned_run(eta, g, RunPlan::white(photons), seed, cap, progress)
}

/// [`white_run_capped`] for a plan that may add short walks: every chunk of `plan`, assembled
/// by [`WhiteRun::from_chunks`].
pub fn planned_run(
    eta: f64,
    g: f64,
    plan: RunPlan,
    seed: u64,
    cap: u32,
    progress: &(dyn Fn(u64) + Sync),
) -> WhiteRun {
    let all: Vec<u64> = (0..plan.chunk_count()).collect();
    WhiteRun::from_chunks(
        eta,
        g,
        plan,
        cap,
        white_chunks(eta, g, plan, seed, cap, &all, progress),
    )
}

/// Chunks of [`CHUNK`] photons in a run of `photons` (the last one may be shorter).
pub fn chunk_count(photons: u64) -> u64 {
    photons.div_ceil(CHUNK)
}

/// Photons of chunk `index` in a run of `photons` (0 past the last chunk).
pub fn chunk_photons(photons: u64, index: u64) -> u64 {
    CHUNK.min(photons.saturating_sub(index.saturating_mul(CHUNK)))
}

/// The exits of one chunk of a white run: everything [`WhiteRun::from_chunks`] needs from it.
/// A chunk's photons come from its own random stream, seeded by (seed, index), so a chunk is
/// the same wherever and whenever it is simulated.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WhiteChunk {
    /// Chunk index (photons index·[`CHUNK`] … of the run).
    pub index: u64,
    /// Photons simulated in the chunk ([`chunk_photons`]).
    pub photons: u64,
    /// Exits as (collisions, exit radius in unreduced mean free paths), in simulation order.
    pub exits: Vec<(u32, f32)>,
    /// Walks stopped at the collision cap.
    pub truncated: u64,
    /// Collisions simulated in the chunk.
    pub collisions: u64,
}

/// Simulates the chunks `indices` of a run of `plan` (white walks stopped at `cap`
/// collisions, short ones at min([`SHORT_CAP`], `cap`)), in parallel on rayon, returned in the
/// order of `indices`; each chunk's bits do not depend on the thread count or on which other
/// chunks run. `progress` gets the photons of each finished chunk.
pub fn white_chunks(
    eta: f64,
    g: f64,
    plan: RunPlan,
    seed: u64,
    cap: u32,
    indices: &[u64],
    progress: &(dyn Fn(u64) + Sync),
) -> Vec<WhiteChunk> {
    let setup = Setup {
        albedo: 1.0,
        eta,
        g,
        photons: plan.photons,
        seed,
        analog: true,
    };
    let white = Walker {
        max_collisions: cap.max(1),
        ..Walker::new(&setup)
    };
    let short = Walker {
        max_collisions: SHORT_CAP.min(cap.max(1)),
        ..Walker::new(&setup)
    };
    // The walker's radii are in σ't units at α' = 1; σt r is in mean free paths.
    let mfp = white.sigma_t;
    indices
        .par_iter()
        .map(|&c| {
            let mut rng = stream(seed, c);
            let n = plan.chunk_photons(c);
            let walker = if plan.is_short(c) { &short } else { &white };
            let mut chunk = WhiteChunk {
                index: c,
                photons: n,
                exits: Vec::with_capacity(n as usize),
                truncated: 0,
                collisions: 0,
            };
            for _ in 0..n {
                let fate = walker.walk(&mut rng);
                chunk.collisions += u64::from(fate.collisions);
                chunk.truncated += u64::from(fate.truncated);
                if let Some((r, _)) = fate.exit {
                    chunk.exits.push((fate.collisions, (r * mfp) as f32));
                }
            }
            progress(n);
            chunk
        })
        .collect()
}

impl WhiteRun {
    /// The run of `plan` made of `chunks` (every chunk of the run, each once, in any order;
    /// white walks capped at `cap`): exits concatenated in chunk order and sorted by a total
    /// order on their values, counts summed as integers — the same bits however the chunks
    /// were scheduled, split into shards or listed. The short chunks' exits go to
    /// `short_exits`, their collisions to `collisions`.
    pub fn from_chunks(
        eta: f64,
        g: f64,
        plan: RunPlan,
        cap: u32,
        mut chunks: Vec<WhiteChunk>,
    ) -> WhiteRun {
        chunks.sort_by_key(|c| c.index);
        let (short, white): (Vec<WhiteChunk>, Vec<WhiteChunk>) =
            chunks.into_iter().partition(|c| plan.is_short(c.index));
        let mut run = WhiteRun {
            eta,
            g,
            photons: plan.photons,
            exits: Vec::with_capacity(white.iter().map(|c| c.exits.len()).sum()),
            truncated: 0,
            collisions: 0,
            short_photons: plan.short,
            short_cap: SHORT_CAP.min(cap.max(1)),
            short_exits: Vec::with_capacity(short.iter().map(|c| c.exits.len()).sum()),
        };
        for c in white {
            run.exits.extend(c.exits);
            run.truncated += c.truncated;
            run.collisions += c.collisions;
        }
        for c in short {
            run.short_exits.extend(c.exits);
            run.collisions += c.collisions;
        }
        // A total order on the values: the result does not depend on how chunks were scheduled.
        let order = |x: &(u32, f32), y: &(u32, f32)| x.0.cmp(&y.0).then(x.1.total_cmp(&y.1));
        run.exits.sort_unstable_by(order);
        run.short_exits.sort_unstable_by(order);
        run
    }
}

/// Runs `setup` and tallies exits into `bins` (parallel on rayon, deterministic).
pub fn simulate(setup: &Setup, bins: &Bins, progress: &(dyn Fn(u64) + Sync)) -> Tally {
    let chunks = setup.photons.div_ceil(CHUNK);
    let nb = bins.edges.len() - 1;
    // Chunks run in batches of BATCH (memory stays at BATCH tallies for any budget) and are
    // summed in chunk order: the same bits for any thread count.
    const BATCH: u64 = 1024;
    let mut sums = Sums::new(nb);
    for start in (0..chunks).step_by(BATCH as usize) {
        let parts: Vec<Sums> = (start..chunks.min(start + BATCH))
            .into_par_iter()
            .map(|c| {
                let n = CHUNK.min(setup.photons - c * CHUNK);
                let s = chunk(setup, bins, c, n);
                progress(n);
                s
            })
            .collect();
        sums = parts.iter().fold(sums, |acc, s| acc.add(s));
    }
    let n = setup.photons.max(1) as f64;
    let mean_se = |sum: f64, sq: f64| {
        let mean = sum / n;
        let var = (sq / n - mean * mean).max(0.0);
        (mean, (var / n).sqrt())
    };
    let (reflectance, stderr) = mean_se(sums.total, sums.total_sq);
    Tally {
        setup: *setup,
        reflectance,
        stderr,
        bins: bins.clone(),
        radial: (0..nb)
            .map(|k| mean_se(sums.bins[k], sums.bins_sq[k]))
            .collect(),
        beyond: sums.beyond / n,
        truncated: sums.truncated,
        collisions: sums.collisions,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deterministic_for_any_thread_count() {
        let setup = Setup {
            albedo: 0.9,
            eta: 1.33,
            g: 0.3,
            photons: 100_000,
            seed: 7,
            analog: false,
        };
        let bins = Bins::log_linear(32, 0.1, 20.0);
        let run = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| simulate(&setup, &bins, &|_| {}))
        };
        let (a, b) = (run(1), run(3));
        assert_eq!(a.reflectance.to_bits(), b.reflectance.to_bits());
        assert_eq!(a.radial, b.radial);
    }

    #[test]
    fn no_scattering_means_no_diffuse_reflectance() {
        let setup = Setup {
            albedo: 0.0,
            eta: 1.4,
            g: 0.0,
            photons: 10_000,
            seed: 1,
            analog: true,
        };
        let t = simulate(&setup, &Bins::log_linear(4, 0.1, 1.0), &|_| {});
        assert_eq!(t.reflectance, 0.0);
    }

    #[test]
    fn scatter_keeps_unit_length_and_the_polar_angle() {
        let mut rng = SplitMix(3);
        for _ in 0..10_000 {
            let d0 = {
                let z = 2.0 * open01(&mut rng) - 1.0;
                let phi = std::f64::consts::TAU * open01(&mut rng);
                let s = (1.0 - z * z).sqrt();
                [s * phi.cos(), s * phi.sin(), z]
            };
            let c = 2.0 * open01(&mut rng) - 1.0;
            let d = scatter(d0, c, azimuth(&mut rng));
            let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            assert!((len - 1.0).abs() < 1e-9);
            let dot = d[0] * d0[0] + d[1] * d0[1] + d[2] * d0[2];
            assert!((dot - c).abs() < 1e-9);
        }
    }

    #[test]
    fn hg_sampling_has_mean_cosine_g() {
        for g in [-0.7, 0.0, 0.3, 0.9] {
            let n = 200_000;
            let mut rng = SplitMix(11);
            let mean: f64 = (0..n).map(|_| hg_cos(g, open01(&mut rng))).sum::<f64>() / n as f64;
            assert!((mean - g).abs() < 5e-3, "g={g}: {mean}");
        }
    }
}
