#!/usr/bin/env bash
# Out-of-tree plugins end to end: install this build into a temporary prefix,
# build examples/plugin against it with find_package(mubench CONFIG), run its
# estimator through list, estimate, a suite and the conformance tests, and
# check that every bad plugin is refused with exit 2 and one line naming it.
#   tests/plugin_test.sh BUILD_DIR SOURCE_DIR CXX_COMPILER
set -uo pipefail
build=$(cd "$1" && pwd); src=$(cd "$2" && pwd); cxx=$3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
ok() { echo "ok: $*"; }

cmake --install "$build" --prefix "$tmp/prefix" >/dev/null || { echo "FAIL: cmake --install"; exit 1; }
M=$tmp/prefix/bin/mubench
[ -x "$M" ] || { echo "FAIL: no installed mubench"; exit 1; }
for h in core/mu_estimator.h estimators/plugin.h estimators/registry.h core/build_config.h; do
  [ -f "$tmp/prefix/include/mubench/$h" ] || fail "header $h not installed"
done
# Internal headers stay out of the installed set.
for h in estimators/lm.h benchmarks/harness/runner.h datasets/simulator.h; do
  [ ! -e "$tmp/prefix/include/mubench/$h" ] || fail "internal header $h installed"
done

build_plugin() {  # build_plugin PREFIX OUT_DIR
  cmake -S "$src/examples/plugin" -B "$2" -G Ninja -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_PREFIX_PATH="$1" >"$2.log" 2>&1 &&
    cmake --build "$2" >>"$2.log" 2>&1
}
if build_plugin "$tmp/prefix" "$tmp/plugin"; then ok "examples/plugin builds against the installed prefix"
else cat "$tmp/plugin.log"; echo "FAIL: examples/plugin does not build"; exit 1; fi
P=$tmp/plugin/mubench_grid.so

# list: the plugin's estimator like a built-in one, with where it comes from.
# (grep reads a here-string: grep -q closing a pipe early would kill the writer and,
# under pipefail, fail the check; `list --json` is larger than a pipe buffer.)
out=$("$M" --plugin "$P" list); grep -q "^estimator  grid .*\[plugin $P\]" <<<"$out" && ok "list shows grid" || fail "list does not show grid"
out=$("$M" list --plugin "$P" --json); grep -q '"origin": "plugin '"$P"'"' <<<"$out" && ok "list --json gives its origin" || fail "list --json origin"
out=$(MUBENCH_PLUGIN_PATH=$tmp/plugin "$M" list); grep -q "^estimator  grid " <<<"$out" && ok "MUBENCH_PLUGIN_PATH (a folder)" || fail "MUBENCH_PLUGIN_PATH folder"
out=$("$M" list); grep -q "^estimator  grid " <<<"$out" && fail "grid listed without the plugin" || ok "no plugin, no grid"

# estimate: grid minimises the same cost as exact, so both give the same
# statuses everywhere and the same mu within grid's tolerance (1e-5).
"$M" simulate --scenario chicane --road wet,ice --concat --out "$tmp/ds" >/dev/null 2>&1 || fail "simulate"
"$M" --plugin "$P" estimate --dataset "$tmp/ds" --estimator grid --forces truth --wheel fl --out "$tmp/grid.csv" 2>/dev/null || fail "estimate grid"
"$M" estimate --dataset "$tmp/ds" --estimator exact --forces truth --wheel fl --out "$tmp/exact.csv" 2>/dev/null || fail "estimate exact"
if paste -d, "$tmp/grid.csv" "$tmp/exact.csv" | awk -F, -v n="$(head -1 "$tmp/grid.csv" | tr ',' '\n' | wc -l)" '
  NR == 1 { next }
  { rows++; if ($4 != $(n + 4)) bad++; if ($3 != "") { both++; d = $3 - $(n + 3); if (d < 0) d = -d; if (d > 1e-4) bad++ } }
  END { printf "grid vs exact: %d rows, %d converged, %d differ\n", rows, both, bad; exit !(rows > 1000 && both > 100 && bad == 0) }'
then ok "grid agrees with exact"; else fail "grid and exact differ"; fi

# A suite: the plugin's rows on the leaderboard beside the built-in ones.
cat >"$tmp/suite.yaml" <<YAML
name: plugin-check
description: the example plugin beside the solver it must agree with
datasets:
  - {label: chicane, scenario: chicane, roads: [wet, ice], mode: concat, seed: 1}
forces: [truth]
wheels: [fl]
estimators:
  - {name: exact}
  - {name: grid}
YAML
if "$M" --plugin "$P" run --suite "$tmp/suite.yaml" --out "$tmp/res" --repetitions 1 >/dev/null 2>&1; then
  # score, mae, rmse, availability of grid and exact (leaderboard.csv columns found by name).
  cols='NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }'
  g=$(awk -F, "$cols"' $3 == "grid" { print $c["score"], $c["mae"], $c["rmse"], $c["availability"] }' "$tmp/res/leaderboard.csv")
  e=$(awk -F, "$cols"' $3 == "exact" { print $c["score"], $c["mae"], $c["rmse"], $c["availability"] }' "$tmp/res/leaderboard.csv")
  [ -n "$g" ] && awk -v g="$g" -v e="$e" 'BEGIN { split(g, a, " "); split(e, b, " ");
    for (i = 1; i <= 4; i++) { d = a[i] - b[i]; if (d < 0) d = -d; if (d > 1e-3) exit 1 } }' &&
    ok "suite: grid on the leaderboard, accuracy as exact's ($g)" || fail "suite leaderboard: grid '$g' exact '$e'"
  grep -q "grid" "$tmp/res/leaderboard.md" || fail "leaderboard.md lacks grid"
else
  fail "suite with the plugin"
fi

# The conformance suite reads MUBENCH_PLUGIN_PATH.
tests_bin=$build/tests/mubench_tests
if [ -x "$tests_bin" ]; then
  out=$(MUBENCH_PLUGIN_PATH=$P "$tests_bin" --gtest_filter='Registered/Conformance.*/grid:Registry.*' 2>&1)
  if [ $? -eq 0 ] && grep -q "OK \] Registered/Conformance.RecoversMuFromExcitedDugoffData/grid" <<<"$out"; then
    ok "conformance suite passes on grid ($(echo "$out" | grep -c 'OK \]') tests)"
  else
    echo "$out" | tail -20; fail "conformance on grid"
  fi
fi

# Refusals: exit 2, one stderr line that names the file.
refused() {  # refused WHAT PATTERN ARGS...
  local what=$1 pattern=$2; shift 2
  "$@" >"$tmp/out" 2>"$tmp/err"; local rc=$?
  if [ $rc -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q -- "$pattern" "$tmp/err"; then ok "$what: $(cat "$tmp/err")"
  else fail "$what: rc $rc, stderr: $(cat "$tmp/err")"; fi
}
refused "missing file" "plugin '$tmp/none.so': no such file" "$M" --plugin "$tmp/none.so" list
echo "not a library" >"$tmp/text.so"
refused "not a shared library" "plugin '$tmp/text.so' is not a shared library for this machine: not an ELF file" "$M" --plugin "$tmp/text.so" list
# A truncated copy of a real plugin: refused before dlopen, which would map
# pages past the file's end (SIGBUS).
size=$(stat -c %s "$P")
for bytes in 1000 20000 100000 $((size - 1)); do
  [ "$bytes" -lt "$size" ] || continue
  head -c "$bytes" "$P" >"$tmp/cut.so"
  refused "the first $bytes bytes of a plugin" "plugin '$tmp/cut.so' is not a shared library for this machine: truncated" "$M" --plugin "$tmp/cut.so" list
done
# An object for another machine (e_machine patched) and a static object (ET_REL).
cp "$P" "$tmp/arm.so" && printf '\xb7\x00' | dd of="$tmp/arm.so" bs=1 seek=18 conv=notrunc status=none
refused "a plugin for another machine" "built for another machine" "$M" --plugin "$tmp/arm.so" list
printf 'int x;\n' >"$tmp/rel.cc" && "$cxx" -c -fPIC "$tmp/rel.cc" -o "$tmp/rel.so"
refused "an object file, not a shared library" "not a shared object" "$M" --plugin "$tmp/rel.so" list
# An entry symbol that is data, not a function: refused, not called.
printf 'extern "C" { extern const int mubench_plugin_v1_entry; const int mubench_plugin_v1_entry = 7; }\n' >"$tmp/data.cc"
"$cxx" -shared -fPIC "$tmp/data.cc" -o "$tmp/data.so"
refused "an entry symbol that is data" "its mubench_plugin_v1_entry is not a function" "$M" --plugin "$tmp/data.so" list
libm=$(ldd "$M" | awk '/libm\.so/ { print $3; exit }')
[ -n "$libm" ] && refused "a library that is no plugin" "is not a mubench plugin" "$M" --plugin "$libm" list
cp "$P" "$tmp/copy.so"
refused "a name registered twice" "registers estimator 'grid', a name already taken (by plugin $P)" \
  "$M" --plugin "$P" --plugin "$tmp/copy.so" list
refused "MUBENCH_PLUGIN_PATH entry that does not exist" "MUBENCH_PLUGIN_PATH: '$tmp/nowhere'" \
  env MUBENCH_PLUGIN_PATH="$tmp/nowhere" "$M" list
# Built against another version, or another build flavour: the same plugin
# source against a copy of the prefix whose build_config.h says so.
for change in 's/MUBENCH_VERSION "[^"]*"/MUBENCH_VERSION "0.0.1"/' 's/MUBENCH_BUILD_FLAVOUR "[^"]*"/MUBENCH_BUILD_FLAVOUR "other"/'; do
  rm -rf "$tmp/other" "$tmp/other-plugin"
  cp -a "$tmp/prefix" "$tmp/other"
  sed -i "$change" "$tmp/other/include/mubench/core/build_config.h"
  if build_plugin "$tmp/other" "$tmp/other-plugin"; then
    refused "built against another mubench ($change)" "was built against 'mubench " "$M" --plugin "$tmp/other-plugin/mubench_grid.so" list
  else
    cat "$tmp/other-plugin.log"; fail "plugin against the changed prefix does not build"
  fi
done
"$M" --plugin "$P" estimate --dataset "$tmp/ds" --estimator grid --forces truth --set grid_step=0 --out - >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] && grep -q "grid" "$tmp/err" && ok "a bad plugin option: $(cat "$tmp/err")" || fail "bad plugin option: $(cat "$tmp/err")"

echo "plugin_test: $fails failure(s)"
[ $fails -eq 0 ]
