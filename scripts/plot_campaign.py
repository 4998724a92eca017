#!/usr/bin/python3
"""Draws the plots of a campaign report (called by `rig campaign report`).

  scripts/plot_campaign.py REPORT_DIR

Reads REPORT_DIR/summary.json and REPORT_DIR/runs.csv (written by the report)
and writes, in REPORT_DIR:
  pass_rates.png        pass rate per scenario and per fault kind, Wilson 95 % bars
  touchdown_time.png    histogram of the touchdown times of done runs, per scenario
  touchdown_offset.png  histogram of the touchdown offsets, per scenario
A plot without data shows "no data". Exit code 0, or 1 when the inputs are unreadable.
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def rate_axes(ax, groups, title):
    names = [g["name"] for g in groups]
    rates = [100.0 * g["passed"] / g["runs"] if g["runs"] else 0.0 for g in groups]
    # Error bars are lengths: never negative, even if a bound is off by rounding.
    lo = [max(0.0, r - 100.0 * g["wilson95"][0]) for r, g in zip(rates, groups)]
    hi = [max(0.0, 100.0 * g["wilson95"][1] - r) for r, g in zip(rates, groups)]
    ax.set_title(title)
    if not groups:
        ax.text(0.5, 0.5, "no data", ha="center", va="center", transform=ax.transAxes)
        return
    y = range(len(names))
    ax.barh(y, rates, xerr=[lo, hi], color="#4c78a8", ecolor="black", capsize=3)
    ax.set_yticks(list(y))
    ax.set_yticklabels(["%s (%d/%d)" % (n, g["passed"], g["runs"]) for n, g in zip(names, groups)])
    ax.set_xlim(0, 100)
    ax.set_xlabel("pass rate % (bars: Wilson 95 % interval)")
    ax.invert_yaxis()


def histogram(rows, column, xlabel, path):
    per_scenario = {}
    for r in rows:
        if r["state"] == "done" and r[column]:
            per_scenario.setdefault(r["scenario"], []).append(float(r[column]))
    fig, ax = plt.subplots(figsize=(8, 4))
    if per_scenario:
        ax.hist(list(per_scenario.values()), bins=20, label=list(per_scenario.keys()), stacked=True)
        ax.legend()
    else:
        ax.text(0.5, 0.5, "no data", ha="center", va="center", transform=ax.transAxes)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("runs")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main():
    if len(sys.argv) != 2 or sys.argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if len(sys.argv) == 2 else 2
    out = sys.argv[1]
    try:
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
        with open(os.path.join(out, "runs.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
    except (OSError, ValueError) as e:
        print("plot_campaign: %s" % e, file=sys.stderr)
        return 1
    scen, kinds = summary.get("per_scenario", []), summary.get("per_fault_kind", [])
    fig, axes = plt.subplots(2, 1, figsize=(8, 1.5 + 0.35 * (len(scen) + len(kinds)) + 2))
    rate_axes(axes[0], scen, "pass rate per scenario")
    rate_axes(axes[1], kinds, "pass rate per fault kind")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "pass_rates.png"), dpi=100)
    plt.close(fig)
    histogram(rows, "t_touchdown_s", "touchdown time [s]", os.path.join(out, "touchdown_time.png"))
    histogram(rows, "touchdown_offset_m", "touchdown offset from the platform centre [m]",
              os.path.join(out, "touchdown_offset.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
