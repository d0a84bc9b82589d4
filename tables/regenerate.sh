#!/usr/bin/env bash
# Re-bakes every default table (and its .exr) into DIR (default: this folder).
# CI runs this into a temporary folder and requires byte-identical output (with
# SKIP=mc-eta1.4-g0.8, which it checks by one shard of its walks: tables/shards/README.md).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
out="${1:-$here}"
mkdir -p "$out"
cd "$here/.."
cargo build --release -q -p bssrdf-generator --bin bssrdf-bake
bake=target/release/bssrdf-bake
# SKIP: space-separated table names not to bake (CI checks those by one shard, tables/shards/).
skip=" ${SKIP:-} "
run() { # name, then bake arguments
  local name=$1; shift
  if [[ "$skip" == *" $name "* ]]; then echo "skipped $name (SKIP)"; return; fi
  "$bake" bake "$@" --quiet --no-check -o "$out/$name.bssrdf" --exr "$out/$name.exr" >/dev/null
  echo "baked $name"
}
run dipole-eta1.33        --model dipole --eta 1.33
run better-dipole-eta1.33 --model better-dipole --eta 1.33
run pbd-eta1.33           --model pbd --eta 1.33
run burley                --model burley
run dipole-eta1.3         --model dipole --eta 1.3
run dipole-eta1.5         --model dipole --eta 1.5
run pbd-eta1.3            --model pbd --eta 1.3
run pbd-eta1.5            --model pbd --eta 1.5
run mc-eta1.33            --model mc --eta 1.33 --mc-photons-log2 21
# Forward scattering (issue 18 §3): 88 radial nodes (80 left PBD's profile at 2.2e-3 against
# 2e-3; 88 fit 32 KiB); the Monte Carlo runs add 16 short walks per white photon (≈ 5 min each).
run pbd-eta1.33-g0.8      --model pbd --eta 1.33 --g 0.8 --radius-nodes 88
run pbd-eta1.4-g0.8       --model pbd --eta 1.4 --g 0.8 --radius-nodes 88
run mc-eta1.33-g0.8       --model mc --eta 1.33 --g 0.8 --radius-nodes 88 --mc-photons-log2 21 --mc-short-log2 4
run mc-eta1.4-g0.8        --model mc --eta 1.4 --g 0.8 --radius-nodes 88 --mc-photons-log2 21 --mc-short-log2 4
# The runtime package ships one default table for its doc examples and example (crates.io gets
# no tables/): regenerating in place refreshes that copy; CI checks it is identical.
if [ "$out" = "$here" ]; then
  cp "$here/pbd-eta1.3.bssrdf" "$here/../runtime/data/pbd-eta1.3.bssrdf"
  echo "copied pbd-eta1.3 to runtime/data/"
fi
