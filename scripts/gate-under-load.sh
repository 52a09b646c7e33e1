#!/usr/bin/env bash
# The timing gate on a busy machine (docs/metrics.md, "Timing"). Runs a suite
# on an idle machine (the baseline), then saturates every core with a busy
# loop and, TRIES times: runs the same build again and gates it against the
# idle run (it should pass), and runs it with every update done twice
# (--test-repeat-updates 2: twin estimators fed the same inputs, the code
# twice as slow) and gates that (it should fail). Prints how often each did
# what it should, and the measured slowdowns on the CPU clock and the wall
# clock. Exit status: 0 when the runs and gates worked (whatever they decided),
# 1 with --require K when fewer than K tries of either kind came out right,
# 2 on a broken run or gate.
#
#   scripts/gate-under-load.sh [--tries N] [--require K] [--suite quick] [--mubench PATH] [--out DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
tries=10 require=0 suite=quick mb=build/release/mubench out=build/release/gate-under-load
while [ $# -gt 0 ]; do
  case "$1" in
    --tries) tries=$2; shift 2 ;;
    --require) require=$2; shift 2 ;;
    --suite) suite=$2; shift 2 ;;
    --mubench) mb=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) echo "gate-under-load: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
[[ "$tries" =~ ^[1-9][0-9]*$ ]] || { echo "gate-under-load: --tries: expected a positive whole number, found '$tries'" >&2; exit 2; }
[[ "$require" =~ ^[0-9]+$ ]] || { echo "gate-under-load: --require: expected a whole number, found '$require'" >&2; exit 2; }
[ -x "$mb" ] || { echo "gate-under-load: no mubench binary at '$mb' (build it first: cmake --build --preset release)" >&2; exit 2; }
cores=$(nproc)
mkdir -p "$out"
log() { echo "gate-under-load: $*" >&2; }

run() {  # run OUT [extra args]: the suite into OUT (mubench's own folder, replaced)
  local dir=$1; shift
  "$mb" run --suite "$suite" --jobs "$cores" --out "$dir" --force "$@" >/dev/null 2>"$dir.log" ||
    { log "run into $dir failed:"; cat "$dir.log" >&2; exit 2; }
}
gate() {  # gate CURRENT: 0 pass, 1 regression; anything else breaks the script
  local rc=0
  "$mb" gate --baseline "$out/idle/results.json" --current "$1/results.json" >"$1.gate" 2>&1 || rc=$?
  [ "$rc" -le 1 ] || { log "gate of $1 failed with status $rc:"; cat "$1.gate" >&2; exit 2; }
  return "$rc"
}
# Median over the timing pools of current / idle for one key of the pooled rows.
ratio() {
  python3 - "$out/idle/results.json" "$1/results.json" "$2" <<'PY' 2>/dev/null || echo "?"
import json, statistics, sys
base, cur, key = (json.load(open(sys.argv[1])), json.load(open(sys.argv[2])), sys.argv[3])
b = {(t["estimator"], t["force"]): t for t in base["timing"]}
r = [t[key] / b[(t["estimator"], t["force"])][key] for t in cur["timing"]
     if t.get(key) and b.get((t["estimator"], t["force"]), {}).get(key)]
print(f"x{statistics.median(r):.2f}" if r else "?")
PY
}

log "idle baseline: $suite on $cores cores"
run "$out/idle"
pids=()
stop_load() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; }
trap stop_load EXIT
for _ in $(seq "$cores"); do
  (while :; do :; done) &
  pids+=($!)
done
log "$cores busy loops started"
passed=0 failed=0
for t in $(seq "$tries"); do
  run "$out/loaded-$t"
  if gate "$out/loaded-$t"; then passed=$((passed + 1)); verdict_same=pass; else verdict_same=FAIL; fi
  run "$out/slow-$t" --test-repeat-updates 2
  if gate "$out/slow-$t"; then verdict_slow=PASS; else failed=$((failed + 1)); verdict_slow=fail; fi
  log "try $t: unchanged $verdict_same (per sample CPU $(ratio "$out/loaded-$t" per_sample_cpu_ns), wall $(ratio "$out/loaded-$t" per_sample_ns); solve p99 CPU $(ratio "$out/loaded-$t" solve_p99_cpu_ns), wall $(ratio "$out/loaded-$t" solve_p99_ns)); twice as slow $verdict_slow (per sample CPU $(ratio "$out/slow-$t" per_sample_cpu_ns), wall $(ratio "$out/slow-$t" per_sample_ns))"
done
stop_load
echo "gate-under-load: $suite on $cores cores, every core also busy: the unchanged build passed $passed of $tries tries; the twice-as-slow build failed $failed of $tries (gates: $out/*.gate)"
if [ "$require" -gt 0 ] && { [ "$passed" -lt "$require" ] || [ "$failed" -lt "$require" ]; }; then exit 1; fi
exit 0
