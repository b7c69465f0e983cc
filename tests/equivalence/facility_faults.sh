#!/usr/bin/env bash
# Faults of the facility itself : each process must detect the other's death or silence,
# write its logs and a summary marked invalid, and exit 3 within a bounded time; a schema mismatch is
# refused by both with exit code 2 and a message naming the message that differs.
#   facility_faults.sh BIN_DIR CASE PORT OUT_DIR      CASE = kill_fsw_udp | kill_sim_pty | schema_mismatch
set -uo pipefail
bin=$1 case=$2 port=$3 out=$4
mission=config/missions/fig9a_nominal_3d.yaml
rm -rf "$out"; mkdir -p "$out"
fail() { echo "FAIL $*"; for f in "$out"/*.txt; do echo "--- $f"; cat "$f"; done; exit 1; }
ok() { echo "ok   $*"; }
# Waits for pid up to $2 s; sets rc to its exit code, or "timeout" (then kills it).
wait_for() {
  local pid=$1 limit=$2 t=0
  while kill -0 "$pid" 2>/dev/null; do
    sleep 0.1; t=$((t + 1))
    if [ $t -ge $((limit * 10)) ]; then kill -9 "$pid" 2>/dev/null; wait "$pid" 2>/dev/null; rc=timeout; return; fi
  done
  wait "$pid"; rc=$?
}
# Waits until FILE has more than N lines (the run is well under way), at most 20 s.
wait_rows() {
  for _ in $(seq 400); do
    [ -f "$1" ] && [ "$(wc -l < "$1")" -gt "$2" ] && return 0
    sleep 0.05
  done
  return 1
}
check_invalid_summary() {  # DIR: summary written, valid false, log present
  /usr/bin/python3 -c "import json,sys; s=json.load(open('$1/summary.json')); sys.exit(0 if s['valid'] is False and s.get('invalid_reason') else 1)" \
    || fail "$1/summary.json not marked invalid"
  ok "$1/summary.json: valid false ($(/usr/bin/python3 -c "import json; print(json.load(open('$1/summary.json'))['invalid_reason'])"))"
}

case "$case" in
  kill_fsw_udp)
    "$bin/vehicle_sim" --mission $mission --link udp://127.0.0.1:$port --mode lockstep --out "$out/sim" --peer-timeout-s 2 > "$out/sim.txt" 2>&1 &
    sim=$!
    "$bin/flight_sw" --mission $mission --link udp://127.0.0.1:$port --mode lockstep --out "$out/fsw" > "$out/fsw.txt" 2>&1 &
    fsw=$!
    wait_rows "$out/sim/log.csv" 300 || fail "the run did not start"
    kill -0 $fsw 2>/dev/null || fail "flight_sw ended before the kill"
    kill -9 $fsw
    wait_for $sim 10
    [ "$rc" = 3 ] || fail "vehicle_sim exit '$rc' after kill -9 of flight_sw (want 3 within 10 s)"
    ok "vehicle_sim detected the silent UDP peer and exited 3"
    check_invalid_summary "$out/sim"
    rows=$(($(wc -l < "$out/sim/log.csv") - 1))
    [ $rows -gt 100 ] || fail "vehicle_sim log has $rows rows"
    ok "vehicle_sim log.csv complete up to the loss ($rows rows)"
    ;;
  kill_sim_pty)
    socat -d pty,raw,echo=0,link="$out/tty_sim" pty,raw,echo=0,link="$out/tty_fsw" 2>"$out/socat.txt" &
    soc=$!
    for _ in $(seq 100); do [ -e "$out/tty_sim" ] && [ -e "$out/tty_fsw" ] && break; sleep 0.05; done
    "$bin/vehicle_sim" --mission $mission --link "serial:$(readlink -f "$out/tty_sim")@921600" --mode realtime --out "$out/sim" > "$out/sim.txt" 2>&1 &
    sim=$!
    "$bin/flight_sw" --mission $mission --link "serial:$(readlink -f "$out/tty_fsw")@921600" --mode realtime --out "$out/fsw" --peer-timeout-s 2 > "$out/fsw.txt" 2>&1 &
    fsw=$!
    wait_rows "$out/sim/log.csv" 300 || fail "the run did not start"
    kill -0 $sim 2>/dev/null || fail "vehicle_sim ended before the kill"
    kill -9 $sim
    wait_for $fsw 10
    kill $soc 2>/dev/null
    [ "$rc" = 3 ] || fail "flight_sw exit '$rc' after kill -9 of vehicle_sim (want 3 within 10 s)"
    ok "flight_sw detected the dead peer on the pty link and exited 3"
    check_invalid_summary "$out/fsw"
    rows=$(($(wc -l < "$out/fsw/flight_log.csv") - 1))
    [ $rows -gt 100 ] || fail "flight_sw log has $rows rows"
    ok "flight_sw flight_log.csv complete up to the loss ($rows rows)"
    ;;
  schema_mismatch)
    "$bin/vehicle_sim" --mission $mission --link udp://127.0.0.1:$port --mode lockstep --out "$out/sim" --handshake-timeout-s 10 > "$out/sim.txt" 2>&1 &
    sim=$!
    "$bin/flight_sw" --mission $mission --link udp://127.0.0.1:$port --mode lockstep --out "$out/fsw" --handshake-timeout-s 10 --inject-schema-mismatch > "$out/fsw.txt" 2>&1 &
    fsw=$!
    wait_for $sim 15; rc_sim=$rc
    wait_for $fsw 15; rc_fsw=$rc
    [ "$rc_sim" = 2 ] || fail "vehicle_sim exit '$rc_sim' on a schema mismatch (want 2)"
    [ "$rc_fsw" = 2 ] || fail "flight_sw exit '$rc_fsw' on a schema mismatch (want 2)"
    grep -q "SensorFrame" "$out/sim.txt" || fail "vehicle_sim does not say which message differs"
    grep -q "SensorFrame" "$out/fsw.txt" || fail "flight_sw does not say which message differs"
    ok "both refused: $(head -1 "$out/sim.txt" | cut -c1-160)"
    ;;
  *) echo "unknown case $case"; exit 2 ;;
esac
exit 0
