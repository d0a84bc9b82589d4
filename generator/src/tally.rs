//! Shard tallies: the partial white runs of a sharded Monte Carlo bake (`bake --shard K/N`)
//! and the checks that `merge` applies before it sums them into one table.
//!
//! The file format is specified in `generator/TALLY.md`: a 28-byte prefix (magic, format
//! version, payload length, FNV-1a checksum) followed by a bincode 2 (serde, standard
//! configuration) payload, a [`ShardTally`].
//!
//! Chunk assignment: chunk c of a run of N shards belongs to shard c mod N (shards are numbered
//! 0 … N − 1). Every chunk draws from its own random stream seeded by (seed, c), so a chunk is
//! the same on any machine, and [`WhiteRun::from_chunks`] assembles any complete set of chunks
//! into the bits a single-process bake simulates.

use std::io::Read;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::bake::BakeSpec;
use crate::models::{COLLISION_CAP, ModelKind, WHITE_RUN_SEED};
use crate::monte_carlo::{CHUNK, RunPlan, SHORT_CAP, WhiteChunk, WhiteRun};
use bssrdf_runtime::Precision;
use bssrdf_runtime::checksum::Fnv1a;

/// First 8 bytes of every tally file.
pub const MAGIC: [u8; 8] = *b"BSSRDFmc";
/// The tally format version this build reads and writes (2: the spec holds the short walks,
/// [`crate::models::ModelSpec::mc_short_log2`]).
pub const VERSION: u32 = 2;
/// Bytes before the payload: magic, version (u32), payload length (u64), checksum (u64).
pub const PREFIX_LEN: usize = 28;
/// Byte offset of the checksum in the prefix.
const CHECKSUM_AT: usize = 20;
/// Most shards a run may be split into.
pub const MAX_SHARDS: u32 = 1 << 20;

/// The largest payload a legal tally can have: every walk of the largest run (2³⁴ white
/// photons and at most 2³⁴ short walks) exiting, at most 10 bytes per exit (a varint u32 and
/// an f32), plus room for the chunk records and the identity. Files declaring more are refused
/// before anything is read past the prefix.
pub const fn max_payload_bytes() -> u64 {
    2 * (10 * (1u64 << 34) + 64 * ((1u64 << 34) / CHUNK)) + (1 << 16)
}

/// What every shard of one bake shares, and must share for a merge.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunId {
    /// `bssrdf-generator` version that simulated the shard (the walker and the baker are its).
    pub generator: String,
    /// The bake: model (η, g, photons), grid and warps.
    pub spec: BakeSpec,
    /// Payload precision of the table: `f16` or `f32`.
    pub precision: String,
    /// Seed of the white run.
    pub seed: u64,
    /// Collision cap of the walks.
    pub collision_cap: u32,
    /// Photons per chunk.
    pub chunk_photons: u64,
    /// Number of shards N.
    pub shards: u32,
}

/// One shard's partial tallies: every chunk c with c mod N = K, in increasing c.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShardTally {
    /// The run this shard belongs to.
    pub id: RunId,
    /// Shard number K ∈ [0, N).
    pub shard: u32,
    /// The shard's chunks.
    pub chunks: Vec<WhiteChunk>,
}

/// The precision a tally names.
pub fn parse_precision(s: &str) -> Option<Precision> {
    match s {
        "f16" => Some(Precision::F16),
        "f32" => Some(Precision::F32),
        _ => None,
    }
}

impl RunId {
    /// The identity of a bake of `spec` at `precision` split into `shards`, by this build.
    pub fn new(spec: &BakeSpec, precision: Precision, shards: u32) -> RunId {
        RunId {
            generator: env!("CARGO_PKG_VERSION").to_string(),
            spec: *spec,
            precision: precision.name().to_string(),
            seed: WHITE_RUN_SEED,
            collision_cap: COLLISION_CAP,
            chunk_photons: CHUNK,
            shards,
        }
    }

    /// Photons of the white run.
    pub fn photons(&self) -> u64 {
        self.plan().photons
    }

    /// The run's chunks: the white run's, then the short walks'.
    pub fn plan(&self) -> RunPlan {
        self.spec.model.mc_plan()
    }

    /// The chunks of shard `k`: c = k, k + N, k + 2N, … below the run's chunk count.
    pub fn shard_chunks(&self, k: u32) -> Vec<u64> {
        (u64::from(k)..self.plan().chunk_count())
            .step_by(self.shards.max(1) as usize)
            .collect()
    }

    /// The first field in which `other` differs from `self`, as (field, self's, other's).
    pub fn difference(&self, other: &RunId) -> Option<(&'static str, String, String)> {
        let (a, b) = (&self.spec, &other.spec);
        let fields: [(&'static str, String, String); 10] = [
            (
                "generator version",
                self.generator.clone(),
                other.generator.clone(),
            ),
            (
                "model",
                a.model.kind.name().into(),
                b.model.kind.name().into(),
            ),
            ("eta", a.model.eta.to_string(), b.model.eta.to_string()),
            ("g", a.model.g.to_string(), b.model.g.to_string()),
            (
                "photons",
                format!(
                    "2^{} (short walks 2^{} per photon)",
                    a.model.mc_photons_log2, a.model.mc_short_log2
                ),
                format!(
                    "2^{} (short walks 2^{} per photon)",
                    b.model.mc_photons_log2, b.model.mc_short_log2
                ),
            ),
            ("grid", format!("{:?}", a.grid), format!("{:?}", b.grid)),
            ("precision", self.precision.clone(), other.precision.clone()),
            ("seed", self.seed.to_string(), other.seed.to_string()),
            (
                "collision cap / chunk size",
                format!("{}/{}", self.collision_cap, self.chunk_photons),
                format!("{}/{}", other.collision_cap, other.chunk_photons),
            ),
            (
                "shard count N",
                self.shards.to_string(),
                other.shards.to_string(),
            ),
        ];
        let differs = |name: &str| match name {
            "eta" => a.model.eta.to_bits() != b.model.eta.to_bits(),
            "g" => a.model.g.to_bits() != b.model.g.to_bits(),
            "grid" => a.grid != b.grid,
            "model" => a.model.kind != b.model.kind || a.model.burley_fit != b.model.burley_fit,
            _ => false,
        };
        fields
            .into_iter()
            .find(|(name, x, y)| x != y || differs(name))
    }

    /// Whether this build can bake the run: a Monte Carlo spec inside its range, a legal grid,
    /// a known precision, and this build's walker parameters and version.
    pub fn check(&self) -> Result<(), String> {
        let mine = RunId::new(&self.spec, Precision::F16, self.shards);
        if self.generator != mine.generator {
            return Err(format!(
                "written by bssrdf-generator {}, this is {}: shards must be merged by the version that baked them",
                self.generator, mine.generator
            ));
        }
        if self.spec.model.kind != ModelKind::MonteCarlo {
            return Err(format!(
                "model {} (only mc bakes are sharded)",
                self.spec.model.kind.name()
            ));
        }
        self.spec.model.check_range().map_err(|e| e.to_string())?;
        if !crate::models::MC_SHORT_LOG2.contains(&self.spec.model.mc_short_log2) {
            return Err(format!(
                "short walks 2^{} per photon (this build walks 2^0, 2^2, 2^4 or 2^6)",
                self.spec.model.mc_short_log2
            ));
        }
        let m = &self.spec.model;
        if m.mc_short_log2 > 0 && u32::from(m.mc_photons_log2) + u32::from(m.mc_short_log2) > 34 {
            return Err(format!(
                "2^{} short walks per photon of 2^{}: more than 2^34 short walks",
                m.mc_short_log2, m.mc_photons_log2
            ));
        }
        if !(12..=34).contains(&self.spec.model.mc_photons_log2) {
            return Err(format!(
                "photons 2^{} outside 2^12..=2^34",
                self.spec.model.mc_photons_log2
            ));
        }
        let g = &self.spec.grid;
        let axis = 4..=bssrdf_runtime::format::MAX_AXIS;
        for n in [g.n_albedo, g.n_radius, g.n_u, g.n_rho] {
            if !axis.contains(&n) {
                return Err(format!("grid axis of {n} nodes outside {axis:?}"));
            }
        }
        if parse_precision(&self.precision).is_none() {
            return Err(format!("unknown precision {:?}", self.precision));
        }
        if (self.seed, self.collision_cap, self.chunk_photons)
            != (mine.seed, mine.collision_cap, mine.chunk_photons)
        {
            return Err(format!(
                "walker parameters (seed {:#x}, cap {}, chunk {}) are not this build's ({:#x}, {}, {})",
                self.seed,
                self.collision_cap,
                self.chunk_photons,
                mine.seed,
                mine.collision_cap,
                mine.chunk_photons
            ));
        }
        if !(1..=MAX_SHARDS).contains(&self.shards) {
            return Err(format!(
                "shard count {} outside 1..={MAX_SHARDS}",
                self.shards
            ));
        }
        Ok(())
    }
}

impl ShardTally {
    /// Whether the tally is one `bake --shard` could have written: a run this build can bake,
    /// K < N, exactly shard K's chunks in increasing order, each with its photon count, no
    /// more exits and truncated walks than photons, and every exit a finite radius ≥ 0 after
    /// 1 … cap collisions.
    pub fn check(&self) -> Result<(), String> {
        self.id.check()?;
        if self.shard >= self.id.shards {
            return Err(format!(
                "shard {} of {}: K must be below N",
                self.shard, self.id.shards
            ));
        }
        let want = self.id.shard_chunks(self.shard);
        let got: Vec<u64> = self.chunks.iter().map(|c| c.index).collect();
        if got != want {
            return Err(format!(
                "holds {} chunks, shard {}/{} of 2^{} photons needs the {} chunks c ≡ {} (mod {})",
                got.len(),
                self.shard,
                self.id.shards,
                self.id.spec.model.mc_photons_log2,
                want.len(),
                self.shard,
                self.id.shards
            ));
        }
        let plan = self.id.plan();
        for c in &self.chunks {
            if c.photons != plan.chunk_photons(c.index) {
                return Err(format!(
                    "chunk {} has {} photons, not {}",
                    c.index,
                    c.photons,
                    plan.chunk_photons(c.index)
                ));
            }
            // A white walk exits after 1 … cap − 1 collisions, a short one before SHORT_CAP.
            let cap = if plan.is_short(c.index) {
                SHORT_CAP.min(self.id.collision_cap)
            } else {
                self.id.collision_cap
            };
            if c.exits.len() as u64 + c.truncated > c.photons {
                return Err(format!(
                    "chunk {} has more exits and truncated walks than photons",
                    c.index
                ));
            }
            if c.exits
                .iter()
                .any(|&(k, r)| k == 0 || k >= cap || !(r >= 0.0 && r.is_finite()))
            {
                return Err(format!("chunk {} holds an exit no walk can make", c.index));
            }
        }
        Ok(())
    }

    /// The file: prefix (magic, version, payload length, checksum) and bincode payload.
    pub fn encode(&self) -> Result<Vec<u8>, String> {
        let payload = bincode::serde::encode_to_vec(self, bincode::config::standard())
            .map_err(|e| format!("encoding the tally: {e}"))?;
        let mut out = Vec::with_capacity(PREFIX_LEN + payload.len());
        out.extend_from_slice(&MAGIC);
        out.extend_from_slice(&VERSION.to_le_bytes());
        out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        out.extend_from_slice(&[0; 8]);
        out.extend_from_slice(&payload);
        let sum = checksum(&out);
        out[CHECKSUM_AT..CHECKSUM_AT + 8].copy_from_slice(&sum.to_le_bytes());
        Ok(out)
    }

    /// Parses and checks a tally file's bytes (the prefix, the checksum, the payload and
    /// [`ShardTally::check`]).
    pub fn decode(bytes: &[u8]) -> Result<ShardTally, String> {
        let payload_len = parse_prefix(bytes)?;
        if bytes.len() as u64 != PREFIX_LEN as u64 + payload_len {
            return Err(format!(
                "truncated or padded: the prefix declares {payload_len} payload bytes, the file has {}",
                bytes.len().saturating_sub(PREFIX_LEN)
            ));
        }
        let stored = u64::from_le_bytes(read8(bytes, CHECKSUM_AT));
        let computed = checksum(bytes);
        if stored != computed {
            return Err(format!(
                "checksum mismatch (stored {stored:#018x}, computed {computed:#018x}): the file is corrupted"
            ));
        }
        let (t, used): (ShardTally, usize) =
            bincode::serde::decode_from_slice(&bytes[PREFIX_LEN..], bincode::config::standard())
                .map_err(|e| format!("payload does not decode: {e}"))?;
        if used as u64 != payload_len {
            return Err(format!(
                "payload has {} bytes after the tally",
                payload_len - used as u64
            ));
        }
        t.check()?;
        Ok(t)
    }
}

fn read8(bytes: &[u8], at: usize) -> [u8; 8] {
    let mut b = [0; 8];
    b.copy_from_slice(&bytes[at..at + 8]);
    b
}

/// Checks magic, version and the declared payload length of the first [`PREFIX_LEN`] bytes;
/// returns the payload length.
fn parse_prefix(bytes: &[u8]) -> Result<u64, String> {
    if bytes.len() < PREFIX_LEN || bytes[..8] != MAGIC {
        return Err("not a shard tally (no BSSRDFmc magic)".into());
    }
    let version = u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]);
    if version != VERSION {
        return Err(format!(
            "tally format version {version}; this build reads version {VERSION}"
        ));
    }
    let len = u64::from_le_bytes(read8(bytes, 12));
    if len > max_payload_bytes() {
        return Err(format!(
            "declares a {len}-byte payload, more than the largest legal tally ({} bytes)",
            max_payload_bytes()
        ));
    }
    Ok(len)
}

/// FNV-1a 64 over the whole file except the 8 checksum bytes (read as zero).
pub fn checksum(bytes: &[u8]) -> u64 {
    let mut h = Fnv1a::default();
    h.update(&bytes[..CHECKSUM_AT]);
    h.update(&[0; 8]);
    h.update(&bytes[CHECKSUM_AT + 8..]);
    h.finish()
}

/// Why a tally file could not be read.
#[derive(Debug)]
pub enum ReadError {
    /// The file is not a valid tally (or cannot be opened): the user's to fix.
    Invalid(String),
    /// A read failed after the file opened.
    Io(std::io::Error),
}

/// Reads and checks a tally file: the prefix first (so a file that is not a tally, or
/// `/dev/zero`, is refused after 28 bytes), then exactly the declared payload.
pub fn read(path: &Path) -> Result<ShardTally, ReadError> {
    let meta = std::fs::metadata(path).map_err(|e| ReadError::Invalid(e.to_string()))?;
    if meta.is_dir() {
        return Err(ReadError::Invalid("is a directory, not a file".into()));
    }
    let mut f = std::fs::File::open(path).map_err(|e| ReadError::Invalid(e.to_string()))?;
    let mut bytes = Vec::new();
    (&mut f)
        .take(PREFIX_LEN as u64)
        .read_to_end(&mut bytes)
        .map_err(ReadError::Io)?;
    let len = parse_prefix(&bytes).map_err(ReadError::Invalid)?;
    if meta.is_file() && meta.len() != PREFIX_LEN as u64 + len {
        return Err(ReadError::Invalid(format!(
            "truncated or padded: the prefix declares {len} payload bytes, the file has {}",
            meta.len().saturating_sub(PREFIX_LEN as u64)
        )));
    }
    f.take(len + 1)
        .read_to_end(&mut bytes)
        .map_err(ReadError::Io)?;
    ShardTally::decode(&bytes).map_err(ReadError::Invalid)
}

/// Simulates shard `k` of the run `id` (`progress` gets the photons of each finished chunk).
pub fn simulate_shard(id: &RunId, k: u32, progress: &(dyn Fn(u64) + Sync)) -> ShardTally {
    let m = &id.spec.model;
    let chunks = crate::monte_carlo::white_chunks(
        m.eta,
        m.g,
        id.plan(),
        id.seed,
        id.collision_cap,
        &id.shard_chunks(k),
        progress,
    );
    ShardTally {
        id: id.clone(),
        shard: k,
        chunks,
    }
}

/// Why a set of tallies does not make one run.
#[derive(Debug, PartialEq)]
pub enum MergeError {
    /// Tally `file` (index into the list) differs from tally 0 in `field`.
    Mismatch {
        /// The differing file's index.
        file: usize,
        /// What differs.
        field: &'static str,
        /// The first file's value.
        first: String,
        /// This file's value.
        this: String,
    },
    /// Files `first` and `second` are both shard `shard`.
    Duplicate {
        /// Index of the earlier file.
        first: usize,
        /// Index of the later file.
        second: usize,
        /// The shard they both hold.
        shard: u32,
    },
    /// These shards of N are missing.
    Missing {
        /// The missing shard numbers.
        shards: Vec<u32>,
        /// N.
        of: u32,
    },
    /// No tallies at all.
    Empty,
}

/// The run assembled from a complete set of shard tallies (each already [`ShardTally::check`]ed),
/// listed in any order: every chunk once, summed in chunk order ([`WhiteRun::from_chunks`]).
pub fn merge(tallies: Vec<ShardTally>) -> Result<(RunId, WhiteRun), MergeError> {
    let Some(first) = tallies.first() else {
        return Err(MergeError::Empty);
    };
    let id = first.id.clone();
    let mut owner: Vec<Option<usize>> = vec![None; id.shards as usize];
    for (i, t) in tallies.iter().enumerate() {
        if let Some((field, a, b)) = id.difference(&t.id) {
            return Err(MergeError::Mismatch {
                file: i,
                field,
                first: a,
                this: b,
            });
        }
        let Some(slot) = owner.get_mut(t.shard as usize) else {
            return Err(MergeError::Mismatch {
                file: i,
                field: "shard number",
                first: format!("< {}", id.shards),
                this: t.shard.to_string(),
            });
        };
        if let Some(j) = *slot {
            return Err(MergeError::Duplicate {
                first: j,
                second: i,
                shard: t.shard,
            });
        }
        *slot = Some(i);
    }
    let missing: Vec<u32> = (0..id.shards)
        .filter(|&k| owner[k as usize].is_none())
        .collect();
    if !missing.is_empty() {
        return Err(MergeError::Missing {
            shards: missing,
            of: id.shards,
        });
    }
    let chunks: Vec<WhiteChunk> = tallies.into_iter().flat_map(|t| t.chunks).collect();
    let m = &id.spec.model;
    let run = WhiteRun::from_chunks(m.eta, m.g, id.plan(), id.collision_cap, chunks);
    Ok((id, run))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bake::GridSpec;
    use crate::models::ModelSpec;
    use crate::monte_carlo::white_run_capped;

    fn id(shards: u32) -> RunId {
        let spec = BakeSpec {
            model: ModelSpec {
                mc_photons_log2: 16,
                ..ModelSpec::new(ModelKind::MonteCarlo)
            },
            grid: GridSpec::for_model(ModelKind::MonteCarlo),
        };
        RunId::new(&spec, Precision::F16, shards)
    }

    #[test]
    fn shards_partition_the_chunks() {
        for n in [1, 2, 3, 4, 7] {
            let id = id(n);
            let mut all: Vec<u64> = (0..n).flat_map(|k| id.shard_chunks(k)).collect();
            all.sort_unstable();
            assert_eq!(all, (0..id.plan().chunk_count()).collect::<Vec<_>>());
        }
    }

    #[test]
    fn merged_shards_are_the_single_run_bit_for_bit() {
        let id = id(3);
        let single = white_run_capped(
            id.spec.model.eta,
            id.spec.model.g,
            id.photons(),
            id.seed,
            id.collision_cap,
            &|_| {},
        );
        let mut tallies: Vec<ShardTally> = (0..3)
            .map(|k| {
                let t = simulate_shard(&id, k, &|_| {});
                // Through the file format and back.
                ShardTally::decode(&t.encode().unwrap()).unwrap()
            })
            .collect();
        tallies.reverse();
        let (_, merged) = merge(tallies).unwrap();
        assert_eq!(merged.photons, single.photons);
        assert_eq!(merged.truncated, single.truncated);
        assert_eq!(merged.collisions, single.collisions);
        assert_eq!(merged.exits.len(), single.exits.len());
        assert!(
            merged
                .exits
                .iter()
                .zip(&single.exits)
                .all(|(a, b)| a.0 == b.0 && a.1.to_bits() == b.1.to_bits())
        );
    }

    #[test]
    fn the_prefix_is_the_documented_layout() {
        // TALLY.md: magic, u32 version, u64 payload length, u64 FNV-1a of the file with the
        // checksum bytes zeroed, then the bincode payload (standard configuration).
        let t = simulate_shard(&id(4), 2, &|_| {});
        let bytes = t.encode().unwrap();
        assert_eq!(&bytes[..8], b"BSSRDFmc");
        assert_eq!(u32::from_le_bytes(bytes[8..12].try_into().unwrap()), 2);
        let len = u64::from_le_bytes(bytes[12..20].try_into().unwrap());
        assert_eq!(len as usize, bytes.len() - 28);
        let mut zeroed = bytes.clone();
        zeroed[20..28].fill(0);
        let mut h = Fnv1a::default();
        h.update(&zeroed);
        assert_eq!(
            u64::from_le_bytes(bytes[20..28].try_into().unwrap()),
            h.finish()
        );
        let (decoded, used): (ShardTally, usize) =
            bincode::serde::decode_from_slice(&bytes[28..], bincode::config::standard()).unwrap();
        assert_eq!((decoded, used), (t, len as usize));
    }

    #[test]
    fn corrupted_and_foreign_bytes_are_refused() {
        let t = simulate_shard(&id(4), 1, &|_| {});
        let bytes = t.encode().unwrap();
        assert_eq!(ShardTally::decode(&bytes).unwrap(), t);
        // Any single flipped byte past the prefix: the checksum catches it.
        for at in [PREFIX_LEN, bytes.len() / 2, bytes.len() - 1] {
            let mut b = bytes.clone();
            b[at] ^= 0x10;
            let e = ShardTally::decode(&b).unwrap_err();
            assert!(e.contains("checksum"), "{e}");
        }
        let mut b = bytes.clone();
        b[8] = 9;
        assert!(ShardTally::decode(&b).unwrap_err().contains("version 9"));
        assert!(ShardTally::decode(&bytes[..bytes.len() - 1]).is_err());
        assert!(
            ShardTally::decode(b"BSSRDFtb")
                .unwrap_err()
                .contains("magic")
        );
        // Another generator version's tally (checksum valid): refused, naming both versions.
        let mut foreign = t.clone();
        foreign.id.generator = "0.0.1-other".into();
        let e = ShardTally::decode(&foreign.encode().unwrap()).unwrap_err();
        assert!(
            e.contains("0.0.1-other") && e.contains(env!("CARGO_PKG_VERSION")),
            "{e}"
        );
        // A checksum recomputed over a tally with a chunk missing: still refused.
        let mut short = t.clone();
        short.chunks.pop();
        let e = ShardTally::decode(&short.encode().unwrap()).unwrap_err();
        assert!(e.contains("chunks"), "{e}");
    }

    #[test]
    fn incomplete_duplicated_and_mismatched_sets_are_named() {
        let a = simulate_shard(&id(2), 0, &|_| {});
        let b = simulate_shard(&id(2), 1, &|_| {});
        assert_eq!(
            merge(vec![a.clone()]).unwrap_err(),
            MergeError::Missing {
                shards: vec![1],
                of: 2
            }
        );
        assert_eq!(
            merge(vec![a.clone(), b.clone(), a.clone()]).unwrap_err(),
            MergeError::Duplicate {
                first: 0,
                second: 2,
                shard: 0
            }
        );
        let mut other = b.clone();
        other.id.spec.model.eta = 1.4;
        assert!(matches!(
            merge(vec![a.clone(), other]).unwrap_err(),
            MergeError::Mismatch {
                file: 1,
                field: "eta",
                ..
            }
        ));
        let mut other = b.clone();
        other.id.spec.model.mc_photons_log2 = 17;
        assert!(matches!(
            merge(vec![a.clone(), other]).unwrap_err(),
            MergeError::Mismatch {
                field: "photons",
                ..
            }
        ));
        let mut other = b;
        other.id.spec.grid.n_radius += 1;
        assert!(matches!(
            merge(vec![a, other]).unwrap_err(),
            MergeError::Mismatch { field: "grid", .. }
        ));
        assert_eq!(merge(Vec::new()).unwrap_err(), MergeError::Empty);
    }
}
