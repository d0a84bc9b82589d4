#!/usr/bin/env bash
# A sharded Monte Carlo bake on one machine: N shard processes, JOBS at a time (GNU parallel if
# installed, else xargs -P), then one merge. The same commands as the Slurm and Kubernetes
# recipes; docs/sharded-baking.md explains them.
#
#   tables/recipes/local.sh N OUT.bssrdf BAKE-OPTIONS...
#   JOBS=2 EXR=mc.exr tables/recipes/local.sh 8 mc.bssrdf --model mc --eta 1.33 --mc-photons-log2 22
#
# Environment: JOBS (processes at once, default N), BAKE (the bssrdf-bake binary, default
# bssrdf-bake on PATH), SHARDS_DIR (default OUT.shards), EXR (also write the table as EXR),
# THREADS (--threads per shard and for the merge, default: all cores), NO_PARALLEL=1 (use
# xargs even if GNU parallel is installed), MERGE_ARGS (more merge options, e.g. --no-check).
set -euo pipefail
[ $# -ge 3 ] || { sed -n '2,13p' "$0" >&2; exit 2; }
n=$1 out=$2
shift 2
bake=${BAKE:-bssrdf-bake}
dir=${SHARDS_DIR:-$out.shards}
jobs=${JOBS:-$n}
mkdir -p "$dir"
threads=()
[ -n "${THREADS:-}" ] && threads=(--threads "$THREADS")
if command -v parallel >/dev/null && [ -z "${NO_PARALLEL:-}" ]; then
  parallel -q -j "$jobs" --halt now,fail=1 \
    "$bake" bake "$@" "${threads[@]}" --quiet --shard "{}/$n" -o "$dir/part-{}.tally" \
    ::: $(seq 0 $((n - 1)))
else
  seq 0 $((n - 1)) | xargs -P "$jobs" -I{} \
    "$bake" bake "$@" "${threads[@]}" --quiet --shard "{}/$n" -o "$dir/part-{}.tally"
fi
# shellcheck disable=SC2086 # MERGE_ARGS is a list of options
"$bake" merge "$dir"/part-*.tally -o "$out" ${EXR:+--exr "$EXR"} "${threads[@]}" ${MERGE_ARGS:-}
