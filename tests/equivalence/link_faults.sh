#!/usr/bin/env bash
# The real-time link under noise and stalls. Each case flies config/missions/1d_nominal.yaml
# (about 30 s) in real time with both processes' peer timeout at 30 s (longer than any stall here),
# then runs svf_verdict. The rule: the flight lands where the link can carry it, or the run is
# invalid (exit 3) with the right reason; never a valid run that crashed because of the link.
#   link_faults.sh BIN_DIR CASE PORT OUT_DIR
#   CASE = garbage_udp_1x | garbage_udp_10x | garbage_udp_bursts | stall_sim | stall_fsw | pty_noise
#          | record_replay | options
set -uo pipefail
bin=$1 case=$2 port=$3 out=$4
mission=config/missions/1d_nominal.yaml
rm -rf "$out"; mkdir -p "$out"
fail() { echo "FAIL $*"; for f in "$out"/*.txt; do echo "--- $f"; tail -20 "$f"; done; exit 1; }
ok() { echo "ok   $*"; }
py() { /usr/bin/python3 - "$out" "$@"; }
wait_rows() {  # FILE N: until FILE has more than N lines, at most 20 s
  for _ in $(seq 400); do
    [ -f "$1" ] && [ "$(wc -l < "$1")" -gt "$2" ] && return 0
    sleep 0.05
  done
  return 1
}
start_pair() {  # LINK_SIM LINK_FSW MODE [extra sim args] -- [extra fsw args]
  local ls=$1 lf=$2 mode=$3; shift 3
  local sim_extra=() fsw_extra=()
  while [ $# -gt 0 ] && [ "$1" != -- ]; do sim_extra+=("$1"); shift; done
  [ $# -gt 0 ] && shift
  fsw_extra=("$@")
  "$bin/vehicle_sim" --mission $mission --link "$ls" --mode "$mode" --out "$out/sim" --peer-timeout-s 30 \
    ${sim_extra[@]+"${sim_extra[@]}"} > "$out/sim.txt" 2>&1 &
  sim=$!
  "$bin/flight_sw" --mission $mission --link "$lf" --mode "$mode" --out "$out/fsw" --peer-timeout-s 30 \
    ${fsw_extra[@]+"${fsw_extra[@]}"} > "$out/fsw.txt" 2>&1 &
  fsw=$!
}
finish_pair() {  # waits (at most 120 s) and runs the verdict: sets rc_sim rc_fsw rc_verdict
  local t=0
  while kill -0 $sim 2>/dev/null || kill -0 $fsw 2>/dev/null; do
    sleep 0.2; t=$((t + 1))
    [ $t -lt 600 ] || { kill -9 $sim $fsw 2>/dev/null; fail "the processes did not end within 120 s (hang)"; }
  done
  wait $sim; rc_sim=$?
  wait $fsw; rc_fsw=$?
  "$bin/svf_verdict" --mission $mission --vehicle-run "$out/sim" --fsw-run "$out/fsw" --out "$out" > "$out/verdict.txt" 2>&1
  rc_verdict=$?
  echo "vehicle_sim exit $rc_sim, flight_sw exit $rc_fsw, svf_verdict exit $rc_verdict: $(head -2 "$out/verdict.txt" | tr '\n' ' ')"
}
# The outcome rule. ALLOWED_REASON: a regex of the invalid reasons this case may legitimately cause.
judge() {
  local allowed=$1
  case $rc_verdict in
    0) ok "valid run, verdict pass (the link carried the flight)" ;;
    3) grep -Eq "^invalid run: ($allowed)" "$out/verdict.txt" \
         || fail "invalid for another reason than /$allowed/: $(head -1 "$out/verdict.txt")"
       ok "invalid run with the expected kind of reason: $(head -1 "$out/verdict.txt")" ;;
    1) fail "a VALID run whose verdict failed: a link-caused crash reported as a flight-software failure" ;;
    *) fail "svf_verdict exit $rc_verdict" ;;
  esac
}
# Counters of one side's link (JSON key path under details.counters.link) must be > 0.
counted() {  # SIDE KEY...
  local side=$1; shift
  py "$side" "$@" <<'PY' || fail "$2 not counted on $1"
import json, sys
out, side, keys = sys.argv[1], sys.argv[2], sys.argv[3:]
s = json.load(open(f"{out}/{side}/summary.json"))
c = s["details"]["counters"]["link"]
print(f"     {side}: " + ", ".join(f"{k} {c[k]}" for k in keys + ["foreign_datagrams", "frames_superseded"]))
sys.exit(0 if all(c[k] > 0 for k in keys) else 1)
PY
}

case "$case" in
  garbage_udp_1x|garbage_udp_10x|garbage_udp_bursts)
    # Garbage with the PEER's source address (raw socket), towards both processes at once.
    case "$case" in
      garbage_udp_1x) rate=100 burst=1 ;;      # the frame rate
      garbage_udp_10x) rate=1000 burst=1 ;;    # 10x the frame rate
      garbage_udp_bursts) rate=5 burst=200 ;;  # bursts of 200 datagrams five times a second
    esac
    "$bin/udp_spoof" --to 1 --from 1 --rate 1 --seconds 1 > /dev/null 2> "$out/spoof_probe.txt"
    [ $? -eq 3 ] && grep -q "no raw socket" "$out/spoof_probe.txt" && { echo "SKIP: no raw sockets here (CAP_NET_RAW)"; exit 77; }
    start_pair "udp://127.0.0.1:$port" "udp://127.0.0.1:$port" realtime
    wait_rows "$out/sim/log.csv" 50 || fail "the run did not start"
    "$bin/udp_spoof" --to $port --from $((port + 1)) --rate $rate --burst $burst --seconds 40 --seed 1 > "$out/spoof_sim.txt" 2>&1 &
    g1=$!
    "$bin/udp_spoof" --to $((port + 1)) --from $port --rate $rate --burst $burst --seconds 40 --seed 2 > "$out/spoof_fsw.txt" 2>&1 &
    g2=$!
    finish_pair
    kill $g1 $g2 2>/dev/null; wait $g1 $g2 2>/dev/null
    # Garbage in separate datagrams never delays a valid frame: this link carries the flight.
    judge "vehicle_sim: stalled|flight_sw: stalled"  # only a host overload may invalidate it
    counted sim crc_errors resyncs bytes_discarded
    counted fsw crc_errors resyncs bytes_discarded
    py <<'PY' || fail "command ages"
import json, sys
s = json.load(open(f"{sys.argv[1]}/sim/summary.json"))
h = s["link_health"]
print(f"     command age p50 {h['command_age_p50_periods']} p99 {h['command_age_p99_periods']} max {h['command_age_max_periods']} periods, late {h['commands_late']}, stale {h['commands_stale']}, held {h['periods_held']}")
sys.exit(0 if not s["valid"] or h["command_age_p99_periods"] <= 2 else 1)
PY
    ok "command age p99 <= 2 periods under garbage"
    ;;
  stall_sim|stall_fsw)
    start_pair "udp://127.0.0.1:$port" "udp://127.0.0.1:$port" realtime
    wait_rows "$out/sim/log.csv" 500 || fail "the run did not start"
    if [ $case = stall_sim ]; then victim=$sim who=vehicle_sim; else victim=$fsw who=flight_sw; fi
    kill -STOP $victim; sleep 2; kill -CONT $victim
    finish_pair
    [ $rc_verdict = 3 ] || fail "a 2 s SIGSTOP of $who gave svf_verdict exit $rc_verdict (want 3: invalid)"
    grep -q "^invalid run: $who: stalled" "$out/verdict.txt" \
      || fail "the reason does not blame $who first: $(head -1 "$out/verdict.txt")"
    ok "2 s SIGSTOP of $who: invalid, and the reason names it: $(head -1 "$out/verdict.txt")"
    ;;
  pty_noise)
    socat -d pty,raw,echo=0,link="$out/tty_sim" pty,raw,echo=0,link="$out/tty_fsw" 2>"$out/socat.txt" &
    soc=$!
    for _ in $(seq 100); do [ -e "$out/tty_sim" ] && [ -e "$out/tty_fsw" ] && break; sleep 0.05; done
    ts=$(readlink -f "$out/tty_sim") tf=$(readlink -f "$out/tty_fsw")
    start_pair "serial:$ts@921600" "serial:$tf@921600" realtime
    wait_rows "$out/sim/log.csv" 50 || { kill $soc; fail "the run did not start"; }
    # Byte noise into both directions: bytes written to one slave come out of the other one, between
    # the processes' own writes (a write to a pty is not split, so the noise lands between frames).
    # Every other burst starts with a fake frame header (sync, version 1, id 1, length 160): the
    # decoder takes the next real frame's bytes into it, fails the CRC and must rescan to find the
    # real frame behind the fake sync.
    noise() {
      for i in $(seq 600); do
        [ $((i % 2)) = 0 ] && printf '\xa5\x5a\x01\x01\x00\x00\xa0\x00'
        head -c $((1 + RANDOM % 24)) /dev/urandom; sleep 0.05
      done
    }
    (noise > "$ts") 2>/dev/null &
    n1=$!
    (noise > "$tf") 2>/dev/null &
    n2=$!
    finish_pair
    kill $n1 $n2 $soc 2>/dev/null; wait $n1 $n2 $soc 2>/dev/null
    judge "(vehicle_sim|flight_sw): (stalled|link: |command age)"
    counted sim bytes_discarded resyncs crc_errors
    counted fsw bytes_discarded resyncs crc_errors
    ;;
  record_replay)
    # A lockstep run recorded by both processes, then flight_sw fed its own recording: the replayed
    # command stream must equal the live one bit for bit (and the simulator's applied one).
    start_pair "udp://127.0.0.1:$port" "udp://127.0.0.1:$port" lockstep --record-link "$out/sim.rec" -- \
      --record-link "$out/fsw.rec"
    finish_pair
    [ $rc_verdict = 0 ] || fail "the recorded lockstep run did not pass"
    "$bin/flight_sw" --mission $mission --replay "$out/fsw.rec" --out "$out/replay" > "$out/replay.txt" 2>&1 \
      || fail "flight_sw --replay exit $?"
    py <<'PY' || fail "the replay differs"
import json, sys
out = sys.argv[1]
live, sim, rep = (json.load(open(f"{out}/{d}/summary.json")) for d in ("fsw", "sim", "replay"))
ok = True
def check(c, what):
    global ok
    print(("ok   " if c else "FAIL ") + what); ok &= bool(c)
check(rep["valid"], "replay valid")
check(rep["command_digest"] == live["command_digest"] == sim["command_digest"],
      f"replayed command stream {rep['command_digest']} == live {live['command_digest']} == applied {sim['command_digest']}")
check(rep["commands"] == live["commands"], f"{rep['commands']} commands")
check(open(f"{out}/replay/plans.json").read() == open(f"{out}/fsw/plans.json").read(), "plans.json identical")
for f in ("flight_log.csv", "events.csv"):  # no wall-clock column in the CSV logs: byte for byte
    check(open(f"{out}/replay/{f}", "rb").read() == open(f"{out}/fsw/{f}", "rb").read(), f"{f} identical")
rec = live["details"]["link_recording"]
check(rec["chunks"] > 1000 and rec["write_errors"] == 0, f"recording: {rec['chunks']} chunks, {rec['bytes']} bytes")
sys.exit(0 if ok else 1)
PY
    # A truncated recording replays up to its last whole chunk and says so (no crash). The cut falls
    # in the middle of the chunk that holds byte 20000 (a fixed offset could land on a boundary).
    cut=$(/usr/bin/python3 -c '
import struct, sys
d = open(sys.argv[1], "rb").read(); pos = 16
while True:
    n = struct.unpack_from("<I", d, pos + 8)[0]
    if pos + 12 + n > 20000: break
    pos += 12 + n
print(pos + 12 + n // 2)' "$out/fsw.rec")
    head -c "$cut" "$out/fsw.rec" > "$out/cut.rec"
    "$bin/flight_sw" --mission $mission --replay "$out/cut.rec" --out "$out/replay_cut" > "$out/replay_cut.txt" 2>&1
    rc=$?
    [ $rc = 3 ] || fail "replay of a cut recording exit $rc (want 3: it ends without end_of_run)"
    grep -q "cut short" "$out/replay_cut.txt" || fail "a cut recording is not reported"
    ok "a cut recording replays to its end and exits 3"
    "$bin/flight_sw" --mission $mission --replay "$out/sim.rec" --out "$out/replay_bad" > "$out/replay_bad.txt" 2>&1
    rc=$?
    [ $rc = 2 ] && grep -q "recorded by vehicle_sim" "$out/replay_bad.txt" || fail "replaying the simulator's recording: exit $rc"
    ok "the simulator's recording is refused (exit 2, says why)"
    ;;
  options)
    # The new options' bad input: exit 2 and a message naming the option (no run starts).
    expect2() {  # WHAT PATTERN CMD...
      local what=$1 pat=$2; shift 2
      "$@" > "$out/opt.txt" 2>&1; local rc=$?
      [ $rc = 2 ] || fail "$what: exit $rc (want 2): $(cat "$out/opt.txt")"
      grep -q -- "$pat" "$out/opt.txt" || fail "$what: message does not say '$pat': $(cat "$out/opt.txt")"
      ok "$what: exit 2, '$(head -1 "$out/opt.txt")'"
    }
    expect2 "vehicle_sim --record-link into a missing folder" "--record-link" "$bin/vehicle_sim" --mission $mission \
      --link "udp://127.0.0.1:$port" --out "$out/s" --record-link "$out/no/such/x.rec" --handshake-timeout-s 1
    expect2 "flight_sw --record-link into a missing folder" "--record-link" "$bin/flight_sw" --mission $mission \
      --link "udp://127.0.0.1:$port" --out "$out/f" --record-link "$out/no/such/x.rec" --handshake-timeout-s 1
    expect2 "flight_sw --replay of a missing file" "--replay" "$bin/flight_sw" --mission $mission \
      --replay "$out/missing.rec" --out "$out/f2"
    echo "not a recording" > "$out/bad.rec"
    expect2 "flight_sw --replay of a file that is not a recording" "not a link recording" "$bin/flight_sw" \
      --mission $mission --replay "$out/bad.rec" --out "$out/f3"
    expect2 "flight_sw --replay in real time" "lockstep only" "$bin/flight_sw" --mission $mission \
      --replay "$out/bad.rec" --mode realtime --out "$out/f4"
    expect2 "flight_sw --replay and --link together" "one of --link or --replay" "$bin/flight_sw" \
      --mission $mission --replay "$out/bad.rec" --link "udp://127.0.0.1:$port" --out "$out/f5"
    ;;
  *) echo "link_faults.sh: unknown case $case" >&2; exit 2 ;;
esac
exit 0
