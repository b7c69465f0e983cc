#!/usr/bin/env bash
# The run id of an SVF run: the two processes agree it in the handshake, each half's summary.json
# records it and the joined record carries it; two runs of the same mission have two ids, and
# svf_verdict refuses a vehicle_sim folder of one run with a flight_sw folder of the other (exit 2,
# both ids named), although mission, config digest and producers all match.
#   run_id.sh BIN_DIR PORT OUT_DIR
set -uo pipefail
bin=$1 port=$2 out=$3
mission=config/missions/1d_nominal.yaml
rm -rf "$out"; mkdir -p "$out"
fail() { echo "FAIL $*"; exit 1; }
for r in a b; do
  FSVF_BIN_DIR=$bin scripts/svf --mission $mission --mode lockstep --link udp --port "$port" --no-build --no-plot \
    --quiet --out "$out/$r" > "$out/$r.txt" 2>&1 || { cat "$out/$r.txt"; fail "lockstep run $r"; }
done
/usr/bin/python3 - "$out" <<'PY' || fail "run ids in the records"
import json, re, sys
out = sys.argv[1]
ids = {}
ok = True
def check(c, what):
    global ok
    print(("ok   " if c else "FAIL ") + what); ok &= bool(c)
for r in "ab":
    v = json.load(open(f"{out}/{r}/vehicle_sim/summary.json"))["run_id"]
    f = json.load(open(f"{out}/{r}/flight_sw/summary.json"))["run_id"]
    j = json.load(open(f"{out}/{r}/summary.json"))["run_id"]
    check(v is not None and re.fullmatch(r"[0-9a-f]{8}-[0-9a-f]{8}", v), f"run {r}: vehicle_sim's run id {v}")
    check(v == f == j, f"run {r}: flight_sw's {f} and the joined record's {j} are the same")
    ids[r] = v
check(ids["a"] != ids["b"], f"two runs, two ids ({ids['a']}, {ids['b']})")
sys.exit(0 if ok else 1)
PY
mkdir -p "$out/join_a" "$out/join_ab"
"$bin/svf_verdict" --mission $mission --vehicle-run "$out/a/vehicle_sim" --fsw-run "$out/a/flight_sw" \
  --out "$out/join_a" > "$out/join_a.txt" 2>&1 || { cat "$out/join_a.txt"; fail "the halves of one run: exit $?"; }
echo "ok   the two halves of one run are judged (exit 0)"
rc=0
"$bin/svf_verdict" --mission $mission --vehicle-run "$out/a/vehicle_sim" --fsw-run "$out/b/flight_sw" \
  --out "$out/join_ab" > "$out/join_ab.txt" 2>&1 || rc=$?
cat "$out/join_ab.txt"
[ "$rc" = 2 ] || fail "halves of two runs: exit $rc (want 2)"
grep -q "the halves are of two runs: vehicle_sim's record has run id .*, flight_sw's .*" "$out/join_ab.txt" ||
  fail "halves of two runs: the reason does not name both run ids"
[ -e "$out/join_ab/summary.json" ] && fail "halves of two runs: a summary.json was written"
echo "ok   halves of two runs refused (exit 2), both ids named, nothing written"
exit 0
