#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz (clang, ASan + UBSan) and runs them.
#   scripts/fuzz.sh [SECONDS]   each target for SECONDS (default 600) from its corpus;
#                               new inputs go to build/PRESET/corpus/TARGET, crashers to build/PRESET/crash-TARGET-*
#   scripts/fuzz.sh --ci        replay every committed corpus, then a fixed number of inputs
#                               per target with a fixed seed (deterministic; what CI runs)
#   ... --preset asan           use another preset's build (the asan preset builds the fuzz
#                               targets too, so CI compiles the library once for both)
# A crasher found is kept as a regression input: copy it into tests/fuzz/corpus/TARGET.
set -euo pipefail
cd "$(dirname "$0")/.."
mode=600
preset=fuzz
while [ $# -gt 0 ]; do
  case $1 in
    --preset) preset=$2; shift 2 ;;
    *) mode=$1; shift ;;
  esac
done
cmake --preset "$preset" >/dev/null
# Only the fuzz targets (and the library they link): not the command line or the tests.
cmake --build --preset "$preset" --target fuzz_dataset fuzz_suite fuzz_scenario fuzz_results fuzz_merge fuzz_import_map fuzz_elf
status=0
for target in dataset suite scenario results merge import_map elf; do
  bin=build/$preset/tests/fuzz/fuzz_$target
  work=build/$preset/corpus/$target
  mkdir -p "$work"
  common=(-rss_limit_mb=2048 -timeout=10 -max_len=65536 -artifact_prefix="build/$preset/crash-$target-" -print_final_stats=1)
  if [ "$mode" = "--ci" ]; then
    echo "fuzz: $target: replaying tests/fuzz/corpus/$target"
    "$bin" "${common[@]}" -runs=0 "tests/fuzz/corpus/$target" >"build/$preset/$target-replay.log" 2>&1 || { status=1; tail -30 "build/$preset/$target-replay.log"; }
    rm -rf "$work" && mkdir -p "$work"
    "$bin" "${common[@]}" -seed=1 -runs=20000 "$work" "tests/fuzz/corpus/$target" >"build/$preset/$target.log" 2>&1 || { status=1; tail -30 "build/$preset/$target.log"; }
  else
    "$bin" "${common[@]}" -max_total_time="$mode" "$work" "tests/fuzz/corpus/$target" >"build/$preset/$target.log" 2>&1 || { status=1; tail -30 "build/$preset/$target.log"; }
  fi
  echo "fuzz: $target: $(grep -E '^stat::number_of_executed_units' "build/$preset/$target.log" | awk '{print $2}') inputs, exit ok=$([ $status -eq 0 ] && echo yes || echo no)"
done
exit $status
