#!/usr/bin/env bash
# ctest campaign_report:real_sample: the report on real campaign output, not the fixture: a
# 12-row stratified sample of test_plan (18 rows: at least one of every class x variant x vehicle)
# flown by build/bin/campaign (one row's worker crashes), then `campaign report` (which makes that
# row's run folder) and check_report.sh (headless Chromium: every value, image and link).
#   real_report.sh CAMPAIGN_BIN WORK_DIR
set -euo pipefail
bin=$1; out=$2
here=$(cd "$(dirname "$0")" && pwd)
[ -x "$bin" ] || { echo "SKIP: $bin not built"; exit 77; }
command -v chromium > /dev/null || { echo "SKIP: no chromium"; exit 77; }
rm -rf "$out"
rc=0
# One row's worker crashes (an errored row: the report must lead to it and make its run folder).
crash=1D-nominal-single-0000
"$bin" run --campaign config/campaigns/test_plan.yaml --out "$out" --sample 12 --jobs 2 --inject-crash $crash \
  > "$out.log" 2>&1 || rc=$?
tail -3 "$out.log"
# 3: the errored row (flight-software failures are the report's business, not this test's)
[ "$rc" = 3 ] || { echo "FAIL: campaign run exit $rc (want 3: one errored row)"; exit 1; }
grep -q "overall CP upper 95% [0-9.]" "$out.log" || { echo "FAIL: campaign run does not print the Clopper-Pearson bound"; exit 1; }
"$bin" report --out "$out"
[ -s "$out/runs/$crash/timeseries.png" ] && [ -s "$out/runs/$crash/trajectory.png" ] \
  || { echo "FAIL: campaign report made no run folder with plots for $crash"; exit 1; }
grep -q 'href="runs/'$crash'.html"' "$out/report/index.html" || { echo "FAIL: the report does not link $crash"; exit 1; }
grep -q 'src="../../runs/'$crash'/timeseries.png"' "$out/report/runs/$crash.html" \
  || { echo "FAIL: $crash's page does not show its run folder's plots"; exit 1; }
echo "ok   report -> $crash's page -> its run folder's plots (two clicks)"
bash "$here/check_report.sh" "$out"
