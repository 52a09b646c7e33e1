#!/usr/bin/env bash
# Quick start, part 2: build and run every test, in the Release build (GCC) and in
# the AddressSanitizer + UndefinedBehaviorSanitizer build (clang); replay the fuzz
# corpora and a fixed fuzz run per target (libFuzzer, from the same clang build);
# then the `quick` suite and the regression gate against the committed baseline,
# the `roads` suite, and the cluster recipes.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$SECONDS
phase() { echo "test.sh: [$((SECONDS - start)) s] $*"; }
scripts/install-deps.sh
for preset in release asan; do
  phase "build $preset"
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset"
  phase "ctest $preset"
  ctest --preset "$preset"
done
phase "fuzz"
scripts/fuzz.sh --ci --preset asan   # the asan build holds the fuzz targets
phase "quick suite and gate"
# --force: a build folder of a mubench older than the results marker is replaced too.
# A second run is the rerun: a timing regression counts only if it shows in both (a busy
# moment on a shared machine does not reproduce; a real slowdown does).
build/release/mubench run --suite quick --jobs "$(nproc)" --out build/release/quick --force >/dev/null
build/release/mubench run --suite quick --jobs "$(nproc)" --out build/release/quick-rerun --force >/dev/null
build/release/mubench gate --baseline results/baseline.json --current build/release/quick/results.json \
  --rerun build/release/quick-rerun/results.json
phase "gate under load"
# The timing gate on a busy machine, once, as a smoke test of the script (its
# verdicts are printed, not enforced: docs/metrics.md, "Timing").
scripts/gate-under-load.sh --tries 1 --out build/release/gate-under-load
phase "roads suite"
# The road-change suite end to end (one repetition: its timings are not gated).
build/release/mubench run --suite roads --jobs "$(nproc)" --repetitions 1 --out build/release/roads --force >/dev/null
phase "cluster recipes"
# The cluster recipes of docs/metrics.md for real: a one-node Slurm job array and GNU
# parallel, each merged and compared with a single-machine run (exit 77: skipped here).
scripts/slurm-smoke.sh build/release/mubench || [ $? -eq 77 ]
scripts/parallel-smoke.sh build/release/mubench || [ $? -eq 77 ]
phase "done"
