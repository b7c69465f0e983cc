#!/usr/bin/env bash
# Live progress of an SVF run (scripts/svf): in real time the first progress line comes within 2 s of
# the start and then one a second (time, mode, height and distance to the pad, speed, plan) until the
# verdict line; lockstep prints them too; --quiet prints the verdict only.
#   progress.sh BIN_DIR PORT OUT_DIR
set -uo pipefail
bin=$1 port=$2 out=$3
mission=config/missions/1d_nominal.yaml
rm -rf "$out"; mkdir -p "$out"
fail() { echo "FAIL $*"; tail -20 "$out"/*.txt; exit 1; }
stamp() { while IFS= read -r l; do printf '%s %s\n' "$(date +%s.%N)" "$l"; done; }
t0=$(date +%s.%N)
FSVF_BIN_DIR=$bin scripts/svf --mission $mission --mode realtime --link udp --port "$port" --no-build --no-plot \
  --out "$out/rt" 2>&1 | stamp > "$out/realtime.txt"
/usr/bin/python3 - "$out/realtime.txt" "$t0" <<'PY' || fail "real-time progress"
import re, sys
rows = [l.rstrip("\n").split(" ", 1) for l in open(sys.argv[1])]
t0 = float(sys.argv[2])
prog = [(float(t), l) for t, l in rows if re.match(r"t +[0-9.]+ s  \w+ ", l)]
verdict = [l for _, l in rows if "(SVF real time): PASS" in l]
ok = True
def check(c, what):
    global ok
    print(("ok   " if c else "FAIL ") + what); ok &= bool(c)
check(len(prog) >= 25, f"{len(prog)} progress lines over the flight")
check(prog and prog[0][0] - t0 < 2.0, f"first progress line {prog[0][0] - t0:.2f} s after the start" if prog else "no progress line")
gaps = [b[0] - a[0] for a, b in zip(prog, prog[1:])]
check(gaps and 0.8 < min(gaps) and max(gaps) < 1.5, f"one a second (gaps {min(gaps):.2f}..{max(gaps):.2f} s)" if gaps else "gaps")
check(all(re.search(r"m up, +[0-9.]+ m from \w+ +[0-9.]+ m/s  (plan \d+|no plan)$", l) for _, l in prog),
      "each line: time, mode, height and distance to the pad, speed, plan")
check(any(" landing " in l for _, l in prog) and any(" optimal " in l for _, l in prog), "the modes as they change")
check(verdict and rows.index(next(r for r in rows if r[1] == verdict[0])) > rows.index(next(r for r in rows if r[1] == prog[-1][1])),
      "the verdict line after the last progress line")
sys.exit(0 if ok else 1)
PY
FSVF_BIN_DIR=$bin scripts/svf --mission $mission --mode lockstep --link udp --port "$port" --no-build --no-plot \
  --out "$out/ls" > "$out/lockstep.txt" 2>&1 || fail "lockstep run"
grep -Eq "^t +0\.0 s  engine_off" "$out/lockstep.txt" || fail "lockstep prints no progress"
echo "ok   lockstep: $(grep -Ec '^t +[0-9.]+ s' "$out/lockstep.txt") progress lines"
FSVF_BIN_DIR=$bin scripts/svf --mission $mission --mode lockstep --link udp --port "$port" --no-build --no-plot \
  --quiet --out "$out/quiet" > "$out/quiet.txt" 2>&1 || fail "quiet run"
grep -Eq "^t +[0-9.]+ s" "$out/quiet.txt" && fail "--quiet printed progress lines"
grep -q "(SVF lockstep): PASS" "$out/quiet.txt" || fail "--quiet printed no verdict"
echo "ok   --quiet: the verdict only ($(wc -l < "$out/quiet.txt") lines)"
exit 0
