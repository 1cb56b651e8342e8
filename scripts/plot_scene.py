#!/usr/bin/python3
"""Renders one cycle dump of `swarmdrive run --snapshot-every N` as a scene picture (PNG).

The style of the paper's figures 1 and 2: the driving area (light grey), the obstacles at the
snapshot time (filled) with their predicted footprints fading along the horizon, the initial swarm
(orange), the optimised swarm (green), the chosen trajectory (bold) with the ego's footprint at a
few poses, the stop line if any; equal axes, zoomed to the ego's surroundings. See docs/plots.md.

Usage: scripts/plot_scene.py DUMP.json [--out PNG] [--extent M] [--title TEXT]
Exit codes: 0 written, 2 missing or malformed dump (one line naming the file and the JSON key).
"""
import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_common import InputError, run_main, save_figure  # noqa: E402

import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch, PathPatch, Polygon  # noqa: E402
from matplotlib.path import Path  # noqa: E402

# Colours (the paper: initial particles orange, final swarm and trajectory green).
AREA_FILL, AREA_EDGE = "#e4e4e4", "#9a9a9a"
DYNAMIC_FILL, STATIC_FILL = "#3b6fb6", "#555555"
INITIAL_SWARM, FINAL_SWARM = "#ff8c1a", "#3cb043"
CHOSEN = "#0b5d1e"
EGO_FILL = "#0b5d1e"
STOP_LINE = "#d62728"

FOOTPRINT_EVERY_S = 1.2  # ego footprint along the chosen trajectory every this many seconds
PREDICTION_EVERY_S = 0.6  # predicted obstacle footprints drawn every this many seconds
MARGIN_M = 6.0  # view margin around the ego, its trajectory and the swarms
MIN_VIEW_M = 30.0  # smallest side of the view
MIN_ASPECT = 1.0 / 3.0  # the short side of the view is at least this share of the long side
FIG_WIDTH_IN = 12.0  # figure width; the height follows the view's aspect


# ------------------------------------------------------------------------------------------------
# Reading the dump (keys as in docs/snapshot.md and src/planner/plan_json.cpp)
# ------------------------------------------------------------------------------------------------
_REQUIRED = object()


class _Reader:
    """Typed access to the dump with errors naming the file and the JSON pointer."""

    def __init__(self, path):
        self.path = path

    def fail(self, ptr, what):
        raise InputError(f"{self.path}: {ptr}: {what}")

    def get(self, obj, key, ptr, default=_REQUIRED):
        if not isinstance(obj, dict):
            self.fail(ptr, "expected an object")
        if key not in obj:
            if default is _REQUIRED:
                self.fail(f"{ptr}/{key}", "missing key")
            return default
        return obj[key]

    def number(self, v, ptr, allow_null=False):
        if v is None and allow_null:
            return None
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            self.fail(ptr, f"expected a number, got {json.dumps(v)[:40]}")
        return float(v)

    def array(self, v, ptr):
        if not isinstance(v, list):
            self.fail(ptr, "expected an array")
        return v

    def pose(self, v, ptr):
        """[x, y, yaw] -> tuple, or None if a component is null (non-finite in the planner)."""
        if not isinstance(v, list) or len(v) != 3:
            self.fail(ptr, "expected [x, y, yaw] of 3 numbers")
        vals = [self.number(c, f"{ptr}/{i}", allow_null=True) for i, c in enumerate(v)]
        return None if None in vals else tuple(vals)

    def poses(self, v, ptr):
        """Array of poses; null poses are dropped."""
        out = [self.pose(p, f"{ptr}/{i}") for i, p in enumerate(self.array(v, ptr))]
        return [p for p in out if p is not None]

    def point(self, v, ptr):
        if not isinstance(v, list) or len(v) != 2:
            self.fail(ptr, "expected [x, y] of 2 numbers")
        return (self.number(v[0], f"{ptr}/0"), self.number(v[1], f"{ptr}/1"))

    def polygon(self, v, ptr, min_points=3):
        pts = [self.point(p, f"{ptr}/{i}") for i, p in enumerate(self.array(v, ptr))]
        if len(pts) < min_points:
            self.fail(ptr, f"needs >= {min_points} points, got {len(pts)}")
        return pts


def load_dump(path):
    """Reads a cycle dump into a plain dict (see docs/plots.md); InputError if malformed."""
    try:
        with open(path, encoding="utf-8") as f:
            root = json.load(f)
    except FileNotFoundError:
        raise InputError(f"{path}: no such file") from None
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(f"{path}: cannot read: {e}") from None
    except json.JSONDecodeError as e:
        raise InputError(f"{path}: malformed JSON (line {e.lineno}, column {e.colno}): "
                         f"{e.msg}") from None
    r = _Reader(path)
    snap = r.get(root, "snapshot", "")
    plan = r.get(root, "plan", "")
    ego = r.get(snap, "ego", "/snapshot")
    shape = r.get(ego, "shape", "/snapshot/ego", {})
    d = {
        "cycle": int(r.number(r.get(root, "cycle", ""), "/cycle")),
        "time_s": r.number(r.get(snap, "time_s", "/snapshot", 0.0), "/snapshot/time_s"),
        "ego_pose": r.pose(r.get(ego, "pose", "/snapshot/ego"), "/snapshot/ego/pose"),
        "ego_speed": r.number(r.get(ego, "speed_mps", "/snapshot/ego"), "/snapshot/ego/speed_mps"),
        "past_poses": r.poses(r.get(ego, "past_poses", "/snapshot/ego", []),
                              "/snapshot/ego/past_poses"),
        "ego_length": r.number(r.get(shape, "length_m", "/snapshot/ego/shape", 4.5),
                               "/snapshot/ego/shape/length_m"),
        "ego_width": r.number(r.get(shape, "width_m", "/snapshot/ego/shape", 1.8),
                              "/snapshot/ego/shape/width_m"),
        "ego_rear": r.number(r.get(shape, "rear_overhang_m", "/snapshot/ego/shape", 1.0),
                             "/snapshot/ego/shape/rear_overhang_m"),
    }
    if d["ego_pose"] is None:
        r.fail("/snapshot/ego/pose", "expected 3 numbers, got null")

    area = r.get(snap, "area", "/snapshot")
    rings = r.array(r.get(area, "rings", "/snapshot/area"), "/snapshot/area/rings")
    if not rings:
        r.fail("/snapshot/area/rings", "needs at least one ring")
    d["rings"] = [r.polygon(ring, f"/snapshot/area/rings/{i}") for i, ring in enumerate(rings)]
    d["reference"] = r.polygon(r.get(area, "reference", "/snapshot/area"),
                               "/snapshot/area/reference", min_points=2)

    d["obstacles"] = []
    for i, o in enumerate(r.array(r.get(snap, "obstacles", "/snapshot", []),
                                  "/snapshot/obstacles")):
        ptr = f"/snapshot/obstacles/{i}"
        d["obstacles"].append({
            "id": str(r.get(o, "id", ptr)),
            "shape": r.polygon(r.get(o, "shape", ptr), f"{ptr}/shape"),
            "static": bool(r.get(o, "static", ptr, False)),
            "predicted": r.poses(r.get(o, "predicted", ptr), f"{ptr}/predicted"),
            "dt": r.number(r.get(o, "prediction_dt_s", ptr, 0.3), f"{ptr}/prediction_dt_s"),
        })

    mode = r.get(snap, "mode", "/snapshot", {})
    stop = r.get(mode, "stop_line", "/snapshot/mode", None)
    d["stop_line"] = None
    if stop is not None:
        d["stop_line"] = {
            "s_m": r.number(r.get(stop, "s_m", "/snapshot/mode/stop_line"),
                            "/snapshot/mode/stop_line/s_m"),
            "reason": str(r.get(stop, "reason", "/snapshot/mode/stop_line", "")),
        }

    traj = r.get(plan, "trajectory", "/plan")
    d["status"] = str(r.get(plan, "status", "/plan", ""))
    d["valid_initial"] = r.get(plan, "valid_initial", "/plan", None)
    d["valid_final"] = r.get(plan, "valid_final", "/plan", None)
    d["total_cost"] = r.number(r.get(plan, "total_cost", "/plan", None), "/plan/total_cost",
                               allow_null=True)
    d["dt"] = r.number(r.get(traj, "dt_s", "/plan/trajectory", 0.3), "/plan/trajectory/dt_s",
                       allow_null=True) or 0.3
    d["trajectory"] = r.poses(r.get(traj, "poses", "/plan/trajectory"), "/plan/trajectory/poses")
    for key in ("initial_swarm", "final_swarm"):
        swarm = r.array(r.get(plan, key, "/plan"), f"/plan/{key}")
        d[key] = [r.poses(p, f"/plan/{key}/{i}") for i, p in enumerate(swarm)]
    return d


# ------------------------------------------------------------------------------------------------
# Geometry
# ------------------------------------------------------------------------------------------------
def transform(shape, pose):
    """Local outline (x forward, y left) placed at pose (x, y, yaw) -> world points."""
    c, s = math.cos(pose[2]), math.sin(pose[2])
    return [(pose[0] + c * x - s * y, pose[1] + s * x + c * y) for x, y in shape]


def ego_outline(d):
    """The ego's rectangle in its rear-axle frame."""
    back, front, half = -d["ego_rear"], d["ego_length"] - d["ego_rear"], 0.5 * d["ego_width"]
    return [(back, -half), (front, -half), (front, half), (back, half)]


def signed_area(ring):
    return 0.5 * sum(x0 * y1 - x1 * y0
                     for (x0, y0), (x1, y1) in zip(ring, ring[1:] + ring[:1]))


def point_in_ring(p, ring):
    """Even-odd point-in-polygon test."""
    x, y = p
    inside = False
    for (x0, y0), (x1, y1) in zip(ring, ring[1:] + ring[:1]):
        if (y0 > y) != (y1 > y) and x < x0 + (y - y0) * (x1 - x0) / (y1 - y0):
            inside = not inside
    return inside


def area_path(rings):
    """One compound path of the even-odd union of the rings: a ring at even nesting depth is
    oriented counter-clockwise, at odd depth (a hole) clockwise, so that matplotlib's non-zero
    fill gives the even-odd result."""
    verts, codes = [], []
    for i, ring in enumerate(rings):
        depth = sum(1 for j, other in enumerate(rings) if j != i and point_in_ring(ring[0], other))
        ccw = signed_area(ring) > 0
        if ccw != (depth % 2 == 0):
            ring = ring[::-1]
        verts += ring + [ring[0]]
        codes += [Path.MOVETO] + [Path.LINETO] * (len(ring) - 1) + [Path.CLOSEPOLY]
    return Path(verts, codes)


def point_at_arc_length(line, s):
    """(point, unit tangent) at arc length s along a polyline (clamped to its ends)."""
    for (x0, y0), (x1, y1) in zip(line, line[1:]):
        seg = math.hypot(x1 - x0, y1 - y0)
        if seg <= 0.0:
            continue
        if s <= seg:
            t = max(s, 0.0) / seg
            return (x0 + t * (x1 - x0), y0 + t * (y1 - y0)), ((x1 - x0) / seg, (y1 - y0) / seg)
        s -= seg
    (x0, y0), (x1, y1) = line[-2], line[-1]
    seg = math.hypot(x1 - x0, y1 - y0) or 1.0
    return (x1, y1), ((x1 - x0) / seg, (y1 - y0) / seg)


def view_box(d, extent=None):
    """(xmin, xmax, ymin, ymax) of the view: a square of half-width `extent` around the ego, or
    the ego, its chosen trajectory and both swarms plus a margin, widened to MIN_VIEW_M and to an
    aspect of at least MIN_ASPECT."""
    ex, ey = d["ego_pose"][0], d["ego_pose"][1]
    if extent:
        return ex - extent, ex + extent, ey - extent, ey + extent
    pts = [(ex, ey)] + [(p[0], p[1]) for p in d["trajectory"]]
    for swarm in (d["initial_swarm"], d["final_swarm"]):
        for particle in swarm:
            pts += [(p[0], p[1]) for p in particle]
    xs, ys = [p[0] for p in pts], [p[1] for p in pts]
    x0, x1 = min(xs) - MARGIN_M, max(xs) + MARGIN_M
    y0, y1 = min(ys) - MARGIN_M, max(ys) + MARGIN_M
    w = max(x1 - x0, MIN_VIEW_M)
    h = max(y1 - y0, MIN_VIEW_M)
    w, h = max(w, h * MIN_ASPECT), max(h, w * MIN_ASPECT)
    cx, cy = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
    return cx - w / 2, cx + w / 2, cy - h / 2, cy + h / 2


# ------------------------------------------------------------------------------------------------
# Drawing
# ------------------------------------------------------------------------------------------------
def _footprints_every(poses, dt, every_s):
    """Indices of poses every `every_s` seconds (at least every pose), always the last one."""
    step = max(1, int(round(every_s / dt)))
    idx = list(range(0, len(poses), step))
    if poses and idx[-1] != len(poses) - 1:
        idx.append(len(poses) - 1)
    return idx


def draw_scene(ax, d, horizon_s):
    """Draws everything of the dump into ax (world coordinates)."""
    ax.add_patch(PathPatch(area_path(d["rings"]), facecolor=AREA_FILL, edgecolor=AREA_EDGE,
                           lw=0.8, zorder=0))
    ref = d["reference"]
    ax.plot([p[0] for p in ref], [p[1] for p in ref], ls=(0, (6, 4)), lw=0.7, color="#8a8a8a",
            zorder=1)

    for o in d["obstacles"]:
        fill = STATIC_FILL if o["static"] else DYNAMIC_FILL
        pred = o["predicted"]
        if not pred:
            continue
        if not o["static"]:
            # Predicted footprints up to the plan's horizon, fading; a repeated pose (a car
            # predicted to stand) is drawn once.
            n = min(len(pred), int(horizon_s / o["dt"]) + 1)
            step = max(1, int(round(PREDICTION_EVERY_S / o["dt"])))
            last = pred[0]
            for k in range(step, n, step):
                p = pred[k]
                if math.hypot(p[0] - last[0], p[1] - last[1]) < 0.3:
                    continue
                last = p
                alpha = 0.3 * (1.0 - k / n) + 0.06
                ax.add_patch(Polygon(transform(o["shape"], p), closed=True, facecolor=fill,
                                     edgecolor="none", alpha=alpha, zorder=2))
        ax.add_patch(Polygon(transform(o["shape"], pred[0]), closed=True, facecolor=fill,
                             edgecolor="black", lw=0.6, alpha=0.9, zorder=3))

    stop = d["stop_line"]
    if stop is not None:
        (px, py), (tx, ty) = point_at_arc_length(ref, stop["s_m"])
        half = 2.0  # half length across the reference line [m]
        ax.plot([px - ty * half, px + ty * half], [py + tx * half, py - tx * half],
                color=STOP_LINE, lw=3.0, solid_capstyle="butt", zorder=4)
        if stop["reason"]:
            ax.annotate(stop["reason"], (px + ty * half, py - tx * half), xytext=(4, -4),
                        textcoords="offset points", color=STOP_LINE, fontsize=8, zorder=9)

    for particle in d["initial_swarm"]:
        ax.plot([p[0] for p in particle], [p[1] for p in particle], color=INITIAL_SWARM,
                lw=0.6, alpha=0.55, zorder=5)
    for particle in d["final_swarm"]:
        ax.plot([p[0] for p in particle], [p[1] for p in particle], color=FINAL_SWARM, lw=0.8,
                alpha=0.6, zorder=6)

    outline = ego_outline(d)
    for p in d["past_poses"]:
        ax.add_patch(Polygon(transform(outline, p), closed=True, fill=False, edgecolor=CHOSEN,
                             lw=0.7, ls=":", zorder=7))
    traj = d["trajectory"]
    for k in _footprints_every(traj, d["dt"], FOOTPRINT_EVERY_S)[1:]:
        ax.add_patch(Polygon(transform(outline, traj[k]), closed=True, fill=False,
                             edgecolor=CHOSEN, lw=1.0, alpha=0.85, zorder=7))
    if traj:
        ax.plot([p[0] for p in traj], [p[1] for p in traj], color=CHOSEN, lw=2.4, zorder=8,
                solid_capstyle="round")
    ax.add_patch(Polygon(transform(outline, d["ego_pose"]), closed=True, facecolor=EGO_FILL,
                         edgecolor="black", lw=1.0, alpha=0.6, zorder=7.5))


def legend_handles(d):
    handles = [
        Patch(facecolor=AREA_FILL, edgecolor=AREA_EDGE, label="driving area"),
        Line2D([], [], color="#8a8a8a", ls=(0, (6, 4)), lw=0.7, label="reference line"),
        Patch(facecolor=DYNAMIC_FILL, edgecolor="black", label="moving obstacle (t0)"),
        Patch(facecolor=DYNAMIC_FILL, alpha=0.25,
              label=f"predicted (every {PREDICTION_EVERY_S:g} s)"),
        Patch(facecolor=STATIC_FILL, edgecolor="black", label="static obstacle"),
        Line2D([], [], color=INITIAL_SWARM, lw=1.2,
               label=f"initial swarm ({len(d['initial_swarm'])})"),
        Line2D([], [], color=FINAL_SWARM, lw=1.2,
               label=f"optimised swarm ({len(d['final_swarm'])})"),
        Line2D([], [], color=CHOSEN, lw=2.4, label="chosen trajectory"),
        Patch(facecolor=EGO_FILL, edgecolor="black", alpha=0.6,
              label=f"ego (t0; outlines every {FOOTPRINT_EVERY_S:g} s)"),
    ]
    if d["stop_line"] is not None:
        handles.append(Line2D([], [], color=STOP_LINE, lw=3, label="stop line"))
    return handles


def title_of(d, prefix=""):
    vi, vf = d["valid_initial"], d["valid_final"]
    parts = [f"cycle {d['cycle']}", f"t = {d['time_s']:.2f} s", f"v = {d['ego_speed']:.1f} m/s",
             f"plan {d['status'] or '?'}"]
    if vi is not None and vf is not None:
        parts.append(f"valid particles {vi} -> {vf} of {len(d['initial_swarm'])}")
    if d["total_cost"] is not None:
        parts.append(f"total cost {d['total_cost']:.3g}")
    text = ", ".join(parts)
    return f"{prefix}: {text}" if prefix else text


def render(d, out_png, extent=None, title_prefix=""):
    """Writes the scene picture of a loaded dump; returns the path."""
    x0, x1, y0, y1 = view_box(d, extent)
    axes_h = FIG_WIDTH_IN * (y1 - y0) / (x1 - x0)
    # Axes placed in inches: 0.6 left, 0.2 right, 1.1 bottom (labels + legend), 0.4 top (title).
    W, H = FIG_WIDTH_IN + 0.8, axes_h + 1.5
    fig = plt.figure(figsize=(W, H))
    ax = fig.add_axes([0.6 / W, 1.1 / H, FIG_WIDTH_IN / W, axes_h / H])
    horizon_s = max(len(d["trajectory"]) - 1, 1) * d["dt"]
    draw_scene(ax, d, horizon_s)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x [m]", labelpad=1)
    ax.set_ylabel("y [m]")
    ax.tick_params(labelsize=8)
    ax.grid(True, lw=0.3, color="#cccccc", zorder=-1)
    ax.set_title(title_of(d, title_prefix), fontsize=10)
    fig.legend(handles=legend_handles(d), loc="lower center", ncol=5, fontsize=8,
               frameon=False, bbox_to_anchor=(0.5, 0.0))
    return save_figure(fig, out_png)


def main():
    ap = argparse.ArgumentParser(description="Render a cycle dump (snapshots/cycle_NNNNNN.json "
                                 "of swarmdrive run --snapshot-every) as a scene PNG.")
    ap.add_argument("dump", help="cycle dump JSON")
    ap.add_argument("--out", help="output PNG (default: the dump's name with .png)")
    ap.add_argument("--extent", type=float, default=None,
                    help="half-width [m] of a square view centred on the ego (default: fit the "
                    "ego, its trajectory and both swarms)")
    ap.add_argument("--title", default="", help="text put before the title (e.g. the scenario)")
    args = ap.parse_args()
    if args.extent is not None and not (args.extent > 0):
        raise InputError(f"--extent: expected a number > 0, got {args.extent:g}")
    out = args.out or os.path.splitext(args.dump)[0] + ".png"
    d = load_dump(args.dump)
    print(render(d, out, args.extent, args.title))
    return 0


if __name__ == "__main__":
    run_main(main)
