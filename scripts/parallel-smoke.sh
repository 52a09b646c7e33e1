#!/usr/bin/env bash
# Runs the GNU parallel recipe of docs/metrics.md ("Beyond one machine") for real: the
# suite in 4 shards, 2 at a time, merged, and the merged results compared with a
# single-machine run on every non-timing metric.
#
#   scripts/parallel-smoke.sh [MUBENCH [SUITE]]     # default build/release/mubench, quick
#
# Installs Debian's parallel (and jq) when missing (root, or sudo). Exit 0: equal;
# 1: a failure; 77: skipped, with the reason. MUBENCH_SMOKE_KEEP=1 keeps the
# temporary folder.
set -euo pipefail
SMOKE_NAME=parallel-smoke
. "$(dirname "$0")/smoke-common.sh"

smoke_args "$@"  # MB, SUITE
start=$SECONDS

smoke_install parallel jq
command -v parallel >/dev/null || smoke_skip "parallel not found after installing it"
grep -q 'GNU parallel' <<<"$(parallel --version 2>/dev/null)" || smoke_skip "'parallel' is not GNU parallel (moreutils?)"

T=$(mktemp -d /tmp/mubench-parallel.XXXXXX)
cleanup() {
  local rc=$?
  if [ "${MUBENCH_SMOKE_KEEP:-0}" = 1 ]; then smoke_log "kept $T"; else rm -rf "$T"; fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM
cd "$T"

# The recipe of docs/metrics.md, with 4 shards. Its exit status is the number of
# shards that failed.
rc=0
seq 0 3 | parallel -j 2 "$MB" run --suite "$SUITE" --jobs 1 --shard {}/4 --out runs/quick-{} '>' /dev/null 2>"$T/parallel.log" || rc=$?
[ "$rc" -eq 0 ] || { cat "$T/parallel.log" >&2; smoke_fail "parallel exited $rc (the number of shards that failed)"; }
"$MB" merge runs/quick-* --out merged >/dev/null 2>>"$T/parallel.log" ||
  { cat "$T/parallel.log" >&2; smoke_fail "mubench merge failed"; }
smoke_log "4 shards run by GNU parallel and merged after $((SECONDS - start)) s"

smoke_single "$MB" "$SUITE" "$T/single"
smoke_compare "$T/single/results.json" "$T/merged/results.json" "$T"
smoke_log "PASS in $((SECONDS - start)) s"
