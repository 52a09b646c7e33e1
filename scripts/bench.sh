#!/usr/bin/env bash
# Runs every Google Benchmark program and writes its output as JSON, usable
# with Google Benchmark's compare.py, into OUT/NAME.json (default out/bench).
#   scripts/bench.sh [OUT]            the portable Release build (build/release)
#   scripts/bench.sh --native [OUT]   the -march=native build (build/native), apart
# Extra Google Benchmark flags go in BENCH_FLAGS, e.g.
#   BENCH_FLAGS="--benchmark_repetitions=5 --benchmark_report_aggregates_only=true"
set -euo pipefail
cd "$(dirname "$0")/.."
preset=release
if [ "${1:-}" = "--native" ]; then
  preset=native
  shift
fi
out=${1:-out/bench}
[ "$preset" = native ] && out=${1:-out/bench-native}
mkdir -p "$out"
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset"
for b in build/"$preset"/benchmarks/bench_*; do
  [ -x "$b" ] || continue
  name=$(basename "$b")
  # shellcheck disable=SC2086
  "$b" --benchmark_out="$out/$name.json" --benchmark_out_format=json ${BENCH_FLAGS:-}
done
echo "wrote $out/*.json ($preset build)"
