#!/usr/bin/python3
"""Soak report: aggregates the real-time SVF runs of a soak folder and the cyclictest baseline into
soak.json and soak.png.  usage: /usr/bin/python3 scripts/soak_report.py SOAK_DIR [--mission M]"""
import argparse
import glob
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from fsvf_version import version_line  # noqa: E402


def read_hist(path):
    hist = {}
    if not os.path.exists(path):
        return hist
    with open(path) as f:
        next(f, None)
        for line in f:
            b, c = line.strip().split(",")
            hist[float(b)] = hist.get(float(b), 0) + int(c)
    return hist


def quantile(hist, p):
    n = sum(hist.values())
    if n == 0:
        return None
    target = p * (n - 1) + 1
    acc = 0
    for b in sorted(hist):
        acc += hist[b]
        if acc >= target:
            return b + 1.0  # upper edge of the 1 us bin
    return max(hist) + 1.0


def read_cyclictest(path):
    hist, overflow, mx = {}, 0, None
    if not os.path.exists(path):
        return hist, overflow, mx
    with open(path) as f:
        for line in f:
            parts = line.split()
            if len(parts) == 2 and parts[0].isdigit() and parts[1].isdigit():
                if int(parts[1]) > 0:
                    hist[float(parts[0])] = hist.get(float(parts[0]), 0) + int(parts[1])
            elif line.startswith("# Max Latencies:"):
                mx = float(parts[-1])
            elif line.startswith("# Histogram Overflows:"):
                overflow = int(parts[-1])
    return hist, overflow, mx


def load_average(path="/proc/loadavg"):
    """1-minute load average (other work on the machine), null if unknown."""
    try:
        with open(path) as f:
            return float(f.read().split()[0])
    except (OSError, ValueError, IndexError):
        return None


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--version", action="version", version=version_line("soak_report.py"))
    ap.add_argument("soak_dir")
    ap.add_argument("--mission", default="")
    ap.add_argument("--seconds", type=float, default=0)
    ap.add_argument("--load", type=int, default=0, help="1: a CPU-bound process ran on the other core")
    ap.add_argument("--cyclictest-interval-us", type=int, default=None, help="the baseline's period")
    a = ap.parse_args()
    runs = sorted(glob.glob(os.path.join(a.soak_dir, "run_*/")), key=lambda p: int(p.rstrip("/").split("_")[-1]))
    lat, exe = {}, {}
    slips = slips_solve = overruns = frames_lost = frames_dropped = crc = 0
    gnc_faults = gnc_fault_cycles = sim_slips = 0
    faults_seen = sim_slips_seen = False  # older binaries do not record them: null, not 0
    sim_late_max_us, sim_rt = None, []
    rss_growth = []
    solves, passes, valid = [], 0, 0
    rss_series = []
    for r in runs:
        fsw = os.path.join(r, "flight_sw")
        for b, c in read_hist(os.path.join(fsw, "wakeup_latency_hist.csv")).items():
            lat[b] = lat.get(b, 0) + c
        for b, c in read_hist(os.path.join(fsw, "execution_time_hist.csv")).items():
            exe[b] = exe.get(b, 0) + c
        try:
            s = json.load(open(os.path.join(r, "summary.json")))
        except (OSError, ValueError):
            continue
        passes += bool(s.get("pass"))
        valid += bool(s.get("valid"))
        f, v = s["details"]["flight_sw"], s["details"]["vehicle_sim"]  # each process's run record
        ex = f["details"].get("executive", {})
        slips += ex.get("slips", 0)
        slips_solve += ex.get("slips_during_solve", 0)
        overruns += ex.get("overruns", 0)
        if "gnc_page_faults" in ex:
            faults_seen = True
            gnc_faults += ex["gnc_page_faults"]
            gnc_fault_cycles += ex.get("gnc_cycles_with_faults", 0)
        t = v["details"].get("timing", {})
        if "slips" in t:
            sim_slips_seen = True
            sim_slips += t["slips"]
        if t.get("max_release_lateness_us") is not None:
            sim_late_max_us = max(sim_late_max_us or 0.0, t["max_release_lateness_us"])
        if "realtime_granted" in t:
            sim_rt.append(bool(t["realtime_granted"]))
        for side in (f, v):
            ls = side["details"].get("counters", {}).get("link", {})
            frames_lost += ls.get("frames_lost", 0)
            frames_dropped += ls.get("frames_dropped_out", 0)
            crc += ls.get("crc_errors", 0)
        if "rss_kb" in f["details"]:
            rss_growth.append(f["details"]["rss_kb"]["growth_after_5s"])
        for p in (f.get("flight") or {}).get("plans", []):
            solves.append(p.get("solve_ms", 0.0))
        rss_path = os.path.join(fsw, "rss.csv")
        if os.path.exists(rss_path):
            with open(rss_path) as fh:
                next(fh, None)
                rss_series.append([tuple(map(float, l.strip().split(","))) for l in fh if l.strip()])
    cyc, cyc_overflow, cyc_max = read_cyclictest(os.path.join(a.soak_dir, "cyclictest.txt"))
    out = {
        "mission": a.mission,
        "seconds": a.seconds,
        "load": bool(a.load),
        "cyclictest_interval_us": a.cyclictest_interval_us,
        "runs": len(runs),
        "runs_valid": valid,
        "runs_pass": passes,
        "gnc_periods": sum(lat.values()),
        "loop_p50_us": quantile(lat, 0.5),
        "loop_p99_us": quantile(lat, 0.99),
        "loop_p999_us": quantile(lat, 0.999),
        "loop_max_us": max(lat) + 1.0 if lat else None,
        "exec_p99_us": quantile(exe, 0.99),
        "exec_max_us": max(exe) + 1.0 if exe else None,
        "cyclictest_samples": sum(cyc.values()),
        "cyclictest_p99_us": quantile(cyc, 0.99),
        "cyclictest_p999_us": quantile(cyc, 0.999),
        "cyclictest_max_us": cyc_max,
        "cyclictest_overflows": cyc_overflow,
        "load_average_1min_start": load_average(os.path.join(a.soak_dir, "loadavg_start")),
        "load_average_1min_end": load_average(),
        "slips": slips,
        "slips_during_solve": slips_solve,
        "overruns": overruns,
        "gnc_page_faults": gnc_faults if faults_seen else None,
        "gnc_cycles_with_faults": gnc_fault_cycles if faults_seen else None,
        # the simulator's own release (its slips are periods it woke > 1 period late; null: not recorded)
        "sim_slips": sim_slips if sim_slips_seen else None,
        "sim_release_late_max_us": sim_late_max_us,
        "sim_realtime_granted": all(sim_rt) if sim_rt else None,
        "rss_growth_kb": max(rss_growth) if rss_growth else None,
        "frames_lost": frames_lost,
        "frames_dropped_out": frames_dropped,
        "crc_errors": crc,
        "solves": len(solves),
        "solve_max_ms": max(solves) if solves else None,
    }
    if out["loop_p999_us"] and out["cyclictest_p999_us"]:
        out["loop_vs_cyclictest_p999"] = out["loop_p999_us"] / out["cyclictest_p999_us"]
    if out["loop_p99_us"] and out["cyclictest_p99_us"]:
        out["loop_vs_cyclictest_p99"] = out["loop_p99_us"] / out["cyclictest_p99_us"]
    with open(os.path.join(a.soak_dir, "soak.json"), "w") as f:
        json.dump(out, f, indent=1)
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    for h, label in ((lat, "G&C wake-up latency (flight_sw)"), (cyc, "cyclictest")):
        if h:
            xs = sorted(h)
            ax[0].step(xs, [h[x] for x in xs], where="post", label=label)
    ax[0].set_xscale("log")
    ax[0].set_yscale("log")
    ax[0].set_xlabel("latency [us]")
    ax[0].set_ylabel("count")
    ax[0].legend()
    for i, series in enumerate(rss_series):
        if series:
            ax[1].plot([t for t, _ in series], [kb for _, kb in series], label=f"run {i}")
    ax[1].set_xlabel("time in run [s]")
    ax[1].set_ylabel("flight_sw RSS [kB]")
    fig.tight_layout()
    fig.savefig(os.path.join(a.soak_dir, "soak.png"), dpi=100)
    print(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
