#!/usr/bin/env bash
# ctest campaign_report:real_sample: the report on real campaign output, not the fixture: a
# 12-row stratified sample of test_plan (18 rows: at least one of every class x variant x vehicle)
# flown by build/bin/campaign, then `campaign report` and check_report.sh (headless Chromium).
#   real_report.sh CAMPAIGN_BIN WORK_DIR
set -euo pipefail
bin=$1; out=$2
here=$(cd "$(dirname "$0")" && pwd)
[ -x "$bin" ] || { echo "SKIP: $bin not built"; exit 77; }
command -v chromium > /dev/null || { echo "SKIP: no chromium"; exit 77; }
rm -rf "$out"
rc=0
"$bin" run --campaign config/campaigns/test_plan.yaml --out "$out" --sample 12 --jobs 2 > "$out.log" 2>&1 || rc=$?
tail -3 "$out.log"
# 0 all passed, 1 some failed (a flight-software failure is the report's business, not this test's)
[ "$rc" = 0 ] || [ "$rc" = 1 ] || { echo "FAIL: campaign run exit $rc"; exit 1; }
"$bin" report --out "$out"
bash "$here/check_report.sh" "$out"
