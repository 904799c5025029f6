#!/usr/bin/env bash
# One shard of a seanav-bench suite per Slurm array task (docs/benchmarks.md, "Beyond one
# machine"). Each task is single-threaded and takes one core.
#   SUITE=consistency OUT=/shared/bench/consistency sbatch --array=1-16 bench_array.sh
# then join the shards (submit_bench.sh does both, the merge after the array succeeds):
#   seanav-bench merge --out "$OUT/merged" "$OUT"/shard*
# SUITE (default `default`), OUT (default bench/$SUITE-slurm) and BIN (default
# build/release/bin, relative to the submit directory) come from the environment.
#SBATCH --job-name=seanav-bench
#SBATCH --cpus-per-task=1
#SBATCH --output=seanav-bench-%A_%a.log
set -euo pipefail
SUITE=${SUITE:-default}
OUT=${OUT:-bench/$SUITE-slurm}
BIN=${BIN:-build/release/bin}
: "${SLURM_ARRAY_TASK_ID:?run as a Slurm array task (sbatch --array=1-N), or set it by hand}"
: "${SLURM_ARRAY_TASK_COUNT:?run as a Slurm array task (sbatch --array=1-N), or set it by hand}"
I=$SLURM_ARRAY_TASK_ID
N=$SLURM_ARRAY_TASK_COUNT
exec "$BIN/seanav-bench" --suite "$SUITE" --shard "$I/$N" --out "$OUT/shard$I" --jobs 1 -q
