#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz (clang, ASan + UBSan) and runs them.
#   scripts/fuzz.sh [SECONDS]   each target for SECONDS (default 600) from its corpus;
#                               new inputs go to build/fuzz/corpus/TARGET, crashers to build/fuzz/crash-TARGET-*
#   scripts/fuzz.sh --ci        replay every committed corpus, then a fixed number of inputs
#                               per target with a fixed seed (deterministic; what CI runs)
# A crasher found is kept as a regression input: copy it into tests/fuzz/corpus/TARGET.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset fuzz >/dev/null
# Only the fuzz targets (and the library they link): not the command line or the tests.
cmake --build --preset fuzz --target fuzz_dataset fuzz_suite fuzz_scenario fuzz_results
mode=${1:-600}
status=0
for target in dataset suite scenario results; do
  bin=build/fuzz/tests/fuzz/fuzz_$target
  work=build/fuzz/corpus/$target
  mkdir -p "$work"
  common=(-rss_limit_mb=2048 -timeout=10 -max_len=65536 -artifact_prefix="build/fuzz/crash-$target-" -print_final_stats=1)
  if [ "$mode" = "--ci" ]; then
    echo "fuzz: $target: replaying tests/fuzz/corpus/$target"
    "$bin" "${common[@]}" -runs=0 "tests/fuzz/corpus/$target" >"build/fuzz/$target-replay.log" 2>&1 || { status=1; tail -30 "build/fuzz/$target-replay.log"; }
    rm -rf "$work" && mkdir -p "$work"
    "$bin" "${common[@]}" -seed=1 -runs=20000 "$work" "tests/fuzz/corpus/$target" >"build/fuzz/$target.log" 2>&1 || { status=1; tail -30 "build/fuzz/$target.log"; }
  else
    "$bin" "${common[@]}" -max_total_time="$mode" "$work" "tests/fuzz/corpus/$target" >"build/fuzz/$target.log" 2>&1 || { status=1; tail -30 "build/fuzz/$target.log"; }
  fi
  echo "fuzz: $target: $(grep -E '^stat::number_of_executed_units' "build/fuzz/$target.log" | awk '{print $2}') inputs, exit ok=$([ $status -eq 0 ] && echo yes || echo no)"
done
exit $status
