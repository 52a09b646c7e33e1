#!/bin/bash
# Regenerates the simulator's reference outputs (tests/test_simulator_reference.cc)
# with a given mubench binary: six runs, their `t` and true_* columns, every
# (rows / 100)-th row. The committed files come from the simulator before the
# speed-up of the tire evaluations (commit 6a6c795); regenerate them only for a
# deliberate change of the simulator's numbers.
#   usage: make_reference.sh MUBENCH [OUT_DIR]
set -euo pipefail
MUBENCH=$1
OUT=${2:-$(dirname "$0")}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
run() {  # name, then simulate's arguments
  local name=$1
  shift
  "$MUBENCH" simulate "$@" --out "$TMP/$name" >/dev/null
  awk -F, -v OFS=, '
    /^#/ { next }
    !header { for (i = 1; i <= NF; i++) if ($i == "t" || $i ~ /^true_/) keep[++n] = i; header = 1; rows = 0 }
    { line[++rows] = $0 }
    END {
      stride = int((rows - 1) / 100); if (stride < 1) stride = 1
      for (r = 1; r <= rows; r++) {
        if (r > 1 && (r - 2) % stride != 0 && r != rows) continue
        split(line[r], f, ",")
        out = ""
        for (k = 1; k <= n; k++) out = out (k > 1 ? "," : "") f[keep[k]]
        print out
      }
    }' "$TMP/$name.csv" >"$OUT/$name.csv"
}
run chicane_dry --scenario chicane --road dry
run circle_wet --scenario circle --road wet
run chicane_wet_tmeasy --scenario chicane --road wet --tire tmeasy_car
run dlc_dry_brush --scenario double_lane_change --road dry --tire brush
run slalom_snow_suv --scenario slalom --road snow --vehicle suv
run sine_ice_dugoff_1khz --scenario sine_steer --road ice --tire dugoff --rate 1000
