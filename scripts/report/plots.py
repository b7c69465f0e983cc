"""The report's figures (PNG, Agg backend). Each function writes one file and returns its name."""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

STATUS_COLOURS = {"passed": "tab:green", "failed": "tab:red", "errored": "tab:gray"}
CLASS_MARKERS = {"1D": "o", "3D": "s", "RTG": "^"}
_META = {"Software": None}  # no version string in the file: same data, same bytes


def _save(fig, folder, name):
    fig.tight_layout()
    fig.savefig(os.path.join(folder, name), dpi=100, metadata=_META)
    plt.close(fig)
    return name


def landing_scatter(rows, folder, name="landing_scatter.png", frame_m=3.0):
    """Touchdown minus pad, East/North, with the 1 m circle (the reference's Figure 10). Only rows that
    expect a landing on their pad: a declared infeasibility's safe landing is not aimed at the pad.
    The frame is +-frame_m (the 1 m circle stays readable); touchdowns outside it are counted."""
    fig, ax = plt.subplots(figsize=(6.4, 6.4))
    t = np.linspace(0.0, 2.0 * np.pi, 361)
    ax.plot(np.cos(t), np.sin(t), "k--", lw=1, label="1 m")
    shown, outside = 0, 0
    for status, colour in STATUS_COLOURS.items():
        for cls, marker in CLASS_MARKERS.items():
            pts = [(r["touchdown_r_east_m"] - r["pad_east_m"], r["touchdown_r_north_m"] - r["pad_north_m"])
                   for r in rows if r["status"] == status and r["class"] == cls
                   and str(r.get("expected") or "landing").startswith("landing")
                   and None not in (r["touchdown_r_east_m"], r["touchdown_r_north_m"], r["pad_east_m"],
                                    r["pad_north_m"])]
            if not pts:
                continue
            e, n = np.array(pts).T
            shown += len(pts)
            outside += int(np.sum(np.maximum(np.abs(e), np.abs(n)) > frame_m))
            ax.scatter(np.clip(e, -frame_m, frame_m), np.clip(n, -frame_m, frame_m), s=12, c=colour,
                       marker=marker, alpha=0.7, label=f"{cls} {status} ({len(pts)})")
    ax.set_xlim(-frame_m * 1.05, frame_m * 1.05)
    ax.set_ylim(-frame_m * 1.05, frame_m * 1.05)
    ax.set_aspect("equal")
    ax.grid(True, alpha=0.3)
    ax.set_xlabel("touchdown East - pad East [m]")
    ax.set_ylabel("touchdown North - pad North [m]")
    ax.set_title(f"Landing error: {shown} landings ({outside} beyond {frame_m:g} m, on the edge)")
    ax.legend(fontsize=7, loc="upper right")
    return _save(fig, folder, name), shown


def histogram(rows, key, label, folder, name, bound=None):
    vals = [r[key] for r in rows if r[key] is not None]
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    if vals:
        ax.hist(vals, bins=min(40, max(5, int(np.sqrt(len(vals))))), color="tab:blue", alpha=0.8)
    for b in bound or []:
        ax.axvline(b, color="k", ls="--", lw=1)
    ax.set_xlabel(label)
    ax.set_ylabel("runs")
    ax.set_title(f"{label}: {len(vals)} runs")
    ax.grid(True, alpha=0.3)
    return _save(fig, folder, name)


def factor_plot(factor, points, folder, name):
    """One factor of a one-factor-at-a-time campaign (the reference's Figure 11): landing error,
    fuel, solver iterations and failed solves against the factor's value; dots are runs, the line
    joins the medians (failed solves: the sum) at each value."""
    fig, axes = plt.subplots(2, 2, figsize=(10, 6.4))
    panels = [("landing_error_m", "landing error [m]", np.median), ("fuel_used_kg", "fuel used [kg]", np.median),
              ("iterations_median", "solver iterations (median of a run)", np.median),
              ("solver_failures", "failed solves", np.sum)]
    for ax, (key, label, agg) in zip(axes.flat, panels):
        xs = sorted({p["x"] for p in points})
        px = [p["x"] for p in points if p[key] is not None]
        py = [p[key] for p in points if p[key] is not None]
        ax.scatter(px, py, s=10, alpha=0.5, color="tab:blue", label="runs")
        line = [(x, agg([p[key] for p in points if p["x"] == x and p[key] is not None]))
                for x in xs if any(p["x"] == x and p[key] is not None for p in points)]
        if line:
            ax.plot([a for a, _ in line], [b for _, b in line], "o-", color="tab:red", lw=1.5, ms=4,
                    label="median at each value" if agg is np.median else "sum at each value")
        # Scaled to the data (a 0.13 -> 0.89 cm trend is a trend, not a flat line under a 1 m limit);
        # the limit is drawn when it is on that scale, else named; an all-zero panel spans 0..1.
        vals = py + [b for _, b in line]
        lo, hi = (min(vals), max(vals)) if vals else (0.0, 1.0)
        if hi - lo <= 0:
            lo, hi = (lo - 0.5, hi + 0.5) if lo != 0 else (0.0, 1.0)
        pad = 0.08 * (hi - lo)
        ax.set_ylim(lo - pad, hi + pad)
        if key == "landing_error_m":
            if lo - pad <= 1.0 <= hi + pad:
                ax.axhline(1.0, color="k", ls="--", lw=1, label="limit 1 m")
            else:
                ax.plot([], [], color="k", ls="--", lw=1, label="limit 1 m (off scale)")
        ax.set_xlabel(factor)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=6)
    fig.suptitle(f"Dispersion: {factor}")
    return _save(fig, folder, name)


VARIANT_ORDER = ("nominal", "robust", "fault")


def _limit_lines(ax, limits, lo, hi):
    """The pass criteria's limits as dashed lines with a legend entry; a limit off the data's scale is
    said in the legend instead of stretching the axis."""
    for value, text in limits:
        if value is None:
            continue
        if lo <= value <= hi:
            ax.axvline(value, color="k", ls="--", lw=1, label=f"{text} {value:g}")
        else:
            ax.plot([], [], color="k", ls="--", lw=1, label=f"{text} {value:g} (off scale)")


def distribution(rows, key, label, limits, folder, name):
    """A histogram per class (rows) and variant (columns), passed and failed stacked, the limits
    drawn, each panel scaled to its data (a 0.1-cm spread is a spread, not a flat bar)."""
    classes = [c for c in CLASS_MARKERS if any(r["class"] == c for r in rows)]
    variants = [v for v in VARIANT_ORDER if any(r["variant"] == v for r in rows)]
    if not classes or not variants:
        classes, variants = classes or ["-"], variants or ["-"]
    fig, axes = plt.subplots(len(classes), len(variants), figsize=(3.6 * len(variants), 2.4 * len(classes)),
                             squeeze=False)
    for i, cls in enumerate(classes):
        for j, var in enumerate(variants):
            ax = axes[i][j]
            sel = [r for r in rows if r["class"] == cls and r["variant"] == var and r[key] is not None]
            # A declared infeasibility that passed is judged by its safe action, not by these limits:
            # its own colour, so that a 20 m/s flight termination is not read as a soft landing.
            good = [r[key] for r in sel if r["status"] == "passed" and not r.get("infeasibility")]
            declared = [r[key] for r in sel if r["status"] == "passed" and r.get("infeasibility")]
            bad = [r[key] for r in sel if r["status"] != "passed"]
            vals = good + declared + bad
            if vals:
                judged = good + bad or declared  # the scale of the rows these limits judge
                lo, hi = min(judged), max(judged)
                span = hi - lo
                pad = span * 0.08 if span > 0 else max(abs(hi) * 0.05, 1e-6)
                lo, hi = lo - pad, hi + pad
                shown = [v for v in declared if lo <= v <= hi]
                off = len(declared) - len(shown)
                bins = np.linspace(lo, hi, min(30, max(6, int(np.sqrt(len(vals)) * 2))) + 1)
                ax.hist([good, shown, bad], bins=bins, stacked=True, color=["tab:green", "tab:orange", "tab:red"],
                        label=[f"passed ({len(good)})",
                               f"declared infeasible, passed ({len(declared)}" + (f", {off} off scale)" if off else ")"),
                               f"not passed ({len(bad)})"])
                ax.set_xlim(lo, hi)
                _limit_lines(ax, limits, lo, hi)
                ax.legend(fontsize=6, loc="upper right")
            else:
                ax.text(0.5, 0.5, "no data", ha="center", va="center", transform=ax.transAxes)
            ax.set_title(f"{cls} {var}: {len(vals)} runs", fontsize=8)
            ax.tick_params(labelsize=7)
            ax.ticklabel_format(axis="x", style="plain", useOffset=False)
            ax.grid(True, alpha=0.3)
            if i == len(classes) - 1:
                ax.set_xlabel(label, fontsize=8)
    fig.suptitle(label, fontsize=10)
    return _save(fig, folder, name)


def landing_scatter_scaled(rows, folder, name="landing_scatter.png", limit_m=1.0):
    """Touchdown minus pad, East/North (the reference's Figure 10), scaled to the data: the frame is
    the largest miss (at least 1 cm) so centimetre failures are visible; the limit circle is drawn when
    it is on the scale. Only rows that expect a landing on their pad."""
    fig, ax = plt.subplots(figsize=(6.4, 6.4))
    pts_all = []
    for status, colour in STATUS_COLOURS.items():
        for cls, marker in CLASS_MARKERS.items():
            pts = [(r["touchdown_r_east_m"] - r["pad_east_m"], r["touchdown_r_north_m"] - r["pad_north_m"])
                   for r in rows if r["status"] == status and r["class"] == cls
                   and str(r.get("expected") or "landing").startswith("landing")
                   and None not in (r["touchdown_r_east_m"], r["touchdown_r_north_m"], r["pad_east_m"],
                                    r["pad_north_m"])]
            if not pts:
                continue
            pts_all += pts
            e, n = np.array(pts).T
            ax.scatter(e, n, s=12, c=colour, marker=marker, alpha=0.7, label=f"{cls} {status} ({len(pts)})")
    frame = max([max(abs(e), abs(n)) for e, n in pts_all] + [0.01]) * 1.1
    t = np.linspace(0.0, 2.0 * np.pi, 361)
    if limit_m <= frame:
        ax.plot(limit_m * np.cos(t), limit_m * np.sin(t), "k--", lw=1, label=f"limit {limit_m:g} m")
    else:
        ax.plot([], [], "k--", lw=1, label=f"limit {limit_m:g} m (off scale)")
    ax.set_xlim(-frame, frame)
    ax.set_ylim(-frame, frame)
    ax.set_aspect("equal")
    ax.grid(True, alpha=0.3)
    ax.set_xlabel("touchdown East - pad East [m]")
    ax.set_ylabel("touchdown North - pad North [m]")
    ax.set_title(f"Landing error: {len(pts_all)} landings (largest {frame / 1.1:.3g} m)")
    ax.legend(fontsize=7, loc="upper right")
    return _save(fig, folder, name), len(pts_all)


def sensitivity_scatter(rows, pairs, folder, name):
    """The reference's Figure 11 for the significant pairs: a dispersed value against a metric, the
    runs as dots and the least-squares line, with Spearman's rho and its p-value."""
    n = len(pairs)
    if n == 0:
        return None
    cols = min(3, n)
    nrows = (n + cols - 1) // cols
    fig, axes = plt.subplots(nrows, cols, figsize=(4.2 * cols, 3.2 * nrows), squeeze=False)
    for k, e in enumerate(pairs):
        ax = axes[k // cols][k % cols]
        d, m = "d." + e["value"], e["metric"]
        xy = [(r[d], r[m]) for r in rows if r.get(d) is not None and r.get(m) is not None]
        x, y = np.array(xy).T
        ax.scatter(x, y, s=6, alpha=0.4, color="tab:blue")
        if len(x) > 1 and np.ptp(x) > 0:
            a, b = np.polyfit(x, y, 1)
            xs = np.array([x.min(), x.max()])
            ax.plot(xs, a * xs + b, color="tab:red", lw=1.5, label=f"trend {a:.3g} per unit")
            ax.legend(fontsize=6)
        ax.set_xlabel(e["value"], fontsize=8)
        ax.set_ylabel(m, fontsize=8)
        ax.set_title(f"rho {e['rho']:.2f}, p {e['p']:.1e} (n {e['n']})", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(True, alpha=0.3)
    for k in range(n, nrows * cols):
        axes[k // cols][k % cols].axis("off")
    fig.suptitle("Sensitivity: significant dispersions against landing error and fuel", fontsize=10)
    return _save(fig, folder, name)
