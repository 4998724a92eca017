#!/usr/bin/python3
"""Draws the pictures of a run folder from its CSV series (docs/run-folder.md).

    scripts/plot_run.py RUN_FOLDER [--out DIR] [--dpi N]

Reads RUN_FOLDER/series/{arena,trajectories,heights,mission_events}.csv and writes
into DIR (default RUN_FOLDER):

  top_view.png           arena, track, MAV and target trajectories with a marker
                         every 250 ms and a ring at each mission state transition
                         (as the paper's Fig. 17); in a treasure hunt the zones, the
                         drop box, the bases' circles and the disks at start and end.
                         A MAV with more than LONG_RUN_TRANSITIONS transitions (a hunt)
                         gets its path coloured by the phase of its mission (PHASES)
                         instead, picks as triangles up and releases as triangles down
  height_<body>.png      per MAV: true, barometric, corrected and LIDAR heights over
                         time, state transitions as vertical lines (as Fig. 21); in a
                         long run the phases as shaded bands instead

Figures have a fixed size (top view 10 x 7.5 in, heights 10 x 5 in) so that
pictures of different runs line up. Rows that cannot be parsed are counted,
reported on stderr and skipped; a missing series file skips its picture.
Exit status: 0 if at least one picture was written, 1 otherwise, 2 on bad usage.
Uses matplotlib from Debian (python3-matplotlib), non-interactive Agg backend; the shebang
names Debian's /usr/bin/python3 because a python3 found first in PATH (pyenv, venv) may lack it.
"""

import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

MARKER_PERIOD_S = 0.25
# Beyond this many state transitions of one MAV, rings and labels would hide the path.
LONG_RUN_TRANSITIONS = 30
# The treasure hunt's states (autonomy/missions/treasure_hunt_mission.hpp) by phase.
PHASES = [
    ("explore", "tab:blue", ("take_off", "explore", "wait_for_control", "regain_control")),
    ("approach and confirm", "tab:orange", ("approach", "confirm")),
    ("pick", "tab:red", ("sink", "lift", "check_attached")),
    ("carry and deliver", "tab:brown",
     ("transfer", "wait_in_front", "search_drop_box", "drop_over_box", "drop_at_centre",
      "safe_delivery")),
    ("leave, home", "0.45", ("leave_drop_zone", "return_home", "land_at_home", "done")),
]
TOP_VIEW_SIZE_IN = (10.0, 7.5)
HEIGHT_SIZE_IN = (10.0, 5.0)


class Series:
    """Rows of one CSV file as dicts, with the count of rows that were skipped."""

    def __init__(self, path, numeric):
        self.path = path
        self.rows = []
        self.bad_rows = 0
        self.present = os.path.exists(path)
        if not self.present:
            return
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            for row in reader:
                parsed = parse_row(row, numeric)
                if parsed is None:
                    self.bad_rows += 1
                else:
                    self.rows.append(parsed)
        if self.bad_rows:
            print(f"plot_run: {path}: skipped {self.bad_rows} malformed rows", file=sys.stderr)


def parse_row(row, numeric):
    """Converts the numeric columns (empty = NaN); None if a value is missing or not a number."""
    out = dict(row)
    for key in numeric:
        text = row.get(key)
        if text is None:
            return None
        if text == "":
            out[key] = math.nan
            continue
        try:
            out[key] = float(text)
        except ValueError:
            return None
    if None in row or any(v is None for v in row.values()):
        return None  # too many or too few fields
    return out


def load(run_folder):
    series = os.path.join(run_folder, "series")
    return {
        "arena": Series(os.path.join(series, "arena.csv"), ["x_m", "y_m"]),
        "trajectories": Series(
            os.path.join(series, "trajectories.csv"),
            ["t_s", "p_x_m", "p_y_m", "p_z_m", "yaw_rad"],
        ),
        "heights": Series(
            os.path.join(series, "heights.csv"),
            ["t_s", "true_height_m", "baro_height_m", "corrected_height_m", "lidar_height_m"],
        ),
        "events": Series(os.path.join(series, "mission_events.csv"), ["t_s"]),
    }


def group(rows, key):
    """Rows by the value of `key`, in first-seen order, each group sorted by time if it has one."""
    groups = {}
    for r in rows:
        groups.setdefault(r[key], []).append(r)
    for rs in groups.values():
        if rs and "t_s" in rs[0]:
            rs.sort(key=lambda r: r["t_s"])
    return groups


def every_period(samples, period_s):
    """The first sample at or after each multiple of period_s (the 250 ms markers)."""
    picked = []
    next_t = None
    for s in samples:
        if next_t is None:
            next_t = math.ceil(s["t_s"] / period_s - 1e-9) * period_s
        if s["t_s"] >= next_t - 1e-9:
            picked.append(s)
            next_t = (math.floor(s["t_s"] / period_s + 1e-9) + 1) * period_s
    return picked


def position_at(samples, t_s):
    """Linear interpolation of (x, y) at t_s; None outside the samples."""
    if not samples or t_s < samples[0]["t_s"] or t_s > samples[-1]["t_s"]:
        return None
    lo, hi = 0, len(samples) - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if samples[mid]["t_s"] <= t_s:
            lo = mid
        else:
            hi = mid
    a, b = samples[lo], samples[hi]
    span = b["t_s"] - a["t_s"]
    w = 0.0 if span <= 0 else (t_s - a["t_s"]) / span
    return (a["p_x_m"] + w * (b["p_x_m"] - a["p_x_m"]), a["p_y_m"] + w * (b["p_y_m"] - a["p_y_m"]))


MAV_COLORS = ["tab:blue", "tab:green", "tab:purple", "tab:brown", "tab:cyan", "tab:olive"]
OTHER_COLORS = {"target": "tab:red", "object": "tab:orange"}

SHAPE_STYLE = {
    "arena": dict(color="black", linewidth=1.5),
    "track": dict(color="0.55", linewidth=1.0, linestyle="--"),
    # The treasure hunt (rig/app/run_records.cpp): zones, box, the bases' circles, and
    # the disks by colour where they started (filled) and where they ended (crosses).
    "start_zone": dict(color="0.3", linewidth=1.0, linestyle=":"),
    "drop_zone": dict(color="tab:purple", linewidth=1.0, linestyle=":"),
    "drop_box": dict(color="tab:purple", linewidth=1.5),
    "moving_base": dict(color="0.6", linewidth=0.8, linestyle="--"),
    "orange_object": dict(color="tab:orange", linewidth=2.0),
}
DISK_COLORS = {"red": "tab:red", "green": "tab:green", "blue": "tab:blue", "yellow": "gold"}


def shape_style(name):
    """The style of an arena.csv shape: by its name, or its prefix (moving_base_2, disks_end_red)."""
    for prefix, marker in (("disks_start_", "o"), ("disks_end_", "x")):
        if name.startswith(prefix):
            colour = DISK_COLORS.get(name[len(prefix):], "0.3")
            return dict(color=colour, linestyle="none", marker=marker, markersize=5)
    for kind in ("moving_base", "orange_object"):
        if name.startswith(kind + "_"):
            return SHAPE_STYLE[kind]
    return SHAPE_STYLE.get(name, dict(color="0.3", linewidth=1.0))


def shape_label(name):
    """One legend entry per kind: the bases and the end positions are not listed one by one."""
    for kind in ("moving_base", "orange_object"):
        if name.startswith(kind + "_"):
            return kind if name == kind + "_1" else None
    if name.startswith("disks_end_"):
        return "disks at the end (x)" if name == "disks_end_red" else None
    return name


def phase_of(state):
    for name, color, states in PHASES:
        if state in states:
            return name, color
    return "other", "0.7"


def plot_phases(ax, samples, events):
    """The path in runs of one phase each, picks (into lift) and releases (into leave)."""
    runs = []  # (phase, color, [samples])
    k = 0
    state = events[0]["state"] if events else None
    for smp in samples:
        while k < len(events) and events[k]["t_s"] <= smp["t_s"]:
            state = events[k]["state"]
            k += 1
        phase, color = phase_of(state)
        if not runs or runs[-1][0] != phase:
            if runs:
                runs[-1][2].append(smp)  # join the runs
            runs.append((phase, color, []))
        runs[-1][2].append(smp)
    labelled = set()
    for phase, color, pts in runs:
        ax.plot([q["p_x_m"] for q in pts], [q["p_y_m"] for q in pts], color=color,
                linewidth=1.2, label=None if phase in labelled else phase)
        labelled.add(phase)
    for state, marker, label in (("lift", "^", "pick (contact)"),
                                 ("leave_drop_zone", "v", "release")):
        pts = [position_at(samples, ev["t_s"]) for ev in events if ev["state"] == state]
        pts = [q for q in pts if q is not None]
        if pts:
            ax.plot([q[0] for q in pts], [q[1] for q in pts], linestyle="none", marker=marker,
                    markersize=9, markerfacecolor="white", markeredgecolor="black",
                    markeredgewidth=1.2, label=f"{label} ({len(pts)})")


def plot_top_view(data, out_path, dpi):
    fig, ax = plt.subplots(figsize=TOP_VIEW_SIZE_IN, dpi=dpi)
    for name, pts in group(data["arena"].rows, "shape").items():
        ax.plot([p["x_m"] for p in pts], [p["y_m"] for p in pts], label=shape_label(name),
                **shape_style(name))
    bodies = group(data["trajectories"].rows, "body")
    events = group(data["events"].rows, "body")
    mav_index = 0
    rings = []  # (x, y) of rings drawn so far, to keep their labels apart
    for body, samples in bodies.items():
        kind = samples[0]["kind"]
        if kind == "mav":
            color = MAV_COLORS[mav_index % len(MAV_COLORS)]
            mav_index += 1
        else:
            color = OTHER_COLORS.get(kind, "0.4")
        body_events = events.get(body, [])
        if kind == "mav" and len(body_events) > LONG_RUN_TRANSITIONS:
            plot_phases(ax, samples, body_events)
            continue
        xs = [s["p_x_m"] for s in samples]
        ys = [s["p_y_m"] for s in samples]
        ax.plot(xs, ys, color=color, linewidth=1.0, label=f"{body} ({kind})")
        marks = every_period(samples, MARKER_PERIOD_S)
        ax.plot(
            [m["p_x_m"] for m in marks],
            [m["p_y_m"] for m in marks],
            linestyle="none",
            marker="o" if kind == "mav" else "s",
            markersize=2.5,
            color=color,
        )
        for ev in body_events:
            p = position_at(samples, ev["t_s"])
            if p is None:
                continue
            ax.plot(*p, marker="o", markersize=14, markerfacecolor="none",
                    markeredgecolor=color, markeredgewidth=1.5, linestyle="none")
            # Several transitions at one place (e.g. take-off then search while
            # climbing) get their labels stacked instead of printed on top of each other.
            near = sum(1 for q in rings if math.hypot(q[0] - p[0], q[1] - p[1]) < 2.0)
            rings.append(p)
            ax.annotate(f"{ev['state']} ({ev['t_s']:.1f} s)", p, xytext=(9, 6 - 11 * near),
                        textcoords="offset points", fontsize=8, color=color)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m] (field frame)")
    ax.set_ylabel("y [m]")
    long_run = any(len(e) > LONG_RUN_TRANSITIONS for e in events.values())
    ax.set_title("Top view; paths coloured by mission phase" if long_run else
                 f"Top view; markers every {int(MARKER_PERIOD_S * 1000)} ms, "
                 "rings at mission state transitions")
    ax.grid(True, linewidth=0.3)
    ax.legend(loc="upper right", fontsize=8)
    fig.savefig(out_path, dpi=dpi)
    plt.close(fig)


# True height last and dashed so it stays visible where an estimate lies on it.
HEIGHT_LINES = [
    ("baro_height_m", "barometric", dict(color="tab:blue", linewidth=1.0)),
    ("corrected_height_m", "corrected", dict(color="tab:green", linewidth=1.0)),
    ("lidar_height_m", "LIDAR", dict(color="tab:orange", linewidth=0.8)),
    ("true_height_m", "true", dict(color="black", linewidth=1.0, linestyle="--")),
]


def plot_heights(body, samples, events, out_path, dpi):
    fig, ax = plt.subplots(figsize=HEIGHT_SIZE_IN, dpi=dpi)
    t = [s["t_s"] for s in samples]
    for key, label, style in HEIGHT_LINES:
        values = [s[key] for s in samples]
        if all(math.isnan(v) for v in values):
            continue  # e.g. no LIDAR on this MAV
        ax.plot(t, values, label=label, **style)
    if len(events) > LONG_RUN_TRANSITIONS:
        # A hunt: each phase as a faint band, one legend entry per phase.
        labelled = set()
        for i, ev in enumerate(events):
            end = events[i + 1]["t_s"] if i + 1 < len(events) else t[-1] if t else ev["t_s"]
            phase, color = phase_of(ev["state"])
            ax.axvspan(ev["t_s"], end, color=color, alpha=0.12, linewidth=0,
                       label=None if phase in labelled else phase)
            labelled.add(phase)
    else:
        for ev in events:
            ax.axvline(ev["t_s"], color="0.6", linewidth=0.6)
            ax.annotate(ev["state"], (ev["t_s"], 1.0), xycoords=("data", "axes fraction"),
                        xytext=(3, -4), textcoords="offset points", fontsize=7, rotation=90,
                        va="top", color="0.4")
    ax.set_xlabel("simulated time [s]")
    ax.set_ylabel("height above ground [m]")
    ax.set_title(f"{body}: height estimates")
    ax.grid(True, linewidth=0.3)
    ax.legend(loc="best", fontsize=8)
    fig.savefig(out_path, dpi=dpi)
    plt.close(fig)


def safe_name(body):
    return "".join(c if c.isalnum() or c in "-_" else "_" for c in body)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("run_folder")
    parser.add_argument("--out", help="folder for the PNGs (default: the run folder)")
    parser.add_argument("--dpi", type=int, default=100, help="dots per inch (default 100)")
    args = parser.parse_args(argv)
    out = args.out or args.run_folder
    os.makedirs(out, exist_ok=True)
    data = load(args.run_folder)
    written = []
    if data["trajectories"].rows or data["arena"].rows:
        path = os.path.join(out, "top_view.png")
        plot_top_view(data, path, args.dpi)
        written.append(path)
    else:
        print("plot_run: no trajectories or arena: no top view", file=sys.stderr)
    events = group(data["events"].rows, "body")
    for body, samples in group(data["heights"].rows, "body").items():
        path = os.path.join(out, f"height_{safe_name(body)}.png")
        plot_heights(body, samples, events.get(body, []), path, args.dpi)
        written.append(path)
    for path in written:
        print(path)
    return 0 if written else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
