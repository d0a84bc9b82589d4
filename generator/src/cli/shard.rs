//! Sharded Monte Carlo bakes: `bake --model mc ... --shard K/N -o part-K.tally` simulates one
//! shard's chunks of the white run, `merge part-*.tally -o table.bssrdf` assembles a complete
//! set into the table a single-process bake of the same parameters writes, byte for byte
//! (`docs/sharded-baking.md`, `generator/TALLY.md`).

use clap::Args;
use std::path::{Path, PathBuf};

use super::CliError;
use super::error::BadValue;
use super::output::OutputSet;
use crate::bake::{BakeSpec, Master, bake_model};
use crate::models::{ModelKind, MonteCarloModel, TotalModel};
use crate::tally::{self, MAX_SHARDS, MergeError, ReadError, RunId};
use bssrdf_runtime::Precision;

/// `--shard K/N`: shard K (0-based) of N.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// This shard, 0 ≤ K < N.
    pub k: u32,
    /// Shards in all.
    pub n: u32,
}

/// Parses `K/N` (clap value parser): integers, 1 ≤ N ≤ 2²⁰, 0 ≤ K < N.
pub fn parse_shard(s: &str) -> Result<Shard, String> {
    let (k, n) = s
        .split_once('/')
        .ok_or_else(|| "expected K/N (shard K of N, K = 0 … N − 1)".to_string())?;
    let k: u32 = k
        .trim()
        .parse()
        .map_err(|_| format!("K {k:?} is not a non-negative integer"))?;
    let n: u32 = n
        .trim()
        .parse()
        .map_err(|_| format!("N {n:?} is not a positive integer"))?;
    if !(1..=MAX_SHARDS).contains(&n) {
        return Err(format!("N = {n} is outside 1..={MAX_SHARDS}"));
    }
    if k >= n {
        return Err(format!(
            "K = {k} must be below N = {n} (shards are numbered 0 … N − 1)"
        ));
    }
    Ok(Shard { k, n })
}

/// Runs `bake --shard`: the options were parsed by `bake`; `spec` is validated. `-o` is the
/// tally; `--exr` and `--archive` belong to `merge` and are refused.
pub fn run_shard(
    spec: &BakeSpec,
    shard: Shard,
    precision: Precision,
    output: &Path,
    threads: Option<u16>,
    quiet: bool,
) -> Result<(), CliError> {
    if spec.model.kind != ModelKind::MonteCarlo {
        return Err(BadValue::new(
            "--shard",
            format!("{}/{}", shard.k, shard.n),
            format!(
                "needs --model mc (only Monte Carlo bakes are sharded; --model {} bakes in one process)",
                spec.model.kind.name()
            ),
        )
        .into());
    }
    let id = RunId::new(spec, precision, shard.n);
    let chunks = id.plan().chunk_count();
    if u64::from(shard.n) > chunks {
        return Err(CliError::Usage(format!(
            "--shard {}/{}: 2^{} photons are {chunks} chunks of {}; N must be at most {chunks}",
            shard.k,
            shard.n,
            spec.model.mc_photons_log2,
            crate::monte_carlo::CHUNK
        )));
    }
    id.check().map_err(CliError::Usage)?;
    let outputs = OutputSet::reserve(&[("-o", output)], &[])?;
    let started = std::time::Instant::now();
    let mine = id.shard_chunks(shard.k);
    let photons: u64 = mine.iter().map(|&c| id.plan().chunk_photons(c)).sum();
    let bar = photon_bar(photons, quiet);
    let run = || tally::simulate_shard(&id, shard.k, &|n| bar.inc(n));
    let t = with_threads(threads, run)?;
    bar.finish_and_clear();
    let bytes = t
        .encode()
        .map_err(|e| CliError::Io(format!("internal error: {e}")))?;
    outputs.commit(&[&bytes])?;
    let exits: usize = t.chunks.iter().map(|c| c.exits.len()).sum();
    eprintln!(
        "simulated shard {}/{} in {:.2?}",
        shard.k,
        shard.n,
        started.elapsed()
    );
    super::stdout(&format!(
        "wrote {} ({} bytes): mc η={} g={} shard {}/{}: {} of {chunks} chunks, {photons} of 2^{} photons, {exits} exits\n",
        output.display(),
        bytes.len(),
        spec.model.eta,
        spec.model.g,
        shard.k,
        shard.n,
        mine.len(),
        spec.model.mc_photons_log2,
    ))
}

fn photon_bar(photons: u64, quiet: bool) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if quiet || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let b = indicatif::ProgressBar::new(photons);
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "shard [{bar:40}] {human_pos}/{human_len} photons, {per_sec}, eta {eta}",
    ) {
        b.set_style(style.progress_chars("=> "));
    }
    b
}

fn with_threads<T: Send>(
    threads: Option<u16>,
    run: impl FnOnce() -> T + Send,
) -> Result<T, CliError> {
    Ok(match threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(usize::from(n))
            .build()
            .map_err(|e| CliError::Io(e.to_string()))?
            .install(run),
        None => run(),
    })
}

/// `merge` arguments.
#[derive(Args, Debug)]
pub struct MergeArgs {
    /// The shard tallies of one bake (`bake --shard K/N -o FILE`), every K of N once, in any
    /// order.
    #[arg(required = true)]
    pub tallies: Vec<PathBuf>,
    /// The table file to write.
    #[arg(short = 'o', long = "output")]
    pub output: PathBuf,
    /// Also write the table as OpenEXR.
    #[arg(long)]
    pub exr: Option<PathBuf>,
    /// Don't measure the written table against the (merged) model.
    #[arg(long)]
    pub no_check: bool,
    /// No progress bar.
    #[arg(long, short = 'q')]
    pub quiet: bool,
    /// Worker threads (default: all cores, at most 1024); the output is identical for any count.
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..=1024), allow_hyphen_values = true)]
    pub threads: Option<u16>,
}

/// Runs `merge`: reserves the outputs, reads and checks every tally, checks that they make
/// one complete run, then bakes and writes the table (and EXR) as `bake` does.
pub fn run_merge(a: &MergeArgs) -> Result<(), CliError> {
    let mut list: Vec<(&str, &Path)> = vec![("-o", a.output.as_path())];
    if let Some(e) = &a.exr {
        list.push(("--exr", e.as_path()));
    }
    let inputs: Vec<&Path> = a.tallies.iter().map(PathBuf::as_path).collect();
    let outputs = OutputSet::reserve(&list, &inputs)?;
    let mut tallies = Vec::with_capacity(a.tallies.len());
    for path in &a.tallies {
        match tally::read(path) {
            Ok(t) => tallies.push(t),
            Err(ReadError::Invalid(why)) => {
                return Err(CliError::input(
                    path,
                    format!("not a usable shard tally: {why}"),
                ));
            }
            Err(ReadError::Io(e)) => return Err(CliError::io_at(path, e)),
        }
    }
    let (id, run) = tally::merge(tallies).map_err(|e| merge_error(e, &a.tallies))?;
    let precision = tally::parse_precision(&id.precision)
        .ok_or_else(|| CliError::input(&a.tallies[0], "unknown precision"))?;
    let started = std::time::Instant::now();
    let spec = id.spec;
    let mc = MonteCarloModel::from_run(run);
    eprintln!("{}", super::bake::mc_noise(&mc, &spec.grid));
    let model = TotalModel(Box::new(mc));
    let bar = super::bake::progress(Master::work(&spec), a.quiet);
    bar.set_message("baking mc (merged)");
    let master = with_threads(a.threads, || bake_model(&spec, &model, &|| bar.inc(1)))?;
    bar.finish_and_clear();
    eprintln!(
        "merged {} shards and baked mc in {:.2?}",
        id.shards,
        started.elapsed()
    );
    let out = super::bake::OutputArgs {
        precision,
        output: a.output.clone(),
        exr: a.exr.clone(),
        no_check: a.no_check,
        quiet: a.quiet,
    };
    super::bake::emit(&master, &out, outputs, None, Some(&model))
}

fn merge_error(e: MergeError, paths: &[PathBuf]) -> CliError {
    let name = |i: usize| paths[i].display().to_string();
    match e {
        MergeError::Mismatch {
            file,
            field,
            first,
            this,
        } => CliError::input(
            &paths[file],
            format!(
                "mismatched shard: {field} {this}, but {} has {first}; every shard of a merge must come from the same bake",
                name(0)
            ),
        ),
        MergeError::Duplicate {
            first,
            second,
            shard,
        } => CliError::input(
            &paths[second],
            format!(
                "duplicate shard {shard}: {} is shard {shard} too",
                name(first)
            ),
        ),
        MergeError::Missing { shards, of } => {
            let list: Vec<String> = shards.iter().map(|k| format!("{k}/{of}")).collect();
            CliError::Usage(format!(
                "missing shard{} {} of {of} (given {}); merge needs every K of 0 … {}",
                if shards.len() == 1 { "" } else { "s" },
                list.join(", "),
                paths.len(),
                of - 1
            ))
        }
        MergeError::Empty => CliError::Usage("merge needs at least one tally".into()),
    }
}
