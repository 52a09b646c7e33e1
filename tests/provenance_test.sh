#!/usr/bin/env bash
# Provenance from the build (core/provenance.h, cmake/provenance.cmake): the
# script that writes the header, on a throwaway git repository (a commit, a
# changed tree, a new commit, no change, no repository); the built mubench's
# --version and results.json against the source tree's HEAD; history add's
# refusal of a run without its commit; history check over two commits of a
# throwaway repository with a planted step.
#   provenance_test.sh MUBENCH SOURCE_DIR
set -euo pipefail
MUBENCH=$1 SRC=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
gen() {  # gen DIR: the header for source folder DIR, printed
  cmake -DSOURCE_DIR="$1" -DOUTPUT="$TMP/p.h" -DBUILD_TYPE=Release -DFLAVOUR=portable "-DCOMPILER=GNU 12" "-DFLAGS=-O3  -Wall" \
    -P "$SRC/cmake/provenance.cmake"
  cat "$TMP/p.h"
}
commit_of() { sed -n 's/^#define MUBENCH_PROVENANCE_COMMIT "\(.*\)"$/\1/p' "$TMP/p.h"; }

# The generator on a repository of its own.
repo="$TMP/repo"
mkdir -p "$repo" && git -C "$repo" init -q && git -C "$repo" config user.email t@t && git -C "$repo" config user.name t
echo a >"$repo/f" && git -C "$repo" add f && git -C "$repo" commit -qm one
one=$(git -C "$repo" rev-parse --short=12 HEAD)
gen "$repo" >/dev/null
[ "$(commit_of)" = "$one" ] || fail "clean tree: expected commit $one, header says '$(commit_of)'"
grep -q '#define MUBENCH_PROVENANCE_FLAGS "-O3 -Wall"' "$TMP/p.h" || fail "flags not recorded: $(cat "$TMP/p.h")"
grep -q "MUBENCH_PROVENANCE_COMMIT_DATE \"$(git -C "$repo" log -1 --format=%cI)\"" "$TMP/p.h" || fail "commit date not recorded"
# Nothing changed: the header is not rewritten (so nothing rebuilds).
touch -d '2001-01-01' "$TMP/p.h"
gen "$repo" >/dev/null
[ "$(stat -c %Y "$TMP/p.h")" = "$(date -d '2001-01-01' +%s)" ] || fail "an unchanged tree rewrote the header"
# A changed tracked file, then an untracked one: -dirty.
echo b >"$repo/f"
gen "$repo" >/dev/null
[ "$(commit_of)" = "$one-dirty" ] || fail "changed file: expected $one-dirty, header says '$(commit_of)'"
git -C "$repo" checkout -q f && echo new >"$repo/g"
gen "$repo" >/dev/null
[ "$(commit_of)" = "$one-dirty" ] || fail "untracked file: expected $one-dirty, header says '$(commit_of)'"
# A new commit: the next build names it.
git -C "$repo" add g && git -C "$repo" commit -qm two
two=$(git -C "$repo" rev-parse --short=12 HEAD)
gen "$repo" >/dev/null
[ "$(commit_of)" = "$two" ] && [ "$two" != "$one" ] || fail "after a new commit: expected $two, header says '$(commit_of)'"
# Not a repository, and a source folder inside some other repository: unknown.
mkdir -p "$TMP/plain" "$repo/sub"
gen "$TMP/plain" >/dev/null
[ "$(commit_of)" = "unknown" ] || fail "outside git: expected unknown, header says '$(commit_of)'"
gen "$repo/sub" >/dev/null
[ "$(commit_of)" = "unknown" ] || fail "a folder inside another repository: expected unknown, header says '$(commit_of)'"
# Quotes and backslashes in a value stay one C string.
cmake -DSOURCE_DIR="$TMP/plain" -DOUTPUT="$TMP/q.h" -DBUILD_TYPE=Release -DFLAVOUR=portable '-DCOMPILER=a"b\c' -DFLAGS= \
  -P "$SRC/cmake/provenance.cmake"
grep -qF '#define MUBENCH_PROVENANCE_COMPILER "a\"b\\c"' "$TMP/q.h" || fail "quote not escaped: $(grep COMPILER "$TMP/q.h")"

# The built mubench names the commit it was built from.
version=$("$MUBENCH" --version)
echo "$version" | grep -q '^mubench [0-9][0-9.]* (commit ' || fail "--version: '$version'"
built=$(echo "$version" | sed -n 's/^mubench [^ ]* (commit \([^,;]*\)[,;].*/\1/p')
if git -C "$SRC" rev-parse --show-toplevel >/dev/null 2>&1 &&
   [ "$(realpath "$(git -C "$SRC" rev-parse --show-toplevel)")" = "$(realpath "$SRC")" ]; then
  head=$(git -C "$SRC" rev-parse --short=12 HEAD)
  [ "${built%-dirty}" = "$head" ] || fail "--version names commit '$built', the source tree is at $head (rebuild after a commit?)"
else
  [ "$built" = unknown ] || fail "--version names '$built' outside a git checkout"
fi
echo "$version" | grep -Eq '; (Release|Debug|RelWithDebInfo|MinSizeRel), (portable|native|asan\+ubsan); ' || fail "--version lacks build type and flavour: $version"
cat >"$TMP/suite.yaml" <<'YAML'
name: prov
description: provenance test
datasets:
  - {label: c, scenario: circle, roads: [snow], mode: single, seed: 1, params: {duration_s: 6}}
estimators:
  - {name: rls}
forces: [truth]
wheels: [fl]
YAML
"$MUBENCH" run --suite "$TMP/suite.yaml" --repetitions 1 --out "$TMP/run" >/dev/null 2>&1 || fail "run failed"
grep -q "\"git_commit\": \"$built\"" "$TMP/run/results.json" || fail "results.json does not name commit $built"
grep -q '"build_type": "[A-Za-z]' "$TMP/run/results.json" || fail "results.json has no build type"
grep -q '"build_flavour": "' "$TMP/run/results.json" || fail "results.json has no build flavour"
grep -q '"compiler_flags": "' "$TMP/run/results.json" || fail "results.json has no compiler flags"

# history add: a run without its commit is refused, unless given one; the
# default database's folder is created.
sed 's#"git_commit": "[^"]*"#"git_commit": "unknown"#' "$TMP/run/results.json" >"$TMP/unknown.json"
set +e
err=$(cd "$TMP" && "$MUBENCH" history add unknown.json 2>&1 >/dev/null); rc=$?
set -e
[ "$rc" = 2 ] || fail "history add of an unknown commit: exit $rc, expected 2 ($err)"
echo "$err" | grep -q "unknown.json: provenance.git_commit is 'unknown'" || fail "history add's error does not name the file and key: $err"
[ ! -e "$TMP/results/history.sqlite" ] || fail "a refused run created the database"
(cd "$TMP" && "$MUBENCH" history add unknown.json --commit "$one") >/dev/null || fail "history add --commit failed"
[ -f "$TMP/results/history.sqlite" ] || fail "history add did not create results/history.sqlite"
set +e
err=$("$MUBENCH" history add "$TMP/unknown.json" --db "$TMP/x.sqlite" --commit 'zz; rm' 2>&1 >/dev/null); rc=$?
set -e
[ "$rc" = 2 ] && echo "$err" | grep -q -- "--commit: expected a commit hash" || fail "a bad --commit: exit $rc ($err)"
out=$(cd "$TMP" && "$MUBENCH" history check)
echo "$out" | grep -q "0 commit pairs compared" || fail "history check of one commit: $out"
echo "$out" | grep -q "nothing compared" || fail "history check of one commit does not say nothing was compared: $out"

# Two commits of the throwaway repository, the second with every score down
# to 1: the step is found, between those commits, in their git order.
sed -e "s#\"git_commit\": \"[^\"]*\"#\"git_commit\": \"$one\"#" "$TMP/run/results.json" >"$TMP/c1.json"
sed -e "s#\"git_commit\": \"[^\"]*\"#\"git_commit\": \"$two\"#" -e 's#"score": [0-9][0-9.e+-]*#"score": 1.0#g' "$TMP/run/results.json" >"$TMP/c2.json"
"$MUBENCH" history add "$TMP/c1.json" --db "$TMP/h.sqlite" >/dev/null
"$MUBENCH" history add "$TMP/c2.json" --db "$TMP/h.sqlite" >/dev/null
set +e
out=$(cd "$repo" && "$MUBENCH" history check --db "$TMP/h.sqlite"); rc=$?
set -e
[ "$rc" = 1 ] || fail "history check over two commits with a planted step: exit $rc, expected 1: $out"
echo "$out" | grep -q "$one .. $two" || fail "the step is not reported between $one and $two: $out"
echo "$out" | grep -q "2 runs of 2 commits, [0-9]* series, 1 commit pairs compared" || fail "history check does not count the commit pair: $out"
echo "provenance: ok (commit $built)"
