#!/usr/bin/env bash
# One shard of a sharded Monte Carlo bake per Slurm array task (docs/sharded-baking.md).
#
#   export BAKE_ARGS="--model mc --eta 1.33 --mc-photons-log2 24" SHARDS_DIR=$PWD/shards
#   jid=$(sbatch --parsable --array=0-15 tables/recipes/slurm-array.sh)
#   sbatch --dependency=afterok:$jid --cpus-per-task=8 --wrap \
#     "bssrdf-bake merge $SHARDS_DIR/part-*.tally -o mc-eta1.33.bssrdf --exr mc-eta1.33.exr"
#
# The array must be 0-(N-1) (shard numbers are 0-based); N is the array's task count. A failed
# task is re-run with `sbatch --array=K ...` and the same N (SHARDS=N then, since that array has
# one task). SHARDS_DIR must be on a file system every node and the merge job see.
#SBATCH --job-name=bssrdf-mc-shard
#SBATCH --cpus-per-task=8
#SBATCH --time=04:00:00
#SBATCH --output=bssrdf-mc-shard-%A_%a.out
set -euo pipefail
: "${BAKE_ARGS:?set BAKE_ARGS to the bake options, e.g. --model mc --eta 1.33 --mc-photons-log2 24}"
: "${SHARDS_DIR:?set SHARDS_DIR to a shared directory for the tallies}"
n=${SHARDS:-$SLURM_ARRAY_TASK_COUNT}
k=$SLURM_ARRAY_TASK_ID
mkdir -p "$SHARDS_DIR"
# shellcheck disable=SC2086 # BAKE_ARGS is a list of options
"${BAKE:-bssrdf-bake}" bake $BAKE_ARGS --threads "${SLURM_CPUS_PER_TASK:-1}" --quiet \
  --shard "$k/$n" -o "$SHARDS_DIR/part-$k.tally"
