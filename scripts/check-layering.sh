#!/usr/bin/env bash
# The layers follow the data flow (DESIGN.md), and an include may only point
# down it:
#   core        -> core
#   datasets    -> core, datasets
#   observers   -> core, observers                  (estimators/observers/)
#   estimators  -> core, observers, estimators
#   harness     -> core, datasets, observers, estimators, harness (benchmarks/harness/)
#   cli         -> everything above, cli
# The installed public headers (MUBENCH_PUBLIC_HEADERS in CMakeLists.txt) may
# include only each other. Exit 1 listing every include against the flow.
#   scripts/check-layering.sh [SOURCE_DIR]
#   scripts/check-layering.sh --self-test     (the check fails on a planted violation)
set -euo pipefail
if [ "${1:-}" = "--self-test" ]; then
  src=$(cd "$(dirname "$0")/.." && pwd)
  tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
  cp -r "$src/core" "$src/datasets" "$src/estimators" "$src/cli" "$src/CMakeLists.txt" "$tmp/"
  mkdir -p "$tmp/benchmarks" && cp -r "$src/benchmarks/harness" "$tmp/benchmarks/"
  "$0" "$tmp" >/dev/null || { echo "self-test: the clean tree fails"; exit 1; }
  for plant in "core/dugoff.cc:benchmarks/harness/runner.h" "estimators/lm.cc:datasets/simulator.h" \
               "estimators/observers/ekf.cc:estimators/lm.h" "datasets/road.cc:estimators/observers/ekf.h" \
               "estimators/registry.h:estimators/lm.h"; do
    rm -rf "$tmp/t" && mkdir "$tmp/t" && cp -r "$tmp"/core "$tmp"/datasets "$tmp"/estimators "$tmp"/cli "$tmp"/benchmarks "$tmp"/CMakeLists.txt "$tmp/t/"
    file=${plant%%:*}; inc=${plant#*:}
    sed -i "0,/^#include \"/s||#include \"$inc\"\n&|" "$tmp/t/$file"
    if out=$("$0" "$tmp/t" 2>&1); then echo "self-test: '$inc' in $file not caught"; exit 1; fi
    grep -q "$file.*$inc" <<<"$out" || { echo "self-test: wrong report for $plant: $out"; exit 1; }
  done
  echo "check-layering self-test: 5 planted violations caught, the clean tree passes"
  exit 0
fi
root=$(cd "${1:-$(dirname "$0")/..}" && pwd)
cd "$root"
# file:include pairs, judged in one awk pass.
bad=0
report=$(find core datasets estimators benchmarks/harness cli \( -name '*.h' -o -name '*.cc' \) -print0 | sort -z |
  xargs -0 grep -H '^[[:space:]]*#[[:space:]]*include[[:space:]]*"' | awk '
  function layer(p) {
    if (p ~ /^core\//) return "core"; if (p ~ /^datasets\//) return "datasets"
    if (p ~ /^estimators\/observers\//) return "observers"; if (p ~ /^estimators\//) return "estimators"
    if (p ~ /^benchmarks\/harness\//) return "harness"; if (p ~ /^cli\//) return "cli"; return "other" }
  BEGIN {
    split("core:core datasets:core datasets:datasets observers:core observers:observers estimators:core " \
          "estimators:observers estimators:estimators harness:core harness:datasets harness:observers " \
          "harness:estimators harness:harness cli:core cli:datasets cli:observers cli:estimators cli:harness cli:cli", ok, " ")
    for (i in ok) allow[ok[i]] = 1 }
  { file = substr($0, 1, index($0, ":") - 1); inc = $0; sub(/^[^"]*"/, "", inc); sub(/".*/, "", inc)
    n++; from = layer(file); to = layer(inc)
    if (!((from ":" to) in allow)) { printf "layering: %s (%s) includes \"%s\" (%s), against the data flow\n", file, from, inc, to; bad++ } }
  END { printf "%d %d\n", n, bad }')
summary=$(tail -1 <<<"$report"); checked=${summary% *}; bad=${summary#* }
sed '$d' <<<"$report"
# The public headers include only public headers.
public=$(sed -n '/^set(MUBENCH_PUBLIC_HEADERS/,/)/p' CMakeLists.txt | tr ' ()' '\n\n\n' | grep '\.h$' || true)
[ -n "$public" ] || { echo "layering: no MUBENCH_PUBLIC_HEADERS list in CMakeLists.txt"; exit 1; }
for h in $public; do
  [ -f "$h" ] || { echo "layering: public header $h does not exist"; bad=$((bad + 1)); continue; }
  while IFS= read -r inc; do
    [ -n "$inc" ] || continue
    [ "$inc" = core/build_config.h ] && continue  # generated, installed beside them
    if ! grep -qx "$inc" <<<"$public"; then
      echo "layering: public header $h includes \"$inc\", which is not installed"
      bad=$((bad + 1))
    fi
  done < <(sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*"\([^"]*\)".*/\1/p' "$h")
done
if [ $bad -gt 0 ]; then echo "layering: $bad include(s) against the flow"; exit 1; fi
echo "layering: $checked includes checked, all along the data flow; $(wc -w <<<"$public") public headers closed"
