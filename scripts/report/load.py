"""Strict readers of a campaign folder: runs.csv, solves.csv, summary.json (formats in
docs/campaign_report.md). Every error names file:line:col, the column or key, and the reason."""
import math
import os

from . import csvpos, jsonpos
from .errors import InputError

RUN_COLUMNS = [
    "id", "class", "variant", "vehicle", "index", "seed", "status", "verdict", "reason", "expected",
    "landing_error_m", "touchdown_vz_mps", "tilt_deg", "rate_norm_dps", "fuel_used_kg", "flight_time_s",
    "plans_applied", "solves", "iterations_median", "iterations_max", "solve_ms_median", "solve_ms_mean",
    "solve_ms_max", "solve_ms_min", "replan_reasons", "modes", "emergency", "min_error", "infeasibility",
    "command_digest", "wall_s", "facility", "requirements", "factor", "rerun", "touchdown_r_east_m",
    "touchdown_r_north_m", "pad_east_m", "pad_north_m"]
# After the d.NAME columns (appended later, in this order; older files end at the d.NAME columns):
# the truth's braking certificate at the first propulsion fault in flight (docs/campaign.md).
RUN_TAIL_COLUMNS = ["fault_t_s", "fault_h_m", "fault_v_up_mps", "fault_twr", "braking_bound_mps",
                    "braking_soft_at_m"]
SOLVE_COLUMNS = ["id", "facility", "index", "reason", "kind", "status", "iterations", "solve_ms"]

ENUMS = {"status": ("passed", "failed", "errored"), "class": ("1D", "3D", "RTG"),
         "variant": ("nominal", "robust", "fault"), "vehicle": ("single", "triple"),
         "emergency": ("0", "1"), "min_error": ("0", "1")}
REQUIRED = ("id", "class", "variant", "vehicle", "index", "seed", "status", "facility")
INTS = ("index", "seed", "plans_applied", "solves", "iterations_max")
FLOATS = ("landing_error_m", "touchdown_vz_mps", "tilt_deg", "rate_norm_dps", "fuel_used_kg",
          "flight_time_s", "iterations_median", "solve_ms_median", "solve_ms_mean", "solve_ms_max",
          "solve_ms_min", "wall_s", "touchdown_r_east_m", "touchdown_r_north_m", "pad_east_m",
          "pad_north_m") + tuple(RUN_TAIL_COLUMNS)
LISTS = ("replan_reasons", "modes", "requirements")
CLASSES = ENUMS["class"]


def _number(path, cell, name, kind):
    text, line, col, _ = cell
    try:
        v = int(text) if kind is int else float(text)
    except ValueError:
        raise InputError(path, line, col, name, f"not {'an integer' if kind is int else 'a number'}: {text!r}")
    if kind is float and not math.isfinite(v):
        raise InputError(path, line, col, name, f"not a finite number: {text!r}")
    return v


def _table(path, expected, allow_dispersed, tail=()):
    records = csvpos.read(path)
    if not records:
        raise InputError(path, 1, 1, None, "empty file: no header row")
    header = [c[0] for c in records[0]]
    for k, name in enumerate(expected):
        if k >= len(header):
            raise InputError(path, 1, records[0][-1][2], name, f"missing column (column {k + 1} expected)")
        if header[k] != name:
            raise InputError(path, 1, records[0][k][2], header[k], f"column {k + 1} must be '{name}'")
    extra = header[len(expected):]
    n_tail = len(tail) if tail and extra[-len(tail):] == list(tail) else 0
    for k, name in enumerate(extra[:len(extra) - n_tail], len(expected)):
        if not allow_dispersed or not name.startswith("d.") or len(name) < 3:
            what = "d.NAME, then " + ", ".join(tail) if tail else "d.NAME"
            raise InputError(path, 1, records[0][k][2], name, f"unexpected column (only {what} may follow)")
    if len(set(header)) != len(header):
        dup = next(h for h in header if header.count(h) > 1)
        raise InputError(path, 1, records[0][header.index(dup)][2], dup, "duplicate column")
    rows = []
    for rec in records[1:]:
        if len(rec) != len(header):
            raise InputError(path, rec[0][1], rec[0][2], None,
                             f"{len(rec)} fields, the header has {len(header)}")
        rows.append(dict(zip(header, rec)))
    return header, rows


def read_runs(path):
    """Rows as dicts: numbers as int/float, empty cells None, lists split on ';', d.* as float."""
    header, raw = _table(path, RUN_COLUMNS, True, RUN_TAIL_COLUMNS)
    dispersed = [h for h in header if h.startswith("d.")]
    rows, seen = [], set()
    for r in raw:
        row = {"_line": r["id"][1]}
        for name, cell in r.items():
            text, line, col, _ = cell
            if text == "":
                if name in REQUIRED:
                    raise InputError(path, line, col, name, "empty (required)")
                row[name] = [] if name in LISTS else None
                continue
            if name in ENUMS and text not in ENUMS[name]:
                raise InputError(path, line, col, name, f"{text!r} not one of {', '.join(ENUMS[name])}")
            if name in INTS:
                row[name] = _number(path, cell, name, int)
            elif name in FLOATS or name in dispersed:
                row[name] = _number(path, cell, name, float)
            elif name in LISTS:
                row[name] = text.split(";")
            elif name in ("emergency", "min_error"):
                row[name] = text == "1"
            elif name == "factor":
                fname, eq, fval = text.partition("=")
                if not eq or not fname:
                    raise InputError(path, line, col, name, f"{text!r} is not NAME=VALUE")
                row["factor"] = (fname, _number(path, (fval, line, col + len(fname) + 1, False), name, float))
            else:
                row[name] = text
        key = (row["id"], row["facility"])
        if key in seen:
            raise InputError(path, r["id"][1], r["id"][2], "id",
                             f"duplicate row {row['id']!r} for facility {row['facility']!r}")
        seen.add(key)
        rows.append(row)
    return rows, dispersed


def read_solves(path):
    _, raw = _table(path, SOLVE_COLUMNS, False)
    rows = []
    for r in raw:
        row = {}
        for name, cell in r.items():
            text, line, col, _ = cell
            if text == "":
                if name in ("id", "facility", "status"):
                    raise InputError(path, line, col, name, "empty (required)")
                row[name] = None
            elif name in ("index", "iterations"):
                row[name] = _number(path, cell, name, int)
            elif name == "solve_ms":
                row[name] = _number(path, cell, name, float)
            else:
                row[name] = text
        rows.append(row)
    return rows


# summary.json: (path pattern, type). '*' is any key of a mapping, '#' any index of a list.
NUM = (int, float)
_SUMMARY_SCHEMA = [
    (("campaign",), str), (("campaign_seed",), int), (("facility",), str), (("planned",), int),
    (("passed",), int), (("failed",), int), (("errored",), int), (("reconciled",), bool),
    (("wall_time_s",), NUM + (type(None),)), (("scenarios_per_s",), NUM + (type(None),)),
    (("jobs",), (int, type(None))), (("git_revision",), str),
    (("groups",), list), (("groups", "#", "class"), str), (("groups", "#", "variant"), str),
    (("groups", "#", "vehicle"), str), (("groups", "#", "planned"), int), (("groups", "#", "passed"), int),
    (("groups", "#", "failed"), int), (("groups", "#", "errored"), int),
    (("statistics",), dict), (("statistics", "overall"), dict),
    (("statistics", "*", "n"), int), (("statistics", "*", "passed"), int),
    (("statistics", "*", "failed"), int), (("statistics", "*", "cp_upper_95"), NUM + (type(None),)),
    (("solver",), dict), (("solver", "*", "solves"), int),
    (("solver", "*", "solve_ms"), dict), (("solver", "*", "iterations"), dict),
    (("solver", "*", "solve_ms", "median"), NUM + (type(None),)),
    (("solver", "*", "solve_ms", "mean"), NUM + (type(None),)),
    (("solver", "*", "solve_ms", "max"), NUM + (type(None),)),
    (("solver", "*", "solve_ms", "min"), NUM + (type(None),)),
    (("solver", "*", "iterations", "median"), NUM + (type(None),)),
    (("solver", "*", "iterations", "mean"), NUM + (type(None),)),
    (("solver", "*", "iterations", "max"), NUM + (type(None),)),
    (("solver", "*", "iterations", "min"), NUM + (type(None),)),
    (("requirements",), list), (("requirements", "#", "id"), str), (("requirements", "#", "text"), str),
    (("requirements", "#", "scenarios"), int), (("requirements", "#", "passed"), int),
    (("requirements", "#", "failed"), int),
    (("coverage",), dict), (("coverage", "modes"), dict), (("coverage", "modes", "*"), int),
    (("coverage", "transitions"), dict), (("coverage", "transitions", "*"), int),
    (("coverage", "replan_reasons"), dict), (("coverage", "replan_reasons", "*"), int),
    (("coverage", "emergency_landings"), int), (("coverage", "min_error_landings"), int),
    (("coverage", "declared_infeasible"), int), (("coverage", "never_exercised"), list),
    (("coverage", "never_exercised", "#"), str),
    (("failures",), list), (("failures", "#", "id"), str), (("failures", "#", "status"), str),
    (("failures", "#", "reason"), (str, type(None))), (("failures", "#", "rerun"), (str, type(None))),
]
# Keys campaign merge writes that older summaries (and the fixture before them) lack: checked when
# present. A '?' step may be absent.
_SUMMARY_SCHEMA += [
    (("requirements", "#", "?criterion"), str), (("requirements", "#", "?errored"), int),
    (("coverage", "?cannot_brake"), dict), (("coverage", "?cannot_brake", "*"), int),
    (("?svf_lockstep",), dict), (("?svf_lockstep", "rows"), int), (("?svf_lockstep", "same"), int),
    (("?svf_lockstep", "mismatches"), list), (("?svf_lockstep", "mismatches", "#", "id"), str),
    (("?svf_lockstep", "mismatches", "#", "why"), str),
    (("failures", "#", "?class"), str), (("failures", "#", "?variant"), str),
    (("failures", "#", "?criteria"), list), (("failures", "#", "?criteria", "#"), str),
    (("failures", "#", "?run_folder"), (str, type(None))), (("failures", "#", "?make_run_folder"), str),
    (("?limits",), dict), (("?limits", "*"), (dict, type(None))),
]


def _type_name(t):
    ts = t if isinstance(t, tuple) else (t,)
    names = {int: "integer", float: "number", str: "string", bool: "true/false", list: "list",
             dict: "object", type(None): "null"}
    return " or ".join(dict.fromkeys(names[x] for x in ts))


def _check(path, pos, doc, pattern, typ):
    def walk(node, i, here):
        if i == len(pattern):
            ts = typ if isinstance(typ, tuple) else (typ,)
            ok = (bool in ts) if isinstance(node, bool) else isinstance(node, ts)  # JSON true is no number
            if not ok:
                line, col = pos.of(here)
                raise InputError(path, line, col, ".".join(map(str, here)),
                                 f"must be {_type_name(typ)}, found {type(node).__name__}")
            return
        step = pattern[i]
        if step == "*":
            if isinstance(node, dict):
                for k, v in node.items():
                    walk(v, i + 1, here + (k,))
            return
        if step == "#":
            if isinstance(node, list):
                for k, v in enumerate(node):
                    walk(v, i + 1, here + (k,))
            return
        if not isinstance(node, dict):
            return  # the parent's type is checked by its own entry
        if step.startswith("?"):
            step = step[1:]
            if step not in node:
                return
        if step not in node:
            line, col = pos.of(here)
            raise InputError(path, line, col, ".".join(map(str, here + (step,))), "missing key")
        walk(node[step], i + 1, here + (step,))

    walk(doc, 0, ())


def read_summary(path):
    doc, pos = jsonpos.load(path)
    if not isinstance(doc, dict):
        raise InputError(path, 1, 1, None, "the top level must be an object")
    for pattern, typ in _SUMMARY_SCHEMA:
        _check(path, pos, doc, pattern, typ)
    for c in CLASSES:
        if c not in doc["statistics"]:
            line, col = pos.of(("statistics",))
            raise InputError(path, line, col, f"statistics.{c}", "missing key")
    for k, g in enumerate(doc["groups"]):
        for name in ("class", "variant", "vehicle"):
            if g[name] not in ENUMS[name]:
                line, col = pos.of(("groups", k, name))
                raise InputError(path, line, col, f"groups.{k}.{name}",
                                 f"{g[name]!r} not one of {', '.join(ENUMS[name])}")
    return doc, pos


def read_campaign(folder):
    """The three inputs of the report; raises InputError on the first problem found."""
    if not os.path.isdir(folder):
        raise InputError(folder, None, None, None, "not a folder")
    summary, _ = read_summary(os.path.join(folder, "summary.json"))
    runs, dispersed = read_runs(os.path.join(folder, "runs.csv"))
    solves = read_solves(os.path.join(folder, "solves.csv"))
    return summary, runs, dispersed, solves
