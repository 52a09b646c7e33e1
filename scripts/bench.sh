#!/usr/bin/env bash
# Runs every Google Benchmark program (Release) and writes its output as JSON,
# usable with Google Benchmark's compare.py, into ${1:-out/bench}/NAME.json.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/bench}
mkdir -p "$out"
cmake --preset release >/dev/null
cmake --build --preset release
for b in build/release/benchmarks/bench_*; do
  [ -x "$b" ] || continue
  name=$(basename "$b")
  "$b" --benchmark_out="$out/$name.json" --benchmark_out_format=json
done
echo "wrote $out/*.json"
