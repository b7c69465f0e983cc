"""The top of the report: the verdict banner, what failed and why (grouped by class and criterion),
and one page per failed row (report/runs/ID.html) that shows its run folder: facts, the Figure 9 and
time-history plots, the logs. Two clicks from the top: the failure's link, then its page."""
import collections
import json
import os

from .fmt import NULL, esc, num, td

CLASS_ORDER = ("1D", "3D", "RTG")


def _criteria(f):
    return f.get("criteria") or (["errored"] if f["status"] == "errored" else ["outcome"])


def page_name(row_id):
    return "runs/" + "".join(c if c.isalnum() or c in "-_." else "_" for c in row_id) + ".html"


def banner(s):
    """PASS or FAIL for the whole campaign, the bound, and what did not pass, in one box."""
    ok = s["failed"] == 0 and s["errored"] == 0 and s["reconciled"]
    cp = s["statistics"]["overall"]["cp_upper_95"]
    word = "PASS" if ok else "FAIL"
    what = (f'<span data-key="passed">{num(s["passed"])}</span> of <span data-key="planned">{num(s["planned"])}</span> '
            f'scenarios passed')
    if not ok:
        what += (f', <span data-key="failed">{num(s["failed"])}</span> failed, '
                 f'<span data-key="errored">{num(s["errored"])}</span> errored')
        if not s["reconciled"]:
            what += " (the counts do NOT reconcile: planned != passed + failed + errored)"
    bound = (f'failure probability &le; <span data-key="statistics.overall.cp_upper_95">{num(cp)}</span> at 95 % '
             "confidence (one-sided Clopper-Pearson)")
    style = ("background:#dfd;border:3px solid #2a2" if ok else "background:#fdd;border:3px solid #c22")
    return (f'<div id="verdict" class="{"ok" if ok else "bad"}" style="{style};padding:12px 16px;margin:12px 0;'
            f'font-size:20px"><b>{word}</b>: {what}; {bound}.'
            + ("" if ok else ' <a href="#failures">What failed and why</a>') + "</div>")


def summary_table(s):
    """Failures grouped by criterion x class, then each failure linked to its page."""
    if not s["failures"]:
        return '<h2 id="failures">What failed and why</h2><p>Nothing: every scenario passed.</p>'
    counts = collections.Counter()
    classes = set()
    for f in s["failures"]:
        cls = f.get("class") or f["id"].split("-")[0]
        classes.add(cls)
        for c in _criteria(f):
            counts[(c, cls)] += 1
    cols = [c for c in CLASS_ORDER if c in classes] + sorted(classes - set(CLASS_ORDER))
    crits = sorted({c for c, _ in counts}, key=lambda c: (-sum(counts[(c, k)] for k in cols), c))
    rows = []
    for c in crits:
        rows.append(f'<td class="t">{esc(c)}</td>' + "".join(td(counts[(c, k)] or None) for k in cols)
                    + td(sum(counts[(c, k)] for k in cols)))
    head = "<tr><th>criterion broken</th>" + "".join(f"<th>{esc(k)}</th>" for k in cols) + "<th>rows</th></tr>"
    grouped = "<table>" + head + "".join(f"<tr>{r}</tr>" for r in rows) + "</table>"
    items = []
    for k, f in enumerate(s["failures"]):
        p = f"failures.{k}"
        items.append(f'<td class="t"><a href="{esc(page_name(f["id"]))}" data-key="{p}.id">{esc(f["id"])}</a></td>'
                     + td(f["status"], p + ".status", "bad") + td(", ".join(_criteria(f)), None, "t")
                     + td(f["reason"], p + ".reason", "t"))
    listing = ("<table><tr><th>row (its run folder)</th><th>status</th><th>criteria</th><th>reason</th></tr>"
               + "".join(f"<tr>{r}</tr>" for r in items) + "</table>")
    return ('<h2 id="failures">What failed and why</h2><p>Rows that did not pass, by the criterion their verdict '
            "broke and their class (a row may break several); each row links to its run folder's page.</p>"
            + grouped + listing)


def _facts_table(summary):
    keys = ["verdict", "outcome", "landing_error_m", "touchdown_vz_mps", "tilt_deg", "rate_norm_dps",
            "fuel_used_kg", "touchdown_pad", "plans_applied", "plan_reasons", "emergency", "min_error_used",
            "declared_infeasibility", "invalid_reason", "command_digest"]
    rows = []
    for k in keys:
        v = summary.get(k)
        if isinstance(v, list):
            v = ", ".join(map(str, v))
        rows.append(f'<td class="t">{esc(k)}</td>' + td(v, None, "t" if isinstance(v, str) else None))
    return "<table><tr><th>fact</th><th>value</th></tr>" + "".join(f"<tr>{r}</tr>" for r in rows) + "</table>"


def write_pages(folder, out, s):
    """report/runs/ID.html for each failure; returns the number of pages whose run folder exists."""
    os.makedirs(os.path.join(out, "runs"), exist_ok=True)
    with_folder = 0
    for f in s["failures"]:
        rid = f["id"]
        rel = f.get("run_folder") or f"runs/{rid}"
        run_dir = os.path.join(folder, rel)
        have = os.path.isfile(os.path.join(run_dir, "summary.json"))
        with_folder += have
        up = "../../" + rel  # from report/runs/ID.html to the campaign folder's run folder
        parts = [f'<!DOCTYPE html><html><head><meta charset="utf-8"><title>{esc(rid)}</title></head>'
                 '<body style="font-family:sans-serif;margin:24px;max-width:1350px">',
                 f'<p><a href="../index.html#failures">&larr; the campaign report</a></p>',
                 f"<h1>{esc(rid)}: {esc(f['status'])}</h1>",
                 f"<p><b>Reason:</b> {esc(f['reason'] or NULL)}</p>",
                 f"<p><b>Criteria broken:</b> {esc(', '.join(_criteria(f)))}</p>"]
        if have:
            with open(os.path.join(run_dir, "summary.json"), encoding="utf-8") as fh:
                rs = json.load(fh)
            parts.append(f'<h2>Run folder <code>{esc(rel)}</code></h2>' + _facts_table(rs))
            links = [n for n in ("summary.json", "log.csv", "flight_log.csv", "events.csv", "plans.json",
                                 "config.resolved.yaml", "log.codes.json", "flight_log.codes.json")
                     if os.path.isfile(os.path.join(run_dir, n))]
            parts.append("<p>Files: " + " ".join(f'<a href="{esc(up)}/{esc(n)}">{esc(n)}</a>' for n in links) + "</p>")
            for png, alt in (("trajectory.png", "the Figure 9 plot"), ("timeseries.png", "the time histories")):
                if os.path.isfile(os.path.join(run_dir, png)):
                    parts.append(f'<h3>{esc(alt)}</h3><img src="{esc(up)}/{esc(png)}" alt="{esc(alt)}" width="1100">')
        else:
            parts.append("<p>No run folder yet: make it (logs, summary.json, plots) with "
                         f"<code>{esc(f.get('make_run_folder') or 'campaign rerun ' + rid + ' --out DIR')}</code>; "
                         "campaign report makes the first ones itself.</p>")
        parts.append(f"<p>The same flight with fes: <code>{esc(f['rerun'] or NULL)}</code></p></body></html>\n")
        with open(os.path.join(out, page_name(rid)), "w", encoding="utf-8") as fh:
            fh.write("\n".join(parts))
    return with_folder


def diff_section(folder):
    """The changes against a baseline campaign (DIR/diff.json of `campaign report --baseline A`)."""
    path = os.path.join(folder, "diff.json")
    if not os.path.isfile(path):
        return ""
    with open(path, encoding="utf-8") as fh:
        d = json.load(fh)
    head = (f"<h2>Changes against {esc(d.get('a'))}</h2><p>campaign diff: {num(d['matched'])} rows matched, "
            f"{num(len(d['changed']))} changed, {num(len(d['only_a']))} only in the baseline, "
            f"{num(len(d['only_b']))} only here; status changes: "
            + (", ".join(f"{esc(k)} {num(v)}" for k, v in d["status_changes"].items()) or "none") + ".</p>")
    rows = []
    for r in d["changed"][:200]:
        what = "; ".join(f"{esc(c)} {esc(v[0])} &rarr; {esc(v[1])}" for c, v in r["changes"].items())
        rows.append(f'<td class="t">{esc(r["id"])}</td><td class="t">{what}</td>')
    return head + ("<table><tr><th>row</th><th>changes</th></tr>" + "".join(f"<tr>{x}</tr>" for x in rows)
                   + "</table>" if rows else "<p>No row changed.</p>")
