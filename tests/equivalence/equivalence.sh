#!/usr/bin/env bash
# FES-vs-SVF equivalence of one mission.
#   equivalence.sh BIN_DIR MISSION LINK MODE PORT OUT_DIR
# lockstep: the SVF's command stream (digest of every ActuatorCommand, both processes), touchdown
#           state and plans (plans.json) must equal the FES's bit for bit.
# realtime: the SVF must land within tolerance of the FES: landing error difference <= 0.5 m and
#           fuel difference <= 3 % (real time shifts when plans are applied by up to one period, and
#           commands are applied up to one period late: the flights differ, the outcome must not).
set -euo pipefail
bin=$1 mission=$2 link=$3 mode=$4 port=$5 out=$6
name=$(basename "$mission" .yaml)
rm -rf "$out"; mkdir -p "$out"
"$bin/fes" --mission "$mission" --out "$out/fes" --no-plot > "$out/fes.txt" || true
svf_rc=0
scripts/svf --mission "$mission" --link "$link" --mode "$mode" --port "$port" --out "$out/svf" --no-build --no-plot \
  > "$out/svf.txt" 2>&1 || svf_rc=$?
cat "$out/fes.txt" "$out/svf.txt"
/usr/bin/python3 - "$out" "$mode" <<'PY'
import json, sys
out, mode = sys.argv[1], sys.argv[2]
fes = json.load(open(f"{out}/fes/summary.json"))
svf = json.load(open(f"{out}/svf/summary.json"))
v, f = svf["details"]["vehicle_sim"], svf["details"]["flight_sw"]  # each process's own record
ok = True
def check(cond, what):
    global ok
    print(("ok   " if cond else "FAIL ") + what)
    ok &= bool(cond)
check(svf["valid"], "SVF run valid")
if mode == "lockstep":
    check(v["command_digest"] == f["command_digest"], f"both SVF processes saw the same command stream ({f['command_digest']})")
    check(f["command_digest"] == fes["command_digest"],
          f"SVF command stream {f['command_digest']} == FES {fes['command_digest']} ({f['commands']} commands)")
    check(f["commands"] == fes["commands"], f"same number of periods ({f['commands']} vs {fes['commands']})")
    td_f, td_s = fes["sim"]["touchdown"], v["sim"]["touchdown"]
    check((td_f is None) == (td_s is None), "touchdown in both or in neither")
    if td_f and td_s:
        for k in ["t_s", "r_I_m", "v_I_mps", "tilt_deg", "rate_norm_dps", "mass_kg"]:
            check(td_f[k] == td_s[k], f"touchdown {k} identical: {td_s[k]}")
    # Every plan (id, reason, status, kind, t_apply, applied, node positions) bit for bit.
    pf = json.load(open(f"{out}/fes/plans.json"))
    ps = json.load(open(f"{out}/svf/flight_sw/plans.json"))
    check(pf == ps, f"flight_sw plans.json == FES plans.json ({len(ps['plans'])} plans)")
    # The same facts under the same keys, from the same code (one run record).
    for k in ["pass", "verdict", "touched_down", "touchdown_pad", "landing_error_m", "touchdown_vz_mps",
              "tilt_deg", "rate_norm_dps", "fuel_used_kg", "max_altitude_m", "plans_applied",
              "plan_reasons", "min_error_used", "emergency", "final_mode"]:
        check(fes[k] == svf[k], f"SVF {k} == FES {k}: {svf[k]}")
    # Modes and plan outcomes (solve times are wall-clock figures of each host: not compared).
    strip = lambda fl: {**fl, "plans": [{k: v for k, v in p.items() if k != "solve_ms"} for p in fl["plans"]]}
    check(strip(fes["flight"]) == strip(svf["flight"]),
          f"SVF modes and plan outcomes == FES ({svf['flight']['mode_sequence']}, {len(svf['flight']['plans'])} plans)")
else:
    # Real time: the simulator applies the newest command at each release, so its applied stream
    # legitimately differs from the one flight_sw sent (a command may be applied twice or skipped).
    check(svf["pass"] == fes["pass"], f"same verdict (FES {fes['pass']}, SVF {svf['pass']})")
    dl = abs(svf["landing_error_m"] - fes["landing_error_m"])
    check(dl <= 0.5, f"landing error within 0.5 m of the FES (diff {dl:.3f} m)")
    if fes["fuel_used_kg"] > 0:
        df = abs(svf["fuel_used_kg"] - fes["fuel_used_kg"]) / fes["fuel_used_kg"]
        check(df <= 0.03, f"fuel within 3 % of the FES (diff {100*df:.2f} %)")
sys.exit(0 if ok else 1)
PY
