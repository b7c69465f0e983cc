#!/usr/bin/python3
"""campaign_report.py on the synthetic fixture and on broken inputs (exit 2, file:line:col: key:
reason), Spearman's rho against hand-computed values, and a byte-identical rerun.
usage: report_test.py WORK_DIR"""
import math
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
sys.path.insert(0, HERE)
import make_fixture  # noqa: E402
from report import load, stats  # noqa: E402

passed, failed = 0, 0


def check(cond, what):
    global passed, failed
    print(("ok   " if cond else "FAIL ") + what)
    passed, failed = passed + bool(cond), failed + (not cond)


def report(folder):
    p = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts", "campaign_report.py"), folder],
                       capture_output=True, text=True)
    return p.returncode, p.stderr.strip()


def broken(work, name, edit):
    """A copy of the fixture with one file edited: edit(folder)."""
    d = os.path.join(work, name)
    shutil.rmtree(d, ignore_errors=True)
    shutil.copytree(os.path.join(work, "good"), d, ignore=shutil.ignore_patterns("report"))
    edit(d)
    return d


def rewrite(path, fn):
    with open(path, newline="") as f:
        text = f.read()
    with open(path, "w", newline="") as f:
        f.write(fn(text))


def expect_2(work, name, edit, message):
    rc, err = report(broken(work, name, edit))
    check(rc == 2 and message in err, f"{name}: exit {rc}, stderr {err!r} (want 2 and {message!r})")


def expect_0(work, name, edit):
    rc, err = report(broken(work, name, edit))
    check(rc == 0, f"{name}: exit {rc}, stderr {err!r} (want 0)")


def drop_tail(text):
    """runs.csv without the 6 braking columns (the format before they were appended)."""
    lines = text.split("\n")
    return "\n".join(",".join(l.split(",")[:-6]) if l else l for l in lines)


def csv_cell_col(line, field):
    """1-based column of field number `field` (0-based) on an unquoted CSV line (hand count)."""
    return sum(len(c) + 1 for c in line.split(",")[:field]) + 1


def main(work):
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    good = os.path.join(work, "good")
    make_fixture.make(good)
    rc, err = report(good)
    check(rc == 0, f"fixture: exit {rc} {err}")
    with open(os.path.join(good, "report", "index.html"), "rb") as f:
        first = f.read()
    png = os.path.join(good, "report", "landing_scatter.png")
    with open(png, "rb") as f:
        first_png = f.read()
    report(good)
    with open(os.path.join(good, "report", "index.html"), "rb") as f, open(png, "rb") as g:
        check(f.read() == first and g.read() == first_png, "rerun: index.html and landing_scatter.png byte-identical")
    check("<script" not in first.decode().lower(), "index.html has no <script>")

    s = os.path.join("summary.json")
    # summary.json: truncated (the corrupted case), missing key, wrong type, duplicate key, NaN.
    expect_2(work, "summary_truncated", lambda d: rewrite(os.path.join(d, s), lambda t: t[: len(t) // 2]),
             "summary.json:")
    with open(os.path.join(good, s)) as f:
        lines = f.read().split("\n")
    n_line = next(i for i, l in enumerate(lines) if l.strip() == '"3D": {') + 1  # 1-based line of the 3D object
    expect_2(work, "summary_missing_key",
             lambda d: rewrite(os.path.join(d, s), lambda t: t.replace('"cp_upper_95": 0.0766', '"cp_upper_9x": 0.0766')),
             f"summary.json:{n_line}:")
    expect_2(work, "summary_missing_key_name",
             lambda d: rewrite(os.path.join(d, s), lambda t: t.replace('"cp_upper_95": 0.0766', '"cp_upper_9x": 0.0766')),
             "statistics.3D.cp_upper_95: missing key")
    p_line = next(i for i, l in enumerate(lines) if l.startswith(' "planned"')) + 1
    expect_2(work, "summary_wrong_type",
             lambda d: rewrite(os.path.join(d, s), lambda t: t.replace(' "planned": 132', ' "planned": "132"', 1)),
             f"summary.json:{p_line}:13: planned: must be integer, found str")
    expect_2(work, "summary_bool_for_int",
             lambda d: rewrite(os.path.join(d, s), lambda t: t.replace(' "jobs": 2', ' "jobs": true', 1)),
             "jobs: must be integer or null, found bool")
    expect_2(work, "summary_duplicate_key",
             lambda d: rewrite(os.path.join(d, s), lambda t: t.replace(' "jobs": 2', ' "jobs": 2, "jobs": 3', 1)),
             "jobs: duplicate key")
    expect_2(work, "summary_nan",
             lambda d: rewrite(os.path.join(d, s), lambda t: t.replace('"wall_time_s": 12.3456', '"wall_time_s": NaN')),
             "unexpected character 'N'")
    expect_2(work, "summary_bad_class",
             lambda d: rewrite(os.path.join(d, s), lambda t: t.replace('"class": "RTG"', '"class": "4D"', 1)),
             "class: '4D' not one of 1D, 3D, RTG")

    # runs.csv: bad enum, non-number, wrong header, field count, empty required cell, bad factor.
    with open(os.path.join(good, "runs.csv")) as f:
        rl = f.read().split("\n")
    col = csv_cell_col(rl[4], 6)
    expect_2(work, "runs_bad_status",
             lambda d: rewrite(os.path.join(d, "runs.csv"), lambda t: t.replace(rl[4], rl[4].replace(",passed,", ",pased,", 1))),
             f"runs.csv:5:{col}: status: 'pased' not one of passed, failed, errored")
    cells = rl[3].split(",")
    cells[10] = "0.2x"
    expect_2(work, "runs_not_a_number",
             lambda d: rewrite(os.path.join(d, "runs.csv"), lambda t: t.replace(rl[3], ",".join(cells))),
             f"runs.csv:4:{csv_cell_col(rl[3], 10)}: landing_error_m: not a number: '0.2x'")
    expect_2(work, "runs_bad_header",
             lambda d: rewrite(os.path.join(d, "runs.csv"), lambda t: t.replace(",verdict,", ",verdikt,", 1)),
             "runs.csv:1:")
    expect_2(work, "runs_extra_column",
             lambda d: rewrite(os.path.join(d, "runs.csv"), lambda t: t.replace("d.sensors.noise_scale", "noise", 1)),
             "noise: unexpected column (only d.NAME, then fault_t_s, fault_h_m, fault_v_up_mps, fault_twr, braking_bound_mps, braking_soft_at_m may follow)")
    # The braking columns are the tail, in order: swapped, they are no tail (and no d.NAME).
    expect_2(work, "runs_tail_order",
             lambda d: rewrite(os.path.join(d, "runs.csv"), lambda t: t.replace("fault_h_m,fault_v_up_mps", "fault_v_up_mps,fault_h_m", 1)),
             "fault_t_s: unexpected column")
    # An older runs.csv without the tail columns is still read (columns are only appended).
    expect_0(work, "runs_without_tail", lambda d: rewrite(os.path.join(d, "runs.csv"), drop_tail))
    expect_2(work, "runs_field_count",
             lambda d: rewrite(os.path.join(d, "runs.csv"), lambda t: t.replace(rl[7], rl[7] + ",1", 1)),
             "runs.csv:8:1: 49 fields, the header has 48")
    expect_2(work, "runs_empty_id",
             lambda d: rewrite(os.path.join(d, "runs.csv"), lambda t: t.replace(rl[2], "," + rl[2].split(",", 1)[1], 1)),
             "runs.csv:3:1: id: empty (required)")
    expect_2(work, "runs_unterminated_quote",
             lambda d: rewrite(os.path.join(d, "runs.csv"), lambda t: t + '"x,'),
             "unterminated quoted field")
    expect_2(work, "solves_missing", lambda d: os.remove(os.path.join(d, "solves.csv")), "solves.csv: cannot read")
    expect_2(work, "summary_missing", lambda d: os.remove(os.path.join(d, "summary.json")), "summary.json: cannot read")
    check(report(os.path.join(work, "nowhere"))[0] == 2, "a folder that does not exist: exit 2")

    # Spearman: hand-computed references.
    rho = stats.spearman([1, 2, 3, 4, 5], [5, 6, 7, 8, 7])  # ranks of y: 1 2 3.5 5 3.5 -> 8/sqrt(95)
    check(rho is not None and abs(rho - 8 / math.sqrt(95)) < 1e-15, f"spearman with a tie: {rho} == 8/sqrt(95)")
    x, y = [3, 1, 4, 1.5, 9, 2.6], [2, 7, 1, 8, 2.8, 1.8]  # no ties: 1 - 6 sum d^2 / (n (n^2 - 1))
    rx, ry = [4, 1, 5, 2, 6, 3], [3, 5, 1, 6, 4, 2]
    ref = 1 - 6 * sum((a - b) ** 2 for a, b in zip(rx, ry)) / (6 * 35)
    check(abs(stats.spearman(x, y) - ref) < 1e-12, f"spearman without ties: {stats.spearman(x, y)} == {ref}")
    check(stats.spearman([1, 2, 3], [4, 4, 4]) is None, "spearman of a constant: undefined (null)")
    check(stats.spearman([1, 2], [1, 2]) is None, "spearman of 2 pairs: undefined (null)")
    check(abs(stats.spearman([1, 2, 3, 4], [10, 20, 30, 45]) - 1.0) < 1e-15, "spearman of a monotone pair: 1")
    # The fixture makes landing error grow with drag_scale: it must top the ranking.
    with open(os.path.join(good, "report", "index.html")) as f:
        page = f.read()
    sens = page[page.index("Sensitivity (Monte Carlo rows)"):]
    first_row = sens[sens.index("<tr><td"):].split("</tr>")[0]
    check("dispersions.drag_scale" in first_row and "landing_error_m" in first_row,
          f"sensitivity led by drag_scale vs landing_error_m: {first_row}")
    # Only the significant pairs are listed (the fixture's other dispersions are noise).
    listed = sens[:sens.index("</table>")].count("<tr><td")
    ranking = stats.sensitivity([r for r in load.read_runs(os.path.join(good, "runs.csv"))[0]
                                 if r["facility"] == "fes" and r["factor"] is None],
                                load.read_runs(os.path.join(good, "runs.csv"))[1], ("landing_error_m",))
    check(0 < listed < len(ranking), f"the sensitivity table lists {listed} significant of {len(ranking)} pairs")
    check('src="sensitivity.png"' in page, "the Figure 11 scatter of the significant dispersions is on the page")
    # The p-value against a hand value: rho 0.5 over 101 pairs: z = 0.5 * 10 = 5, p = erfc(5 / sqrt 2).
    check(abs(stats.spearman_p(0.5, 101) - math.erfc(5 / math.sqrt(2))) < 1e-18, "spearman p-value (z = rho sqrt(n-1))")
    check(stats.spearman_p(0.5, 9) is None, "no p-value below 10 pairs")
    # The verdict first: the banner leads the page and links to the failures.
    top = page[:page.index("<h2")]
    check('id="verdict"' in top and "FAIL" in top and 'href="#failures"' in top,
          "the verdict banner comes first and links to what failed")
    check(page.index('id="failures"') < page.index("Landing (the reference"), "what failed comes before the plots")
    # Clopper-Pearson of the fixture's own bisection against the closed form for 0 failures.
    check(abs(make_fixture.cp_upper_95(0, 2576) - (1 - 0.05 ** (1 / 2576))) < 1e-12,
          "fixture's Clopper-Pearson: 0 of 2576 failed -> 1 - 0.05^(1/2576) (1.163e-3)")
    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
