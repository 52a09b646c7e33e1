#!/usr/bin/env bash
# Hostile input and faults (docs/cli.md "Errors"): crafted shards, maps,
# datasets, parameters and output races that once crashed, hung or lost a
# folder must now end with exit 2 and one line naming the file, key or flag,
# or with the documented behaviour. Each case is one of the findings it
# guards against.
#   tests/hostile_input_test.sh MUBENCH DATA_DIR
set -u
MUBENCH=$(realpath "$1")
DATA=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fails=0
passes=0

expect() {  # expect CODE PATTERN -- command... (each command under a 120 s limit: a hang fails)
  local code=$1 pattern=$2; shift 3
  timeout 120 "$@" >"$TMP/out" 2>"$TMP/err"
  local got=$?
  if [ "$got" -ne "$code" ]; then
    echo "FAIL: exit $got, expected $code: $*"; head -c 2000 "$TMP/err"; fails=$((fails + 1)); return
  fi
  if [ -n "$pattern" ] && ! grep -q -- "$pattern" "$TMP/out" "$TMP/err"; then
    echo "FAIL: output lacks '$pattern': $*"; head -c 2000 "$TMP/out" "$TMP/err"; fails=$((fails + 1)); return
  fi
  if [ "$code" -eq 2 ] && [ "$(wc -l <"$TMP/err")" -ne 1 ]; then
    echo "FAIL: expected one error line: $*"; cat "$TMP/err"; fails=$((fails + 1)); return
  fi
  passes=$((passes + 1))
}

# merge: a shard field that is not I/N with 0 <= I < N (once an unchecked index).
printf 'name: tiny\ndatasets:\n  - {label: c, scenario: chicane, roads: [dry], params: {duration_s: 3}}\nforces: [truth]\nestimators:\n  - {name: rls}\n' >"$TMP/tiny.yaml"
expect 0 "" -- "$MUBENCH" run --suite "$TMP/tiny.yaml" --shard 0/2 --repetitions 1 --out "$TMP/sh0"
for shard in 0/0 5/2 -1/2 99999999999/2 / 1/-1 1/ /2 "1/2/3" " 0/2"; do
  mkdir -p "$TMP/bad"
  sed "s#\"shard\": \"0/2\"#\"shard\": \"$shard\"#" "$TMP/sh0/results.json" >"$TMP/bad/results.json"
  expect 2 "provenance.shard" -- "$MUBENCH" merge "$TMP/bad" --out "$TMP/merged"
done

# import: a map column entry without an expression (once a segfault).
for entry in '{scale: 2}' '{}' '{flip: true}' '{sign: -1}' '{optional: false}' '{optional: true}'; do
  printf 'time: Time\ncolumns:\n  ax: %s\n  ay: Car.ay\n  yaw_rate: Car.YawRate\n  steer: Vhcl.Steer.Ang\n  vx: Car.vx\n' "$entry" >"$TMP/noexpr.yaml"
  expect 2 "noexpr.yaml:3:7: key 'columns.ax': expected 'expr'" -- "$MUBENCH" import --map "$TMP/noexpr.yaml" "$DATA/import/carmaker.csv" --vehicle midsize --out "$TMP/x"
done

# observe --score on time in epoch nanoseconds (t >= 2^53: 1 s no longer
# changes it) and on a gap of 1e12 s: once a hang in the drift statistic.
expect 0 "" -- "$MUBENCH" simulate --scenario chicane --set duration_s=3 --out "$TMP/d"
awk -F, 'NR == 1 { print; next } { $1 = sprintf("%.0f", 1.7e18 + $1 * 1e9); print }' OFS=, "$TMP/d.csv" >"$TMP/ns.csv"
cp "$TMP/d.json" "$TMP/ns.json"
expect 0 "" -- "$MUBENCH" observe --dataset "$TMP/ns" --observer linear_kf --score
awk -F, 'NR == 1 { print; next } { if ($1 + 0 > 1.5) $1 = sprintf("%.6f", $1 + 1e12); print }' OFS=, "$TMP/d.csv" >"$TMP/gap.csv"
cp "$TMP/d.json" "$TMP/gap.json"
expect 0 "" -- "$MUBENCH" observe --dataset "$TMP/gap" --observer linear_kf --score

# simulate: parameters no car drives are refused by name (once exit 3 from a
# non-finite simulation), in a suite too.
expect 2 "parameter 'speed_kmh' must be at most 500" -- "$MUBENCH" simulate --scenario chicane --set speed_kmh=1e8 --out "$TMP/x"
expect 2 "parameter 'speed_kmh' must be at most 500" -- "$MUBENCH" simulate --scenario brake_in_turn --set speed_kmh=1e308 --out "$TMP/x"
expect 2 "parameter 'accel_mps2' must be at most 50" -- "$MUBENCH" simulate --scenario circle --set accel_mps2=1e308 --out "$TMP/x"
expect 2 "parameter 'level_g' must be at most 5" -- "$MUBENCH" simulate --scenario traction_ramp --set level_g=1e308 --out "$TMP/x"
printf 'name: fast\ndatasets:\n  - {label: c, scenario: chicane, roads: [dry], params: {speed_kmh: 1e8}}\nforces: [truth]\nestimators:\n  - {name: rls}\n' >"$TMP/fast.yaml"
expect 2 "speed_kmh" -- "$MUBENCH" run --suite "$TMP/fast.yaml" --out "$TMP/fast-out"

# simulate: a simulation asks for 2 to 1.5 million samples (once 0 rows with
# exit 0, and 21 GB for 6 h).
expect 2 "rate: 1e-09 Hz is more than 100000 integrator steps" -- "$MUBENCH" simulate --scenario chicane --rate 1e-9 --out "$TMP/x"
expect 2 "at least 2" -- "$MUBENCH" simulate --scenario chicane --rate 0.05 --set duration_s=10 --out "$TMP/x"
expect 2 "the limit is 1.5e+06" -- "$MUBENCH" simulate --scenario chicane --set duration_s=21600 --out "$TMP/x"
# Seeds are whole numbers in [0, 2^64 - 1], not wrapped.
for s in -1 18446744073709551616 1e23 0x10 ""; do
  expect 2 "--seed: expected a whole number" -- "$MUBENCH" simulate --scenario chicane --set duration_s=1 --seed "$s" --out "$TMP/x"
done
expect 0 "" -- "$MUBENCH" simulate --scenario chicane --set duration_s=1 --seed 18446744073709551615 --out "$TMP/x"

# gate: a tolerance of nan would turn the timing check off.
for flag in --per-sample-ratio --solve-ratio; do
  for v in nan inf -1 0; do
    expect 2 "$flag" -- "$MUBENCH" gate --baseline "$TMP/sh0/results.json" --current "$TMP/sh0/results.json" $flag $v
  done
done

# Whole-file inputs stop at their cap (docs/cli.md, "Input limits"), and at a
# NUL byte: /dev/zero as a suite, a scenario file, a map, a results file, a
# dataset's metadata (once 2 GB read before an allocation failed).
expect 2 "/dev/zero: byte 0 is NUL: not a text file" -- "$MUBENCH" run --suite /dev/zero --out "$TMP/x"
ln -s /dev/zero "$TMP/zero.yaml"
expect 2 "zero.yaml: byte 0 is NUL" -- "$MUBENCH" simulate --scenario "$TMP/zero.yaml" --out "$TMP/x"
expect 2 "/dev/zero: byte 0 is NUL" -- "$MUBENCH" import --map /dev/zero "$DATA/import/carmaker.csv" --out "$TMP/x"
expect 2 "/dev/zero: byte 0 is NUL" -- "$MUBENCH" gate --baseline "$TMP/sh0/results.json" --current /dev/zero
ln -s /dev/zero "$TMP/zero.json" && cp "$TMP/d.csv" "$TMP/zero.csv"
expect 2 "zero.json: byte 0 is NUL" -- "$MUBENCH" inspect --dataset "$TMP/zero"
# Above the cap, by the file's size before any read (sparse files: no disk used).
truncate -s 17M "$TMP/big.yaml" && truncate -s 3G "$TMP/big.json"
expect 2 "big.yaml: larger than 16777216 bytes, the limit of a suite file" -- "$MUBENCH" run --suite "$TMP/big.yaml" --out "$TMP/x"
expect 2 "big.json: larger than 2147483648 bytes, the limit of a results file" -- "$MUBENCH" gate --baseline "$TMP/sh0/results.json" --current "$TMP/big.json"

# A leaderboard.csv cell is no formula and no terminal escape.
printf 'name: inj
datasets:
  - {label: c, scenario: chicane, roads: [dry], params: {duration_s: 3}}
forces: [truth]
estimators:
  - {name: rls, label: "=HYPERLINK(1)"}
' >"$TMP/inj.yaml"
expect 0 "" -- "$MUBENCH" run --suite "$TMP/inj.yaml" --repetitions 1 --out "$TMP/inj"
expect 0 ",'=HYPERLINK(1)," -- cat "$TMP/inj/leaderboard.csv"

# Standard output on a full disk: exit 2 with the reason, not 0.
if [ -w /dev/full ]; then
  for cmd in "list" "list --json" "tires --json"; do
    expect 2 "standard output: write failed: No space left on device" -- sh -c "\"$MUBENCH\" $cmd >/dev/full"
  done
fi

# Datasets: no data rows, overlapping segments, more rows than the cap.
head -1 "$TMP/d.csv" >"$TMP/empty.csv" && cp "$TMP/d.json" "$TMP/empty.json"
sed -i 's/"samples": [0-9]*/"samples": 0/' "$TMP/empty.json"
expect 2 "empty.csv:2: no data rows" -- "$MUBENCH" inspect --dataset "$TMP/empty"
python3 - "$TMP/d.json" "$TMP/overlap.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
j["segments"] = [{"start_s": 0, "end_s": 2, "road": "dry", "mu": 0.9}, {"start_s": 1, "end_s": 3, "road": "wet", "mu": 0.5}]
json.dump(j, open(sys.argv[2], "w"))
PY
cp "$TMP/d.csv" "$TMP/overlap.csv"
expect 2 "segments must not overlap" -- "$MUBENCH" inspect --dataset "$TMP/overlap"
awk 'BEGIN { print "t,ax,ay,yaw_rate,steer,vx"; for (i = 0; i < 1500001; i++) printf "%d,0,0,0,0,10\n", i }' >"$TMP/long.csv"
sed 's/"samples": [0-9]*,//' "$TMP/d.json" >"$TMP/long.json"
expect 2 "long.csv:1500002: more than 1500000 rows" -- "$MUBENCH" inspect --dataset "$TMP/long"
# observe and estimate on observer forces: at most 500,000 rows.
head -500002 "$TMP/long.csv" >"$TMP/half.csv" && cp "$TMP/long.json" "$TMP/half.json"
expect 2 "an observer runs over at most 500000" -- "$MUBENCH" observe --dataset "$TMP/half" --observer linear_kf --score
expect 2 "an observer runs over at most 500000" -- "$MUBENCH" estimate --dataset "$TMP/half" --forces ekf --out "$TMP/x.csv"
# import: resampling bounded before it allocates.
printf 'time: Time\ncolumns: {ax: Car.ax, ay: Car.ay, yaw_rate: Car.YawRate, steer: Vhcl.Steer.Ang, vx: Car.vx}\nvehicle_preset: midsize\n' >"$TMP/im.yaml"
expect 2 "more than the 1500000 of a dataset" -- "$MUBENCH" import --map "$TMP/im.yaml" "$DATA/import/carmaker.csv" --rate 1e9 --out "$TMP/x"
expect 2 "taps, more than 100001" -- "$MUBENCH" import --map "$TMP/im.yaml" "$DATA/import/carmaker.csv" --rate 1e-3 --out "$TMP/x"
# import never writes a dataset its reader refuses: a fixed rate so far from
# 0 that its steps round away (an infinite time is refused earlier: cells and
# expressions that overflow are errors).
printf 'time: {rate_hz: 100, start_s: 1e17}\ncolumns: {ax: Car.ax, ay: Car.ay, yaw_rate: Car.YawRate, steer: Vhcl.Steer.Ang, vx: Car.vx}\nvehicle_preset: midsize\n' >"$TMP/far.yaml"
expect 2 "not a finite, strictly increasing time" -- "$MUBENCH" import --map "$TMP/far.yaml" "$DATA/import/carmaker.csv" --out "$TMP/x"

# --concat of 200 roads ends (its time is measured, not asserted: docs/simulator.md
# "Performance" has 200 roads in 8 s, once 35 s when it was quadratic).
roads=$(printf 'dry,%.0s' $(seq 1 199))dry
expect 0 "" -- "$MUBENCH" simulate --scenario chicane --road "$roads" --concat --set duration_s=2 --out "$TMP/many"

# YAML: a key twice, a second document, deep nesting, an empty per-road list.
printf 'name: t\ndatasets:\n  - {label: c, scenario: chicane, roads: [dry]}\nforces: [truth]\nforces: [ekf]\nestimators:\n  - {name: rls}\n' >"$TMP/dup.yaml"
expect 2 "dup.yaml:5:1: key 'forces' appears twice" -- "$MUBENCH" run --suite "$TMP/dup.yaml" --out "$TMP/x"
printf 'scenario: chicane\n---\nscenario: circle\n' >"$TMP/two.yaml"
expect 2 "a second YAML document" -- "$MUBENCH" simulate --scenario "$TMP/two.yaml" --out "$TMP/x"
python3 -c "print('time: Time\ncolumns: ' + '[' * 200 + ']' * 200)" >"$TMP/deep.yaml"
expect 2 "deep.yaml:2:.*nested deeper than 64 levels" -- "$MUBENCH" import --map "$TMP/deep.yaml" "$DATA/import/carmaker.csv" --out "$TMP/x"
printf 'name: t\ndatasets:\n  - {label: c, scenario: chicane, roads: [dry, wet], mode: concat, params: {duration_s: []}}\nforces: [truth]\nestimators:\n  - {name: rls}\n' >"$TMP/emptylist.yaml"
expect 2 "key 'params.duration_s': expected a number, or a list of one per road; found \[\]" -- "$MUBENCH" run --suite "$TMP/emptylist.yaml" --out "$TMP/x"
# Every dataset key is checked before any job runs: a missing file, a vehicle
# the mismatch makes invalid.
printf 'name: t\ndatasets:\n  - {label: c, scenario: chicane, roads: [dry], params: {duration_s: 2}}\n  - {label: f, file: %s/none}\nforces: [truth]\nestimators:\n  - {name: rls}\n' "$TMP" >"$TMP/nofile.yaml"
expect 2 "suite dataset f: key 'file': .*none.csv: no such file" -- "$MUBENCH" run --suite "$TMP/nofile.yaml" --out "$TMP/x"
printf 'name: t\ndatasets:\n  - {label: c, scenario: chicane, roads: [dry], params: {duration_s: 2}}\n  - {label: m, scenario: chicane, roads: [dry], vehicle_mismatch: {cg_position: 5}}\nforces: [truth]\nestimators:\n  - {name: rls}\n' >"$TMP/mismatch.yaml"
expect 2 "vehicle_mismatch: the written vehicle is not valid" -- "$MUBENCH" run --suite "$TMP/mismatch.yaml" --out "$TMP/x"
if [ ! -e "$TMP/x" ]; then passes=$((passes + 1)); else echo "FAIL: a refused suite wrote output"; fails=$((fails + 1)); fi
# Results the gate and the history take: each job once, values in range.
python3 - "$TMP/sh0/results.json" "$TMP" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
def out(name, f):
    j = json.loads(json.dumps(r)); f(j); json.dump(j, open(f"{sys.argv[2]}/{name}.json", "w"))
out("twice", lambda j: j["jobs"].extend(j["jobs"]))
out("negmae", lambda j: j["jobs"][0].__setitem__("mae", -5))
out("bigscore", lambda j: j["jobs"][0].__setitem__("score", 1e308))
PY
expect 2 "appears twice" -- "$MUBENCH" gate --baseline "$TMP/sh0/results.json" --current "$TMP/twice.json"
expect 2 "jobs\[0\].mae: expected a number in \[0," -- "$MUBENCH" gate --baseline "$TMP/sh0/results.json" --current "$TMP/negmae.json"
expect 2 "jobs\[0\].score: expected a number in \[-10000, 100\]" -- "$MUBENCH" history add "$TMP/bigscore.json" --db "$TMP/h.db"
# Terminal escapes from files are shown as \xHH.
printf 'name: t\ndatasets:\n  - {label: c, scenario: chicane, roads: [dry]}\nforces: [truth]\nestimators:\n  - {name: rls}\n"bad\x1b[31mkey": 1\n' >"$TMP/esc.yaml"
expect 2 'bad\\x1b\[31mkey' -- "$MUBENCH" run --suite "$TMP/esc.yaml" --out "$TMP/x"
if ! grep -q $'\x1b' "$TMP/err"; then passes=$((passes + 1)); else echo "FAIL: a raw escape reached stderr"; fails=$((fails + 1)); fi
# Clear messages: run --out "", a ramp's speed, a decimal comma.
expect 2 "--out: expected a folder name" -- "$MUBENCH" run --suite "$TMP/tiny.yaml" --out ""
expect 2 "parameter 'start_speed_kmh' must be above 3.6 km/h" -- "$MUBENCH" simulate --scenario braking_ramp --set start_speed_kmh=2 --out "$TMP/x"
printf 'Time,Car.ax,Car.ay,Car.YawRate,Vhcl.Steer.Ang,Car.vx\n0.0,0,0,0,0,10\n0.01,0,0,5,0,0,0,0,10\n' >"$TMP/comma.csv"
expect 2 "numbers with a decimal comma" -- "$MUBENCH" import --map "$TMP/im.yaml" "$TMP/comma.csv" --out "$TMP/x"
# Labels that make the same file name, or a 300-character one, still plot.
long=$(printf 'L%.0s' $(seq 1 300))
printf 'name: t\ndatasets:\n  - {label: "a/b", scenario: chicane, roads: [dry], params: {duration_s: 2}}\n  - {label: "a_b", scenario: chicane, roads: [dry], params: {duration_s: 2}}\n  - {label: "%s", scenario: chicane, roads: [dry], params: {duration_s: 2}}\nforces: [truth]\nestimators:\n  - {name: rls}\n' "$long" >"$TMP/names.yaml"
expect 0 "" -- "$MUBENCH" run --suite "$TMP/names.yaml" --repetitions 1 --out "$TMP/names"
expect 0 "mu-a_b-truth-fl-2.svg" -- ls "$TMP/names/plots"
# estimate --wheel all on a dataset with one wheel's hub forces: refused by name.
python3 - "$TMP/d.csv" "$TMP/fl.csv" <<'PY'
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
keep = [i for i, n in enumerate(rows[0]) if not any(n == f"{q}_{w}" for q in ("fy", "fz", "alpha", "fx", "mz") for w in ("fr", "rl", "rr"))]
with open(sys.argv[2], "w", newline="") as f:
    w = csv.writer(f, lineterminator="\n")
    for r in rows: w.writerow([r[i] for i in keep])
PY
cp "$TMP/d.json" "$TMP/fl.json"
expect 2 "fy_fr" -- "$MUBENCH" estimate --dataset "$TMP/fl" --forces measured --wheel all --out "$TMP/x.csv"
# Six history adds into one new database at once: the schema is made once
# (never "table meta already exists"), and the database is a history after.
for k in 1 2 3 4 5 6; do "$MUBENCH" history add "$TMP/inj/results.json" --db "$TMP/race.db" >/dev/null 2>"$TMP/hist$k.err" & done
wait
if ! grep -q "already exists\|not a history" "$TMP"/hist*.err; then passes=$((passes + 1)); else echo "FAIL: concurrent history add: $(cat "$TMP"/hist*.err)"; fails=$((fails + 1)); fi
expect 0 "" -- "$MUBENCH" history show --db "$TMP/race.db"

# Output folders (docs/outputs.md). A slow enough run: a 60 s drive, four estimators.
printf 'name: slow\ndatasets:\n  - {label: c, scenario: chicane, roads: [dry, wet], mode: concat, params: {duration_s: 30}}\nforces: [truth, linear_kf]\nestimators:\n  - {name: lm}\n  - {name: exact}\n  - {name: rls}\n  - {name: imm}\n' >"$TMP/slow.yaml"
wait_for() {  # wait_for GLOB: until a file matching it exists (at most 60 s)
  for _ in $(seq 1 6000); do compgen -G "$1" >/dev/null && return 0; sleep 0.01; done
  return 1
}
nothing_left() {  # nothing_left DIR NAME: no temporary and no lock of NAME in DIR
  if compgen -G "$1/.$2.mubench-*" >/dev/null; then echo "FAIL: left behind: $(ls -a "$1" | grep mubench)"; fails=$((fails + 1)); else passes=$((passes + 1)); fi
}
# A folder that appears at --out while the run goes on is not replaced; the
# run's output is kept beside it.
mkdir -p "$TMP/race"
"$MUBENCH" run --suite "$TMP/slow.yaml" --repetitions 1 --out "$TMP/race/out" >"$TMP/race.out" 2>"$TMP/race.err" &
pid=$!
wait_for "$TMP/race/.out.mubench-lock"
mkdir "$TMP/race/out" && echo precious >"$TMP/race/out/thesis.txt"
wait $pid; rc=$?
if [ $rc -eq 2 ] && grep -q "changed while mubench was writing it" "$TMP/race.err" && [ "$(cat "$TMP/race/out/thesis.txt")" = precious ] &&
   compgen -G "$TMP/race/out.mubench-new-*/results.json" >/dev/null; then passes=$((passes + 1))
else echo "FAIL: a folder made during the run: rc $rc, $(cat "$TMP/race.err"), $(ls -a "$TMP/race" "$TMP/race/out")"; fails=$((fails + 1)); fi
nothing_left "$TMP/race" out
# A writer replaces only its own kind: a dashboard at a run's folder is refused.
expect 0 "" -- "$MUBENCH" run --suite "$TMP/tiny.yaml" --repetitions 1 --out "$TMP/run1"
expect 2 "is a mubench results folder, not a dashboard folder" -- "$MUBENCH" report --html "$TMP/run1" --results "$TMP/run1"
expect 0 "" -- cat "$TMP/run1/results.json"
expect 0 "" -- "$MUBENCH" report --html "$TMP/dash" --results "$TMP/run1"
expect 2 "is a mubench dashboard folder, not a results folder" -- "$MUBENCH" run --suite "$TMP/tiny.yaml" --repetitions 1 --out "$TMP/dash"
# Without RENAME_EXCHANGE (NFS, CIFS), a TERM between the two renames puts the
# old results back (once both were lost).
MUBENCH_TEST_NO_EXCHANGE=1 MUBENCH_TEST_PAUSE_BETWEEN_RENAMES_MS=5000 "$MUBENCH" run --suite "$TMP/tiny.yaml" --repetitions 1 --out "$TMP/run1" >/dev/null 2>&1 &
pid=$!
wait_for "$TMP/.run1.mubench-old~*"
kill -TERM $pid; wait $pid; rc=$?
if [ $rc -eq 143 ] && [ -f "$TMP/run1/results.json" ]; then passes=$((passes + 1)); else echo "FAIL: TERM between the renames: rc $rc, $(ls -a "$TMP")"; fails=$((fails + 1)); fi
nothing_left "$TMP" run1
MUBENCH_TEST_NO_EXCHANGE=1 expect 0 "" -- "$MUBENCH" run --suite "$TMP/tiny.yaml" --repetitions 1 --out "$TMP/run1"
# HUP, TERM and INT during a run leave no temporary and no lock.
for sig in HUP TERM INT; do
  "$MUBENCH" run --suite "$TMP/slow.yaml" --repetitions 1 --out "$TMP/sig$sig" >/dev/null 2>&1 &
  pid=$!
  wait_for "$TMP/.sig$sig.mubench-tmp~*"
  kill -$sig $pid; wait $pid
  nothing_left "$TMP" "sig$sig"
done
# A closed pipe ends the run's output, not its cleanup.
"$MUBENCH" run --suite "$TMP/tiny.yaml" --repetitions 1 --progress-every 1 --out "$TMP/piped" 2>&1 | head -1 >/dev/null
nothing_left "$TMP" piped
# Long names: a 240-character folder name works, and leaves no lock.
long=$(printf 'n%.0s' $(seq 1 240))
expect 0 "" -- "$MUBENCH" run --suite "$TMP/tiny.yaml" --repetitions 1 --out "$TMP/$long"
nothing_left "$TMP" "$long"
# A replaced file keeps its mode; a dangling link at --out stays a link and its target is written.
expect 0 "" -- "$MUBENCH" estimate --dataset "$TMP/d" --estimator rls --out "$TMP/est.csv"
chmod 600 "$TMP/est.csv"
expect 0 "" -- "$MUBENCH" estimate --dataset "$TMP/d" --estimator rls --out "$TMP/est.csv"
expect 0 "600" -- stat -c %a "$TMP/est.csv"
ln -s "$TMP/made-by-link.csv" "$TMP/link.csv"
expect 0 "" -- "$MUBENCH" estimate --dataset "$TMP/d" --estimator rls --out "$TMP/link.csv"
if [ -L "$TMP/link.csv" ] && [ -s "$TMP/made-by-link.csv" ]; then passes=$((passes + 1)); else echo "FAIL: dangling link replaced"; fails=$((fails + 1)); fi

echo "$passes passed, $fails failed"
[ "$fails" -eq 0 ]
