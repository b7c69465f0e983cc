#!/usr/bin/python3
"""Synthetic campaign folder for the report's tests: runs.csv, solves.csv and summary.json in the
campaign formats (docs/campaign_report.md), with known numbers, from a fixed seed.
usage: make_fixture.py DIR
Rows: 18 groups (class x variant x vehicle) x 6 Monte Carlo rows (d.* columns; landing error grows
with d.dispersions.drag_scale by construction), 2 dispersion factors x 4 values x 3 rows, and an
svf-lockstep copy of the first 6 rows (one with another command digest). 3 failed, 1 errored.
Counts and statistics in summary.json are computed here from the rows; the Clopper-Pearson bound by
bisection on the binomial CDF (independent of the campaign executable)."""
import csv
import json
import math
import os
import random
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from report.load import RUN_COLUMNS, RUN_TAIL_COLUMNS, SOLVE_COLUMNS  # noqa: E402  (the column order is the format)

DISPERSED = ["d.initial.mass_kg", "d.dispersions.drag_scale", "d.sensors.noise_scale"]
REQS = [("REQ-LAND-001", "landing error <= 1 m"), ("REQ-LAND-002", "touchdown speed 0.5 +- 0.1 m/s"),
        ("REQ-LAND-003", "upright at touchdown (tilt <= 10 deg)"), ("REQ-SAFE-001", "infeasibility declared")]


def binom_cdf(k, n, p):
    if p <= 0.0:
        return 1.0
    if p >= 1.0:
        return 1.0 if k >= n else 0.0
    return sum(math.exp(math.lgamma(n + 1) - math.lgamma(i + 1) - math.lgamma(n - i + 1)
                        + i * math.log(p) + (n - i) * math.log1p(-p)) for i in range(k + 1))


def cp_upper_95(failed, n):
    """One-sided 95 % Clopper-Pearson upper bound: the p with P(X <= failed | n, p) = 0.05."""
    if n == 0:
        return None
    if failed == n:
        return 1.0
    lo, hi = 0.0, 1.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        (lo, hi) = (mid, hi) if binom_cdf(failed, n, mid) > 0.05 else (lo, mid)
    return 0.5 * (lo + hi)


def make(folder):
    rng = random.Random(13)
    rows, solves = [], []
    index = 0

    def row(cls, variant, vehicle, status, factor=None, facility="fes"):
        nonlocal index
        rid = f"{cls}-{variant}-{vehicle}-{index:04d}"
        d = {"d.initial.mass_kg": round(rng.gauss(80.0, 1.0), 3),
             "d.dispersions.drag_scale": round(rng.uniform(0.8, 1.2), 4),
             "d.sensors.noise_scale": round(rng.uniform(0.5, 3.0), 3)}
        if factor:
            d["d." + factor[0]] = factor[1]  # the factor is one of the dispersed values
        err = 0.1 + 0.6 * (d["d.dispersions.drag_scale"] - 0.8) + rng.uniform(0.0, 0.05)
        ang = rng.uniform(0, 2 * math.pi)
        pad_e, pad_n = rng.choice([(0.0, 0.0), (50.0, -20.0), (-100.0, 100.0)])
        touched = status != "errored"
        if status == "failed":
            err = 1.5 + rng.uniform(0, 0.5)
        r = {c: "" for c in RUN_COLUMNS}
        r.update({"id": rid, "class": cls, "variant": variant, "vehicle": vehicle, "index": index,
                  "seed": 1000 + index, "status": status,
                  "verdict": {"passed": "pass", "failed": "fail", "errored": "invalid"}[status],
                  "reason": {"passed": "", "failed": "landing error 1.7 m > 1 m",
                             "errored": "worker killed (signal 9)"}[status],
                  "expected": "land", "facility": facility,
                  "replan_reasons": "first_plan;phase_change" + (";retarget" if cls == "RTG" else ""),
                  "modes": "engine_off;engine_startup;takeoff;optimal;landing;idle",
                  "emergency": "0", "min_error": "1" if status == "failed" else "0",
                  "infeasibility": "", "command_digest": f"{rng.getrandbits(64):016x}",
                  "wall_s": f"{rng.uniform(0.1, 0.3):.3f}",
                  "requirements": "REQ-LAND-001;REQ-LAND-002;REQ-LAND-003",
                  "factor": f"{factor[0]}={factor[1]}" if factor else "",
                  "rerun": f"build/bin/campaign rerun {rid} --campaign config/campaigns/test_plan.yaml",
                  "pad_east_m": pad_e, "pad_north_m": pad_n})
        n_solves = 3 if cls == "RTG" else 2
        iters = [rng.randint(8, 40) for _ in range(n_solves)]
        ms = [round(rng.uniform(5, 60), 3) for _ in range(n_solves)]
        if touched:
            r.update({"landing_error_m": round(err, 4), "touchdown_vz_mps": round(rng.gauss(-0.5, 0.03), 4),
                      "tilt_deg": round(abs(rng.gauss(0, 1.5)), 3), "rate_norm_dps": round(abs(rng.gauss(0, 2)), 3),
                      "fuel_used_kg": round(rng.uniform(2, 6), 3), "flight_time_s": round(rng.uniform(20, 60), 2),
                      "touchdown_r_east_m": round(pad_e + err * math.cos(ang), 4),
                      "touchdown_r_north_m": round(pad_n + err * math.sin(ang), 4)})
        r.update({"plans_applied": n_solves, "solves": n_solves, "iterations_median": sorted(iters)[n_solves // 2],
                  "iterations_max": max(iters), "solve_ms_median": sorted(ms)[n_solves // 2],
                  "solve_ms_mean": round(sum(ms) / n_solves, 3), "solve_ms_max": max(ms), "solve_ms_min": min(ms)})
        r.update(d)
        # The braking certificate after the d.* columns: fault rows only (empty otherwise).
        r.update({c: "" for c in RUN_TAIL_COLUMNS})
        if variant == "fault" and touched:
            r.update({"fault_t_s": round(rng.uniform(10, 30), 3), "fault_h_m": round(rng.uniform(5, 80), 3),
                      "fault_v_up_mps": round(rng.uniform(-10, 5), 3), "fault_twr": round(rng.uniform(1.05, 1.4), 3),
                      "braking_bound_mps": "", "braking_soft_at_m": round(rng.uniform(1, 40), 3)})
        reasons = ["first_plan", "phase_change", "retarget"]
        for k in range(n_solves):
            solves.append({"id": rid, "facility": facility, "index": k, "reason": reasons[k], "kind": "min_fuel",
                           "status": "infeasible" if (factor and factor[1] >= 1.3 and k == 1) else "success",
                           "iterations": iters[k], "solve_ms": ms[k]})
        index += 1
        rows.append(r)
        return r

    statuses = {5: "failed", 40: "failed", 77: "failed", 100: "errored"}
    k = 0
    for cls in ("1D", "3D", "RTG"):
        for variant in ("nominal", "robust", "fault"):
            for vehicle in ("single", "triple"):
                for _ in range(6):
                    row(cls, variant, vehicle, statuses.get(k, "passed"))
                    k += 1
    for name, values in (("dispersions.drag_scale", (0.8, 1.0, 1.2, 1.4)),
                         ("sensors.noise_scale", (1.0, 2.0, 3.0, 4.0))):
        for v in values:
            for _ in range(3):
                row("3D", "robust", "single", "passed", factor=(name, v))
    # svf-lockstep copies of the first 6 rows: same verdicts, one digest differs.
    for src in [dict(r) for r in rows[:6]]:
        src["facility"] = "svf-lockstep"
        if src["id"].endswith("0003"):
            src["command_digest"] = "0" * 16
        rows.append(src)
        solves.extend(dict(s, facility="svf-lockstep") for s in list(solves) if s["id"] == src["id"] and s["facility"] == "fes")

    header = RUN_COLUMNS + DISPERSED + RUN_TAIL_COLUMNS
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "runs.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=header, extrasaction="ignore", lineterminator="\n")
        w.writeheader()
        for r in rows:
            w.writerow(r)
    with open(os.path.join(folder, "solves.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=SOLVE_COLUMNS, lineterminator="\n")
        w.writeheader()
        w.writerows(solves)

    fes = [r for r in rows if r["facility"] == "fes"]
    def count(rs, st):
        return sum(1 for r in rs if r["status"] == st)
    groups = []
    for cls in ("1D", "3D", "RTG"):
        for variant in ("nominal", "robust", "fault"):
            for vehicle in ("single", "triple"):
                g = [r for r in fes if (r["class"], r["variant"], r["vehicle"]) == (cls, variant, vehicle)]
                groups.append({"class": cls, "variant": variant, "vehicle": vehicle, "planned": len(g),
                               "passed": count(g, "passed"), "failed": count(g, "failed"), "errored": count(g, "errored")})
    statistics = {}
    for name, g in [(c, [r for r in fes if r["class"] == c]) for c in ("1D", "3D", "RTG")] + [("overall", fes)]:
        n, p = len(g), count(g, "passed")
        e = count(g, "errored")  # errored rows count as failures in the bound (as campaign merge does)
        statistics[name] = {"n": n, "passed": p, "failed": n - p - e, "errored": e, "cp_upper_95": cp_upper_95(n - p, n)}

    def dist(xs):
        xs = sorted(xs)
        n = len(xs)
        med = xs[n // 2] if n % 2 else 0.5 * (xs[n // 2 - 1] + xs[n // 2])
        return {"median": med, "mean": sum(xs) / n, "max": xs[-1], "min": xs[0]}
    solver = {}
    for fac in ("fes", "svf-lockstep"):
        ss = [s for s in solves if s["facility"] == fac]
        solver[fac] = {"solves": len(ss), "solve_ms": dist([s["solve_ms"] for s in ss]),
                       "iterations": dist([s["iterations"] for s in ss])}
    reqs = []
    for rid, text in REQS:
        g = [r for r in fes if rid in r["requirements"].split(";")]
        reqs.append({"id": rid, "text": text, "criterion": "outcome", "scenarios": len(g),
                     "passed": count(g, "passed"), "failed": len(g) - count(g, "passed") - count(g, "errored"),
                     "errored": count(g, "errored")})
    summary = {
        "campaign": "fixture", "campaign_seed": 1, "facility": "fes", "planned": len(fes),
        "passed": count(fes, "passed"), "failed": count(fes, "failed"), "errored": count(fes, "errored"),
        "reconciled": True, "wall_time_s": 12.3456, "scenarios_per_s": len(fes) / 12.3456, "jobs": 2,
        "git_revision": "0123456789abcdef", "groups": groups, "statistics": statistics, "solver": solver,
        "requirements": reqs,
        "coverage": {"modes": {"engine_off": len(fes), "takeoff": len(fes) - 1, "optimal": len(fes) - 1,
                               "landing": len(fes) - 1, "emergency": 0},
                     "transitions": {"engine_off->engine_startup": len(fes), "takeoff->optimal": len(fes) - 1,
                                     "optimal->emergency": 0},
                     "replan_reasons": {"first_plan": len(fes), "retarget": 36, "propulsion_fault": 0},
                     "emergency_landings": 0, "min_error_landings": 3, "declared_infeasible": 0,
                     "cannot_brake": {"declared_certified": 0, "declared_not_certified": 0, "certified_not_declared": 0},
                     "never_exercised": ["mode emergency", "transition optimal->emergency",
                                         "replan propulsion_fault"]},
        "failures": [{"id": r["id"], "status": r["status"], "reason": r["reason"], "rerun": r["rerun"]}
                     for r in fes if r["status"] != "passed"]}
    # campaign merge's comparison of the SVF rows with the FES rows (the 0003 digest differs)
    svf = [r for r in rows if r["facility"] == "svf-lockstep"]
    bad = [r["id"] for r in svf if r["command_digest"] == "0" * 16]
    summary["svf_lockstep"] = {"rows": len(svf), "same": len(svf) - len(bad),
                               "mismatches": [{"id": i, "why": "FES pass, SVF pass: another command digest"}
                                              for i in bad]}
    with open(os.path.join(folder, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: make_fixture.py DIR")
    make(sys.argv[1])
