#!/usr/bin/env bash
# Runs the libFuzzer targets of the readers (tests/fuzz, docs/testing.md "Fuzzing"), one after
# the other, each for a set time, and prints per target the executions, exec/s, libFuzzer's
# coverage figures (cov: edges, ft: features, corpus size) and any crash, leak or timeout file.
#
# Usage: scripts/fuzz.sh [--coverage] [--jobs N] [SECONDS_PER_TARGET] [TARGET...]
#   SECONDS_PER_TARGET  how long each target runs (default 60)
#   TARGET              e.g. rtklib_pos_fuzz (default: every target of the fuzz preset)
#   --coverage          also build the fuzz-coverage preset and report the line coverage of each
#                       target's reader sources (its "// fuzz-sources:" line) on the corpus
#   --jobs N            build parallelism (default 2)
# Builds the `fuzz` preset (clang, libFuzzer, ASan + UBSan) first. Corpora grow in
# build/fuzz/corpus/<target> (kept between runs, never committed), seeded from
# tests/fuzz/seeds/<target> and the target's "// fuzz-seeds:" folders; crash files go to
# build/fuzz/crashes/<target>/, logs to build/fuzz/logs/<target>.log. Exit 1 if any target
# left a crash, leak or timeout file in this run.
set -euo pipefail
cd "$(dirname "$0")/.."
src=$(pwd)

usage() { sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'; }
coverage=0
jobs=2
while [ $# -gt 0 ]; do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --coverage) coverage=1; shift ;;
    --jobs) jobs=$2; shift 2 ;;
    --*) echo "fuzz.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
    *) break ;;
  esac
done
seconds=60
if [ $# -gt 0 ] && [[ "$1" =~ ^[0-9]+$ ]]; then seconds=$1; shift; fi
command -v clang++ >/dev/null ||
  { echo "fuzz.sh: clang++ not found (scripts/setup.sh --fuzz installs it)" >&2; exit 1; }

build() {  # build PRESET
  [ -f "build/$1/build.ninja" ] || cmake --preset "$1" >"build/$1.configure.log" 2>&1 ||
    { cat "build/$1.configure.log" >&2; exit 1; }
  cmake --build --preset "$1" -j "$jobs" >"build/$1.build.log" 2>&1 ||
    { tail -n 40 "build/$1.build.log" >&2; echo "fuzz.sh: build of $1 failed" >&2; exit 1; }
}
mkdir -p build
echo "fuzz.sh: building the fuzz preset (build/fuzz)"
build fuzz
out=build/fuzz
if [ $# -eq 0 ]; then
  mapfile -t targets < <(cd "$out/fuzz" && ls -- *_fuzz 2>/dev/null | sort)
else
  targets=("$@")
fi
[ ${#targets[@]} -gt 0 ] || { echo "fuzz.sh: no fuzz targets in $out/fuzz" >&2; exit 1; }

# The "// fuzz-seeds:" / "// fuzz-sources:" / "// fuzz-dict:" lines of a target's source.
meta() { sed -n "s|^// $2: *||p" "tests/fuzz/$1.cc" | tr ' ' '\n' | sed '/^$/d'; }

found=0
summary=()
for t in "${targets[@]}"; do
  bin=$out/fuzz/$t
  [ -x "$bin" ] || { echo "fuzz.sh: no target $t (in $out/fuzz)" >&2; exit 2; }
  corpus=$out/corpus/$t
  crashes=$out/crashes/$t
  mkdir -p "$corpus" "$crashes" "$out/logs"
  seeds=()
  [ -d "tests/fuzz/seeds/$t" ] && seeds+=("tests/fuzz/seeds/$t")
  while read -r d; do seeds+=("$d"); done < <(meta "$t" fuzz-seeds)
  dict=()
  d=$(meta "$t" fuzz-dict | head -n 1)
  [ -z "$d" ] && [ -f "tests/fuzz/dict/$t.dict" ] && d=tests/fuzz/dict/$t.dict
  [ -n "$d" ] && dict=(-dict="$d")
  before=$(find "$crashes" -type f | sort)
  log=$out/logs/$t.log
  echo "fuzz.sh: $t for $seconds s (corpus $corpus, seeds: ${seeds[*]:-none})"
  # -timeout: an input taking longer than 10 s is a finding (a reader must not hang);
  # -rss_limit_mb: nor take 2 GB. ASan's leak check is on (libFuzzer reports leaks).
  set +e
  "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$crashes/" "${dict[@]}" "$corpus" "${seeds[@]}" >"$log" 2>&1
  rc=$?
  set -e
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -n 1)
  last=$(grep -E '^#[0-9]+' "$log" | grep -E 'cov: ' | tail -n 1 || true)
  cov=$(sed -n 's/.*cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.*ft: \([0-9]*\).*/\1/p' <<<"$last")
  corp=$(sed -n 's/.*corp: \([0-9]*\).*/\1/p' <<<"$last")
  new=$(comm -13 <(echo "$before") <(find "$crashes" -type f | sort) | tr '\n' ' ')
  line=$(printf '%-18s execs %-10s exec/s %-7s cov %-6s ft %-6s corpus %-6s exit %s' "$t" \
    "${execs:-?}" "${rate:-?}" "${cov:-?}" "${ft:-?}" "${corp:-?}" "$rc")
  if [ -n "${new// /}" ] || [ "$rc" -ne 0 ]; then
    found=1
    line+="  FINDINGS: ${new}(log: $log)"
  fi
  summary+=("$line")
  echo "  $line"
done

if [ $coverage -eq 1 ]; then
  echo "fuzz.sh: building the fuzz-coverage preset (build/fuzz-coverage)"
  build fuzz-coverage
  for t in "${targets[@]}"; do
    cbin=build/fuzz-coverage/fuzz/$t
    prof=build/fuzz-coverage/profiles/$t
    rm -rf "$prof" && mkdir -p "$prof"
    seeds=()
    [ -d "tests/fuzz/seeds/$t" ] && seeds+=("tests/fuzz/seeds/$t")
    while read -r d; do seeds+=("$d"); done < <(meta "$t" fuzz-seeds)
    # -runs=0: run every input of the corpus once, then stop.
    LLVM_PROFILE_FILE="$prof/%p.profraw" "$cbin" -runs=0 "$out/corpus/$t" "${seeds[@]}" \
      >"$prof/run.log" 2>&1 || true
    llvm-profdata-14 merge -sparse "$prof"/*.profraw -o "$prof/merged.profdata"
    mapfile -t sources < <(meta "$t" fuzz-sources | sed "s|^|$src/|")
    total=$(llvm-cov-14 export -summary-only "$cbin" -instr-profile="$prof/merged.profdata" \
        "${sources[@]}" | /usr/bin/python3 -c '
import json, sys
l = json.load(sys.stdin)["data"][0]["totals"]["lines"]
print("%d of %d lines (%.1f%%)" % (l["covered"], l["count"], l["percent"]))')
    echo "  $t line coverage of $(meta "$t" fuzz-sources | tr '\n' ' '): $total"
    summary+=("$(printf '%-18s lines: %s' "$t" "$total")")
  done
fi

echo
echo "fuzz.sh: summary ($seconds s per target)"
printf '  %s\n' "${summary[@]}"
exit $found
