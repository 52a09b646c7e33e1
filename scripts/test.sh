#!/usr/bin/env bash
# Quick start, part 2: build and run every test, in the Release build and in the
# AddressSanitizer + UndefinedBehaviorSanitizer build; replay the fuzz corpora
# and a fixed fuzz run per target (clang, libFuzzer); then the `quick` suite and
# the regression gate against the committed baseline.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
for preset in release asan; do
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset"
  ctest --preset "$preset"
done
scripts/fuzz.sh --ci
# --force: a build folder of a mubench older than the results marker is replaced too.
build/release/mubench run --suite quick --jobs "$(nproc)" --out build/release/quick --force >/dev/null
build/release/mubench gate --baseline results/baseline.json --current build/release/quick/results.json
# The road-change suite end to end (one repetition: its timings are not gated).
build/release/mubench run --suite roads --jobs "$(nproc)" --repetitions 1 --out build/release/roads --force >/dev/null
