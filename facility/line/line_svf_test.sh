#!/usr/bin/env bash
# The SVF through the line emulator (scripts/svf --line), the acceptance of issue 11:
#   line_svf_test.sh BIN_DIR OUT_DIR CASE
#   lockstep_udp / lockstep_pty: 921600 baud, ber=0, latency 0.5 ms + jitter 0.2 ms: the run lands and
#     both processes' command stream equals the FES's bit for bit; the emulator's counters show the
#     bytes paced through it unchanged.
#   lockstep_udp_ber: the same at ber=1e-5 (seed 3): corrupted frames are rejected by the CRC and
#     re-sent (lockstep), and the command stream still equals the FES's.
#   realtime_115200: 172-byte frames need 14.9 ms at 115200 baud, more than the 10 ms period: the
#     overload must show as queue delay on the line, counted late/stale commands and an invalid run
#     (svf exit 3), never as a valid run that crashed.
#   realtime_pty_kill_sim: kill -9 of vehicle_sim: the emulator closes flight_sw's pty in turn, and
#     flight_sw ends (peer closed) within 2 s instead of waiting out its peer timeout.
set -euo pipefail
bin=$1 out=$2 case=$3
mission=config/missions/1d_nominal.yaml
rm -rf "$out"; mkdir -p "$out"
svf() { FSVF_BIN_DIR="$bin" scripts/svf --mission "$mission" --no-build --no-plot "$@"; }
rc=0
case "$case" in
  lockstep_udp|lockstep_pty|lockstep_udp_ber)
    link=${case#lockstep_}; link=${link%_ber}
    ber=0 seed=5; [ "$case" = lockstep_udp_ber ] && ber=1e-5 seed=3
    "$bin/fes" --mission "$mission" --out "$out/fes" --no-plot > "$out/fes.txt"
    svf --link "$link" --out "$out/svf" --line baud=921600,ber=$ber,latency_ms=0.5,jitter_ms=0.2,seed=$seed \
      > "$out/svf.txt" 2>&1 || rc=$?
    ;;
  realtime_115200)
    svf --mode realtime --out "$out/svf" --line baud=115200,seed=5 > "$out/svf.txt" 2>&1 || rc=$?
    ;;
  realtime_pty_kill_sim)
    # kill -9 of vehicle_sim behind the emulator's ptys: the emulator passes the closed port on, and
    # flight_sw sees its peer close at once (not after its peer timeout).
    svf --mode realtime --link pty --out "$out/svf" --line baud=921600,seed=5 > "$out/svf.txt" 2>&1 &
    svf_pid=$!
    for _ in $(seq 400); do [ -f "$out/svf/vehicle_sim/log.csv" ] && [ "$(wc -l < "$out/svf/vehicle_sim/log.csv")" -gt 300 ] && break; sleep 0.05; done
    sim_pid=$(pgrep -f "bin/vehicle_sim .*--out $out/svf/vehicle_sim" | head -1)
    [ -n "$sim_pid" ] || { echo "FAIL no vehicle_sim process"; exit 1; }
    t0=$(date +%s%N)
    kill -9 "$sim_pid"
    for _ in $(seq 200); do pgrep -f "bin/flight_sw .*--out $out/svf/flight_sw" > /dev/null || break; sleep 0.02; done
    t1=$(date +%s%N)
    wait $svf_pid || rc=$?
    echo "flight_sw ended $(( (t1 - t0) / 1000000 )) ms after the kill"
    [ $(( (t1 - t0) / 1000000 )) -lt 2000 ] || { echo "FAIL flight_sw took more than 2 s to see its peer gone"; exit 1; }
    ;;
  *) echo "unknown case $case" >&2; exit 2 ;;
esac
cat "$out/svf.txt"
/usr/bin/python3 - "$out" "$case" "$rc" <<'PY'
import json, sys
out, case, rc = sys.argv[1], sys.argv[2], int(sys.argv[3])
svf = json.load(open(f"{out}/svf/summary.json"))
line = json.load(open(f"{out}/svf/line.json"))
v, f = svf["details"]["vehicle_sim"], svf["details"]["flight_sw"]
ok = True
def check(cond, what):
    global ok
    print(("ok   " if cond else "FAIL ") + what)
    ok &= bool(cond)
down, up = line["sim_to_fsw"], line["fsw_to_sim"]
check(line["line"]["baud"] == (115200 if case == "realtime_115200" else 921600) and line["line"]["bits_per_byte"] == 10,
      f"line.json records the line ({line['line']})")
check(down["bytes_in"] > 0 and up["bytes_in"] > 0, f"bytes through the line: {down['bytes_in']} down, {up['bytes_in']} up")
if case == "realtime_pty_kill_sim":
    fsw = json.load(open(f"{out}/svf/flight_sw/summary.json"))
    check(rc == 3, f"svf exit 3 (got {rc})")
    check(line["closed_by"] == "vehicle_sim", f"the emulator saw vehicle_sim close its port ({line['closed_by']})")
    check(fsw["invalid_kind"] == "peer_closed", f"flight_sw: {fsw['invalid_kind']}: {fsw['invalid_reason']}")
    check(svf["invalid_kind"] == "no_record", f"the run: {svf['invalid_kind']}: {svf['invalid_reason']}")
    sys.exit(0 if ok else 1)
if case.startswith("lockstep"):
    fes = json.load(open(f"{out}/fes/summary.json"))
    check(rc == 0, f"svf exit 0 (got {rc})")
    check(svf["valid"] and svf["pass"], f"valid run that passes ({svf['outcome'] if 'outcome' in svf else ''})")
    check(v["command_digest"] == f["command_digest"] == fes["command_digest"],
          f"command stream == FES bit for bit ({f['command_digest']} vs {fes['command_digest']}, {f['commands']} commands)")
    check(svf["landing_error_m"] == fes["landing_error_m"], f"landing error == FES ({svf['landing_error_m']} m)")
    if case == "lockstep_udp_ber":
        crc = [x["details"]["counters"]["link"]["crc_errors"] for x in (v, f)]
        check(down["bits_flipped"] > 0 and up["bits_flipped"] > 0,
              f"bits flipped on the line ({down['bits_flipped']} down, {up['bits_flipped']} up)")
        check(crc[0] > 0 and crc[1] > 0, f"CRC errors counted by both processes (vehicle_sim {crc[0]}, flight_sw {crc[1]})")
    else:
        for d in (down, up):
            check(d["bits_flipped"] == 0 and d["bytes_dropped"] == 0 and d["bytes_overflow"] == 0, "ber=0: nothing flipped or lost")
    if case == "lockstep_udp":  # datagrams: every byte delivered once the process is up
        # ... except what is still on the line when scripts/svf stops the emulator: at most the
        # simulator's last end-of-run frame (172 bytes), which it re-sends in lockstep while flight_sw
        # is already gone (seen in 1 of 3 runs at -j2).
        in_flight = down["bytes_in"] - down["bytes_out"]
        check(in_flight in (0, 172) and up["bytes_out"] == up["bytes_in"],
              f"every byte delivered (sim->fsw in flight at stop: {in_flight}, fsw->sim {up['bytes_in'] - up['bytes_out']})")
else:
    h = v["link_health"]
    check(rc == 3, f"svf exit 3: an invalid run, a facility fault (got {rc})")
    check(svf["valid"] is False and svf["invalid_reason"], f"valid: false, reason: {svf['invalid_reason']}")
    check(h["commands_late"] + h["commands_stale"] > 0,
          f"late/stale commands counted ({h['commands_late']} late, {h['commands_stale']} stale)")
    check(down["queue_delay_max_s"] > 0.010, f"the line queued frames beyond a period ({down['queue_delay_max_s'] * 1e3:.1f} ms)")
sys.exit(0 if ok else 1)
PY
