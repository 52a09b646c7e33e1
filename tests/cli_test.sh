#!/usr/bin/env bash
# The command line's contract (../shared/spec/cli.md): exit 0 on success, 2 on
# bad usage or input with one line on stderr, byte-identical output for the same
# arguments.
set -u
MUBENCH=$(realpath "$1")
DATA=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fails=0
passes=0

expect() {  # expect CODE PATTERN -- command...
  local code=$1 pattern=$2; shift 3
  "$@" >"$TMP/out" 2>"$TMP/err"
  local got=$?
  local lines
  lines=$(wc -l <"$TMP/err")
  if [ "$got" -ne "$code" ]; then
    echo "FAIL: exit $got, expected $code: $*"; cat "$TMP/err"; fails=$((fails + 1)); return
  fi
  if [ -n "$pattern" ] && ! grep -q -- "$pattern" "$TMP/out" "$TMP/err"; then
    echo "FAIL: output lacks '$pattern': $*"; cat "$TMP/out" "$TMP/err"; fails=$((fails + 1)); return
  fi
  if [ "$code" -eq 2 ] && [ "$lines" -ne 1 ]; then
    echo "FAIL: expected one error line, got $lines: $*"; cat "$TMP/err"; fails=$((fails + 1)); return
  fi
  passes=$((passes + 1))
}

expect 0 "chicane" -- "$MUBENCH" list
expect 0 '"scenarios"' -- "$MUBENCH" list --json
expect 0 "--road" -- "$MUBENCH" simulate --help
expect 2 "" -- "$MUBENCH"
expect 2 "frobnicate" -- "$MUBENCH" frobnicate
expect 2 "--out" -- "$MUBENCH" simulate --scenario chicane
expect 2 "unknown scenario 'hairpin'" -- "$MUBENCH" simulate --scenario hairpin --out "$TMP/x"
expect 2 "mud" -- "$MUBENCH" simulate --road mud --out "$TMP/x"
expect 2 "add --concat or --continuous" -- "$MUBENCH" simulate --road dry,ice --out "$TMP/x"
expect 2 "unknown parameter 'bogus'" -- "$MUBENCH" simulate --set bogus=1 --out "$TMP/x"
expect 2 "expected a number" -- "$MUBENCH" simulate --set speed_kmh=fast --out "$TMP/x"
expect 2 "--noise" -- "$MUBENCH" simulate --noise loud --out "$TMP/x"
expect 2 "cannot open file" -- "$MUBENCH" inspect --dataset "$TMP/nothing"
expect 2 "bad_number.csv:3: column 'ay'" -- "$MUBENCH" inspect --dataset "$DATA/broken/bad_number"
expect 2 "cannot open file" -- "$MUBENCH" simulate --scenario "$TMP/none.yaml" --out "$TMP/x"

expect 0 "" -- "$MUBENCH" simulate --scenario chicane --road dry,ice --concat --set duration_s=2 --out "$TMP/a"
expect 0 "" -- "$MUBENCH" simulate --scenario chicane --road dry,ice --concat --set duration_s=2 --out "$TMP/b"
if cmp -s "$TMP/a.csv" "$TMP/b.csv"; then passes=$((passes + 1)); else echo "FAIL: same arguments, different bytes"; fails=$((fails + 1)); fi
expect 0 "ice" -- "$MUBENCH" inspect --dataset "$TMP/a"

# Tire and vehicle presets (docs/tires.md, docs/simulator.md).
expect 0 "tmeasy_car" -- "$MUBENCH" list
expect 0 '"vehicle_presets"' -- "$MUBENCH" list --json
expect 0 "brush_static_sliding" -- "$MUBENCH" tires
expect 0 "" -- "$MUBENCH" simulate --scenario chicane --tire mf_peaky --vehicle suv --set duration_s=2 --out "$TMP/p"
expect 0 '"tire_preset": "mf_peaky"' -- cat "$TMP/p.json"
expect 0 '"vehicle_preset": "suv"' -- cat "$TMP/p.json"
expect 0 "" -- "$MUBENCH" simulate --scenario chicane --tire dugoff --set duration_s=2 --out "$TMP/p"
expect 2 "unknown tire model 'slick'; valid presets and models: mf_default" -- "$MUBENCH" simulate --tire slick --out "$TMP/x"
expect 2 "unknown vehicle 'van'; valid: midsize, compact_fwd" -- "$MUBENCH" simulate --vehicle van --out "$TMP/x"
printf 'scenario: chicane\nvehicle_preset: van\n' >"$TMP/vp.yaml"
expect 2 "vp.yaml:2:17: key 'vehicle_preset': unknown vehicle 'van'" -- "$MUBENCH" simulate --scenario "$TMP/vp.yaml" --out "$TMP/x"
printf 'name: t\nestimators: [{name: lm}]\ndatasets:\n  - {label: a, scenario: chicane, tire: slick}\n' >"$TMP/tp.yaml"
expect 2 "tp.yaml:4:41: key 'tire': unknown tire model 'slick'" -- "$MUBENCH" run --suite "$TMP/tp.yaml" --out "$TMP/x"
expect 0 "" -- "$MUBENCH" tires --svg "$TMP"
expect 0 "</svg>" -- cat "$TMP/tire-mf_peaky.svg"
# The default run's bytes are a fixed point: the golden digests of the default
# chicane (a deliberate change to the simulator's numbers updates them). Last
# change: the longitudinal and moment signals added the columns steer_torque,
# fx_*, kappa_*, mz_*, true_mz_* after the older ones (whose values are
# unchanged: their noise has its own generator) and the vehicle keys
# steering_ratio, mechanical_trail_m and steering_assist_gain (the EPS that
# made steer_torque) to the JSON. Before: the faster tire
# evaluations moved 6 of the CSV's 224,000 values by one unit of their ninth digit.
expect 0 "" -- "$MUBENCH" simulate --scenario chicane --road dry --out "$TMP/default"
expect 0 "5814daa70f6d045d7989b8c683cbb312055d0d36d718720eb71b92d82f57b844" -- sha256sum "$TMP/default.csv"
expect 0 "76230fd440ed5e44c2e137eb6f9277b0d00a112ed036b70a8e08e1f525afba3f" -- sha256sum "$TMP/default.json"
# The older columns of the default run, byte for byte as before the new signals.
expect 0 "7ffc1fbb19f52a75015d9928ae2d52c0203157cb9b93f775a6534c69bd172956" -- bash -c "cut -d, -f1-56 '$TMP/default.csv' | sha256sum"
expect 0 "steer_torque, fy_\*, fz_\*, alpha_\*, fx_\*, mz_\*, kappa_\*, true_mu_\*" -- "$MUBENCH" inspect --dataset "$TMP/default"
expect 0 "true_mz_\*" -- "$MUBENCH" inspect --dataset "$TMP/default"
expect 0 "" -- "$MUBENCH" simulate --scenario abs_stop --road ice --tire dugoff --set duration_s=2 --out "$TMP/abs"
expect 0 "absent:  steer_torque, mz_\*, true_mz_\*" -- "$MUBENCH" inspect --dataset "$TMP/abs"
expect 0 "kappa_\*" -- "$MUBENCH" inspect --dataset "$TMP/abs"
expect 2 "abs_slip must be in" -- "$MUBENCH" simulate --scenario abs_stop --set abs_slip=0.9 --out "$TMP/x"

# Observers, per-road parameters, noise profiles, vehicle mismatch.
expect 2 "one road each" -- "$MUBENCH" simulate --scenario chicane --set speed_kmh=60,40 --out "$TMP/x"
expect 2 "unknown vehicle_mismatch key 'wheels'" -- "$MUBENCH" simulate --vehicle-mismatch wheels=0.1 --out "$TMP/x"
expect 2 "relative change" -- "$MUBENCH" simulate --vehicle-mismatch mass=-2 --out "$TMP/x"
expect 0 "" -- "$MUBENCH" simulate --scenario chicane --road dry,snow --concat --set speed_kmh=60,40 --set duration_s=3 \
  --noise realistic --vehicle-mismatch mass=0.1 --out "$TMP/s"
expect 0 '"vehicle_mismatch"' -- cat "$TMP/s.json"
expect 0 '"beta_rmse_deg"' -- "$MUBENCH" observe --dataset "$TMP/s" --observer linear_kf --score
expect 0 "" -- "$MUBENCH" observe --dataset "$TMP/s" --observer ukf --out "$TMP/obs.csv"
expect 0 ",ok,reinit" -- head -1 "$TMP/obs.csv"
expect 2 "required (or --score)" -- "$MUBENCH" observe --dataset "$TMP/s" --observer ekf
expect 2 "unknown" -- "$MUBENCH" observe --dataset "$TMP/s" --observer ekf --set q_nothing=1 --score
expect 0 "" -- "$MUBENCH" estimate --dataset "$TMP/s" --estimator lm --forces linear_kf --out "$TMP/e.csv"
expect 2 "--forces" -- "$MUBENCH" estimate --dataset "$TMP/s" --estimator lm --forces ukf --observer-set q_mu=-1 --out "$TMP/e.csv"

# Outputs replace only what mubench wrote (../shared/spec/cli.md, Outputs).
SUITE="$TMP/tiny.yaml"
cat >"$SUITE" <<'YAML'
name: tiny
datasets:
  - {label: c, scenario: chicane, roads: [ice], mode: single, params: {duration_s: 1}}
forces: [truth]
estimators:
  - {name: rls}
YAML
mkdir -p "$TMP/thesis" && echo "my thesis" >"$TMP/thesis/thesis.tex"
expect 2 "not a mubench results folder" -- "$MUBENCH" run --suite "$SUITE" --out "$TMP/thesis"
expect 2 "not a mubench results folder" -- "$MUBENCH" run --suite "$SUITE" --out "$TMP/thesis/"
expect 0 "my thesis" -- cat "$TMP/thesis/thesis.tex"
echo "notes" >"$TMP/notes.txt"
expect 2 "is a file mubench did not write" -- "$MUBENCH" run --suite "$SUITE" --out "$TMP/notes.txt"
expect 0 "notes" -- cat "$TMP/notes.txt"
expect 2 "working folder" -- bash -c "cd '$TMP/thesis' && '$MUBENCH' run --suite '$SUITE' --out ."
expect 2 "working folder" -- bash -c "cd '$TMP/thesis' && '$MUBENCH' run --suite '$SUITE' --out .. --force"
expect 0 "my thesis" -- cat "$TMP/thesis/thesis.tex"
expect 2 "special file" -- "$MUBENCH" run --suite "$SUITE" --out /dev/null
expect 0 "" -- "$MUBENCH" run --suite "$SUITE" --out "$TMP/res"
# Not a terminal: progress as lines on stderr, every --progress-every jobs and at the end.
if grep -q '^mubench run: [0-9]*/[0-9]* jobs, .* jobs/s, took ' "$TMP/err"; then passes=$((passes + 1)); else echo "FAIL: no progress line on stderr"; cat "$TMP/err"; fails=$((fails + 1)); fi
expect 0 "" -- "$MUBENCH" run --suite "$SUITE" --out "$TMP/res" --progress-every 0
if grep -q '^mubench run:' "$TMP/err"; then echo "FAIL: --progress-every 0 printed progress"; cat "$TMP/err"; fails=$((fails + 1)); else passes=$((passes + 1)); fi
expect 2 "progress-every" -- "$MUBENCH" run --suite "$SUITE" --out "$TMP/res" --progress-every -3
expect 0 "written_by" -- cat "$TMP/res/.mubench-results"
echo "stale" >"$TMP/res/extra.txt"
expect 0 "" -- "$MUBENCH" run --suite "$SUITE" --out "$TMP/res/"     # a results folder is replaced whole
if [ ! -e "$TMP/res/extra.txt" ] && [ -e "$TMP/res/results.json" ]; then passes=$((passes + 1)); else echo "FAIL: results folder not replaced"; fails=$((fails + 1)); fi
expect 0 "" -- "$MUBENCH" run --suite "$SUITE" --out "$TMP/thesis" --force
if ls -a "$TMP" | grep -q "mubench-tmp"; then echo "FAIL: temporaries left behind"; ls -a "$TMP"; fails=$((fails + 1)); else passes=$((passes + 1)); fi
sed 's/name: tiny/name: ..\/..\/x/' "$SUITE" >"$TMP/evil.yaml"
expect 2 "not a plain folder name" -- "$MUBENCH" run --suite "$TMP/evil.yaml"
# A stale temporary of a dead process on this host is removed by the next run.
mkdir -p "$TMP/.res.mubench-tmp~$(hostname | tr '~/' '__')~999999999~1"
expect 0 "" -- "$MUBENCH" run --suite "$SUITE" --out "$TMP/res"
if ls -a "$TMP" | grep -q "res.mubench-tmp"; then echo "FAIL: stale temporary kept"; fails=$((fails + 1)); else passes=$((passes + 1)); fi
# SIGTERM during a run leaves the old results and no temporary.
( "$MUBENCH" run --suite quick --jobs 1 --out "$TMP/res" >/dev/null 2>&1 & pid=$!; sleep 1; kill -TERM $pid; wait $pid; exit 0 )
if [ -e "$TMP/res/results.json" ] && ! ls -a "$TMP" | grep -q "res.mubench-tmp"; then passes=$((passes + 1)); else echo "FAIL: interrupted run lost the old results or left a temporary"; ls -a "$TMP"; fails=$((fails + 1)); fi
# A suite of a few seconds (quick itself takes minutes under the sanitizers).
MEDIUM="$TMP/medium.yaml"
printf 'name: medium\ndatasets:\n  - {label: m, scenario: chicane, roads: [wet, snow], mode: concat, seed: 5, instances: 4, params: {duration_s: 6}}\nforces: [truth, linear_kf]\nwheels: [fl, rl]\nestimators:\n  - {name: lm}\n  - {name: rls}\n' >"$MEDIUM"
# Two runs into one folder: the second is refused while the first holds the lock.
"$MUBENCH" run --suite "$MEDIUM" --jobs 1 --out "$TMP/busy" >/dev/null 2>&1 &
busy=$!
# Wait for the first run to take its lock (a fixed sleep flakes on a busy machine).
for _ in $(seq 100); do [ -e "$TMP/.busy.mubench-lock" ] && break; sleep 0.1; done
expect 2 "another mubench is writing" -- "$MUBENCH" run --suite "$SUITE" --out "$TMP/busy"
wait $busy
if [ -e "$TMP/busy/results.json" ] && ! ls -a "$TMP" | grep -q "busy.mubench"; then passes=$((passes + 1)); else echo "FAIL: lock run"; ls -a "$TMP"; fails=$((fails + 1)); fi
# File outputs: "-" is standard output; devices and FIFOs are written through; links followed.
expect 0 "t,wheel,mu" -- "$MUBENCH" estimate --dataset "$TMP/s" --estimator rls --out -
expect 0 "" -- "$MUBENCH" estimate --dataset "$TMP/s" --estimator rls --out /dev/null
if [ -c /dev/null ]; then passes=$((passes + 1)); else echo "FAIL: /dev/null replaced"; fails=$((fails + 1)); fi
if [ -e /dev/full ]; then expect 2 "No space left on device" -- "$MUBENCH" estimate --dataset "$TMP/s" --estimator rls --out /dev/full; fi
# The reader's end is waited for, not slept on (a fixed sleep flakes on a busy machine).
mkfifo "$TMP/fifo"
cat "$TMP/fifo" >"$TMP/fifo.out" &
reader=$!
expect 0 "" -- "$MUBENCH" estimate --dataset "$TMP/s" --estimator rls --out "$TMP/fifo"
wait $reader
if [ -p "$TMP/fifo" ] && grep -q "t,wheel,mu" "$TMP/fifo.out"; then passes=$((passes + 1)); else echo "FAIL: FIFO not written through"; fails=$((fails + 1)); fi
mkdir -p "$TMP/real" && ln -s real/est.csv "$TMP/link.csv" && echo old >"$TMP/real/est.csv"
expect 0 "" -- "$MUBENCH" estimate --dataset "$TMP/s" --estimator rls --out "$TMP/link.csv"
if [ -L "$TMP/link.csv" ] && grep -q "t,wheel,mu" "$TMP/real/est.csv"; then passes=$((passes + 1)); else echo "FAIL: link not followed"; fails=$((fails + 1)); fi
expect 2 "is a folder" -- "$MUBENCH" observe --dataset "$TMP/s" --observer ekf --out "$TMP/real"
expect 2 "two files" -- "$MUBENCH" simulate --out -
if ls -a "$TMP" "$TMP/real" | grep -q "mubench-tmp"; then echo "FAIL: file temporaries left behind"; fails=$((fails + 1)); else passes=$((passes + 1)); fi

# Limits and hostile input: one-line errors, never a crash or a hang.
sed 's/"mass_kg": [0-9.]*/"mass_kg": 1e999/' "$TMP/s.json" >"$TMP/big.json" && cp "$TMP/s.csv" "$TMP/big.csv"
expect 2 "big.json: invalid JSON" -- "$MUBENCH" inspect --dataset "$TMP/big"
python3 -c "print('{\"name\": ' + '['*100 + ']'*100 + '}')" >"$TMP/deep.json" 2>/dev/null || \
  { printf '{"name": '; for i in $(seq 100); do printf '['; done; for i in $(seq 100); do printf ']'; done; printf '}\n'; } >"$TMP/deep.json"
cp "$TMP/s.csv" "$TMP/deep.csv"
expect 2 "nested deeper than 64" -- "$MUBENCH" inspect --dataset "$TMP/deep"
expect 2 "window must be 1 to 1000000" -- "$MUBENCH" estimate --dataset "$TMP/s" --estimator lm --set window=1000000000 --out "$TMP/e.csv"
expect 2 "at most 86400" -- "$MUBENCH" simulate --set duration_s=1e300 --out "$TMP/x"
printf '\xef\xbb\xbf' >"$TMP/bom.csv" && cat "$TMP/s.csv" >>"$TMP/bom.csv" && cp "$TMP/s.json" "$TMP/bom.json"
expect 0 "dataset" -- "$MUBENCH" inspect --dataset "$TMP/bom"
sed '3s/^[^,]*,/+-0.5,/' "$TMP/s.csv" >"$TMP/pm.csv" && cp "$TMP/s.json" "$TMP/pm.json"
expect 2 "pm.csv:3: column 't'" -- "$MUBENCH" inspect --dataset "$TMP/pm"
tr '\n' '\r' <"$TMP/s.csv" >"$TMP/cr.csv" && cp "$TMP/s.json" "$TMP/cr.json"
expect 2 "CR only" -- "$MUBENCH" inspect --dataset "$TMP/cr"
# Suites run what they say or nothing (exit 2 before anything runs).
suite_case() {  # suite_case PATTERN YAML-DATASETS-AND-MORE
  printf 'name: t\nforces: [truth]\nestimators:\n  - {name: rls}\n%s\n' "$2" >"$TMP/case.yaml"
  expect 2 "$1" -- "$MUBENCH" run --suite "$TMP/case.yaml" --out "$TMP/case-out"
}
suite_case "expected true or false" "generate_full: nope"
suite_case "expected default, realistic, none" "datasets:
  - {scenario: chicane, noise: off}"
suite_case "each entry is a map" "datasets: [circle]"
suite_case "expected single, concat or continuous" "datasets:
  - {scenario: chicane, mode: singel}"
suite_case "expected a list" "datasets:
  - {scenario: chicane, roads: dry}"
suite_case "exclude each other" "datasets:
  - {scenario: circle, file: runs/x}"
suite_case "used twice" "datasets:
  - {label: a, scenario: chicane}
  - {label: a, scenario: circle}"
suite_case "expected a non-negative integer" "datasets:
  - {scenario: chicane, seed: abc}"
suite_case "expected a finite number" "datasets:
  - {scenario: chicane, params: {duration_s: abc}}"
suite_case "unknown scenario" "datasets:
  - {scenario: hairpin}"
suite_case "need mode concat" "datasets:
  - {scenario: chicane, roads: [dry, ice], mode: single}"
suite_case "key 'stretches\[1\].at_m': expected a distance beyond" "datasets:
  - {scenario: chicane, stretches: [{road: dry}, {at_m: 0, road: ice}]}"
# Road layouts at given distances (docs/simulator.md, Roads).
printf 'scenario: chicane\nstretches:\n  - {road: dry}\n  - {at_m: 150, road: mud}\n' >"$TMP/st.yaml"
expect 2 "st.yaml:4:23: key 'stretches\[1\].road'" -- "$MUBENCH" simulate --scenario "$TMP/st.yaml" --out "$TMP/x"
printf 'scenario: chicane\nstretches:\n  - {road: dry}\n  - {at_m: 150, road: ice}\n  - {at_m: 120, road: dry}\n' >"$TMP/st.yaml"
expect 2 "st.yaml:5:12: key 'stretches\[2\].at_m'" -- "$MUBENCH" simulate --scenario "$TMP/st.yaml" --out "$TMP/x"
printf 'scenario: chicane\nnoise: none\nstretches: [{road: dry}, {at_m: 100, road: ice, mu_right: 0.9}]\ndistance_m: 150\n' >"$TMP/st.yaml"
expect 0 "" -- "$MUBENCH" simulate --scenario "$TMP/st.yaml" --out "$TMP/st"
expect 0 '"stretches"' -- cat "$TMP/st.json"
printf 'name: t\nforces: [truth]\nestimators:\n  - {name: lm, options: [window, 5]}\ndatasets:\n  - {scenario: chicane}\n' >"$TMP/case.yaml"
expect 2 "expected a map of KEY: VALUE" -- "$MUBENCH" run --suite "$TMP/case.yaml" --out "$TMP/case-out"
printf 'name: t\nforces: [truth]\nestimators: [lm]\ndatasets:\n  - {scenario: chicane}\n' >"$TMP/case.yaml"
expect 2 "each entry is a map" -- "$MUBENCH" run --suite "$TMP/case.yaml" --out "$TMP/case-out"
printf 'name: t\nforces: [truth]\nestimators:\n  - {name: rls}\n  - {name: rls}\ndatasets:\n  - {scenario: chicane}\n' >"$TMP/case.yaml"
expect 2 "estimator label 'rls' is used twice" -- "$MUBENCH" run --suite "$TMP/case.yaml" --out "$TMP/case-out"
printf 'name: t\nforces: [truth]\nestimators:\n  - {name: lm, options: {excitation: yes}}\ndatasets:\n  - {scenario: chicane}\n' >"$TMP/case.yaml"
expect 2 "expected true or false" -- "$MUBENCH" run --suite "$TMP/case.yaml" --out "$TMP/case-out"   # YAML 1.1's yes is not a boolean here
printf 'name: t\nforces: [truth]\nestimators:\n  - {name: lm, options: {excitation: false}}\ndatasets:\n  - {scenario: chicane, params: {duration_s: 2}}\n' >"$TMP/case.yaml"
expect 0 "" -- "$MUBENCH" run --suite "$TMP/case.yaml" --out "$TMP/case-out"
expect 2 "whole numbers" -- "$MUBENCH" run --suite "$SUITE" --shard 1.5/2 --out "$TMP/case-out"
expect 2 "--jobs" -- "$MUBENCH" run --suite "$SUITE" --jobs 100000 --out "$TMP/case-out"
expect 2 "has no jobs" -- "$MUBENCH" run --suite "$SUITE" --shard 1/2 --out "$TMP/case-out"
mkdir -p "$TMP/suitedir/logs" && cp "$TMP/s.csv" "$TMP/suitedir/logs/s.csv" && cp "$TMP/s.json" "$TMP/suitedir/logs/s.json"
printf 'name: t\nforces: [truth]\nestimators:\n  - {name: rls}\ndatasets:\n  - {label: log, file: logs/s}\n' >"$TMP/suitedir/rel.yaml"
expect 0 "" -- "$MUBENCH" run --suite "$TMP/suitedir/rel.yaml" --out "$TMP/rel-out"   # file: relative to the suite file
# The gate and merge fail closed.
echo '{"schema": "mubench.results/4.0", "score_version": "3.0", "suite": "tiny", "reference_workload_ns": 1, "jobs": []}' >"$TMP/empty.json"
expect 2 "no jobs" -- "$MUBENCH" gate --baseline "$TMP/res/results.json" --current "$TMP/empty.json"
expect 2 "no jobs" -- "$MUBENCH" gate --baseline "$TMP/empty.json" --current "$TMP/res/results.json"
echo '[1, 2]' >"$TMP/list.json"
expect 2 "expected a results object" -- "$MUBENCH" gate --baseline "$TMP/res/results.json" --current "$TMP/list.json"
expect 2 "expected a results object" -- "$MUBENCH" gate --update-baseline --baseline "$TMP/base.json" --current "$TMP/list.json"
expect 0 "" -- "$MUBENCH" run --suite "$MEDIUM" --shard 0/2 --repetitions 1 --out "$TMP/sh0"
expect 2 "merge the shards first" -- "$MUBENCH" gate --baseline "$TMP/sh0/results.json" --current "$TMP/sh0/results.json"
expect 2 "shard 1/2 is missing" -- "$MUBENCH" merge "$TMP/sh0" --out "$TMP/merged"
expect 2 "given twice" -- "$MUBENCH" merge "$TMP/sh0" "$TMP/sh0" --out "$TMP/merged"
expect 0 "gate: pass" -- "$MUBENCH" gate --baseline "$TMP/res/results.json" --current "$TMP/res/results.json"
# Scores of another major version mean something else: no comparison; an older schema is refused.
# Score 2.x (the capped composite) is refused by the gate and by merge.
sed 's/"score_version": "3\.[0-9]*"/"score_version": "2.0"/' "$TMP/res/results.json" >"$TMP/v1.json"
expect 2 "key 'score_version': expected" -- "$MUBENCH" gate --baseline "$TMP/v1.json" --current "$TMP/res/results.json"
mkdir -p "$TMP/v2shard" && cp "$TMP/v1.json" "$TMP/v2shard/results.json"
expect 2 "score_version" -- "$MUBENCH" merge "$TMP/v2shard" --out "$TMP/v2merged"
sed 's/"score_version": "3\.[0-9]*"/"score_version": "3.7"/' "$TMP/res/results.json" >"$TMP/v27.json"
expect 0 "gate: pass" -- "$MUBENCH" gate --baseline "$TMP/v27.json" --current "$TMP/res/results.json"
sed 's#"schema": "mubench.results/4\.[0-9]*"#"schema": "mubench.results/3.4"#' "$TMP/res/results.json" >"$TMP/s1.json"
expect 2 "major 4" -- "$MUBENCH" gate --baseline "$TMP/s1.json" --current "$TMP/res/results.json"
expect 0 '"peak_utilisation"' -- "$MUBENCH" inspect --dataset "$TMP/a" --json
expect 0 "unknown" -- "$MUBENCH" inspect --dataset "$DATA/valid/quirks"
expect 0 "" -- "$MUBENCH" simulate --scenario circle --road 0.4 --continuous --set duration_s=3 --noise none --tire dugoff --out "$TMP/c"
# What a simulation may ask for is limited (it would otherwise run for days or exhaust memory).
expect 2 "sample rate in (0, 10000] Hz" -- "$MUBENCH" simulate --scenario chicane --rate 1e9 --out "$TMP/big"
printf 'scenario: circle\nrate_hz: 10000\nparams: {duration_s: 86400}\n' >"$TMP/big.yaml"
expect 2 "the limit is 1.5e+06" -- "$MUBENCH" simulate --scenario "$TMP/big.yaml" --out "$TMP/big"
printf 'scenario: chicane\nroads: [wet, snow]\nparams: {duration_s: 1}\n' >"$TMP/s.yaml"
expect 0 "" -- "$MUBENCH" simulate --scenario "$TMP/s.yaml" --out "$TMP/f"
expect 0 "snow" -- "$MUBENCH" inspect --dataset "$TMP/f"

# mubench estimate
"$MUBENCH" simulate --scenario chicane --road snow --set duration_s=5 --out "$TMP/snow" 2>/dev/null
expect 0 "" -- "$MUBENCH" estimate --dataset "$TMP/snow" --estimator lm --forces truth --wheel fl --out "$TMP/est.csv"
if head -1 "$TMP/est.csv" | grep -q '^t,wheel,mu,status,mu_lower,mu_upper,road_state,p_dry,p_wet,p_snow,p_ice,mu_used,margin,warning,road_change,true_mu' && grep -q ',fl,0\.[0-9]*,converged,' "$TMP/est.csv"; then
  passes=$((passes + 1))
else
  echo "FAIL: estimate output lacks the spec's columns or a converged estimate"; head -3 "$TMP/est.csv"; fails=$((fails + 1))
fi
expect 0 "" -- "$MUBENCH" estimate --dataset "$TMP/snow" --estimator rls --forces measured --wheel all --set min_updates=10 --out "$TMP/est2.csv"
rows=$(($(wc -l <"$TMP/est2.csv") - 1))
if [ "$rows" -eq $((4 * 2130)) ]; then passes=$((passes + 1)); else echo "FAIL: expected 8520 rows, got $rows"; fails=$((fails + 1)); fi
if grep -qi 'nan' "$TMP/est2.csv"; then echo "FAIL: NaN in estimate output"; fails=$((fails + 1)); else passes=$((passes + 1)); fi
# Road state: imm fills p_dry ... p_ice (summing to 1) and names snow; bad grip flags are refused.
expect 0 "" -- "$MUBENCH" estimate --dataset "$TMP/snow" --estimator imm --forces truth --wheel fl --out "$TMP/imm.csv"
if awk -F, 'NR > 1 && $8 != "" { s = $8 + $9 + $10 + $11; if (s < 0.999 || s > 1.001) bad = 1; n++ }
            NR > 1 && $4 == "converged" && $7 == "snow" { snow++ } END { exit !(n > 0 && !bad && snow > 0) }' "$TMP/imm.csv"; then
  passes=$((passes + 1))
else
  echo "FAIL: imm's probabilities do not sum to 1 or it never names snow"; fails=$((fails + 1))
fi
expect 2 "warn-share" -- "$MUBENCH" estimate --dataset "$TMP/snow" --warn-share 1.5 --out "$TMP/e.csv"
expect 2 "brake-share-front" -- "$MUBENCH" estimate --dataset "$TMP/snow" --brake-share-front -1 --out "$TMP/e.csv"
expect 2 "unknown estimator 'magic'" -- "$MUBENCH" estimate --dataset "$TMP/snow" --estimator magic --out "$TMP/e.csv"
expect 2 "unknown option 'windw'" -- "$MUBENCH" estimate --dataset "$TMP/snow" --set windw=5 --out "$TMP/e.csv"
expect 2 "option 'window': expected an integer" -- "$MUBENCH" estimate --dataset "$TMP/snow" --set window=big --out "$TMP/e.csv"
expect 2 "option 'excitation': expected true or false, found 'on'" -- "$MUBENCH" estimate --dataset "$TMP/snow" --set excitation=on --out "$TMP/e.csv"
expect 2 "cannot open file" -- "$MUBENCH" estimate --dataset "$TMP/none" --out "$TMP/e.csv"
expect 0 '"estimators"' -- "$MUBENCH" list --json

# mubench observe and the filter force sources
expect 0 "" -- "$MUBENCH" observe --dataset "$TMP/snow" --observer ukf --out "$TMP/obs.csv"
if head -1 "$TMP/obs.csv" | grep -q '^t,vx,beta,fy_fl,fy_fr,fy_rl,fy_rr,fz_fl,fz_fr,fz_rl,fz_rr,alpha_fl,alpha_fr,alpha_rl,alpha_rr'; then
  passes=$((passes + 1)); else echo "FAIL: observe header"; head -1 "$TMP/obs.csv"; fails=$((fails + 1)); fi
expect 0 "" -- "$MUBENCH" observe --dataset "$TMP/snow" --observer ekf --production-sensors --out "$TMP/obs2.csv"
expect 0 "" -- "$MUBENCH" estimate --dataset "$TMP/snow" --estimator exact --forces ekf --out "$TMP/est3.csv"
expect 0 "" -- "$MUBENCH" estimate --dataset "$TMP/snow" --estimator ukf_mu --wheel all --out "$TMP/est4.csv"
expect 2 "unknown observer 'kalman'" -- "$MUBENCH" observe --dataset "$TMP/snow" --observer kalman --out "$TMP/o.csv"
expect 2 "unknown option 'q'" -- "$MUBENCH" observe --dataset "$TMP/snow" --observer ekf --set q=1 --out "$TMP/o.csv"
expect 2 "unknown observer 'guess'" -- "$MUBENCH" estimate --dataset "$TMP/snow" --forces guess --out "$TMP/e.csv"

# mubench run, merge and gate
printf 'name: cli\ndatasets:\n  - {label: c, scenario: chicane, roads: [snow], mode: single, params: {duration_s: 5}}\nforces: [truth]\nestimators:\n  - {name: lm}\n  - {name: rls}\n' >"$TMP/suite.yaml"
expect 0 "rank  group  estimator" -- "$MUBENCH" run --suite "$TMP/suite.yaml" --jobs 2 --out "$TMP/run"
expect 0 "full tables: $TMP/run/leaderboard.md" -- "$MUBENCH" run --suite "$TMP/suite.yaml" --jobs 2 --out "$TMP/run"
expect 0 "| rank | group | estimator" -- "$MUBENCH" run --suite "$TMP/suite.yaml" --jobs 2 --out "$TMP/run" --print full
expect 2 "--print" -- "$MUBENCH" run --suite "$TMP/suite.yaml" --out "$TMP/run" --print some
# A label that is a terminal escape sequence is printed as text, not obeyed.
printf 'name: cli\ndatasets:\n  - {label: c, scenario: chicane, roads: [snow], mode: single, params: {duration_s: 5}}\nforces: [truth]\nestimators:\n  - {name: lm, label: "x\\e[2Jy"}\n' >"$TMP/esc.yaml"
expect 0 'x\\x1b\[2Jy' -- "$MUBENCH" run --suite "$TMP/esc.yaml" --out "$TMP/esc-run"
expect 0 "" -- "$MUBENCH" run --suite "$TMP/suite.yaml" --shard 0/2 --out "$TMP/s0"
expect 0 "" -- "$MUBENCH" run --suite "$TMP/suite.yaml" --shard 1/2 --out "$TMP/s1"
expect 0 "rank  group  estimator" -- "$MUBENCH" merge "$TMP/s0" "$TMP/s1" --out "$TMP/merged"
# Separately timed runs (sanitizers, a busy machine): accuracy is compared, timing only loosely
# (timing regressions are tested in test_timing_gate.cc with controlled inputs).
expect 0 "gate: pass" -- "$MUBENCH" gate --baseline "$TMP/run/results.json" --current "$TMP/merged/results.json" --per-sample-ratio 1000 --solve-ratio 1000
# mubench compare and the held-out split
expect 0 "wrote $TMP/run/compare/compare.md" -- "$MUBENCH" compare "$TMP/run"
expect 0 "truth: 2 rows over 1 common jobs\|truth: 2 row" -- "$MUBENCH" compare "$TMP/run/results.json" --out "$TMP/cmp" --control lm
expect 2 "--control: no row is labelled 'nope'" -- "$MUBENCH" compare "$TMP/run" --out "$TMP/cmp2" --control nope
expect 2 "expected RESULTS" -- "$MUBENCH" compare
expect 2 "cannot open file" -- "$MUBENCH" compare "$TMP/none"
expect 2 "needs --split-seed" -- "$MUBENCH" run --suite "$TMP/suite.yaml" --split test --out "$TMP/x"
expect 2 "only with --split test" -- "$MUBENCH" run --suite "$TMP/suite.yaml" --split-seed 4 --out "$TMP/x"
expect 2 "--split-seed: expected a non-negative whole number" -- "$MUBENCH" run --suite "$TMP/suite.yaml" --split test --split-seed -4 --out "$TMP/x"
expect 2 "--split" -- "$MUBENCH" run --suite "$TMP/suite.yaml" --split train --out "$TMP/x"
expect 0 "" -- "$MUBENCH" run --suite "$TMP/suite.yaml" --split test --split-seed 31337 --out "$TMP/test-split"
if grep -q '"split_seed_hash"' "$TMP/test-split/results.json" && ! grep -qw 31337 "$TMP/test-split/results.json"; then passes=$((passes + 1)); else echo "FAIL: the test split's seed is written or its hash is not"; fails=$((fails + 1)); fi
expect 0 "rows in both runs" -- "$MUBENCH" compare --dev "$TMP/run" --test "$TMP/test-split"
expect 2 "expects a run with --split test" -- "$MUBENCH" compare --dev "$TMP/run" --test "$TMP/run" --out "$TMP/gap2"
expect 2 "splits differ" -- "$MUBENCH" gate --baseline "$TMP/run/results.json" --current "$TMP/test-split/results.json"
expect 2 "--repetitions" -- "$MUBENCH" run --suite "$TMP/suite.yaml" --repetitions 0 --out "$TMP/x"
expect 2 "merge the shards first" -- "$MUBENCH" gate --baseline "$TMP/run/results.json" --current "$TMP/s0/results.json"
expect 2 "cannot open file" -- "$MUBENCH" gate --baseline "$TMP/none.json" --current "$TMP/run/results.json"
printf 'name: bad\ndatasets: [{scenario: chicane}]\nestimators: [{name: magic}]\n' >"$TMP/bad.yaml"
expect 2 "unknown estimator 'magic'" -- "$MUBENCH" run --suite "$TMP/bad.yaml" --out "$TMP/x"
expect 2 "--shard" -- "$MUBENCH" run --suite "$TMP/suite.yaml" --shard 3/2 --out "$TMP/x"
expect 0 "suite      paper" -- "$MUBENCH" list

# mubench history and report --html (docs/history.md)
# (--commit: the run's own is unknown where the tests run outside a git checkout.)
expect 0 "history: added run 1" -- "$MUBENCH" history add "$TMP/run/results.json" --db "$TMP/h.sqlite" --commit 000000000000
expect 0 "nothing added" -- "$MUBENCH" history add "$TMP/run" --db "$TMP/h.sqlite" --commit 000000000000
expect 0 "| commit | commit date | run date | host | truth |" -- "$MUBENCH" history show --db "$TMP/h.sqlite" --estimator lm
expect 0 "0 step regressions" -- "$MUBENCH" history check --db "$TMP/h.sqlite"
# Three more commits; every score of the newest drops to 1: a step regression.
for c in 1 2 3; do
  mkdir -p "$TMP/hist$c"
  sed -e "s#\"git_commit\": \"[^\"]*\"#\"git_commit\": \"00000000000$c\"#" \
      -e "s#\"git_commit_date\": [^,]*#\"git_commit_date\": \"2030-01-0${c}T00:00:00+00:00\"#" "$TMP/run/results.json" >"$TMP/hist$c/results.json"
done
sed -i 's#"score": [0-9][0-9.e+-]*#"score": 1.0#g' "$TMP/hist3/results.json"   # every score drops to 1
expect 0 "history: added run 2" -- "$MUBENCH" history add "$TMP/hist1/results.json" --db "$TMP/h.sqlite"
expect 0 "history: added run 3" -- "$MUBENCH" history add "$TMP/hist2/results.json" --db "$TMP/h.sqlite"
expect 0 "0 step regressions" -- "$MUBENCH" history check --db "$TMP/h.sqlite"
expect 0 "history: added run 4" -- "$MUBENCH" history add "$TMP/hist3/results.json" --db "$TMP/h.sqlite"
expect 1 "REGRESSION" -- "$MUBENCH" history check --db "$TMP/h.sqlite"
expect 0 "000000000003" -- "$MUBENCH" history show --db "$TMP/h.sqlite" --suite cli --metric mae
echo "not a database" >"$TMP/bad.sqlite"
expect 2 "not a history database" -- "$MUBENCH" history check --db "$TMP/bad.sqlite"
expect 2 "not a history database" -- "$MUBENCH" history add "$TMP/run/results.json" --db "$TMP/bad.sqlite" --commit 000000000000
expect 2 "no history database here" -- "$MUBENCH" history show --db "$TMP/none.sqlite"
expect 2 "no values of 'score' for estimator 'magic'" -- "$MUBENCH" history show --db "$TMP/h.sqlite" --estimator magic
expect 2 "expected a results object" -- "$MUBENCH" history add "$TMP/list.json" --db "$TMP/h.sqlite"
expect 2 "merge the shards first" -- "$MUBENCH" history add "$TMP/s0/results.json" --db "$TMP/h.sqlite"
expect 0 "" -- "$MUBENCH" report --html "$TMP/dash" --results "$TMP/run" --db "$TMP/h.sqlite"
expect 0 "<tr id='job-1'" -- cat "$TMP/dash/index.html"
expect 0 "" -- cat "$TMP/dash/.mubench-results"
expect 0 "" -- "$MUBENCH" report --html "$TMP/dash" --results "$TMP/run"   # its own folder: replaced
expect 2 "cannot open file" -- "$MUBENCH" report --html "$TMP/dash2" --results "$TMP/suitedir"
expect 2 "refused\|not written by mubench\|--force" -- "$MUBENCH" report --html "$TMP/suitedir" --results "$TMP/run"

# Real logs in (docs/import.md): a shipped map by name, a map file by path, errors naming line:column.
expect 0 "carmaker" -- "$MUBENCH" import --list-maps
expect 0 "Car.CFL.Tire.FrcC.y" -- "$MUBENCH" import --show-map carmaker
expect 0 "" -- "$MUBENCH" import --map carmaker "$DATA/import/carmaker.csv" --vehicle midsize --out "$TMP/cm"
expect 0 "present:.*fy_" -- "$MUBENCH" inspect --dataset "$TMP/cm"
expect 0 '"map": "carmaker"' -- cat "$TMP/cm.json"
"$MUBENCH" import --show-map logger >"$TMP/logger.yaml"
expect 0 "" -- "$MUBENCH" import --map "$TMP/logger.yaml" "$DATA/import/logger.csv" --vehicle suv --rate 100 --out "$TMP/lg"
expect 0 "" -- "$MUBENCH" inspect --dataset "$TMP/lg"
expect 2 "maps/carmaker.yaml: key 'vehicle.mass_kg': required key is missing" -- "$MUBENCH" import --map carmaker "$DATA/import/carmaker.csv" --out "$TMP/x"
expect 2 "unknown map 'carmakr'" -- "$MUBENCH" import --map carmakr "$DATA/import/carmaker.csv" --out "$TMP/x"
printf 'time: Time\ncolumns: {ax: Car.ax, ay: Car.ay, yaw_rate: Car.YawRate, steer: Car.Steer, vx: Car.vx}\nvehicle: {mass_kg: 1500, colour: 3}\n' >"$TMP/badkey.yaml"
expect 2 "badkey.yaml:3:26: unknown key 'vehicle.colour'" -- "$MUBENCH" import --map "$TMP/badkey.yaml" "$DATA/import/carmaker.csv" --out "$TMP/x"
printf 'time: Time\ncolumns:\n  ax: Car.ax\n  ay: Car.ay\n  yaw_rate: Car.YawRate\n  steer: Car.Steer / 16\n  vx: Car.vx\n' >"$TMP/nocol.yaml"
expect 2 "nocol.yaml:6:10: key 'columns.steer': column 'Car.Steer' is not in" -- "$MUBENCH" import --map "$TMP/nocol.yaml" "$DATA/import/carmaker.csv" --vehicle midsize --out "$TMP/x"
printf 'time: Time\ncolumns:\n  ax: Car.ax\n  ay: Car.ay *\n  yaw_rate: Car.YawRate\n  steer: Car.vx\n  vx: Car.vx\n' >"$TMP/syntax.yaml"
expect 2 "syntax.yaml:4:15: key 'columns.ay': expression 'Car.ay \*': unexpected end" -- "$MUBENCH" import --map "$TMP/syntax.yaml" "$DATA/import/carmaker.csv" --out "$TMP/x"
expect 2 "--set steering: maps/carmaker.yaml has no constant" -- "$MUBENCH" import --map carmaker "$DATA/import/carmaker.csv" --set steering=3 --out "$TMP/x"
cp "$DATA/import/carmaker.csv" "$TMP/log.csv"
expect 2 "would replace the log" -- "$MUBENCH" import --map carmaker "$TMP/log.csv" --vehicle midsize --out "$TMP/log"
if cmp -s "$TMP/log.csv" "$DATA/import/carmaker.csv"; then passes=$((passes + 1)); else echo "FAIL: import replaced its own log"; fails=$((fails + 1)); fi
expect 2 "a dataset is two files" -- "$MUBENCH" import --map carmaker "$DATA/import/carmaker.csv" --vehicle midsize --out -

echo "$passes passed, $fails failed"
[ "$fails" -eq 0 ]
