#!/usr/bin/env bash
# Regenerates the committed results: the paper, quick, tires, roads and families leaderboards under
# results/ and the CI gate's baseline (results/baseline.json, from the quick
# suite). Run after a deliberate change of accuracy, and commit the diff.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset release >/dev/null
cmake --build --preset release
build/release/mubench run --suite paper --jobs 2 --out results/paper >/dev/null
build/release/mubench run --suite quick --jobs 2 --out results/quick >/dev/null
build/release/mubench run --suite tires --jobs 2 --out results/tires >/dev/null
build/release/mubench run --suite roads --jobs 2 --out results/roads >/dev/null
build/release/mubench run --suite families --jobs 2 --out results/families >/dev/null
build/release/mubench gate --update-baseline --baseline results/baseline.json --current results/quick/results.json
echo "updated results/paper, results/quick, results/tires, results/roads, results/families and results/baseline.json"
