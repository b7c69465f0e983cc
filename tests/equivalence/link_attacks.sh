#!/usr/bin/env bash
# The real-time link under attack: a man in the middle (link_mitm) between the two processes over
# UDP replays, reorders and forges frames; a process is killed or held. Each case flies
# config/missions/1d_nominal.yaml (about 30 s) in real time and states what must hold:
#   replay_commands  commands of 20 ms before re-sent (re-numbered) in 5 % of the periods, sent instead
#                    of the genuine one in 2 %, and for 1 s commands for frames 300 steps ahead: valid
#                    and passes, the replays and the future commands are counted and the simulator
#                    never applies a command older than the one in effect (log.csv cmd_step never
#                    goes back)
#   sequence         10 % of adjacent datagrams swapped, one frame 30000 sequence numbers ahead, one
#                    frame of 5 s before: valid and passes, nothing counted lost, each fact counted
#   stale_frames     sensor frames of 20 ms before re-sent (re-numbered) in 5 % of the periods and
#                    sent instead of the genuine one in 2 %,
#                    another run's end_of_run (a shorter run's), another run's frames 300 steps ahead,
#                    and a frame right behind the real end: flight_sw flies on to the real end, never
#                    acts on an older frame or one from the future, and ends with the simulator
#   holds_stall      flight_sw stopped 80 ms of every 110 ms (each hold under the command-age limit):
#                    invalid, commands held
#   holds_proxy      commands released only every 90 ms: invalid, commands held
#   kill9_fsw        kill -9 of flight_sw (scripts/svf, UDP): exit 3, a record naming flight_sw
#   kill9_sim        kill -9 of vehicle_sim (scripts/svf, pty): exit 3, a record naming vehicle_sim
#   link_attacks.sh BIN_DIR CASE PORT OUT_DIR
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
start_attack() {  # MITM options...: the man in the middle, then both processes through it
  "$bin/link_mitm" --port "$port" --stats "$out/mitm.json" "$@" > "$out/mitm.txt" 2>&1 &
  mitm=$!
  sleep 0.2
  kill -0 $mitm 2>/dev/null || fail "link_mitm did not start"
  "$bin/vehicle_sim" --mission $mission --link "udp://127.0.0.1:$port:$((port + 1))" --mode realtime \
    --out "$out/sim" --peer-timeout-s 30 > "$out/sim.txt" 2>&1 &
  sim=$!
  "$bin/flight_sw" --mission $mission --link "udp://127.0.0.1:$((port + 3)):$((port + 2))" --mode realtime \
    --out "$out/fsw" --peer-timeout-s 30 > "$out/fsw.txt" 2>&1 &
  fsw=$!
}
finish() {  # waits (at most 120 s), stops the MITM, runs the verdict: sets rc_sim rc_fsw rc_verdict, t_sim t_fsw
  local t=0
  t_sim="" t_fsw=""
  while kill -0 $sim 2>/dev/null || kill -0 $fsw 2>/dev/null; do
    sleep 0.05; t=$((t + 1))
    [ -z "$t_sim" ] && ! kill -0 $sim 2>/dev/null && t_sim=$t
    [ -z "$t_fsw" ] && ! kill -0 $fsw 2>/dev/null && t_fsw=$t
    [ $t -lt 2400 ] || { kill -9 $sim $fsw 2>/dev/null; fail "the processes did not end within 120 s (hang)"; }
  done
  t_sim=${t_sim:-$t} t_fsw=${t_fsw:-$t}
  wait $sim; rc_sim=$?
  wait $fsw; rc_fsw=$?
  kill -TERM $mitm 2>/dev/null; wait $mitm 2>/dev/null
  "$bin/svf_verdict" --mission $mission --vehicle-run "$out/sim" --fsw-run "$out/fsw" --out "$out" > "$out/verdict.txt" 2>&1
  rc_verdict=$?
  echo "vehicle_sim exit $rc_sim, flight_sw exit $rc_fsw, svf_verdict exit $rc_verdict: $(head -2 "$out/verdict.txt" | tr '\n' ' ')"
  echo "     man in the middle: $(cat "$out/mitm.json" 2>/dev/null)"
}
expect_pass() {
  [ "$rc_verdict" = 0 ] || fail "svf_verdict exit $rc_verdict (want 0: the link defences carry the flight): $(head -1 "$out/verdict.txt")"
  ok "valid run, verdict pass"
}
expect_invalid() {  # KIND: svf_verdict exits 3 with this invalid_kind
  [ "$rc_verdict" = 3 ] || fail "svf_verdict exit $rc_verdict (want 3: invalid): $(head -1 "$out/verdict.txt")"
  py "$1" <<'PY' || fail "invalid for another reason than $1: $(head -1 "$out/verdict.txt")"
import json, sys
s = json.load(open(f"{sys.argv[1]}/summary.json"))
print(f"     invalid_kind {s['invalid_kind']}: {s['invalid_reason']}")
sys.exit(0 if s["valid"] is False and s["invalid_kind"] == sys.argv[2] else 1)
PY
  ok "invalid ($1)"
}

case "$case" in
  replay_commands)
    start_attack --replay-commands 0.05 --substitute-commands 0.02 --future-commands-at 12 --seed 3
    finish
    expect_pass
    py <<'PY' || fail "a replayed command was applied"
import json, sys
out = sys.argv[1]
m = json.load(open(f"{out}/mitm.json"))
s = json.load(open(f"{out}/sim/summary.json"))
h = s["link_health"]
rows = [l.rstrip("\n").split(",") for l in open(f"{out}/sim/log.csv")]
col = rows[0].index("cmd_step {-}")
steps = [int(r[col]) for r in rows[1:]]
back = sum(1 for a, b in zip(steps, steps[1:]) if b < a)
c = s["details"]["counters"]["link"]
print(f"     {m['replayed']} commands replayed, {m['substituted']} sent instead of the genuine one; the simulator "
      f"refused {h['commands_old']} as not newer than the one in effect, {c['drain_out_of_order']} as older than "
      f"another in the same drain and {h['frames_superseded']} were superseded by a newer one there; the applied "
      f"stream went back {back} times over {len(steps)} periods")
print(f"     {m['future_commands']} commands for frames 300 steps ahead: {c['drain_beyond_step']} not taken")
ok = (m["replayed"] > 50 and m["substituted"] > 20 and h["commands_old"] > 20 and back == 0
      and m["future_commands"] > 50 and c["drain_beyond_step"] > 50)
sys.exit(0 if ok else 1)
PY
    ok "replays refused, the applied command never went back in time"
    ;;
  sequence)
    start_attack --swap 0.1 --forge-jump-at 8 --old-frame-at 14 --seed 5
    finish
    expect_pass
    py <<'PY' || fail "loss, late and implausible frames are not told apart"
import json, sys
out = sys.argv[1]
m = json.load(open(f"{out}/mitm.json"))
ok = m["swapped"] > 200 and m["forged_jumps"] == 1 and m["old_frames"] == 1
for side in ("sim", "fsw"):
    s = json.load(open(f"{out}/{side}/summary.json"))
    h, c = s["link_health"], s["details"]["counters"]["link"]
    print(f"     {side}: loss {h['frame_loss_fraction']}, late {h['frames_late']}, duplicate {h['frames_duplicate']}, "
          f"implausible {h['frames_implausible']}, lost {c['frames_lost']}")
    ok &= h["frame_loss_fraction"] is not None and h["frame_loss_fraction"] < 0.005 and h["frames_late"] > 100
f = json.load(open(f"{out}/fsw/summary.json"))["link_health"]
ok &= f["frames_implausible"] >= 2  # the forged jump and the 5 s old frame
sys.exit(0 if ok else 1)
PY
    ok "reordering is late, not lost; the forged jump and the old frame are implausible, not loss"
    ;;
  stale_frames)
    start_attack --replay-frames 0.05 --substitute-frames 0.02 --stale-end-at 6 --stale-end-offset -500 --future-frames-at 9 --after-end --seed 7
    finish
    expect_pass
    py <<'PY' || fail "flight_sw acted on another run's frames"
import json, sys
out = sys.argv[1]
m = json.load(open(f"{out}/mitm.json"))
v = json.load(open(f"{out}/sim/summary.json"))
f = json.load(open(f"{out}/fsw/summary.json"))
rows = [l.rstrip("\n").split(",") for l in open(f"{out}/fsw/flight_log.csv")]
col = rows[0].index("step {-}")
steps = [int(r[col]) for r in rows[1:]]
jumps = max(b - a for a, b in zip(steps, steps[1:]))
back = sum(1 for a, b in zip(steps, steps[1:]) if b <= a)
fr = f["details"]["frames"]
print(f"     injected: {m['replayed_frames']} frames of 20 ms before, {m['substituted_frames']} instead of the "
      f"genuine one, {m['stale_ends']} stale end, {m['future_frames']} "
      f"future frames, {m['after_end']} behind the end; flight_sw: {f['commands']} commands (simulator "
      f"{v['commands']}), older frames skipped {fr['stale_frames']}, stale ends ignored {fr['stale_end_of_run']}, "
      f"future frames not taken {fr['future_frames']}, steps acted on went back {back} times, largest step forward {jumps}")
ok = (m["replayed_frames"] > 50 and m["substituted_frames"] > 20 and m["stale_ends"] == 1 and m["future_frames"] > 50 and m["after_end"] >= 1
      and fr["stale_end_of_run"] >= 1 and fr["future_frames"] > 50 and fr["stale_frames"] > 20 and back == 0
      and jumps < 50 and f["commands"] >= v["commands"] - m["substituted_frames"] - 20)  # one answer per genuine frame
sys.exit(0 if ok else 1)
PY
    gap=$(( (t_fsw - t_sim) * 50 ))
    [ $gap -le 2000 ] || fail "flight_sw ended $gap ms after vehicle_sim (the end behind another frame was missed)"
    ok "flight_sw ended $gap ms after vehicle_sim"
    ;;
  holds_stall)
    start_attack
    wait_rows "$out/sim/log.csv" 300 || fail "the run did not start"
    ( while kill -0 $fsw 2>/dev/null; do kill -STOP $fsw 2>/dev/null; sleep 0.08; kill -CONT $fsw 2>/dev/null; sleep 0.03; done ) &
    staller=$!
    finish
    kill $staller 2>/dev/null; wait $staller 2>/dev/null; kill -CONT $fsw 2>/dev/null
    expect_invalid commands_held
    ;;
  holds_proxy)
    start_attack --hold-commands-ms 90
    finish
    expect_invalid commands_held
    ;;
  kill9_fsw|kill9_sim)
    if [ $case = kill9_fsw ]; then link=udp victim=flight_sw; else link=pty victim=vehicle_sim; fi
    FSVF_BIN_DIR="$bin" scripts/svf --mission $mission --link $link --mode realtime --port "$port" --out "$out/svf" --no-build --no-plot \
      > "$out/svf.txt" 2>&1 &
    svf=$!
    wait_rows "$out/svf/vehicle_sim/log.csv" 300 || { kill $svf; fail "the run did not start"; }
    pid=$(pgrep -f "bin/$victim .*--out $out/svf/$victim" | head -1)
    [ -n "$pid" ] || fail "no $victim process"
    kill -9 "$pid"
    t=0
    while kill -0 $svf 2>/dev/null; do
      sleep 0.1; t=$((t + 1))
      [ $t -lt 400 ] || { pkill -9 -f "$out/svf/" ; fail "scripts/svf did not end within 40 s of the kill"; }
    done
    wait $svf; rc=$?
    cat "$out/svf.txt"
    [ $rc = 3 ] || fail "scripts/svf exit $rc after kill -9 of $victim (want 3: invalid run)"
    [ -f "$out/svf/summary.json" ] || fail "no summary.json for the run"
    grep -q "svf: $victim was ended by signal 9" "$out/svf.txt" || fail "scripts/svf does not say $victim was killed"
    grep -q "^run folder: .*summary.json" "$out/svf.txt" || fail "the run folder line does not list summary.json"
    grep -q "^run folder: .*$victim/summary.json" "$out/svf.txt" && fail "the run folder line lists a record $victim never wrote"
    py $victim <<'PY' || fail "the record does not name the process that left none"
import json, sys
s = json.load(open(f"{sys.argv[1]}/svf/summary.json"))
print(f"     invalid_kind {s['invalid_kind']}: {s['invalid_reason']}")
sys.exit(0 if s["valid"] is False and s["invalid_kind"] == "no_record" and s["invalid_reason"].startswith(sys.argv[2] + ": no run record") else 1)
PY
    ok "kill -9 of $victim: exit 3, a record that names it"
    ;;
  *) echo "link_attacks.sh: unknown case $case" >&2; exit 2 ;;
esac
exit 0
