#!/usr/bin/python3
"""Time histories of a run folder (timeseries.png): altitude, horizontal distance to the landing pad,
speed, thrust (commanded, engine, produced; with the current available range), tilt, vane deflections
and the flight mode, on one time axis, with a marker at every retarget, engine fault, gust, replan
(plan applied / failed / discarded, with its reason), emergency and touchdown.

usage: /usr/bin/python3 scripts/plot_timeseries.py --run RUN_DIR [--out FILE.png] [--list-markers]
       /usr/bin/python3 scripts/plot_timeseries.py --log SIM/log.csv [--flight-log FSW/flight_log.csv]
           [--events FSW/events.csv] [--config config.resolved.yaml] [--summary summary.json] --out FILE.png
An SVF run folder (scripts/svf) keeps the logs in vehicle_sim/ and flight_sw/; --run finds them there.
--list-markers prints the title, then one line per marker drawn: time [s], category, label (tab-separated).
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import run_plot_common as rpc  # noqa: E402
from fsvf_version import version_line  # noqa: E402

# flight_sw/mvm/mode_selector.hpp: the mode codes the flight software logs.
MODE_NAMES = {-1: "engine off", 0: "engine start-up", 1: "takeoff", 2: "optimal", 3: "landing", 4: "idle"}

# Marker categories in drawing order (also the rows of the event strip): colour, line style.
CATEGORIES = {
    "retarget": ("tab:purple", "-"),
    "fault": ("tab:red", "-"),
    "gust": ("tab:cyan", "-"),
    "replan": ("tab:green", ":"),
    "replan failed": ("tab:orange", "--"),
    "emergency": ("darkred", "-."),
    "touchdown": ("black", "-"),
}


def load_mission(paths):
    """The mission of a run from its resolved config file(s). Keys missing from the first file are
    taken from the next (an SVF process may resolve only its own part of the mission)."""
    import yaml  # Debian's python3-yaml (scripts/setup)

    cfg = {}
    for path in paths:
        with open(path) as f:
            doc = yaml.safe_load(f) or {}
        # Older resolved files nest the mission under `mission:` beside the vehicle and provenance.
        m = doc.get("mission")
        doc = m if isinstance(m, dict) else doc
        for k, v in doc.items():
            cfg.setdefault(k, v)
    return cfg


def fmt_num(x):
    return f"{x:g}"


def config_markers(cfg):
    """Retargets, faults (grouped by time) and gusts from the mission; gusts also as spans."""
    markers, spans = [], []
    fsw = cfg.get("flight_sw") or {}
    for r in (fsw.get("targets") or {}).get("retargets") or []:
        markers.append((float(r["t_s"]), "retarget", f"retarget to pad '{r.get('pad', '?')}'"))
    by_time = {}
    for f in cfg.get("faults") or []:
        t = float(f["t_s"])
        kind = f.get("type", "fault")
        if kind == "thrust_range":
            what = f"thrust [{fmt_num(f['thrust_min_N'])}, {fmt_num(f['thrust_max_N'])}] N"
        elif kind == "vane_range":
            what = f"vanes ±{fmt_num(f['vane_max_deg'])} deg"
        elif kind == "thrust_efficiency":
            what = f"efficiency {fmt_num(f['efficiency'])}"
        else:
            what = kind
        by_time.setdefault(t, []).append(what)
    for t, whats in sorted(by_time.items()):
        markers.append((t, "fault", "engine fault: " + ", ".join(whats)))
    wind = (cfg.get("environment") or {}).get("wind") or {}
    for g in wind.get("gusts") or []:
        t0, dur = float(g["start_s"]), float(g["duration_s"])
        speed = g.get("speed_mps")
        label = f"gust {fmt_num(speed)} m/s for {fmt_num(dur)} s" if speed is not None else f"gust for {fmt_num(dur)} s"
        markers.append((t0, "gust", label))
        spans.append((t0, t0 + dur))
    return markers, spans


def pad_names(cfg):
    return [p.get("name", str(i)) for i, p in enumerate(cfg.get("pads") or [])]


def event_markers(events, pads):
    """Replans (applied / failed / discarded, with the reason), emergencies, engine failures and the
    flight software's touchdown transition, from events.csv."""
    markers, fsw_touchdown = [], None
    if not events:
        return markers, fsw_touchdown
    n = len(events["t"])
    for i in range(n):
        t = float(events["t"][i])
        kind = str(events["kind"][i])
        what = str(events["what"][i])
        detail = str(events["detail"][i])
        plan_id = int(float(events["plan"][i]))
        plan = f"plan {plan_id}" if plan_id > 0 else "plan"  # an injected failure names no plan
        if kind == "plan_applied":
            markers.append((t, "replan", f"{plan} applied: {detail}"))
        elif kind == "plan_failed":
            reason = f" ({detail})" if detail else ""
            markers.append((t, "replan failed", f"{plan} failed: {what}{reason}"))
        elif kind == "plan_discarded":
            markers.append((t, "replan failed", f"{plan} discarded: {what}"))
        elif kind == "emergency":
            pad = int(float(events["pad"][i]))
            name = pads[pad] if 0 <= pad < len(pads) else str(pad)
            markers.append((t, "emergency", f"emergency landing on '{name}' ({what})"))
        elif kind == "engine_failure":
            markers.append((t, "emergency", "engine failed"))
        elif kind == "transition" and what == "touchdown" and fsw_touchdown is None:
            fsw_touchdown = t
    return markers, fsw_touchdown


def touchdown_record(summary):
    """The simulator's touchdown record wherever this summary keeps it (run record `sim.touchdown`,
    older FES `touchdown`, SVF `vehicle_sim.…`), or None."""
    for d in (summary, summary.get("vehicle_sim") or {}):
        for td in ((d.get("sim") or {}).get("touchdown"), d.get("touchdown")):
            if isinstance(td, dict) and td.get("t_s") is not None:
                return td
    return None


def touchdown_marker(summary, fsw_touchdown, sim):
    """The simulator's touchdown record (summary.json), else the flight software's touchdown
    transition, else the first ground contact after liftoff in the simulator's log."""
    td = touchdown_record(summary)
    if td:
        pad = td.get("pad") or summary.get("touchdown_pad")
        error = td.get("position_error_m", summary.get("landing_error_m"))
        label = "touchdown"
        if pad:
            label += f" on '{pad}'"
        if error is not None:
            label += f", error {error:.2f} m"
        if td.get("vertical_speed_mps") is not None:
            label += f", vz {td['vertical_speed_mps']:.2f} m/s"
        return (float(td["t_s"]), "touchdown", label)
    if fsw_touchdown is not None:
        return (fsw_touchdown, "touchdown", "touchdown (flight software)")
    g = sim.get("on_ground")
    if g is not None and g.size:
        airborne = np.nonzero(g < 0.5)[0]
        if airborne.size:
            after = np.nonzero(g[airborne[0]:] > 0.5)[0]
            if after.size:
                return (float(sim["t"][airborne[0] + after[0]]), "touchdown", "touchdown (ground contact)")
    return None


def distance_to_landing_pad(sim, flight, cfg):
    """Horizontal distance from the flown position to the landing pad the flight software was
    steering to at each instant (flight_log landing_pad: index into the mission's pads)."""
    pads = cfg.get("pads") or []
    if not pads:
        return None, ""
    t = sim["t"]
    if flight and "landing_pad" in flight and flight["t"].size:
        k = np.clip(np.searchsorted(flight["t"], t, side="right") - 1, 0, flight["t"].size - 1)
        idx = flight["landing_pad"][k].astype(int)
        label = "to the current landing pad"
    else:
        name = ((cfg.get("flight_sw") or {}).get("targets") or {}).get("landing_pad")
        names = pad_names(cfg)
        idx = np.full(t.shape, names.index(name) if name in names else 0)
        label = f"to pad '{name}'"
    idx = np.clip(idx, 0, len(pads) - 1)
    r = np.array([p["r_I_m"] for p in pads], dtype=float)  # [up, east, north]
    return np.hypot(sim["r_east"] - r[idx, 1], sim["r_north"] - r[idx, 2]), label


def place_labels(items, t0, t1, width_pt):
    """Levels and alignment of event-strip labels in one row so that labels close in time do not
    overlap: a label right of its marker (left of it near the end of the axis), on the first level
    whose previous label has ended. Widths are estimated from the character count."""
    span = max(t1 - t0, 1e-9)
    per_char = 4.1 / width_pt * span  # ~4.1 pt per character at the strip's font size
    ends, out = [], []
    for tm, label in items:
        w = (len(label) + 2) * per_char
        right = tm + w > t1
        x0, x1 = (tm - w, tm) if right else (tm, tm + w)
        level = next((k for k, e in enumerate(ends) if x0 > e), len(ends))
        if level == len(ends):
            ends.append(x1)
        else:
            ends[level] = x1
        out.append((level, right))
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--version", action="version", version=version_line("plot_timeseries.py"))
    p.add_argument("run_dir", nargs="?", default=None, help="run folder (same as --run)")
    p.add_argument("--run", default=None, help="run folder (FES, or SVF with vehicle_sim/ and flight_sw/)")
    p.add_argument("--log", default=None, help="simulator log.csv")
    p.add_argument("--flight-log", default=None, help="flight software flight_log.csv")
    p.add_argument("--events", default=None, help="flight software events.csv")
    p.add_argument("--config", default=None, help="config.resolved.yaml (pads, faults, gusts, retargets)")
    p.add_argument("--summary", default=None, help="summary.json (run kind, verdict, touchdown)")
    p.add_argument("--out", default=None, help="PNG to write (default RUN_DIR/timeseries.png)")
    p.add_argument("--list-markers", action="store_true", help="print the markers drawn (time, category, label)")
    args = p.parse_args()
    run = args.run or args.run_dir
    log_path = args.log or rpc.find_run_file(run, "log.csv")
    if log_path is None:
        p.error("no simulator log: give --run RUN_DIR (with log.csv or vehicle_sim/log.csv) or --log")
    flight_path = args.flight_log or rpc.find_run_file(run, "flight_log.csv")
    events_path = args.events or rpc.find_run_file(run, "events.csv")
    config_paths = [args.config] if args.config else rpc.find_run_files(run, "config.resolved.yaml")
    summary_path = args.summary or rpc.find_summary(run, near=(log_path, args.out))
    out = args.out or os.path.join(run or os.path.dirname(os.path.abspath(log_path)), "timeseries.png")

    sim, _ = rpc.read_csv_log(log_path)
    flight = rpc.read_csv_log(flight_path)[0] if flight_path and os.path.isfile(flight_path) else None
    events = rpc.read_csv_log(events_path)[0] if events_path and os.path.isfile(events_path) else None
    cfg = load_mission(config_paths)
    summary = rpc.read_summary(summary_path)

    markers, spans = config_markers(cfg)
    ev, fsw_td = event_markers(events, pad_names(cfg))
    markers += ev
    td = touchdown_marker(summary, fsw_td, sim)
    if td:
        markers.append(td)
    markers.sort(key=lambda m: (m[0], list(CATEGORIES).index(m[1])))

    t = sim["t"]
    t_start = float(t[0]) if t.size else 0.0
    t_end = float(t[-1]) if t.size else 1.0
    fig, axes = plt.subplots(8, 1, sharex=True, figsize=(13, 16.5),
                             gridspec_kw={"height_ratios": [1.5, 1, 1, 1, 1.2, 1, 1.2, 0.9]})
    strip, ax_alt, ax_dist, ax_speed, ax_thrust, ax_tilt, ax_vane, ax_mode = axes
    # Fixed margins: the legends sit right of the panels, never over the data.
    left, right = 0.09, 0.82
    fig.subplots_adjust(left=left, right=right, top=0.965, bottom=0.04, hspace=0.12)
    strip_width_pt = fig.get_figwidth() * (right - left) * 72.0

    def legend(ax):
        if not ax.get_legend_handles_labels()[0]:
            return
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.005, 1.0), borderaxespad=0.0)

    # Altitude: truth, and the reference the flight software tracked.
    ax_alt.plot(t, sim["r_up"], "k-", lw=1.2, label="flown (truth)")
    if flight and "r_ref_up" in flight:
        ax_alt.plot(flight["t"], flight["r_ref_up"], "-", color="tab:blue", lw=0.9, alpha=0.8, label="reference")
    ax_alt.set_ylabel("altitude [m]")
    legend(ax_alt)

    dist, dist_label = distance_to_landing_pad(sim, flight, cfg)
    if dist is not None:
        ax_dist.plot(t, dist, "k-", lw=1.2, label=dist_label)
    ax_dist.set_ylabel("horizontal\ndistance [m]")
    legend(ax_dist)

    v_h = np.hypot(sim["v_east"], sim["v_north"])
    ax_speed.plot(t, np.sqrt(v_h ** 2 + sim["v_up"] ** 2), "k-", lw=1.2, label="|v|")
    ax_speed.plot(t, v_h, "-", color="tab:blue", lw=0.9, label="horizontal")
    ax_speed.plot(t, sim["v_up"], "-", color="tab:green", lw=0.9, label="vertical (up)")
    ax_speed.set_ylabel("speed [m/s]")
    legend(ax_speed)

    # Thrust: the available range is the fault-modified one the simulator applies (and reports).
    if "thrust_max_avail" in sim:
        ax_thrust.fill_between(t, sim["thrust_min_avail"], sim["thrust_max_avail"], step="post",
                               color="0.85", alpha=0.6, lw=0, label="available range")
        ax_thrust.step(t, sim["thrust_max_avail"], where="post", color="0.4", lw=0.9, ls="--", label="max available")
        ax_thrust.step(t, sim["thrust_min_avail"], where="post", color="0.4", lw=0.9, ls="-.", label="min available")
    cmd = flight["thrust_cmd"] if flight and "thrust_cmd" in flight else None
    if cmd is not None:
        ax_thrust.plot(flight["t"], cmd, "-", color="tab:orange", lw=1.0, label="commanded")
    else:
        ax_thrust.plot(t, sim["cmd_thrust"], "-", color="tab:orange", lw=1.0, label="commanded")
    ax_thrust.plot(t, sim["thrust_gross"], "-", color="tab:blue", lw=0.9, label="engine (gross)")
    ax_thrust.plot(t, sim["thrust"], "k-", lw=1.1, label="produced")
    ax_thrust.set_ylabel("thrust [N]")
    legend(ax_thrust)

    ax_tilt.plot(t, sim["tilt"], "k-", lw=1.2, label="flown (truth)")
    if flight and "tilt_cmd" in flight:
        ax_tilt.plot(flight["t"], flight["tilt_cmd"], "-", color="tab:orange", lw=0.9, alpha=0.8, label="commanded")
    ax_tilt.set_ylabel("tilt [deg]")
    legend(ax_tilt)

    for name, c in (("vane_pitch", "tab:blue"), ("vane_yaw", "tab:green"), ("vane_roll", "tab:red")):
        ax_vane.plot(t, sim[name], "-", color=c, lw=0.9, label=name.replace("vane_", ""))
    if "vane_max_avail" in sim:
        ax_vane.step(t, sim["vane_max_avail"], where="post", color="0.4", lw=0.9, ls="--", label="± max available")
        ax_vane.step(t, -sim["vane_max_avail"], where="post", color="0.4", lw=0.9, ls="--")
    ax_vane.set_ylabel("vane\ndeflection [deg]")
    legend(ax_vane)

    if flight and "mode" in flight:
        mode_t, mode = flight["t"], flight["mode"]
    else:
        mode_t, mode = t, sim["cmd_mode"]
    ax_mode.step(mode_t, mode, where="post", color="k", lw=1.2)
    ax_mode.set_yticks(sorted(MODE_NAMES))
    ax_mode.set_yticklabels([MODE_NAMES[k] for k in sorted(MODE_NAMES)], fontsize=8)
    ax_mode.set_ylim(-1.5, 4.5)
    ax_mode.set_ylabel("flight mode")
    ax_mode.set_xlabel("time [s]")

    # Markers: a vertical line through every panel, and a labelled entry in the event strip.
    rows = [c for c in CATEGORIES if any(m[1] == c for m in markers)]
    for t0, t1 in spans:
        for ax in axes:
            ax.axvspan(t0, t1, color=CATEGORIES["gust"][0], alpha=0.12, lw=0)
    for tm, cat, _ in markers:
        color, ls = CATEGORIES[cat]
        for ax in axes[1:]:
            ax.axvline(tm, color=color, ls=ls, lw=0.9, alpha=0.7)
    for row, cat in enumerate(rows):
        color, ls = CATEGORIES[cat]
        mine = [m for m in markers if m[1] == cat]
        places = place_labels([(m[0], m[2]) for m in mine], t_start, t_end, strip_width_pt)
        y = len(rows) - 1 - row
        for (tm, _, label), (lev, right) in zip(mine, places):
            strip.vlines(tm, y - 0.42, y + 0.42, color=color, ls=ls, lw=1.2)
            strip.annotate(label, (tm, y), xytext=(-3 if right else 3, 6 - 10 * lev),
                           textcoords="offset points", fontsize=7.5, color=color, va="center",
                           ha="right" if right else "left", clip_on=True, zorder=3,
                           # Opaque box: a later marker's line passes behind the label, not through it.
                           bbox=dict(boxstyle="square,pad=0.1", fc="white", ec="none", alpha=0.9))
    strip.set_ylim(-0.7, max(len(rows), 1) - 0.3)
    strip.set_yticks(range(len(rows)))
    strip.set_yticklabels(list(reversed(rows)), fontsize=8)
    strip.set_ylabel("events")
    strip.grid(False)
    handles = [Line2D([], [], color=CATEGORIES[c][0], ls=CATEGORIES[c][1], lw=1.4, label=c) for c in rows]
    if spans:
        handles.append(Patch(color=CATEGORIES["gust"][0], alpha=0.25, label="gust duration"))
    if handles:
        strip.legend(handles=handles, fontsize=8, loc="upper left", bbox_to_anchor=(1.005, 1.0),
                     borderaxespad=0.0, title="markers", title_fontsize=8)

    for ax in axes:
        ax.grid(True, lw=0.3, alpha=0.6)
    strip.grid(False)
    strip.set_xlim(t_start, t_end)

    mission = cfg.get("name") or os.path.basename(os.path.normpath(run or os.path.dirname(log_path)))
    title = rpc.run_title(summary, "Time histories", mission)
    fig.suptitle(title, fontsize=12, y=0.99)
    fig.savefig(out, dpi=100)
    if args.list_markers:
        print(f"title\t{title}")
        for tm, cat, label in markers:
            print(f"{tm:.3f}\t{cat}\t{label}")
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
