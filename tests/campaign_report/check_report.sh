#!/usr/bin/env bash
# The campaign report in a real browser (headless Chromium, Debian's package).
#   check_report.sh DIR      DIR holds summary.json and report/index.html (campaign_report.py's output)
# Checks: the page has no JavaScript; every value of summary.json the report shows is in its data-key
# cell with the stated rounding (the DOM as Chromium rendered it, parsed with html.parser); every <img>
# is a relative link to an existing, valid PNG/SVG and loads in the browser (naturalWidth > 0, through a
# test-only probe page outside the report); keeps the screenshot as DIR/report/screenshot.png.
# Exit 0 ok, 1 a check failed, 2 usage or no browser.
set -euo pipefail
[ $# -eq 1 ] || { echo "usage: check_report.sh DIR" >&2; exit 2; }
dir=$(cd "$1" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
page=$dir/report/index.html
[ -f "$page" ] || { echo "check_report: $page missing" >&2; exit 1; }
browser=$(command -v chromium || command -v chromium-browser || true)
[ -n "$browser" ] || { echo "check_report: no chromium (scripts/setup installs it)" >&2; exit 2; }
work=$(mktemp -d /tmp/check_report.XXXXXX)
trap 'rm -rf "$work"' EXIT
# Own profile per run: two tests in parallel must not share Chromium's singleton lock.
flags=(--headless --no-sandbox --disable-gpu --user-data-dir="$work/profile" --window-size=1400,3000)
# "Failed to connect to the bus" lines on stderr are harmless (no D-Bus here): kept in a file.
"$browser" "${flags[@]}" --virtual-time-budget=5000 --dump-dom "file://$page" > "$work/dom.html" 2> "$work/dom.err" \
  || { cat "$work/dom.err" >&2; echo "check_report: chromium --dump-dom failed" >&2; exit 1; }
rc=0
/usr/bin/python3 "$here/check_report.py" dom "$dir" "$work/dom.html" "$work/probe.html" || rc=1
if [ -f "$work/probe.html" ]; then
  "$browser" "${flags[@]}" --allow-file-access-from-files --virtual-time-budget=10000 --dump-dom \
    "file://$work/probe.html" > "$work/probe_dom.html" 2> "$work/probe.err" || rc=1
  /usr/bin/python3 "$here/check_report.py" probe "$work/probe_dom.html" || rc=1
fi
rm -f "$dir/report/screenshot.png"
"$browser" "${flags[@]}" --hide-scrollbars --screenshot="$dir/report/screenshot.png" "file://$page" \
  > "$work/shot.out" 2>&1 || { cat "$work/shot.out" >&2; rc=1; }
/usr/bin/python3 "$here/check_report.py" png "$dir/report/screenshot.png" 1400 3000 || rc=1
[ $rc -eq 0 ] && echo "check_report: ok ($dir/report/screenshot.png)" || echo "check_report: FAILED"
exit $rc
