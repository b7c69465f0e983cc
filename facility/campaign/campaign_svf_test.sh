#!/usr/bin/env bash
# ctest campaign:svf_lockstep: 6 rows of test_plan (1D nominal, 3D robust in wind, RTG late retarget,
# RTG engine_out on the triple, two declared-infeasibility rows) flown by
# `campaign run --facility svf-lockstep`: vehicle_sim and flight_sw as two processes in lockstep over
# UDP, judged by svf_verdict, beside the FES row. Every row must have the FES's verdict and command
# digest (merge exit 0 and summary.json svf_lockstep.same = 6), and the report must show it.
#   campaign_svf_test.sh BIN_DIR WORK_DIR
set -euo pipefail
bin=$1; out=$2/campaign_svf
mkdir -p "$2"  # a fresh build tree has no test_work/ yet
rm -rf "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }
ids=1D-nominal-single-0000,3D-robust-triple-0001,RTG-nominal-single-0035,RTG-fault-triple-0003
ids=$ids,3D-fault-single-0016,1D-fault-triple-0033
rc=0
"$bin/campaign" run --campaign config/campaigns/test_plan.yaml --out "$out" --ids "$ids" \
  --facility svf-lockstep --jobs 2 > "$out.log" 2>&1 || rc=$?
cat "$out.log"
[ "$rc" = 0 ] || fail "campaign run --facility svf-lockstep exit $rc (0 expected: all passed, all equal)"
/usr/bin/python3 - "$out/summary.json" <<'PY' || fail "summary.json svf_lockstep"
import json, sys
s = json.load(open(sys.argv[1]))
v = s["svf_lockstep"]
assert v == {"rows": 6, "same": 6, "mismatches": []}, v
assert s["planned"] == 6 and s["passed"] == 6, (s["planned"], s["passed"])
assert s["coverage"]["declared_infeasible"] == 2, s["coverage"]["declared_infeasible"]
assert "svf-lockstep" in s["solver"] and "fes" in s["solver"], list(s["solver"])
PY
n=$(grep -c ',svf-lockstep,' "$out/runs.csv" || true)
[ "$n" = 6 ] || fail "runs.csv has $n svf-lockstep rows, 6 expected"
"$bin/campaign" report --out "$out" || fail "campaign report"
grep -q 'FES vs SVF lockstep</h2><p>6 of 6 rows' "$out/report/index.html" || fail "report: no '6 of 6' FES/SVF line"
echo "campaign:svf_lockstep ok"
