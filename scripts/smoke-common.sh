# Shared by scripts/slurm-smoke.sh and scripts/parallel-smoke.sh (sourced, not run):
# installing Debian packages, the single-machine reference run, and the comparison of a
# merged run with it on every non-timing metric. Exit 77 means "skipped" (the
# environment cannot run the check), anything else non-zero a failure.

SMOKE_SKIP=77

smoke_log() { echo "$SMOKE_NAME: $*" >&2; }
smoke_skip() { smoke_log "SKIP: $*"; exit "$SMOKE_SKIP"; }
smoke_fail() { smoke_log "FAIL: $*"; exit 1; }

# smoke_args [MUBENCH [SUITE]]: sets MB (the binary, absolute; default
# build/release/mubench) and SUITE (default quick; a suite file made absolute).
smoke_args() {
  MB=$(realpath "${1:-build/release/mubench}") || smoke_fail "no mubench binary '${1:-build/release/mubench}'"
  SUITE=${2:-quick}
  [ -x "$MB" ] || smoke_fail "$MB is not an executable"
  if [[ "$SUITE" == */* || "$SUITE" == *.yaml ]]; then SUITE=$(realpath "$SUITE"); fi
}

# smoke_install PKG...: apt-get install the packages that are not installed yet.
smoke_install() {
  local missing=() p
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  command -v apt-get >/dev/null || smoke_skip "no apt-get to install ${missing[*]}"
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null && sudo -n true 2>/dev/null || smoke_skip "not root (and no sudo) to install ${missing[*]}"
    sudo="sudo -n"
  fi
  smoke_log "installing ${missing[*]}"
  $sudo apt-get update -qq || smoke_skip "apt-get update failed"
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null ||
    smoke_skip "apt-get install ${missing[*]} failed"
}

# smoke_accuracy RESULTS.json: the results without what is timing (per-job timing
# fields: every key ending in _ns or _ns_per_sample, and the raw timings) or
# provenance (host, date, shard), jobs in a fixed order; jq -S sorts the keys. The
# fields dropped are those the harness test drops (tests/test_harness.cc, Accuracy).
smoke_accuracy() {
  jq -S '
    def strip: with_entries(select(.key | test("_ns$|_ns_per_sample$") | not)) | del(.timing);
    {schema, score_version, suite, suite_description, datasets,
     jobs: (.jobs | map(strip) | sort_by(.dataset, .force, .estimator, .wheel))}' "$1"
}

# smoke_compare SINGLE.json MERGED.json WORKDIR: fails unless every job's non-timing
# metrics are identical (and both have the same jobs).
smoke_compare() {
  local single="$1" merged="$2" work="$3" n
  smoke_accuracy "$single" >"$work/single.acc.json" || smoke_fail "cannot read $single"
  smoke_accuracy "$merged" >"$work/merged.acc.json" || smoke_fail "cannot read $merged"
  n=$(jq '.jobs | length' "$work/single.acc.json")
  [ "$n" -gt 0 ] || smoke_fail "the single-machine run has no jobs"
  if ! cmp -s "$work/single.acc.json" "$work/merged.acc.json"; then
    smoke_log "merged ($(jq '.jobs | length' "$work/merged.acc.json") jobs) and single-machine ($n jobs) results differ:"
    diff "$work/single.acc.json" "$work/merged.acc.json" | head -40 >&2
    smoke_fail "the merged shards are not the single-machine run"
  fi
  [ "$(jq -r '.provenance.shard' "$merged")" = merged ] || smoke_fail "$merged: provenance.shard is not 'merged'"
  smoke_log "merged results equal the single-machine run: $n jobs, every non-timing metric identical"
}

# smoke_single MUBENCH SUITE OUT: the reference run on this machine.
smoke_single() {
  "$1" run --suite "$2" --jobs "$(nproc)" --out "$3" >/dev/null 2>"$3.log" ||
    { cat "$3.log" >&2; smoke_fail "the single-machine run failed"; }
}
