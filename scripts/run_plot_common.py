"""Shared by the run plots (plot_trajectory.py, plot_timeseries.py): finding a run folder's files,
reading the `name {unit}` CSV logs, and the title that carries the run kind and the verdict."""
import csv
import json
import os

import numpy as np

# Where each file sits: the run folder itself (FES) or a process's subfolder (SVF: scripts/svf).
SUBFOLDERS = {
    "log.csv": ("vehicle_sim",),
    "plans.json": ("flight_sw",),
    "flight_log.csv": ("flight_sw",),
    "events.csv": ("flight_sw",),
    "config.resolved.yaml": ("vehicle_sim", "flight_sw"),
}


def find_run_files(run_dir, name):
    """Every RUN_DIR/name and RUN_DIR/<subfolder>/name (SVF) that exists, the top folder first."""
    if run_dir is None:
        return []
    paths = [os.path.join(run_dir, name)] + [os.path.join(run_dir, d, name) for d in SUBFOLDERS.get(name, ())]
    return [p for p in paths if os.path.isfile(p)]


def find_run_file(run_dir, name):
    """RUN_DIR/name, else RUN_DIR/<subfolder>/name (SVF), else None."""
    found = find_run_files(run_dir, name)
    return found[0] if found else None


def find_summary(run_dir=None, near=()):
    """summary.json of a run: RUN_DIR's, else beside (or one folder above, for SVF subfolders) the
    given files. The top-level SVF summary is preferred to a process's own."""
    candidates = []
    if run_dir:
        candidates.append(os.path.join(run_dir, "summary.json"))
    for f in near:
        if not f:
            continue
        d = os.path.dirname(os.path.abspath(f))
        if os.path.basename(d) in ("vehicle_sim", "flight_sw"):
            candidates.append(os.path.join(os.path.dirname(d), "summary.json"))
        candidates.append(os.path.join(d, "summary.json"))
    for c in candidates:
        if os.path.isfile(c):
            return c
    return None


def read_summary(path):
    if not path or not os.path.isfile(path):
        return {}
    with open(path) as f:
        return json.load(f)


def read_csv_log(path):
    """{name: column} and {name: unit} of a `name {unit}` CSV log; non-numeric columns stay strings."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        rows = [row for row in reader if row]
    names, units = [], {}
    for h in header:
        name, _, unit = h.partition(" {")
        name = name.strip()
        names.append(name)
        units[name] = unit.rstrip("}").strip()
    cols = {}
    for i, n in enumerate(names):
        raw = [r[i] if i < len(r) else "" for r in rows]
        try:
            cols[n] = np.array([float(x) for x in raw])
        except ValueError:
            cols[n] = np.array(raw, dtype=object)
    return cols, units


def run_kind(summary):
    """FES / SVF lockstep / SVF real time; older summaries without `run_kind` are recognised by
    their keys (only the FES reports a realtime factor; the SVF verdict copies the link mode). A key
    can be present and null (an absent fact), so values are tested, not keys."""
    kind = summary.get("run_kind")
    if kind:
        return kind
    if summary.get("producer") == "fes" or summary.get("realtime_factor") is not None:
        return "FES"
    mode = summary.get("mode") or summary.get("vehicle_sim", {}).get("mode", "")
    if mode == "lockstep":
        return "SVF lockstep"
    if mode in ("realtime", "real_time", "real time"):
        return "SVF real time"
    return "run"


def verdict(summary):
    """PASS / FAIL / INVALID / no verdict: an invalid run (link lost, peer gone) has no pass or fail."""
    if summary.get("valid") is False:
        return "INVALID"
    p = summary.get("pass")
    if p is True:
        return "PASS"
    if p is False:
        return "FAIL"
    return "no verdict"


def run_title(summary, what, mission=None):
    """'<what>: <mission> | <run kind> | <verdict>', e.g. 'fig9c_retarget_engine_fault | FES | PASS'.
    A campaign row's run folder (summary.json details.campaign) names the row, and a failure its first
    reason: 'RTG-fault-single-0060 (fig9b_retarget) | FES | FAIL: landing error 32.1 m > 1.000 m'."""
    name = summary.get("mission") or mission or "run"
    row = (summary.get("details") or {}).get("campaign") or {}
    if row.get("id"):
        name = f"{row['id']} ({name})"
    v = verdict(summary)
    failures = summary.get("failures") or []
    if v == "FAIL" and failures:
        first = str(failures[0])
        v += ": " + (first if len(first) <= 70 else first[:67] + "...")
    elif v == "INVALID" and summary.get("invalid_reason"):
        reason = str(summary["invalid_reason"])
        v += ": " + (reason if len(reason) <= 70 else reason[:67] + "...")
    return f"{what}{': ' if what else ''}{name}  |  {run_kind(summary)}  |  {v}"
