"""The static report page (no JavaScript). Every number taken from summary.json sits in a cell with
data-key="path.in.summary" so the browser test can compare it with the file."""
import collections
import os
import re

from . import failures, fmt, plots, stats
from .fmt import esc, num, td

SOLVE_OK = ("success", "acceptable")
METRICS = ("landing_error_m", "touchdown_vz_mps", "tilt_deg", "fuel_used_kg", "iterations_median",
           "iterations_max", "plans_applied")
CSS = """body{font-family:sans-serif;margin:24px;max-width:1350px}
table{border-collapse:collapse;margin:8px 0 16px}td,th{border:1px solid #bbb;padding:3px 8px;text-align:right}
th{background:#eee}td.t{text-align:left}.bad{background:#fdd}.ok{background:#dfd}
code{font-size:12px}img{border:1px solid #ddd;margin:4px}h2{border-bottom:2px solid #444}"""


def _slug(s):
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", s)


def _table(head, rows_html, cls=None):
    c = f' class="{cls}"' if cls else ""
    return (f"<table{c}><tr>" + "".join(f"<th>{esc(h)}</th>" for h in head) + "</tr>\n"
            + "\n".join(f"<tr>{r}</tr>" for r in rows_html) + "</table>")


def _header(s):
    keys = ["campaign", "campaign_seed", "facility", "git_revision", "planned", "passed", "failed",
            "errored", "reconciled", "wall_time_s", "scenarios_per_s", "jobs"]
    rows = [f'<td class="t">{esc(k)}</td>' + td(s[k], k, "t" if isinstance(s[k], str) else None) for k in keys]
    return "<h2>Campaign</h2>" + _table(["key", "value"], rows)


def _statistics(s):
    out = ["<h2>Statistical statement</h2>",
           "<p>k of n scenarios passed and the one-sided 95 % Clopper-Pearson upper bound on the "
           "probability that a scenario of the class fails (summary.json <code>statistics</code>).</p>"]
    rows, sentences = [], []
    has_errored = any("errored" in st for st in s["statistics"].values())  # the merge may add it
    order = [c for c in ("1D", "3D", "RTG") if c in s["statistics"]] + \
        sorted(k for k in s["statistics"] if k not in ("1D", "3D", "RTG", "overall")) + ["overall"]
    for c in order:
        st = s["statistics"][c]
        p = f"statistics.{c}"
        rows.append(f'<td class="t">{esc(c)}</td>' + td(st["n"], p + ".n") + td(st["passed"], p + ".passed")
                    + td(st["failed"], p + ".failed")
                    + (td(st["errored"], p + ".errored") if has_errored else "")
                    + td(st["cp_upper_95"], p + ".cp_upper_95"))
        sentences.append(f"<li>{esc(c)}: {num(st['passed'])} of {num(st['n'])} passed; failure probability "
                         f"&le; {num(st['cp_upper_95'])} at 95 % confidence (one-sided Clopper-Pearson).</li>")
    head = ["class", "n", "passed", "failed"] + (["errored"] if has_errored else []) + ["CP upper 95 % (p_fail)"]
    return "\n".join(out) + _table(head, rows) + \
        "<ul>" + "".join(sentences) + "</ul>"


def _groups(s):
    rows = []
    for k, g in enumerate(s["groups"]):
        p = f"groups.{k}"
        bad = g["failed"] + g["errored"] > 0
        rows.append(td(g["class"], p + ".class", "t") + td(g["variant"], p + ".variant", "t")
                    + td(g["vehicle"], p + ".vehicle", "t") + td(g["planned"], p + ".planned")
                    + td(g["passed"], p + ".passed", "ok" if not bad else None)
                    + td(g["failed"], p + ".failed", "bad" if g["failed"] else None)
                    + td(g["errored"], p + ".errored", "bad" if g["errored"] else None))
    return "<h2>Pass/fail by class, variant and vehicle</h2>" + \
        _table(["class", "variant", "vehicle", "planned", "passed", "failed", "errored"], rows)


def _solver(s):
    out = ["<h2>Solver (the reference's Table 1)</h2>"]
    for fac, sv in s["solver"].items():
        p = f"solver.{fac}"
        rows = []
        for q, label in (("solve_ms", "solve time [ms]"), ("iterations", "iterations")):
            rows.append(f'<td class="t">{label}</td>' + "".join(td(sv[q][a], f"{p}.{q}.{a}")
                                                                for a in ("median", "mean", "max", "min")))
        out.append(f"<h3>{esc(fac)}: <span data-key=\"{esc(p)}.solves\">{num(sv['solves'])}</span> solves</h3>")
        out.append(_table(["", "median", "mean", "max", "min"], rows))
    return "\n".join(out)


def _failures(s):
    if not s["failures"]:
        return "<h2>Failures: how to fly each again</h2><p>None.</p>"
    rows = []
    for k, f in enumerate(s["failures"]):
        p = f"failures.{k}"
        crit = " ".join(f'<span data-key="{p}.criteria.{j}">{esc(c)}</span>' for j, c in enumerate(f.get("criteria") or []))
        opt = [(name, f.get(name)) for name in ("class", "variant", "vehicle")]
        rows.append(f'<td class="t"><a href="{esc(failures.page_name(f["id"]))}">{esc(f["id"])}</a></td>'
                    + td(f["status"], p + ".status", "t")
                    + "".join(td(v, f"{p}.{name}" if name in f else None, "t") for name, v in opt)
                    + f'<td class="t">{crit or fmt.NULL}</td>'
                    + td(f["reason"], p + ".reason", "t")
                    + (td(f["run_folder"], p + ".run_folder", "t") if "run_folder" in f else td(None))
                    + (f'<td class="t" data-key="{p}.make_run_folder"><code>{esc(f["make_run_folder"])}</code></td>'
                       if "make_run_folder" in f else td(None))
                    + f'<td class="t" data-key="{p}.rerun"><code>{esc(f["rerun"]) if f["rerun"] else fmt.NULL}</code></td>')
    return ("<h2>Failures: how to fly each again</h2>"
            + _table(["id", "status", "class", "variant", "vehicle", "criteria", "reason", "run folder",
                      "make its run folder", "the same flight with fes"], rows))


def _coverage(s):
    c = s["coverage"]
    out = ["<h2>MVM coverage</h2>", "<p>Runs that exercised each mode, transition and replan reason.</p>"]
    for part, title in (("modes", "mode"), ("transitions", "transition"), ("replan_reasons", "replan reason")):
        rows = [td(k, None, "t") + td(v, f"coverage.{part}.{k}", "bad" if v == 0 else None)
                for k, v in c[part].items()]
        out.append(_table([title, "runs"], rows))
    rows = [f'<td class="t">{label}</td>' + td(c[k], f"coverage.{k}")
            for k, label in (("emergency_landings", "emergency landings"),
                             ("min_error_landings", "min-error landings"),
                             ("declared_infeasible", "declared infeasible"))]
    out.append(_table(["landing", "runs"], rows))
    if "cannot_brake" in c:
        labels = {"declared_certified": "cannot_brake declared, the truth's bound certifies it",
                  "declared_not_certified": "cannot_brake declared, not certified (fails the row)",
                  "certified_not_declared": "certified (bound > 0.6 m/s), nothing declared"}
        rows = [f'<td class="t">{esc(labels.get(k, k))}</td>' + td(v, f"coverage.cannot_brake.{k}")
                for k, v in c["cannot_brake"].items()]
        out.append(_table(["cannot_brake (braking certificate)", "runs"], rows))
    never = c["never_exercised"]
    items = "".join(f'<li data-key="coverage.never_exercised.{k}">{esc(n)}</li>' for k, n in enumerate(never))
    out.append(f"<p>Never exercised ({len(never)}):</p><ul>{items}</ul>" if never
               else "<p>Never exercised: none.</p>")
    return "\n".join(out)


def _requirements(s, rows):
    failing = collections.defaultdict(list)
    for r in rows:
        if r["status"] != "passed":
            for q in r["requirements"]:
                failing[q].append(r["id"])
    out = []
    for k, q in enumerate(s["requirements"]):
        p = f"requirements.{k}"
        ids = failing.get(q["id"], [])
        shown = ", ".join(esc(i) for i in ids[:20]) + (f" and {len(ids) - 20} more" if len(ids) > 20 else "")
        # criterion and errored: written by campaign merge, optional in the schema (older summaries)
        crit = td(q["criterion"], p + ".criterion", "t") if "criterion" in q else td(None)
        err = td(q["errored"], p + ".errored", "bad" if q["errored"] else None) if "errored" in q else td(None)
        out.append(td(q["id"], p + ".id", "t") + td(q["text"], p + ".text", "t") + crit
                   + td(q["scenarios"], p + ".scenarios")
                   + td(q["passed"], p + ".passed") + td(q["failed"], p + ".failed", "bad" if q["failed"] else None)
                   + err + f'<td class="t">{shown or fmt.NULL}</td>')
    return ("<h2>Requirements verification matrix</h2><p>Requirement &rarr; scenarios that verify it "
            "&rarr; passed / failed / errored (summary.json); the last column lists the scenarios of runs.csv "
            "that did not pass.</p>"
            + _table(["requirement", "text", "criterion", "scenarios", "passed", "failed", "errored",
                      "not passed (runs.csv)"], out))


def _factors(rows, solve_failures, folder):
    by_factor = collections.defaultdict(list)
    for r in rows:
        if r["factor"] is not None:
            name, x = r["factor"]
            by_factor[name].append({"x": x, "landing_error_m": r["landing_error_m"],
                                    "fuel_used_kg": r["fuel_used_kg"], "iterations_median": r["iterations_median"],
                                    "solver_failures": solve_failures.get((r["id"], r["facility"]), 0)})
    if not by_factor:
        return ""
    out = ["<h2>Dispersion analysis: one factor at a time (the reference's Figure 11)</h2>"]
    for name in sorted(by_factor):
        pts = by_factor[name]
        img = plots.factor_plot(name, pts, folder, f"factor_{_slug(name)}.png")
        out.append(f"<h3>{esc(name)} ({len(pts)} runs, {len({p['x'] for p in pts})} values)</h3>"
                   f'<img src="{esc(img)}" alt="{esc(name)}" width="1000">')
    return "\n".join(out)


def _sensitivity(rows, dispersed, out):
    mc = [r for r in rows if r["factor"] is None]
    if not dispersed or len(mc) < 3:
        return ""
    ranking = stats.sensitivity(mc, dispersed, METRICS)
    sig = stats.significant(ranking)
    tested = sum(1 for e in ranking if e["rho"] is not None and e["n"] >= 10)
    body = [td(e["value"], None, "t") + td(e["metric"], None, "t") + td(e["n"]) + td(e["rho"]) + td(e["p"])
            + td(e["p_adjusted"]) for e in sig]
    text = (f"<h2>Sensitivity (Monte Carlo rows)</h2><p>Spearman rank correlation of each dispersed value with "
            f"each metric over the {len(mc)} rows without a factor (ties share their mean rank); {tested} "
            "pairs tested against no association (two-sided, normal approximation z = rho sqrt(n - 1)), "
            f"Bonferroni-corrected; the {len(sig)} significant at 5 % are listed, strongest first, computed "
            "from runs.csv.</p>")
    if not sig:
        return text + "<p>None is significant: no dispersion of this campaign moves a metric measurably.</p>"
    focus = [e for e in sig if e["metric"] in ("landing_error_m", "fuel_used_kg")][:6]
    img = plots.sensitivity_scatter(mc, focus, out, "sensitivity.png") if focus else None
    return (text + _table(["dispersed value", "metric", "n", "rho", "p", "p (Bonferroni)"], body)
            + (f"<h3>The reference's Figure 11: the significant dispersions against landing error and fuel</h3>"
               f'<img src="{img}" alt="sensitivity scatter" width="1100">' if img else ""))


def _svf_summary(s):
    """summary.json svf_lockstep (campaign merge): rows, same, and each mismatch with why."""
    v = s.get("svf_lockstep")
    if v is None:
        return ""
    head = (td(v["rows"], "svf_lockstep.rows") + td(v["same"], "svf_lockstep.same")
            + td(len(v["mismatches"]), None, "bad" if v["mismatches"] else "ok"))
    body = [td(m["id"], f"svf_lockstep.mismatches.{k}.id", "t") + td(m["why"], f"svf_lockstep.mismatches.{k}.why", "t")
            for k, m in enumerate(v["mismatches"])]
    return ("<p>campaign merge's comparison (summary.json svf_lockstep):</p>"
            + _table(["SVF rows", "same verdict and digest", "mismatches"], [head])
            + (_table(["id", "why"], body) if body else ""))


def _equivalence(all_rows, primary, summary=None):
    by = collections.defaultdict(dict)
    for r in all_rows:
        by[r["id"]][r["facility"]] = r
    pairs = [(i, f) for i, f in by.items() if primary in f and "svf-lockstep" in f and primary != "svf-lockstep"]
    if not pairs:
        return "<h2>FES vs SVF lockstep</h2>" + _svf_summary(summary) if summary and "svf_lockstep" in summary else ""
    body, same = [], 0
    for i, f in sorted(pairs):
        a, b = f[primary], f["svf-lockstep"]
        v_ok, d_ok = a["verdict"] == b["verdict"], a["command_digest"] == b["command_digest"] and a["command_digest"] is not None
        same += v_ok and d_ok
        body.append(td(i, None, "t") + td(a["verdict"], None, "t") + td(b["verdict"], None, "t")
                    + td("yes" if v_ok else "NO", None, "ok" if v_ok else "bad")
                    + td(a["command_digest"], None, "t") + td(b["command_digest"], None, "t")
                    + td("yes" if d_ok else "NO", None, "ok" if d_ok else "bad"))
    return (f"<h2>FES vs SVF lockstep</h2><p>{same} of {len(pairs)} rows run by both facilities have the same "
            "verdict and command digest.</p>" + (_svf_summary(summary) if summary else "")
            + _table(["id", f"verdict {primary}", "verdict svf-lockstep", "same", f"digest {primary}",
                      "digest svf-lockstep", "same"], body))


def _consistency(s, rows):
    counts = collections.Counter(r["status"] for r in rows)
    n = len(rows)
    ok = (n, counts["passed"], counts["failed"], counts["errored"]) == (s["planned"], s["passed"], s["failed"], s["errored"])
    verdict = "matches" if ok else "DIFFERS FROM"
    return (f"<p class=\"{'ok' if ok else 'bad'}\">runs.csv ({s['facility']} rows): {n} rows, {counts['passed']} passed, "
            f"{counts['failed']} failed, {counts['errored']} errored: {verdict} summary.json.</p>")


def _limits(summary, rows):
    """The pass criteria's limits shared by the rows shown (summary.json limits per class)."""
    per = [v for v in (summary.get("limits") or {}).values() if v]
    if not per:
        return {}
    first = per[0]
    return {k: first[k] for k in first if all(p.get(k) == first[k] for p in per)}


def _distributions(rows, summary, out):
    lim = _limits(summary, rows)
    vz, tol = lim.get("touchdown_vz_mps"), lim.get("touchdown_vz_tol_mps")
    specs = [("landing_error_m", "landing error [m]", [(lim.get("landing_error_max_m"), "limit")]),
             ("touchdown_vz_mps", "touchdown vertical speed [m/s]",
              [(vz - tol if vz is not None and tol is not None else None, "lower limit"),
               (vz + tol if vz is not None and tol is not None else None, "upper limit")]),
             ("tilt_deg", "tilt at touchdown [deg]", [(lim.get("tilt_max_deg"), "limit")]),
             ("rate_norm_dps", "angular rate norm at touchdown [deg/s]", [(lim.get("rate_norm_max_dps"), "limit")]),
             ("fuel_used_kg", "fuel used [kg]", [])]
    imgs = [plots.distribution(rows, k, label, limits, out, f"dist_{k}.png") for k, label, limits in specs]
    return ("<h2>Distributions by class and variant</h2><p>Passed landings (green), declared infeasibilities that "
            "passed on their safe action (orange: not judged by these limits) and rows that did not pass (red) "
            "stacked, the pass criteria's limits dashed, each panel scaled to its own data.</p>"
            + "".join(f'<img src="{i}" alt="{i}" width="1080">' for i in imgs))


def build(folder, summary, runs, dispersed, solves):
    """Writes folder/report/index.html, its PNGs and one page per failure; returns the page's path."""
    out = os.path.join(folder, "report")
    os.makedirs(out, exist_ok=True)
    primary = summary["facility"]
    rows = [r for r in runs if r["facility"] == primary]
    solve_failures = collections.Counter((x["id"], x["facility"]) for x in solves if x["status"] not in SOLVE_OK)
    limit_m = _limits(summary, rows).get("landing_error_max_m") or 1.0
    scatter, shown = plots.landing_scatter_scaled(rows, out, limit_m=limit_m)
    failures.write_pages(folder, out, summary)
    parts = [
        f"<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>Campaign {esc(summary['campaign'])}</title>"
        f"<style>{CSS}</style></head><body>",
        f"<h1>Campaign report: {esc(summary['campaign'])}</h1>",
        failures.banner(summary), failures.summary_table(summary), failures.diff_section(folder),
        f"<p>Number format: {esc(fmt.RULE)} Tables marked summary.json print its values; the plots, the "
        "sensitivity ranking and the FES/SVF table are computed from runs.csv and solves.csv.</p>",
        _statistics(summary), _groups(summary), _header(summary), _consistency(summary, rows),
        "<h2>Landing (the reference's Figure 10)</h2>",
        f'<p>{shown} of {len(rows)} runs touched down with a known pad position.</p>'
        f'<img src="{scatter}" alt="landing error scatter" width="640">',
        _distributions(rows, summary, out),
        _solver(summary), _failures(summary), _coverage(summary), _requirements(summary, rows),
        _factors(rows, solve_failures, out), _sensitivity(rows, dispersed, out), _equivalence(runs, primary, summary),
        "</body></html>\n"]
    path = os.path.join(out, "index.html")
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(p for p in parts if p))
    return path
