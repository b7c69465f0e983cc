#!/usr/bin/env bash
# The report of the synthetic campaign in headless Chromium.
#   browser_test.sh good WORK            fixture -> report -> check_report.sh must pass (screenshot kept)
#   browser_test.sh missing_image WORK   the same with one PNG removed: check_report.sh must fail
#   browser_test.sh corrupt_summary WORK a truncated summary.json: campaign_report.py must exit 2
set -euo pipefail
case=$1 work=$2
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
rm -rf "$work"; mkdir -p "$work"
/usr/bin/python3 "$here/make_fixture.py" "$work"
if [ "$case" = corrupt_summary ]; then
  head -c 500 "$work/summary.json" > "$work/s.tmp" && mv "$work/s.tmp" "$work/summary.json"
  rc=0; /usr/bin/python3 "$repo/scripts/campaign_report.py" "$work" || rc=$?
  [ $rc -eq 2 ] && { echo "browser_test: ok, exit 2 on a corrupted summary.json"; exit 0; }
  echo "browser_test: FAIL exit $rc on a corrupted summary.json (want 2)"; exit 1
fi
/usr/bin/python3 "$repo/scripts/campaign_report.py" "$work"
if [ "$case" = missing_image ]; then
  rm "$work/report/dist_tilt_deg.png"
  rc=0; bash "$here/check_report.sh" "$work" || rc=$?
  [ $rc -eq 1 ] && { echo "browser_test: ok, the check fails on a missing image"; exit 0; }
  echo "browser_test: FAIL check_report.sh exit $rc with an image missing (want 1)"; exit 1
fi
bash "$here/check_report.sh" "$work"
