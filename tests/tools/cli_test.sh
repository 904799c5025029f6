#!/usr/bin/env bash
# The seanav-* programs as a user meets them: --help everywhere, clear failures on bad input,
# simulate -> run -> files, and seanav-paper's table and figures.
# Usage: cli_test.sh BIN_DIR WORK_DIR
set -euo pipefail
bin=$1
work=$2
rm -rf "$work" && mkdir -p "$work" && cd "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }

for p in seanav-earth seanav-simulate seanav-run seanav-paper seanav-mc seanav-bench seanav-import \
    seanav-align; do
  # Output to a file, not a pipe: grep -q exits at its first match, and the writer's SIGPIPE
  # would fail the pipeline under pipefail now and then.
  "$bin/$p" --help > help.txt || fail "$p --help failed"
  grep -q "Usage" help.txt || fail "$p --help has no usage line"
done

# Bad input: a non-zero exit and a message that names the problem.
if "$bin/seanav-simulate" --scenario no_such_scenario --out x 2> err.txt; then fail "unknown scenario accepted"; fi
grep -q "not found" err.txt || fail "unknown scenario: $(cat err.txt)"
if "$bin/seanav-run" --estimator eskf --dataset no_such_dir 2> err.txt; then fail "missing data set accepted"; fi
grep -q "not a directory" err.txt || fail "missing data set: $(cat err.txt)"
if "$bin/seanav-run" --estimator nope --dataset . 2> err.txt; then fail "unknown estimator accepted"; fi
grep -q "unknown estimator 'nope'" err.txt || fail "unknown estimator: $(cat err.txt)"
if "$bin/seanav-bench" --suite no_such_suite -q 2> err.txt; then fail "unknown suite accepted"; fi
grep -q "suite 'no_such_suite' not found (suites: ablations, consistency, default" err.txt \
  || fail "unknown suite: $(cat err.txt)"
if "$bin/seanav-bench" --shard 5/4 -q 2> err.txt; then fail "shard 5/4 accepted"; fi
grep -q "expected 1 <= I <= N" err.txt || fail "bad shard: $(cat err.txt)"
if "$bin/seanav-bench" compare a 2> err.txt; then fail "compare with one input accepted"; fi
# A real log that is not there is skipped, saying so; the suite still succeeds.
"$bin/seanav-bench" --list > suites.txt || fail "seanav-bench --list failed"
grep -q "^drive .*1 real log" suites.txt || fail "--list lacks the drive suite: $(cat suites.txt)"
"$bin/seanav-bench" --suite drive --log-dir "$work/no_log" --out drv --no-plots > drv.txt \
  2> drv_err.txt || fail "drive suite without its log failed: $(cat drv_err.txt)"
grep -q "real log rtklibexplorer_drive skipped: the log is not there" drv_err.txt \
  || fail "absent log: $(cat drv_err.txt)"
test -s drv/report.md || fail "drive suite without its log wrote no report"

"$bin/seanav-simulate" --scenario paper_turn --seed 2 --out ds -q > sim.txt
grep -q "GNSS           180 fixes" sim.txt || fail "simulate summary: $(cat sim.txt)"
for f in dataset.yaml imu.csv gnss.csv truth.csv; do test -s "ds/$f" || fail "ds/$f missing"; done
"$bin/seanav-run" --list > list.txt || fail "--list failed"
grep -q "^rts" list.txt || fail "--list lacks rts"
"$bin/seanav-run" --estimator eskf --dataset ds --out est --dense > run.txt
grep -q "^eskf" run.txt || fail "no metrics row: $(cat run.txt)"
for f in estimate.csv estimate_dense.csv innovations.csv errors.csv; do test -s "est/$f" || fail "est/$f missing"; done
test "$(wc -l < est/estimate.csv)" -eq 182 || fail "estimate.csv: expected header + 181 epochs"
grep -q "^estimator: eskf" est/options.yaml && grep -q "dense_output: true" est/options.yaml \
  || fail "options.yaml: $(cat est/options.yaml)"
grep -q "^    gate_probability       = 0.999" list.txt || fail "--list lacks the options"

# Withheld fixes: scored against the estimate, dropped.csv written; a bad window refused.
"$bin/seanav-run" --estimator eskf --dataset ds --out estd --drop-gnss 60:20,120:10 > drop.txt 2> drop_err.txt
grep -q "withheld GNSS     60.0 s +  20.0 s: 20 fixes" drop.txt || fail "--drop-gnss: $(cat drop.txt)"
test "$(wc -l < estd/dropped.csv)" -eq 3 || fail "dropped.csv: expected header + 2 windows"
if "$bin/seanav-run" --estimator eskf --dataset ds --drop-gnss 60 2> err.txt; then fail "bad --drop-gnss accepted"; fi
grep -q "expected START:LEN" err.txt || fail "bad --drop-gnss: $(cat err.txt)"

# Estimator options: --set, refusals naming the key, and options.yaml given back with --options.
"$bin/seanav-run" --estimator eskf --dataset ds --out est2 --set gate_probability=0 \
  --set use_lever_arm=false > run2.txt || fail "--set: $(cat run2.txt)"
grep -q "gate_probability: 0" est2/options.yaml || fail "--set not recorded: $(cat est2/options.yaml)"
if "$bin/seanav-run" --estimator eskf --dataset ds --set gate_probabilty=0 2> err.txt; then fail "unknown option accepted"; fi
grep -q "unknown option 'gate_probabilty'" err.txt || fail "unknown option: $(cat err.txt)"
if "$bin/seanav-run" --estimator eskf --dataset ds --set gate_probability=2 2> err.txt; then fail "bad value accepted"; fi
grep -q "option 'gate_probability': expected a number in \[0, 1)" err.txt || fail "bad value: $(cat err.txt)"
"$bin/seanav-run" --estimator eskf --dataset ds --out est3 --options est2/options.yaml > /dev/null
cmp -s <(grep -v "^dataset" est2/options.yaml) <(grep -v "^dataset" est3/options.yaml) \
  || fail "--options did not give back the options"
cmp -s est2/estimate.csv est3/estimate.csv || fail "--options gave another estimate"
if "$bin/seanav-run" --estimator rts --dataset ds --options est2/options.yaml 2> err.txt; then fail "options of another estimator accepted"; fi
grep -q "the options are for 'eskf', not 'rts'" err.txt || fail "options of eskf for rts: $(cat err.txt)"
grep -q "^NIS gnss_position " run2.txt || fail "NIS per kind: $(cat run2.txt)"

# A malformed data set is refused with file, line and column.
sed -i '5s/^[^,]*,/0.04,abc,/' ds/imu.csv
if "$bin/seanav-run" --estimator eskf --dataset ds 2> err.txt; then fail "malformed imu.csv accepted"; fi
grep -q "imu.csv:5:" err.txt || fail "malformed imu.csv: $(cat err.txt)"

"$bin/seanav-paper" --out paper > paper.txt
grep -q "horizontal RMS relative to GPS alone" paper.txt || fail "seanav-paper: $(cat paper.txt)"
for s in paper_straight paper_turn; do test -s "paper/$s/$s.png" || fail "paper/$s/$s.png missing"; done

# seanav-allan on a simulated imu.csv (180 s: too short for the parameters, enough to run).
"$bin/seanav-allan" --help > help.txt || fail "seanav-allan --help failed"
grep -q "Usage" help.txt || fail "seanav-allan --help has no usage line"
"$bin/seanav-simulate" --scenario paper_straight --out ds_allan -q > /dev/null
"$bin/seanav-allan" ds_allan/imu.csv --out allan -q > allan.txt || fail "seanav-allan: $(cat allan.txt)"
for f in allan.csv allan_params.csv allan.png; do test -s "allan/$f" || fail "allan/$f missing"; done
grep -q "^gyro_z " allan.txt && grep -q "gyro_noise_rad_s_sqrt_hz:" allan.txt || fail "seanav-allan table: $(cat allan.txt)"
# seanav-import: an unknown log lists the shipped ones; a failed import leaves DIR as it was.
if "$bin/seanav-import" no_such_log --out imp 2> err.txt; then fail "unknown log accepted"; fi
grep -q "rtklibexplorer_drive" err.txt || fail "seanav-import unknown log: $(cat err.txt)"
mkdir -p imp && echo keep > imp/marker
printf 'name: x\nimu: {file: i.csv, mapping: m.yaml, start_gpst: "2025-07-08 19:34:21"}\ngnss: {file: g.pos}\n' > bad_import.yaml
if "$bin/seanav-import" bad_import.yaml --out imp 2> err.txt; then fail "bad import accepted"; fi
grep -q "bad_import.yaml" err.txt || fail "seanav-import bad config: $(cat err.txt)"
test -f imp/marker || fail "seanav-import: a failed import touched the output folder"
# seanav-import end to end on a 2 s log written here: the report counts what was read (it once
# printed zeros, read before the import filled it).
mkdir -p implog
printf 'fields: 7\ntime: {column: 7, unit: ms}\naccel: {columns: [1, 2, 3], unit: g}\ngyro: {columns: [4, 5, 6], unit: deg/s}\n' > implog/map.yaml
awk 'BEGIN { for (i = 0; i < 200; ++i) printf "0,0,-1,0.01,0.02,%.3f,%d\n", 0.03 + 0.001 * (i % 7), 5000 + 10 * i }' > implog/imu.csv
{ echo "%  GPST                  latitude(deg) longitude(deg)  height(m)   Q  ns   sdn(m)   sde(m)   sdu(m)  sdne(m)  sdeu(m)  sdun(m) age(s)  ratio"
  for s in 22.000 22.500 23.000 23.500; do
    echo "2025/07/08 19:34:$s   40.0966268 -105.1474483  1601.4740   1  21   0.0200   0.0300   0.0500   0.0000   0.0000   0.0000   0.00    0.0"
  done; } > implog/sol.pos
cat > implog/import.yaml <<'YAML'
name: cli
imu:
  file: imu.csv
  mapping: map.yaml
  start_gpst: "2025-07-08 19:34:21.854"
  noise: {gyro_noise_rad_s_sqrt_hz: 1e-4, accel_noise_m_s2_sqrt_hz: 1e-3, gyro_bias_rw_rad_s2_sqrt_hz: 1e-6,
          accel_bias_rw_m_s3_sqrt_hz: 1e-4, gyro_bias_sigma_rad_s: 1e-3, accel_bias_sigma_m_s2: 0.05}
gnss: {file: sol.pos}
initial: {yaw_deg: 0, level_s: 1}
YAML
"$bin/seanav-import" implog/import.yaml --out imp_ok > imp.txt 2>&1 || fail "seanav-import: $(cat imp.txt)"
grep -q "^IMU rows: 200 read, 200 kept" imp.txt || fail "seanav-import report: $(cat imp.txt)"
grep -q "^GNSS epochs: 4 read, 4 kept" imp.txt || fail "seanav-import report: $(cat imp.txt)"
grep -q "^IMU rows: 200 read" imp_ok/import_report.txt || fail "import_report.txt: $(cat imp_ok/import_report.txt)"
test -s imp_ok/dataset.yaml || fail "seanav-import wrote no dataset.yaml"
# seanav-run --align says where it aligned and which attitude it found.
"$bin/seanav-simulate" --scenario paper_turn --seed 3 --out ds_align -q > /dev/null
"$bin/seanav-run" -e eskf -d ds_align --align level_cog > /dev/null 2> err.txt || fail "seanav-run --align: $(cat err.txt)"
grep -q "aligned at .* (level_cog)" err.txt && grep -q "aligned attitude roll .* yaw .* deg; 1-sigma" err.txt \
  || fail "seanav-run --align: $(cat err.txt)"
# seanav-run --point refuses a malformed point.
if "$bin/seanav-run" -e eskf -d ds_allan --point 1,2 2> err.txt; then fail "bad --point accepted"; fi
grep -q "FWD,RIGHT,DOWN" err.txt || fail "seanav-run --point: $(cat err.txt)"
echo "cli_test: all checks passed"
