#!/usr/bin/env bash
# Quick start, part 1: install what is missing, build (Release), run the main
# job: the `paper` suite (the seed's protocol), leaderboard printed.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset release >/dev/null
# Only what the main job needs: the mubench command and its libraries (the
# tests and benchmarks are built by scripts/test.sh).
cmake --build --preset release --target mubench
# The default folder is mubench's own (--force also replaces one written before
# results folders carried their marker); a folder of your choosing is protected.
if [ -z "${MUBENCH_OUT:-}" ]; then
  build/release/mubench run --suite paper --jobs "$(nproc)" --out out/paper --force
else
  build/release/mubench run --suite paper --jobs "$(nproc)" --out "$MUBENCH_OUT"
fi
