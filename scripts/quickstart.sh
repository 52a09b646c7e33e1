#!/usr/bin/env bash
# Quick start, part 1: install what is missing, build (Release), run the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release
out=${MUBENCH_OUT:-out/paper}
mkdir -p "$out"
# The seed paper's data: the 60 km/h chicane on dry, wet, snowy and icy roads.
for road in dry wet snow ice; do
  build/release/mubench simulate --scenario chicane --road "$road" --out "$out/chicane-$road"
  build/release/mubench inspect --dataset "$out/chicane-$road"
  echo
done
