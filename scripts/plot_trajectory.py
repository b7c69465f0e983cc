#!/usr/bin/python3
"""Figure-9-style plot of a run folder: flown path solid, every computed trajectory dotted in its own
colour, takeoff/landing/abort pads as dots, glide-slope cones. Reads log.csv and plans.json; the
title carries the run kind and the verdict from summary.json.

usage: /usr/bin/python3 scripts/plot_trajectory.py RUN_DIR [--out FILE.png]
       /usr/bin/python3 scripts/plot_trajectory.py --log SIM/log.csv --plans FSW/plans.json --out FILE.png
           [--summary summary.json]
(an SVF run keeps the flown path in vehicle_sim/log.csv and the plans in flight_sw/plans.json; RUN_DIR
finds them there, and summary.json is looked for in RUN_DIR or above vehicle_sim/)
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import run_plot_common as rpc  # noqa: E402
from fsvf_version import version_line  # noqa: E402


def read_log(path):
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        names = [h.split(" {")[0].strip() for h in header]
        rows = [[float(x) for x in row] for row in reader if row]
    data = np.array(rows) if rows else np.zeros((0, len(names)))
    return {n: data[:, i] for i, n in enumerate(names)}


def cone(ax, apex, slope_deg, height, color):
    # r_up - apex_up >= tan(gs) * |r_h - apex_h|: radius grows as height / tan(gs).
    t = math.tan(math.radians(slope_deg))
    if t <= 0:
        return
    theta = np.linspace(0, 2 * math.pi, 40)
    for h in np.linspace(height / 4, height, 4):
        rad = h / t
        ax.plot(apex[1] + rad * np.cos(theta), apex[2] + rad * np.sin(theta), apex[0] + h,
                color=color, lw=0.4, alpha=0.5)
    for a in np.linspace(0, 2 * math.pi, 9)[:-1]:
        rad = height / t
        ax.plot([apex[1], apex[1] + rad * math.cos(a)], [apex[2], apex[2] + rad * math.sin(a)],
                [apex[0], apex[0] + height], color=color, lw=0.4, alpha=0.5)


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--version", action="version", version=version_line("plot_trajectory.py"))
    p.add_argument("run_dir", nargs="?", default=None)
    p.add_argument("--log", default=None, help="simulator log.csv (default RUN_DIR/log.csv)")
    p.add_argument("--plans", default=None, help="plans.json (default RUN_DIR/plans.json)")
    p.add_argument("--summary", default=None, help="summary.json (default: found beside the run's files)")
    p.add_argument("--out", default=None)
    args = p.parse_args()
    if args.run_dir is None and (args.log is None or args.plans is None or args.out is None):
        p.error("give RUN_DIR, or --log, --plans and --out")
    log_path = args.log or rpc.find_run_file(args.run_dir, "log.csv") or os.path.join(args.run_dir, "log.csv")
    plans_path = args.plans or rpc.find_run_file(args.run_dir, "plans.json") or os.path.join(args.run_dir, "plans.json")
    log = read_log(log_path)
    with open(plans_path) as f:
        plans = json.load(f)
    summary = rpc.read_summary(args.summary or rpc.find_summary(args.run_dir, near=(log_path, args.out)))

    fig = plt.figure(figsize=(9, 7))
    ax = fig.add_subplot(111, projection="3d")
    ax.plot(log["r_east"], log["r_north"], log["r_up"], "k-", lw=1.8, label="flown")
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, plan in enumerate(plans.get("plans", [])):
        r = np.array(plan["r_I_m"])
        if r.size == 0:
            continue
        c = colors[i % len(colors)]
        ax.plot(r[:, 1], r[:, 2], r[:, 0], ":", color=c, lw=1.5,
                label=f"plan {plan['id']} t={plan['t_apply_s']:.1f} s ({plan['reason']}, {plan['status']})")
    top = max(float(np.max(log["r_up"])) if log["r_up"].size else 10.0, 10.0)
    for pad in plans.get("pads", []):
        r = pad["r_I_m"]
        kind = pad["name"]
        style = {"takeoff": ("o", "tab:green"), "landing": ("o", "tab:red")}.get(kind, ("o", "tab:orange"))
        ax.scatter([r[1]], [r[2]], [r[0]], marker=style[0], color=style[1], s=40, label=f"{kind} pad '{pad.get('pad', kind)}'")
        if pad.get("cone", False):
            cone(ax, r, plans.get("glide_slope_deg", 0.0), 0.35 * top, style[1])
    ax.set_xlabel("East [m]")
    ax.set_ylabel("North [m]")
    ax.set_zlabel("Up [m]")
    ax.set_title(rpc.run_title(summary, "", plans.get("title", "run")), fontsize=10)
    ax.legend(fontsize=7, loc="upper left")
    out = args.out or os.path.join(args.run_dir, "trajectory.png")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
