#!/usr/bin/python3
"""Per-run figures of a `swarmdrive run` folder (cycles.csv, summary.json, snapshots/).

Writes into RUN_DIR/plots/ (or --out DIR):
  cost_terms.png       the nine weighted cost terms of the chosen trajectory over time, normalised
                       (default: each term's share of the cycle's total cost; --cost-norm max:
                       each term divided by its own maximum over the run), one line per term
  valid_particles.png  valid particles after initialisation and after optimisation over time
  motion.png           speed, acceleration and jerk of the ego over time, with the limits
  scene_NNNNNN.png     one scene picture per cycle dump snapshots/cycle_NNNNNN.json (plot_scene.py)
Rows without a plan (empty plan columns, e.g. --driver sumo) are left out of the plan figures; if
no row has a plan, cost_terms.png and valid_particles.png are not written (a note on stderr).

Usage: scripts/plot_run.py RUN_DIR [--out DIR] [--cost-norm share|max] [--no-scenes]
Exit codes: 0 figures written, 2 missing or malformed input (one line naming the file and the
column or key; the other figures are still written). See docs/plots.md.
"""
import argparse
import glob
import json
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_common import (COST_TERMS, EXIT_INPUT, InputError, finite, number_column,  # noqa: E402
                         read_csv, run_main, save_figure)
import plot_scene  # noqa: E402
import run_files  # noqa: E402

import matplotlib.pyplot as plt  # noqa: E402

MOTION_COLUMNS = ("time_s", "speed_mps", "accel_mps2", "jerk_mps3")
PLAN_COLUMNS = tuple(f"cost_{t}" for t in COST_TERMS) + ("total_cost", "valid_initial",
                                                         "valid_final", "fallback")
TERM_COLORS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
               "#7f7f7f", "#17becf")


# ------------------------------------------------------------------------------------------------
# Data
# ------------------------------------------------------------------------------------------------
def load_cycles(path):
    """cycles.csv -> dict: 'time', 'speed', 'accel', 'jerk' (every row) and 'plan' (the rows with
    a plan: 'time', 'costs' {term: [..]}, 'total', 'valid_initial', 'valid_final', 'fallback').

    A row has a plan when its total_cost field is not empty; a row with some plan columns filled
    and others empty is malformed (InputError naming the line and column).
    """
    header, rows = read_csv(path, MOTION_COLUMNS + PLAN_COLUMNS)
    out = {
        "time": number_column(path, rows, "time_s"),
        "speed": number_column(path, rows, "speed_mps"),
        "accel": number_column(path, rows, "accel_mps2"),
        "jerk": number_column(path, rows, "jerk_mps3"),
    }
    plan_rows = [r for r in rows if r["total_cost"].strip() != ""]
    for r in rows:
        if r["total_cost"].strip() == "":
            filled = [c for c in PLAN_COLUMNS if r[c].strip() != ""]
            if filled:
                raise InputError(f"{path}: line {r['_line']}, column total_cost: empty, but "
                                 f"{filled[0]} is not (a row has all plan columns or none)")
    plan = {"time": number_column(path, plan_rows, "time_s")}
    plan["costs"] = {t: number_column(path, plan_rows, f"cost_{t}") for t in COST_TERMS}
    plan["total"] = number_column(path, plan_rows, "total_cost")
    plan["valid_initial"] = number_column(path, plan_rows, "valid_initial")
    plan["valid_final"] = number_column(path, plan_rows, "valid_final")
    # Runs recorded before the column existed have no personal-best count.
    plan["valid_personal_best"] = (number_column(path, plan_rows, "valid_personal_best")
                                   if "valid_personal_best" in header else None)
    plan["fallback"] = [v == 1.0 for v in number_column(path, plan_rows, "fallback")]
    out["plan"] = plan
    return out


def normalise_costs(costs, mode):
    """Normalised cost terms: {term: [value or nan]}.

    mode 'share': term / (sum of the nine terms) of the same cycle, so the terms of a cycle add
    up to 1; a cycle whose terms are not all finite or sum to 0 gives nan for every term (a gap).
    mode 'max': term / (largest finite value of that term over the run); a term that is 0 over the
    whole run stays 0; a non-finite value gives nan.
    """
    n = len(next(iter(costs.values()))) if costs else 0
    out = {t: [math.nan] * n for t in costs}
    if mode == "share":
        for i in range(n):
            vals = [costs[t][i] for t in costs]
            total = sum(vals) if all(finite(v) for v in vals) else math.nan
            if finite(total) and total > 0.0:
                for t in costs:
                    out[t][i] = costs[t][i] / total
    elif mode == "max":
        for t, vals in costs.items():
            peak = max((v for v in vals if finite(v)), default=0.0)
            out[t] = [(v / peak if peak > 0.0 else 0.0) if finite(v) else math.nan
                      for v in vals]
    else:
        raise ValueError(f"unknown normalisation '{mode}'")
    return out


def load_summary(run_dir):
    """summary.json as a dict, or {} if it is absent (a run still going or killed)."""
    path = os.path.join(run_dir, run_files.SUMMARY)
    if not os.path.exists(path):
        return {}
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except json.JSONDecodeError as e:
        raise InputError(f"{path}: malformed JSON (line {e.lineno}, column {e.colno}): "
                         f"{e.msg}") from None
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(f"{path}: cannot read: {e}") from None
    if not isinstance(data, dict):
        raise InputError(f"{path}: expected a JSON object")
    return data


def dump_files(run_dir):
    """(cycle, path) of every snapshots/cycle_NNNNNN.json, by cycle."""
    found = []
    for path in glob.glob(os.path.join(run_dir, run_files.SNAPSHOTS_DIR, "cycle_*.json")):
        m = re.fullmatch(r"cycle_(\d+)\.json", os.path.basename(path))
        if m:
            found.append((int(m.group(1)), path))
    return sorted(found)


def limits_from_dump(path):
    """(ego limits, mode) of a cycle dump, for the motion figure; ({}, {}) if unreadable."""
    try:
        with open(path, encoding="utf-8") as f:
            snap = json.load(f)["snapshot"]
        return snap["ego"].get("limits", {}), snap.get("mode", {})
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return {}, {}


# ------------------------------------------------------------------------------------------------
# Figures
# ------------------------------------------------------------------------------------------------
def run_title(summary):
    if not summary:
        return ""
    parts = [str(summary.get("scenario", "?"))]
    for key, fmt in (("driver", "driver {}"), ("seed", "seed {}"), ("outcome", "{}")):
        if key in summary:
            parts.append(fmt.format(summary[key]))
    return ", ".join(parts)


def _nan_none(values):
    return [math.nan if v is None else v for v in values]


def _mark_fallbacks(ax, plan):
    """Red ticks at the bottom of ax for the cycles whose plan was the fallback."""
    t = [t for t, fb in zip(plan["time"], plan["fallback"]) if fb]
    if t:
        ax.plot(t, [0.0] * len(t), "|", color="red", ms=10, mew=1.5,
                transform=ax.get_xaxis_transform(), label=f"fallback ({len(t)} cycles)",
                clip_on=False)


def plot_cost_terms(plan, mode, out_png, title):
    norm = normalise_costs(plan["costs"], mode)
    fig, (ax_total, ax) = plt.subplots(2, 1, figsize=(12, 7.5), sharex=True,
                                       gridspec_kw={"height_ratios": [1, 3]})
    total = [v if finite(v) and v > 0 else math.nan for v in plan["total"]]
    ax_total.plot(plan["time"], total, color="black", lw=1.0)
    positive = [v for v in total if finite(v)]
    if positive and max(positive) > 100.0 * min(positive):
        ax_total.set_yscale("log")  # spans more than two decades
    ax_total.set_ylabel("total cost\nΣ w·C")
    ax_total.grid(True, lw=0.3)
    _mark_fallbacks(ax_total, plan)
    if ax_total.get_legend_handles_labels()[0]:
        ax_total.legend(loc="upper right", fontsize=8)
    for color, term in zip(TERM_COLORS, COST_TERMS):
        ax.plot(plan["time"], norm[term], color=color, lw=1.1, label=term)
    ax.set_ylim(-0.02, 1.02)
    ax.set_xlabel("simulation time [s]")
    ax.set_ylabel("share of the cycle's total cost" if mode == "share"
                  else "term / its maximum over the run")
    ax.grid(True, lw=0.3)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=9, fontsize=8, frameon=False)
    heading = "Normalised cost terms of the chosen trajectory (weighted w·C, " + \
        ("per-cycle share of the total)" if mode == "share" else "each term / its run maximum)")
    fig.suptitle(f"{heading}\n{title}" if title else heading, fontsize=11)
    fig.tight_layout()
    return save_figure(fig, out_png)


def plot_valid_particles(plan, swarm_size, out_png, title):
    fig, ax = plt.subplots(figsize=(12, 4.5))
    ax.plot(plan["time"], plan["valid_initial"], color="#ff8c1a", lw=1.0,
            label="valid after initialisation")
    ax.plot(plan["time"], plan["valid_final"], color="#2c8c3c", lw=1.2,
            label="valid after optimisation")
    if plan.get("valid_personal_best") is not None:
        ax.plot(plan["time"], plan["valid_personal_best"], color="#6a3d9a", lw=0.8, ls=":",
                label="valid personal bests")
    if swarm_size:
        ax.axhline(swarm_size, color="grey", ls="--", lw=0.8, label=f"swarm size ({swarm_size})")
    _mark_fallbacks(ax, plan)
    ax.set_ylim(bottom=0)
    ax.set_xlabel("simulation time [s]")
    ax.set_ylabel("valid particles")
    ax.grid(True, lw=0.3)
    ax.legend(loc="lower left", fontsize=8)
    heading = "Valid particles per cycle"
    ax.set_title(f"{heading}: {title}" if title else heading, fontsize=11)
    fig.tight_layout()
    return save_figure(fig, out_png)


def plot_motion(cycles, limits, mode, out_png, title):
    fig, axes = plt.subplots(3, 1, figsize=(12, 8), sharex=True)
    t = cycles["time"]
    specs = (
        (axes[0], "speed", "speed [m/s]", "#1f77b4"),
        (axes[1], "accel", "acceleration [m/s²]", "#d62728"),
        (axes[2], "jerk", "jerk [m/s³]", "#9467bd"),
    )
    for ax, key, label, color in specs:
        ax.plot(t, _nan_none(cycles[key]), color=color, lw=1.0)
        ax.set_ylabel(label)
        ax.grid(True, lw=0.3)
    lim = dict(color="black", ls="--", lw=0.8)
    if "speed_limit_mps" in mode:
        axes[0].axhline(mode["speed_limit_mps"], label="speed limit", **lim)
    if "desired_speed_mps" in mode and mode.get("desired_speed_mps") != mode.get("speed_limit_mps"):
        axes[0].axhline(mode["desired_speed_mps"], color="green", ls=":", lw=0.8,
                        label="desired speed")
    if "max_accel_mps2" in limits:
        axes[1].axhline(limits["max_accel_mps2"], label="max accel", **lim)
    if "max_decel_mps2" in limits:
        axes[1].axhline(-limits["max_decel_mps2"], label="−max decel", **lim)
    if "max_jerk_mps3" in limits:
        axes[2].axhline(limits["max_jerk_mps3"], label="±max jerk", **lim)
        axes[2].axhline(-limits["max_jerk_mps3"], **lim)
    for ax in axes:
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="lower right", fontsize=8)
    axes[0].set_ylim(bottom=min(0.0, min((v for v in cycles["speed"] if finite(v)), default=0)))
    axes[2].set_xlabel("simulation time [s]")
    heading = "Ego motion"
    note = "" if limits else " (limits unknown: no cycle dump in the run folder)"
    fig.suptitle(f"{heading}: {title}{note}" if title else heading + note, fontsize=11)
    fig.tight_layout()
    return save_figure(fig, out_png)


# ------------------------------------------------------------------------------------------------
def make_plots(run_dir, out_dir, cost_norm="share", scenes=True, log=print):
    """Writes every figure; returns (written paths, errors as one-line messages)."""
    if not os.path.isdir(run_dir):
        raise InputError(f"{run_dir}: no such run folder")
    summary = load_summary(run_dir)
    title = run_title(summary)
    cycles = load_cycles(os.path.join(run_dir, run_files.CYCLES))
    if not cycles["time"]:
        raise InputError(f"{os.path.join(run_dir, run_files.CYCLES)}: no rows (no cycle recorded)")
    dumps = dump_files(run_dir)
    limits, mode = limits_from_dump(dumps[0][1]) if dumps else ({}, {})
    swarm_size = None
    if dumps:
        try:
            with open(dumps[0][1], encoding="utf-8") as f:
                swarm_size = len(json.load(f)["plan"]["initial_swarm"]) or None
        except (OSError, ValueError, KeyError, TypeError):
            swarm_size = None

    written, errors = [], []
    plan = cycles["plan"]
    if plan["time"]:
        written.append(plot_cost_terms(plan, cost_norm, os.path.join(out_dir, "cost_terms.png"),
                                       title))
        written.append(plot_valid_particles(plan, swarm_size,
                                            os.path.join(out_dir, "valid_particles.png"), title))
    else:
        note = ("no cycle with a plan (e.g. --driver sumo): cost_terms.png and "
                "valid_particles.png not written")
        print(f"{os.path.basename(sys.argv[0])}: note: {note}", file=sys.stderr)
    written.append(plot_motion(cycles, limits, mode, os.path.join(out_dir, "motion.png"), title))
    if scenes:
        for cycle, path in dumps:
            try:
                d = plot_scene.load_dump(path)
                written.append(plot_scene.render(d, os.path.join(out_dir, f"scene_{cycle:06d}.png"),
                                                 title_prefix=str(summary.get("scenario", ""))))
            except InputError as e:
                errors.append(str(e))
    for p in written:
        log(p)
    return written, errors


def main():
    ap = argparse.ArgumentParser(description="Per-run figures of a swarmdrive run folder.")
    ap.add_argument("run_dir", help="run folder (cycles.csv, summary.json, snapshots/)")
    ap.add_argument("--out", help="output folder (default: RUN_DIR/plots)")
    ap.add_argument("--cost-norm", choices=("share", "max"), default="share",
                    help="cost normalisation: per-cycle share of the total (default) or each "
                    "term divided by its maximum over the run")
    ap.add_argument("--no-scenes", action="store_true", help="skip the scene pictures")
    args = ap.parse_args()
    out_dir = args.out or os.path.join(args.run_dir, "plots")
    _, errors = make_plots(args.run_dir, out_dir, args.cost_norm, not args.no_scenes)
    for e in errors:
        print(f"{os.path.basename(sys.argv[0])}: error: {e}", file=sys.stderr)
    return EXIT_INPUT if errors else 0


if __name__ == "__main__":
    run_main(main)
