#!/usr/bin/env bash
# Submits a seanav-bench suite as a Slurm job array of N shards and, once every shard has
# succeeded, a job that merges them into OUT/merged (results.json, report.md, figures).
# Usage: submit_bench.sh SUITE N [OUT]   (from the source tree, with build/release/bin built)
set -euo pipefail
SUITE=${1:?usage: submit_bench.sh SUITE N [OUT]}
N=${2:?usage: submit_bench.sh SUITE N [OUT]}
OUT=${3:-bench/$SUITE-slurm}
BIN=${BIN:-build/release/bin}
HERE=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$OUT"
array=$(SUITE=$SUITE OUT=$OUT BIN=$BIN sbatch --parsable --array=1-"$N" \
          --output="$OUT/shard-%a.log" "$HERE/bench_array.sh")
merge=$(sbatch --parsable --dependency=afterok:"$array" --job-name=seanav-bench-merge \
          --output="$OUT/merge.log" \
          --wrap "$BIN/seanav-bench merge --out $OUT/merged $(for i in $(seq 1 "$N"); do printf '%s ' "$OUT/shard$i"; done)")
echo "submitted array $array ($N shards of suite $SUITE) and merge $merge; results in $OUT/merged/"
