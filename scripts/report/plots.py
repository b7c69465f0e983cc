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
        ax.scatter(px, py, s=10, alpha=0.5, color="tab:blue")
        line = [(x, agg([p[key] for p in points if p["x"] == x and p[key] is not None]))
                for x in xs if any(p["x"] == x and p[key] is not None for p in points)]
        if line:
            ax.plot([a for a, _ in line], [b for _, b in line], "o-", color="tab:red", lw=1.5, ms=4)
        if key == "landing_error_m":
            ax.axhline(1.0, color="k", ls="--", lw=1)
        ax.set_xlabel(factor)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    fig.suptitle(f"Dispersion: {factor}")
    return _save(fig, folder, name)
