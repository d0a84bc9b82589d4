//! Bounds on what a command line or an input file can make the program do.

use bssrdf_runtime::format::{HEADER_LEN, MAX_AXIS, ROW_FIELDS};

/// The largest file a legal table can be: every axis at [`MAX_AXIS`], f32 grids (FORMAT.md's
/// layout: header, row records, the ρ_eff inverse, profile, forward and inverse grids).
/// ≈ 201 MB; `inspect`, `query` and `report` read no more than one byte past it.
pub const fn max_table_bytes() -> usize {
    let n = MAX_AXIS as usize;
    HEADER_LEN + n * ROW_FIELDS * 4 + n * 4 + 3 * n * n * 4
}

/// The largest `bake --archive` file `export` reads: the f64 master grid of the largest table
/// is about twice the f32 table, plus the spec; 4× leaves room for bincode's varints.
pub const fn max_archive_bytes() -> usize {
    4 * max_table_bytes()
}

/// The longest `--stdin` line (a query is a few dozen bytes).
pub const MAX_LINE_BYTES: usize = 64 * 1024;

/// The largest Monte Carlo budget of `exact --model mc` (`--photons`, or what
/// `--target-stderr` needs): 2³⁴ ≈ 1.7·10¹⁰ photons, the same as `bake --mc-photons-log2 34`.
/// The white run behind the answer costs the same at every albedo (≈ 1.9·10³ collisions per
/// photon at η = 1.33, g = 0, walks capped at 2¹⁷ collisions), so [`MAX_COLLISIONS`] binds
/// first, near 7·10⁷ photons; the run keeps 8 bytes per exit (≈ 0.6 GB there).
pub const MAX_PHOTONS: u64 = 1 << 34;

/// The largest Monte Carlo work `exact --model mc` accepts, in collisions of the white run
/// (per photon measured on a pilot of at most 2¹⁴ photons, the run's own first chunk):
/// 2³⁷ ≈ 1.4·10¹¹, ≈ 35 min on 2 cores at the ≈ 3.5·10⁷ collisions/s measured per core.
pub const MAX_COLLISIONS: u64 = 1 << 37;

#[cfg(test)]
mod tests {
    use super::*;
    use bssrdf_runtime::format::{Header, Precision};

    #[test]
    fn the_cap_is_the_largest_legal_layout() {
        // The layout the runtime computes for the largest header equals the cap.
        let bytes = include_bytes!("../../../tables/burley.bssrdf");
        let h = bssrdf_runtime::format::parse_header(bytes).unwrap();
        let n = MAX_AXIS;
        let big = Header {
            precision: Precision::F32,
            n_albedo: n,
            n_radius: n,
            n_u: n,
            n_rho: n,
            ..h
        };
        assert_eq!(big.layout().len, max_table_bytes());
        assert!(max_table_bytes() > 200_000_000 && max_table_bytes() < 202_000_000);
    }
}
