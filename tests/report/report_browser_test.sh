#!/usr/bin/env bash
# CTest report.browser: the results pages open in a real browser (Debian's headless Chromium,
# which scripts/test installs). Each committed reference's report.html (results/<protocol>/) and
# one written here by `report` (a copy of the isolation reference's lines and trace, with a
# picture folder made for its first failed attempt, as `run --dump-images` names them) is loaded
# from file://; the check (report_dom_check.py) reads the DOM the browser built: the rates the
# attempts.jsonl beside it gives (computed there from the JSON lines, not by our code) must be on
# the page, every image must have loaded and exist beside the page, nothing may point off the
# machine. The fresh report's tables.md must be the committed one byte for byte, and a screenshot
# of it is written (OUT/report.png). Exit 77 (skipped) without Chromium.
#   report_browser_test.sh SCOOTER_TWIN PROJECT_ROOT OUT
set -euo pipefail
BIN="$(realpath "${1:?usage: report_browser_test.sh SCOOTER_TWIN PROJECT_ROOT OUT}")"
ROOT="$(realpath "${2:?usage: report_browser_test.sh SCOOTER_TWIN PROJECT_ROOT OUT}")"
OUT="${3:?usage: report_browser_test.sh SCOOTER_TWIN PROJECT_ROOT OUT}"
CHROMIUM="$(command -v chromium || true)"
if [ -z "$CHROMIUM" ]; then
  echo "report.browser: skipped: no chromium (scripts/test installs Debian's)"
  exit 77
fi
command -v python3 >/dev/null || { echo "report.browser: needs python3" >&2; exit 1; }
rm -rf "$OUT"
mkdir -p "$OUT/fresh"
browse() {  # browse PAGE ARGS...: the headless browser on file://PAGE
  local page="$1"
  shift
  # Its own profile, no first-run or update noise; stderr (D-Bus complaints) kept apart.
  timeout 120 "$CHROMIUM" --headless --no-sandbox --disable-gpu --no-first-run \
    --user-data-dir="$OUT/profile" --hide-scrollbars "$@" "file://$page" 2>>"$OUT/chromium.log"
}

# The fresh report: the isolation reference's lines and trace, and pictures for its first failure.
cp "$ROOT/results/isolation/attempts.jsonl" "$ROOT/results/isolation/trace.jsonl" "$OUT/fresh/"
folder="$(python3 -c '
import json, sys
for line in open(sys.argv[1]):
    a = json.loads(line)
    if not a["grasp_success"]:
        print("t%02d_a%03d_%s" % (a["trial"], a["attempt"], a["target"]))
        break
' "$OUT/fresh/attempts.jsonl")"
mkdir -p "$OUT/fresh/images/$folder"
for picture in monitor lit_scene dsar; do
  cp "$ROOT/results/examples/$picture.png" "$OUT/fresh/images/$folder/$picture.png"
done
"$BIN" report "$OUT/fresh" >/dev/null
cmp "$OUT/fresh/tables.md" "$ROOT/results/isolation/tables.md" ||
  { echo "report.browser: a fresh report's tables.md differs from results/isolation/tables.md" >&2; exit 1; }

status=0
for page in "$ROOT"/results/{isolation,insitu,pnp,selection}/report.html "$OUT/fresh/report.html"; do
  [ -f "$page" ] || { echo "report.browser: missing $page (scooter-twin report its folder)" >&2; status=1; continue; }
  name="$(basename "$(dirname "$page")")"
  browse "$page" --dump-dom >"$OUT/$name.dom.html" || true
  python3 "$ROOT/tests/report/report_dom_check.py" "$page" "$OUT/$name.dom.html" || status=1
done
browse "$OUT/fresh/report.html" --window-size=1280,2400 --screenshot="$OUT/report.png" >/dev/null || true
[ -s "$OUT/report.png" ] || { echo "report.browser: no screenshot written" >&2; status=1; }
[ "$status" -eq 0 ] && echo "report.browser: 5 pages checked in $("$CHROMIUM" --version 2>/dev/null); screenshot $OUT/report.png"
exit "$status"
