#!/usr/bin/python3
"""Per-sweep figures from SWEEP_DIR/jobs.csv (`swarmdrive sweep`).

Writes into SWEEP_DIR/plots/ (or --out DIR):
  sweep_<scenario>.png   success rate, mean speed and planning time against traffic density,
                         one line per driver (swarmdrive, sumo = the baseline) and combination of
                         the other varied keys, the spread over seeds as min/max error bars
  sweep_aggregate.csv    the numbers behind the figures, one row per scenario/driver/variant/density
Only jobs with status == ok count. A job is a success (--success goal, the default, as report.md
counts it) when it reached its goal without collision; with --success safe when it completed
(outcome `completed`) without collision, goal or not (for sweeps too short to reach the goal).

Usage: scripts/plot_sweep.py SWEEP_DIR [--out DIR] [--success goal|safe]
Exit codes: 0 written, 2 missing or malformed jobs.csv (one line naming the file, line and column).
See docs/plots.md.
"""
import argparse
import csv
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_common import (InputError, parse_bool, parse_number, read_csv, run_main,  # noqa: E402
                         save_figure)

import matplotlib.pyplot as plt  # noqa: E402

# Columns this script reads; the columns between `seed` and `status` are the other varied keys.
REQUIRED = ("job", "scenario", "driver", "density", "seed", "status", "outcome", "goal_reached",
            "collisions", "mean_speed_mps", "plan_ms_p50", "plan_ms_p99")
STATUSES = ("ok", "failed", "crashed", "timeout", "interrupted", "pending")
METRICS = ("mean_speed_mps", "plan_ms_p50", "plan_ms_p99")
SWARMDRIVE_COLORS = ("#1b7f3b", "#1f77b4", "#9467bd", "#17becf", "#bcbd22", "#e377c2")
BASELINE_COLORS = ("#444444", "#8c564b", "#7f7f7f", "#d62728")


def variant_columns(header):
    """The varied keys other than density and seed: the columns between `seed` and `status`."""
    i, j = header.index("seed"), header.index("status")
    return header[i + 1:j] if j > i else []


def load_jobs(path):
    """jobs.csv -> (variant column names, jobs as dicts with parsed fields)."""
    header, rows = read_csv(path, REQUIRED)
    variants = variant_columns(header)
    jobs = []
    for r in rows:
        where = f"{path}: line {r['_line']}"
        status = r["status"].strip()
        if status not in STATUSES:
            raise InputError(f"{where}, column status: expected one of {'|'.join(STATUSES)}, "
                             f"got '{status}'")
        density = parse_number(r["density"], f"{where}, column density")
        if density is None:
            raise InputError(f"{where}, column density: expected a number, got an empty field")
        job = {
            "job": r["job"].strip(),
            "scenario": r["scenario"].strip(),
            "driver": r["driver"].strip(),
            "density": density,
            "seed": r["seed"].strip(),
            # SUMO's driver ignores the planner's options: planner.* keys do not split its lines.
            "variant": tuple((c, r[c].strip()) for c in variants
                             if not (r["driver"].strip() == "sumo" and c.startswith("planner."))),
            "status": status,
        }
        if status == "ok":
            job["outcome"] = r["outcome"].strip()
            job["goal_reached"] = parse_bool(r["goal_reached"], f"{where}, column goal_reached")
            job["collisions"] = parse_number(r["collisions"], f"{where}, column collisions")
            for m in METRICS:
                job[m] = parse_number(r[m], f"{where}, column {m}")
            if job["driver"] == "sumo":  # SUMO's driver makes no plan (the sweep writes 0)
                job["plan_ms_p50"] = job["plan_ms_p99"] = None
        jobs.append(job)
    return variants, jobs


def is_success(job, criterion):
    """'goal': the goal reached without collision (as report.md counts it); 'safe': the run
    completed (no violation ended it, no failure) without collision."""
    if job["collisions"] is None or job["collisions"] != 0:
        return False
    if criterion == "goal":
        return bool(job["goal_reached"])
    return job["outcome"] == "completed"


def _spread(values):
    """(mean, min, max, n) of the finite values; (nan, nan, nan, 0) if none."""
    vals = [v for v in values if v is not None and math.isfinite(v)]
    if not vals:
        return math.nan, math.nan, math.nan, 0
    return sum(vals) / len(vals), min(vals), max(vals), len(vals)


def aggregate(jobs, criterion="goal"):
    """One dict per (scenario, driver, variant, density), sorted: jobs (all statuses, one per
    seed), ok,
    statuses {status: count}, successes, success_rate (of the ok jobs; nan without ok jobs), and
    per metric <m>_mean, <m>_min, <m>_max, <m>_n over the ok jobs with a value."""
    groups = {}
    for j in jobs:
        key = (j["scenario"], j["driver"], j["variant"], j["density"])
        seeds = groups.setdefault(key, {})
        # One job per seed: SUMO-driver jobs that differ only in planner.* keys are the same run
        # (the first ok one counts).
        if j["seed"] not in seeds or (seeds[j["seed"]]["status"] != "ok" and j["status"] == "ok"):
            seeds[j["seed"]] = j
    groups = {k: list(v.values()) for k, v in groups.items()}
    out = []
    for key in sorted(groups, key=lambda k: (k[0], k[1] != "swarmdrive", k[1], k[2], k[3])):
        group = groups[key]
        ok = [j for j in group if j["status"] == "ok"]
        statuses = {}
        for j in group:
            statuses[j["status"]] = statuses.get(j["status"], 0) + 1
        successes = sum(1 for j in ok if is_success(j, criterion))
        row = {"scenario": key[0], "driver": key[1], "variant": key[2], "density": key[3],
               "jobs": len(group), "ok": len(ok), "statuses": statuses, "successes": successes,
               "success_rate": successes / len(ok) if ok else math.nan}
        for m in METRICS:
            mean, lo, hi, n = _spread([j[m] for j in ok])
            row.update({f"{m}_mean": mean, f"{m}_min": lo, f"{m}_max": hi, f"{m}_n": n})
        out.append(row)
    return out


def variant_label(driver, variant):
    name = driver + (" (baseline)" if driver == "sumo" else "")
    if any(v != "" for _, v in variant):
        name += " " + ", ".join(f"{k}={v}" for k, v in variant if v != "")
    return name.strip()


def write_aggregate_csv(rows, variants, path):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    cols = (["scenario", "driver"] + list(variants) +
            ["density", "jobs", "ok", "successes", "success_rate"] +
            [f"{m}_{s}" for m in METRICS for s in ("mean", "min", "max", "n")])
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for r in rows:
            values = dict(r["variant"])
            line = [r["scenario"], r["driver"]] + [values.get(v, "") for v in variants]
            for c in cols[2 + len(variants):]:
                v = r[c]
                line.append("" if isinstance(v, float) and math.isnan(v) else f"{v:.6g}"
                            if isinstance(v, float) else v)
            w.writerow(line)
    return path


def _safe_name(text):
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", text) or "scenario"


def plot_scenario(scenario, rows, jobs, out_png, criterion):
    lines = {}
    for r in rows:
        lines.setdefault((r["driver"], r["variant"]), []).append(r)
    densities = sorted({r["density"] for r in rows})
    span = (densities[-1] - densities[0]) if len(densities) > 1 else 1.0
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.8))
    n_sd = n_base = 0
    for i, ((driver, variant), pts) in enumerate(lines.items()):
        if driver == "sumo":
            color = BASELINE_COLORS[n_base % len(BASELINE_COLORS)]
            n_base += 1
        else:
            color = SWARMDRIVE_COLORS[n_sd % len(SWARMDRIVE_COLORS)]
            n_sd += 1
        shift = (i - (len(lines) - 1) / 2) * 0.012 * span  # keep error bars apart
        label = variant_label(driver, variant)
        style = dict(color=color, marker="o" if driver != "sumo" else "s", ms=5, lw=1.5,
                     ls="-" if driver != "sumo" else "--", capsize=3)
        x = [p["density"] + shift for p in pts]
        axes[0].plot(x, [100.0 * p["success_rate"] for p in pts], label=label,
                     **{k: v for k, v in style.items() if k != "capsize"})
        for ax, m in ((axes[1], "mean_speed_mps"), (axes[2], "plan_ms_p50")):
            have = [p for p in pts if p[f"{m}_n"] > 0]
            if not have:
                continue
            xs = [p["density"] + shift for p in have]
            mean = [p[f"{m}_mean"] for p in have]
            yerr = [[p[f"{m}_mean"] - p[f"{m}_min"] for p in have],
                    [p[f"{m}_max"] - p[f"{m}_mean"] for p in have]]
            ax.errorbar(xs, mean, yerr=yerr, label=label + (" p50" if ax is axes[2] else ""),
                        **style)
            if ax is axes[2]:
                p99 = [p for p in have if p["plan_ms_p99_n"] > 0]
                ax.plot([p["density"] + shift for p in p99], [p["plan_ms_p99_mean"] for p in p99],
                        color=color, ls=":", marker="^", ms=4, lw=1.0, label=label + " p99")
    axes[0].set_ylim(-3, 103)
    axes[0].set_ylabel("success rate [%] of the ok jobs")
    axes[0].set_title("success: " + ("goal reached without collision" if criterion == "goal"
                                     else "completed without collision"), fontsize=9)
    axes[1].set_ylabel("mean speed [m/s]")
    axes[1].set_title("mean speed (mean over seeds, bars min/max)", fontsize=9)
    axes[2].set_ylabel("planning time [ms]")
    axes[2].set_title("plan time p50 (bars min/max over seeds), p99 dotted", fontsize=9)
    for ax in axes[1:]:
        ax.set_ylim(0.0, max(ax.get_ylim()[1], 1e-9) * 1.08)  # room above the error bars
    for ax in axes:
        ax.set_xlabel("traffic density [veh/h/lane]")
        ax.set_xticks(densities)
        ax.grid(True, lw=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7, loc="best")
    counts = {}
    for j in jobs:
        counts[j["status"]] = counts.get(j["status"], 0) + 1
    seeds = len({j["seed"] for j in jobs})
    status_text = ", ".join(f"{counts[s]} {s}" for s in STATUSES if s in counts)
    fig.suptitle(f"{scenario}: {len(jobs)} jobs ({status_text}), {seeds} seeds; only ok jobs count",
                 fontsize=11)
    if not any(r["ok"] for r in rows):
        fig.text(0.5, 0.5, "no job with status ok", ha="center", fontsize=14, color="red")
    fig.tight_layout()
    return save_figure(fig, out_png)


def make_plots(sweep_dir, out_dir, criterion="goal", log=print):
    if not os.path.isdir(sweep_dir):
        raise InputError(f"{sweep_dir}: no such sweep folder")
    path = os.path.join(sweep_dir, "jobs.csv")
    variants, jobs = load_jobs(path)
    if not jobs:
        raise InputError(f"{path}: no job rows")
    rows = aggregate(jobs, criterion)
    written = [write_aggregate_csv(rows, variants, os.path.join(out_dir, "sweep_aggregate.csv"))]
    for scenario in sorted({j["scenario"] for j in jobs}):
        written.append(plot_scenario(
            scenario, [r for r in rows if r["scenario"] == scenario],
            [j for j in jobs if j["scenario"] == scenario],
            os.path.join(out_dir, f"sweep_{_safe_name(scenario)}.png"), criterion))
    for p in written:
        log(p)
    return written


def main():
    ap = argparse.ArgumentParser(description="Per-sweep figures from SWEEP_DIR/jobs.csv.")
    ap.add_argument("sweep_dir", help="sweep folder (jobs.csv)")
    ap.add_argument("--out", help="output folder (default: SWEEP_DIR/plots)")
    ap.add_argument("--success", choices=("goal", "safe"), default="goal",
                    help="success = goal reached without collision (goal, default) or completed "
                    "without collision (safe)")
    args = ap.parse_args()
    make_plots(args.sweep_dir, args.out or os.path.join(args.sweep_dir, "plots"), args.success)
    return 0


if __name__ == "__main__":
    run_main(main)
