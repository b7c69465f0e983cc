#!/usr/bin/env bash
# Cross-ISA equivalence of one mission: the x86-64 FES against the SVF with vehicle_sim on the host and
# flight_sw cross-built for arm64 running under qemu-aarch64-static, over a pty pair (the serial code
# path, 921600 baud, raw 8N1) in lockstep.
#   equivalence_arm64.sh HOST_BIN ARM64_BUILD MISSION PORT OUT_DIR
# Must hold (else exit 1): the SVF run is valid, both SVF processes saw the same command stream, and
# the verdict, mode sequence, plan outcomes and reasons, touchdown pad and final mode equal the FES's.
# Then either the command stream, touchdown state and plans are bit-identical to the FES's (the result
# we get: docs/target.md), or the first divergent period and its size are reported and the touchdown
# must lie within the bounds below (a library we do not build, Debian's arm64 Ipopt/MUMPS/BLAS, may
# round differently in its last bits: they do, docs/target.md). OUT_DIR/cross_isa.json records which,
# with the wall times and the solve times under emulation.
set -euo pipefail
host_bin=$1 arm64_build=$2 mission=$3 port=$4 out=$5
[ -x "$host_bin/fes" ] && [ -x "$host_bin/vehicle_sim" ] && [ -x "$host_bin/svf_verdict" ] ||
  { echo "equivalence_arm64: $host_bin lacks fes, vehicle_sim or svf_verdict (build them)" >&2; exit 3; }
[ -x "$arm64_build/bin/flight_sw" ] ||
  { echo "equivalence_arm64: $arm64_build/bin/flight_sw missing (cmake --build --preset arm64 --target flight_sw)" >&2; exit 3; }
rm -rf "$out"; mkdir -p "$out"
t0=$(date +%s.%N)
"$host_bin/fes" --mission "$mission" --out "$out/fes" --no-plot > "$out/fes.txt" || true
t1=$(date +%s.%N)
svf_rc=0
FSVF_BIN_DIR=$host_bin FSVF_ARM64_BUILD_DIR=$arm64_build \
  scripts/svf --fsw-target arm64 --mission "$mission" --link pty --mode lockstep --port "$port" \
  --out "$out/svf" --no-build --no-plot > "$out/svf.txt" 2>&1 || svf_rc=$?
t2=$(date +%s.%N)
cat "$out/fes.txt" "$out/svf.txt"
file "$arm64_build/bin/flight_sw" | grep -q "ARM aarch64" ||
  { echo "FAIL $arm64_build/bin/flight_sw is not an aarch64 executable"; exit 1; }
/usr/bin/python3 - "$out" "$mission" "$t0" "$t1" "$t2" "$svf_rc" <<'PY'
import csv, json, sys
out, mission, t0, t1, t2, svf_rc = sys.argv[1], sys.argv[2], *map(float, sys.argv[3:6]), int(sys.argv[6])
fes = json.load(open(f"{out}/fes/summary.json"))
svf = json.load(open(f"{out}/svf/summary.json"))
v, f = svf["details"]["vehicle_sim"], svf["details"]["flight_sw"]
ok = True
def check(cond, what):
    global ok
    print(("ok   " if cond else "FAIL ") + what)
    ok &= bool(cond)

# What must hold whatever the last bits do: the same flight, decided the same way.
check(svf["valid"], "SVF run valid (vehicle_sim host, flight_sw arm64 under qemu, pty lockstep)")
check(v["command_digest"] == f["command_digest"], f"both SVF processes saw the same command stream ({f['command_digest']})")
for k in ["pass", "verdict", "touched_down", "touchdown_pad", "plans_applied", "plan_reasons",
          "min_error_used", "emergency", "final_mode"]:
    check(fes[k] == svf[k], f"SVF {k} == FES {k}: {svf[k]}")
check(fes["flight"]["mode_sequence"] == svf["flight"]["mode_sequence"],
      f"mode sequence == FES: {svf['flight']['mode_sequence']}")
keys = lambda fl: [{k: p.get(k) for k in ("id", "reason", "what", "applied", "t_s")} for p in fl["plans"]]
check(keys(fes["flight"]) == keys(svf["flight"]), f"plan ids, reasons, kinds, applied, times == FES ({len(svf['flight']['plans'])} plans)")

# Bit-identical, or within stated bounds.
pf = json.load(open(f"{out}/fes/plans.json"))
ps = json.load(open(f"{out}/svf/flight_sw/plans.json"))
td_f, td_s = fes["sim"]["touchdown"], v["sim"]["touchdown"]
identical = (f["command_digest"] == fes["command_digest"] and f["commands"] == fes["commands"]
             and td_f == td_s and pf == ps)
result = {"mission": mission, "bit_identical": identical, "commands": f["commands"],
          "fes_commands": fes["commands"], "command_digest_fes": fes["command_digest"],
          "command_digest_svf": f["command_digest"], "wall_s_fes": round(t1 - t0, 2),
          "wall_s_svf_arm64": round(t2 - t1, 2), "svf_exit": svf_rc,
          "solve_ms_svf": [p.get("solve_ms") for p in svf["flight"]["plans"]],
          "solve_ms_fes": [p.get("solve_ms") for p in fes["flight"]["plans"]]}
if identical:
    check(True, f"command stream bit-identical to the x86-64 FES ({f['commands']} commands, digest {f['command_digest']}), "
                f"touchdown state and plans.json identical")
else:
    # First period whose logged command differs, and the largest difference over the flight.
    def rows(p):
        with open(p) as fh:
            return list(csv.DictReader(fh))
    a, b = rows(f"{out}/fes/flight_log.csv"), rows(f"{out}/svf/flight_sw/flight_log.csv")
    cols = [c for c in a[0] if c.startswith(("thrust_cmd", "vane_pitch", "vane_yaw", "vane_roll"))]
    first, dmax = None, {c: 0.0 for c in cols}
    for i, (ra, rb) in enumerate(zip(a, b)):
        for c in cols:
            d = abs(float(ra[c]) - float(rb[c]))
            if d > 0 and first is None:
                first = {"step": int(ra["step {-}"]), "t_s": float(ra["t {s}"]), "column": c, "fes": ra[c], "svf": rb[c]}
            dmax[c] = max(dmax[c], d)
    first_plan = next((i for i, (x, y) in enumerate(zip(pf["plans"], ps["plans"])) if x != y), None)
    # Largest difference of any number in plans.json (node positions, times), absolute and relative.
    diffs = []
    def walk(x, y):
        if isinstance(x, dict) and isinstance(y, dict):
            for k in x: walk(x[k], y.get(k))
        elif isinstance(x, list) and isinstance(y, list):
            for u, w in zip(x, y): walk(u, w)
        elif isinstance(x, float) and isinstance(y, (int, float)) and x != y:
            diffs.append((abs(x - y), abs(x - y) / max(abs(x), 1e-300)))
    walk(pf, ps)
    plan_diff = {"numbers_differing": len(diffs), "max_abs": max((d[0] for d in diffs), default=0.0),
                 "max_rel": max((d[1] for d in diffs), default=0.0)}
    result.update({"first_divergence": first, "max_command_difference": dmax, "first_different_plan": first_plan,
                   "plans_difference": plan_diff})
    print(f"info command streams differ: first logged difference {first}, largest {dmax}, first different plan {first_plan}, plans.json {plan_diff}")
    # Bounds (docs/target.md): last-bit differences of the plans (measured ~1e-13 relative) must stay
    # last-bit sized at touchdown (measured <= 7e-14 m/s, 2e-12 s): within 1e-6 m, m/s, s, deg, 1e-9 fuel.
    check((td_f is None) == (td_s is None), "touchdown in both or in neither")
    if td_f and td_s:
        dr = max(abs(x - y) for x, y in zip(td_f["r_I_m"], td_s["r_I_m"]))
        dv = max(abs(x - y) for x, y in zip(td_f["v_I_mps"], td_s["v_I_mps"]))
        dt, dtilt = abs(td_f["t_s"] - td_s["t_s"]), abs(td_f["tilt_deg"] - td_s["tilt_deg"])
        result["touchdown_difference"] = {"r_m": dr, "v_mps": dv, "t_s": dt, "tilt_deg": dtilt}
        check(dr <= 1e-6 and dv <= 1e-6 and dt <= 1e-6 and dtilt <= 1e-6,
              f"touchdown within bounds: |dr| {dr:.3g} m, |dv| {dv:.3g} m/s, |dt| {dt:.3g} s, |dtilt| {dtilt:.3g} deg")
    if fes["fuel_used_kg"]:
        dfuel = abs(svf["fuel_used_kg"] - fes["fuel_used_kg"]) / fes["fuel_used_kg"]
        result["fuel_difference_rel"] = dfuel
        check(dfuel <= 1e-9, f"fuel within 1e-9 relative ({dfuel:.3g})")
result["ok"] = bool(ok)
json.dump(result, open(f"{out}/cross_isa.json", "w"), indent=1)
print(f"info wall time: FES {t1 - t0:.1f} s, SVF with arm64 flight_sw under qemu {t2 - t1:.1f} s; "
      f"solve_ms under emulation {result['solve_ms_svf']}")
sys.exit(0 if ok else 1)
PY
