#!/usr/bin/env bash
# The dashboard in a real browser (docs/history.md): headless Chromium renders
# `mubench report --html` of the committed paper run, with hostile labels
# injected, and the DOM is checked: every estimator shown, one leaderboard row
# per job, plots as svg elements, filter controls present and working, and no
# label turned into a script element; then a screenshot must be a real image.
# Installs Debian's chromium with apt-get when missing (as root); exits 77
# (CTest: skipped) with the reason when it cannot.
#   tests/html_dashboard_test.sh MUBENCH SOURCE_DIR [SCREENSHOT.png]
set -u
MUBENCH=$(realpath "$1")
SRC=$(realpath "$2")
SHOT=${3:-}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fails=0
passes=0
check() {  # check DESCRIPTION CONDITION...
  local what=$1; shift
  if "$@"; then passes=$((passes + 1)); else echo "FAIL: $what"; fails=$((fails + 1)); fi
}
now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }

CHROMIUM=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$CHROMIUM" ]; then
  if [ "$(id -u)" -ne 0 ] || ! command -v apt-get >/dev/null; then
    echo "SKIP: chromium is not installed and this is not root with apt-get to install it"; exit 77
  fi
  t0=$(now)
  if ! { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends chromium; } >"$TMP/apt.log" 2>&1; then
    echo "SKIP: apt-get install chromium failed:"; tail -3 "$TMP/apt.log"; exit 77
  fi
  echo "installed chromium in $(elapsed "$t0") s"
  CHROMIUM=$(command -v chromium || true)
  [ -n "$CHROMIUM" ] || { echo "SKIP: chromium installed but not on PATH"; exit 77; }
fi
"$CHROMIUM" --version

# The paper run with hostile labels, twice in a history (two commits) for trends.
mkdir -p "$TMP/run" "$TMP/run2"
sed -e 's#"estimator": "rls"#"estimator": "<script>alert(1)</script>"#' \
    -e "s#\"estimator\": \"gradient_descent\"#\"estimator\": \"a,b \\\\\"q'\\\\\" \& ../x\"#" \
    "$SRC/results/paper/results.json" >"$TMP/run/results.json"
sed 's#"git_commit": "[^"]*"#"git_commit": "000000000001"#' "$TMP/run/results.json" >"$TMP/run2/results.json"
"$MUBENCH" history add "$TMP/run2/results.json" --db "$TMP/h.sqlite" >/dev/null || { echo "FAIL: history add"; exit 1; }
"$MUBENCH" history add "$TMP/run/results.json" --db "$TMP/h.sqlite" --commit 000000000000 >/dev/null || { echo "FAIL: history add"; exit 1; }
"$MUBENCH" report --html "$TMP/dash" --results "$TMP/run" --db "$TMP/h.sqlite" 2>&1 | tee "$TMP/report.log"
[ "${PIPESTATUS[0]}" -eq 0 ] || { echo "FAIL: report --html"; exit 1; }
echo "index.html: $(wc -c <"$TMP/dash/index.html") bytes"
jobs=$(grep -c '"wheel": ' "$TMP/run/results.json")

# Chromium's profile and crash folders in the temporary folder (HOME may be read-only).
export HOME="$TMP/home"
mkdir -p "$HOME"
flags=(--headless --no-sandbox --disable-gpu --no-first-run --user-data-dir="$TMP/profile")
t0=$(now)
timeout 120 "$CHROMIUM" "${flags[@]}" --dump-dom "file://$TMP/dash/index.html" >"$TMP/dom.html" 2>"$TMP/chromium.log"
echo "chromium --dump-dom: $(elapsed "$t0") s"
DOM="$TMP/dom.html"
check "the DOM was dumped" test -s "$DOM"
for est in lm lm-seed lm_joint exact ceres_lm nlopt imm ukf_mu ekf_mu; do
  check "estimator $est in the page" grep -q "<td>$est</td>" "$DOM"
done
check "the injected label is shown as text" grep -q '<td>&lt;script&gt;alert(1)&lt;/script&gt;</td>' "$DOM"
check "the label with quotes, comma and & is shown as text" grep -q "<td>a,b \"q'\" &amp; ../x</td>" "$DOM"
check "only the page's own script element" test "$(grep -o '<script' "$DOM" | wc -l)" -eq 1
rows=$(grep -o '<tr id="job-[0-9]*"' "$DOM" | wc -l)
check "leaderboard rows ($rows) = jobs in results.json ($jobs)" test "$rows" -eq "$jobs"
check "the script ran: every job shown" grep -q ">$jobs of $jobs jobs shown<" "$DOM"
svgs=$(grep -o '<svg' "$DOM" | wc -l)
# Every plot the report says it put inline, and every trend chart (instances
# k > 0 keep no series: scored, not plotted; beyond the cap plots are files).
inline=$(sed -n 's/.* \([0-9]*\) plots inline.*/\1/p' "$TMP/report.log")
trends=$(sed -n 's/.* \([0-9]*\) trend charts.*/\1/p' "$TMP/report.log")
check "the report counted its plots ($inline inline, $trends trends)" test -n "$inline" -a -n "$trends" -a "${inline:-0}" -gt 0
check "svg plots ($svgs) = inline plots and trends" test "$svgs" -ge "$((inline + trends))"
for f in roads forces wheels; do check "filter control $f" grep -q "<select id=\"filter-$f\" data-filter=\"$f\">" "$DOM"; done
check "the filters are visible (script ran)" grep -q '<form id="filters" class="filters"' "$DOM"
# A filtered view: ?forces=ukf shows the ukf jobs only.
timeout 120 "$CHROMIUM" "${flags[@]}" --dump-dom "file://$TMP/dash/index.html?forces=ukf" >"$TMP/ukf.html" 2>>"$TMP/chromium.log"
ukf_rows=$(grep -o '<tr id="job-[0-9]*" data-roads="[^"]*" data-forces="\[&quot;ukf&quot;\]"' "$TMP/ukf.html" | wc -l)
shown=$(grep -o '<tr id="job-[0-9]*"[^>]*>' "$TMP/ukf.html" | grep -vc 'class="hidden"')
check "filter forces=ukf shows the $ukf_rows ukf jobs ($shown shown)" test "$shown" -eq "$ukf_rows" -a "$ukf_rows" -gt 0 -a "$ukf_rows" -lt "$jobs"
check "filter forces=ukf says so" grep -q ">$ukf_rows of $jobs jobs shown<" "$TMP/ukf.html"

t0=$(now)
timeout 120 "$CHROMIUM" "${flags[@]}" --screenshot="$TMP/shot.png" --window-size=1400,2000 "file://$TMP/dash/index.html" >>"$TMP/chromium.log" 2>&1
echo "chromium --screenshot: $(elapsed "$t0") s"
size=$(stat -c %s "$TMP/shot.png" 2>/dev/null || echo 0)
check "screenshot is a PNG" test "$(head -c 8 "$TMP/shot.png" 2>/dev/null | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a"
check "screenshot is not trivial ($size bytes > 30000)" test "$size" -gt 30000
[ -n "$SHOT" ] && cp "$TMP/shot.png" "$SHOT"
if [ "$fails" -ne 0 ]; then echo "chromium log:"; tail -5 "$TMP/chromium.log"; fi
echo "$passes passed, $fails failed"
[ "$fails" -eq 0 ]
