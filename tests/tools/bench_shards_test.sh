#!/usr/bin/env bash
# seanav-bench beyond one machine: a suite run as 3 shards by GNU parallel and merged equals the
# suite run at once (results.json without its timing, report.md before its "## Time" section,
# and every per-run CSV). Then compare finds no change between the two.
# Usage: bench_shards_test.sh BIN_DIR WORK_DIR SUITE_FILE
set -euo pipefail
BIN=$1
WORK=$2
SUITE=$3
PY=/usr/bin/python3  # Debian's python (json is in its standard library)
command -v parallel >/dev/null || { echo "GNU parallel missing (scripts/setup.sh installs it)"; exit 1; }
rm -rf "$WORK" && mkdir -p "$WORK"

# The GNU parallel one-liner of docs/benchmarks.md: one single-threaded job per shard.
parallel -j 2 --halt now,fail=1 \
  "$BIN/seanav-bench" --suite "$SUITE" --shard {}/3 --out "$WORK/shard{}" --no-cache --no-plots -q \
  ::: 1 2 3 >"$WORK/shards.log"
"$BIN/seanav-bench" merge --out "$WORK/merged" "$WORK"/shard{1,2,3} --no-plots -q >"$WORK/merge.txt"
"$BIN/seanav-bench" --suite "$SUITE" --out "$WORK/whole" --jobs 2 --no-cache --no-plots -q >"$WORK/whole.txt"

$PY - "$WORK" <<'PYEOF'
import json, sys
w = sys.argv[1]
def strip(j):
    if isinstance(j, dict):
        return {k: strip(v) for k, v in j.items() if k != "timing"}
    if isinstance(j, list):
        return [strip(v) for v in j]
    return j
a = strip(json.load(open(f"{w}/whole/results.json")))
b = strip(json.load(open(f"{w}/merged/results.json")))
assert len(a["runs"]) == 4, len(a["runs"])
for k in a:
    if a[k] != b.get(k):
        sys.exit(f"results.json differ in '{k}'")
assert a == b
ra = open(f"{w}/whole/report.md").read().split("## Time")[0]
rb = open(f"{w}/merged/report.md").read().split("## Time")[0]
assert ra == rb, "report.md differs before ## Time"
shards = [json.load(open(f"{w}/shard{i}/results.json")) for i in range(1, 4)]
assert [len(s["runs"]) for s in shards] == [2, 1, 1], [len(s["runs"]) for s in shards]
assert sorted(r["index"] for s in shards for r in s["runs"]) == list(range(4))
print("sharded and merged == one run: results.json (without timing), report.md, 4 runs")
PYEOF
diff -r "$WORK/whole/runs" "$WORK/merged/runs"
# The merged table as printed equals the one run's, timing aside.
diff <(sed '/^time per run/,$d' "$WORK/whole.txt" | sed '1,2d') <(sed '/^time per run/,$d' "$WORK/merge.txt")
"$BIN/seanav-bench" compare "$WORK/whole" "$WORK/merged" >"$WORK/compare.txt"
grep -q " 0 with an interval that excludes 0" "$WORK/compare.txt" || { cat "$WORK/compare.txt"; exit 1; }
echo "bench_shards_test: passed"
