#!/usr/bin/python3
"""Generates the test snapshots tests/data/*.json (schema: docs/snapshot.md).

Deterministic (fixed seeds, no clock), standard library only:

    /usr/bin/python3 scripts/make_test_snapshots.py [--out tests/data]

Conventions of every scene: SI units, world frame x east / y north, yaw CCW from +x. The ego's
rear-axle pose is the origin heading +x (default 4.5 x 1.8 m shape, 1.0 m rear overhang), lanes are
3.5 m wide, traffic drives on the right. The driving area covers the ego's lane(s) from 10 m behind
to ~120 m ahead along the route, the reference line is the ego lane's centre over the same range
(so stop-line arc lengths count from 10 m behind the ego). Obstacles are 4.5 x 1.8 m boxes centred
on their pose; moving ones are predicted at constant velocity for 26 poses at 0.3 s (7.5 s, the
planner's 7.2 s horizon plus one step), static ones have a single pose.

Before writing, every scene is checked: the ego starts inside the area (its circle cover, too),
nothing overlaps the ego or comes closer than the planner's safety margin at t = 0 (except in
infeasible.json, where an overlap is the point), and no two obstacles overlap at any predicted time.
"""

import argparse
import json
import math
import pathlib
import random

SCHEMA = "swarmdrive.snapshot/1"
LANE = 3.5  # m, lane width
BEHIND = 10.0  # m of area and reference behind the ego
AHEAD = 120.0  # m of area and reference ahead of the ego
DT = 0.3  # s, prediction step
STEPS = 26  # predicted poses per moving obstacle
CAR_L, CAR_W = 4.5, 1.8  # m, obstacle box

# Ego defaults (geometry::VehicleShape, world::VehicleLimits) and the planner's collision model
# (planner::Options: 3 circles, 0.15 m safety margin) used by the sanity checks.
EGO_SHAPE = {"length_m": 4.5, "width_m": 1.8, "rear_overhang_m": 1.0, "wheelbase_m": 2.7}
EGO_LIMITS = {
    "max_accel_mps2": 2.0,
    "max_decel_mps2": 4.0,
    "max_jerk_mps3": 4.0,
    "max_yaw_rate_radps": 0.8,
    "max_steer_rad": 0.6,
    "max_steer_rate_radps": 0.6,
    "allow_reverse": False,
}
EGO_CIRCLES = 3
SAFETY_MARGIN = 0.15


# --------------------------------------------------------------------------------------------
# Building blocks


def box(length=CAR_L, width=CAR_W):
    """Counter-clockwise rectangle centred on the origin (obstacle local frame, x forward)."""
    hl, hw = 0.5 * length, 0.5 * width
    return [[hl, -hw], [hl, hw], [-hl, hw], [-hl, -hw]]


def rect(x0, x1, y0, y1):
    """Axis-aligned counter-clockwise ring."""
    return [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]


def straight(x0, x1, y, step=2.0):
    """Points from (x0, y) to (x1, y) every `step` m (the last one exactly at x1)."""
    n = max(1, int(math.ceil((x1 - x0) / step - 1e-9)))
    return [[x0 + (x1 - x0) * i / n, y] for i in range(n + 1)]


def arc(centre, radius, a0, a1, max_step_rad):
    """Points on a circle from angle a0 to a1 (rad), both included."""
    n = max(1, int(math.ceil(abs(a1 - a0) / max_step_rad - 1e-9)))
    return [
        [centre[0] + radius * math.cos(a0 + (a1 - a0) * i / n),
         centre[1] + radius * math.sin(a0 + (a1 - a0) * i / n)]
        for i in range(n + 1)
    ]


def ego(speed, x=0.0, y=0.0, yaw=0.0):
    """Ego state driving straight at constant speed; past poses at -0.6 s and -0.3 s."""
    c, s = math.cos(yaw), math.sin(yaw)
    past = [[x - c * speed * k * DT, y - s * speed * k * DT, yaw] for k in (2, 1)]
    return {
        "pose": [x, y, yaw],
        "speed_mps": speed,
        "accel_mps2": 0.0,
        "yaw_rate_radps": 0.0,
        "past_poses": past,
        "past_dt_s": DT,
        "shape": dict(EGO_SHAPE),
        "limits": dict(EGO_LIMITS),
    }


def moving(oid, x, y, yaw, speed):
    """A car driving at constant velocity along its heading."""
    c, s = math.cos(yaw), math.sin(yaw)
    return {
        "id": oid,
        "shape": box(),
        "static": False,
        "predicted": [[x + c * speed * k * DT, y + s * speed * k * DT, yaw] for k in range(STEPS)],
        "prediction_dt_s": DT,
        "speed_mps": speed,
    }


def parked(oid, x, y, yaw):
    """A standing car (static obstacle, one pose)."""
    return {
        "id": oid,
        "shape": box(),
        "static": True,
        "predicted": [[x, y, yaw]],
        "prediction_dt_s": DT,
        "speed_mps": 0.0,
    }


def mode(desired, limit, stop_line=None, bias=0.0):
    return {
        "desired_speed_mps": desired,
        "speed_limit_mps": limit,
        "stop_line": stop_line,
        "lateral_bias_m": bias,
    }


def snapshot(ego_state, obstacles, rings, reference, drive_mode, time_s=0.0):
    return {
        "schema": SCHEMA,
        "time_s": time_s,
        "ego": ego_state,
        "obstacles": obstacles,
        "area": {"rings": rings, "reference": reference},
        "mode": drive_mode,
    }


# --------------------------------------------------------------------------------------------
# Scenes


def free_road():
    """Straight two-lane road, one lane per direction; only the ego lane is the area. Two cars
    far ahead come towards the ego in the other lane."""
    obstacles = [
        moving("oncoming_1", 105.0, LANE, math.pi, 13.0),
        moving("oncoming_2", 150.0, LANE, math.pi, 13.0),
    ]
    area = [rect(-BEHIND, AHEAD, -0.5 * LANE, 0.5 * LANE)]
    return snapshot(ego(10.0), obstacles, area, straight(-BEHIND, AHEAD, 0.0), mode(13.9, 13.9))


def parked_cars():
    """The paper's scenario I: a suburban main street with parking along both sides. The area is
    the ego lane plus the 2.5 m parking strip on its right; the cars parked there sit in the strip,
    some sloppily up to the lane edge. The left strip (beyond the oncoming lane) is outside the
    area. A car drives ahead in the ego lane, another comes towards it in the other lane."""
    strip = 2.5
    right_y = -0.5 * LANE - 0.5 * strip  # centre of the right parking strip
    left_y = 1.5 * LANE + 0.5 * strip  # centre of the left parking strip
    # (x, lateral offset from the strip centre towards the lane, yaw offset); positive offsets
    # move a car towards the road, 0.35 puts its side exactly on the lane edge.
    right = [(-6.0, 0.0, 0.0), (0.5, -0.05, 0.01), (7.0, 0.05, -0.01), (13.8, 0.3, 0.02),
             (26.0, 0.0, 0.0), (32.6, 0.35, 0.0), (39.5, -0.1, -0.02), (52.0, 0.25, 0.015),
             (58.5, 0.0, 0.0), (65.2, 0.3, -0.01), (79.0, 0.0, 0.0), (85.6, 0.15, 0.02),
             (99.0, 0.35, 0.0), (112.0, 0.0, -0.01)]
    left = [(-4.0, 0.0, 0.0), (2.8, 0.1, 0.01), (16.0, -0.05, 0.0), (22.7, 0.2, -0.02),
            (41.0, 0.0, 0.0), (47.5, 0.05, 0.01), (70.0, 0.0, 0.0), (76.8, 0.15, 0.0),
            (92.0, 0.0, -0.01), (105.5, 0.1, 0.0)]
    obstacles = [parked(f"parked_r{i + 1}", x, right_y + dy, dyaw)
                 for i, (x, dy, dyaw) in enumerate(right)]
    obstacles += [parked(f"parked_l{i + 1}", x, left_y - dy, math.pi + dyaw)
                  for i, (x, dy, dyaw) in enumerate(left)]
    obstacles += [moving("lead", 45.0, 0.0, 0.0, 9.0),
                  moving("oncoming", 95.0, LANE, math.pi, 11.0)]
    area = [rect(-BEHIND, AHEAD, -0.5 * LANE - strip, 0.5 * LANE)]
    return snapshot(ego(8.0), obstacles, area, straight(-BEHIND, AHEAD, 0.0), mode(13.9, 13.9))


def junction():
    """The paper's scenario II: the ego comes up a side street (eastbound, y = 0) to a T junction
    with a stop sign 25 m ahead, then turns right onto the main street (southbound lane, x = 33)
    along a 90 degree arc of radius 8 m that starts at the stop line. A car is parked around the
    corner at the right kerb, reaching 0.65 m into the ego's target lane. Traffic on the main
    street crosses in both directions; a car leaves the junction in the side street's other lane.
    The reference starts 10 m behind the ego, so the stop line is at s = 35 m."""
    radius = 8.0
    x_turn = 25.0  # stop line and start of the turn
    centre = (x_turn, -radius)  # turn centre
    x_target = x_turn + radius  # centre of the target lane (southbound)
    y_end = -(AHEAD - x_turn - 0.5 * math.pi * radius) - radius  # ~120 m of route ahead
    half = 0.5 * LANE

    down = straight(radius, -y_end, 0.0)  # x = 8 .. -y_end, mirrored below to y = -8 .. y_end
    reference = straight(-BEHIND, x_turn, 0.0)
    reference += arc(centre, radius, 0.5 * math.pi, 0.0, math.radians(90.0 / 13.0))[1:]
    reference += [[x_target, -p[0]] for p in down][1:]

    ring = [[-BEHIND, -half], [x_turn, -half]]
    ring += arc(centre, radius - half, 0.5 * math.pi, 0.0, math.radians(5.0))[1:]  # kerb return
    ring += [[x_target - half, y_end], [x_target + half, y_end]]
    ring += arc(centre, radius + half, 0.0, 0.5 * math.pi, math.radians(5.0))
    ring += [[-BEHIND, half]]

    south = -0.5 * math.pi
    north = 0.5 * math.pi
    obstacles = [
        parked("parked_corner", x_target - half - 0.5 * CAR_W + 0.65, -26.0, south),
        moving("main_south_1", x_target + 0.2, 30.0, south, 11.0),
        moving("main_south_2", x_target, 75.0, south, 12.0),
        moving("main_north_1", x_target + LANE, -45.0, north, 12.0),
        moving("main_north_2", x_target + LANE, 10.0, north, 10.0),
        moving("side_west", 18.0, LANE, math.pi, 6.0),
    ]
    stop = {"s_m": BEHIND + x_turn, "reason": "stop_sign"}
    return snapshot(ego(7.0), obstacles, [ring], reference, mode(8.3, 13.9, stop_line=stop))


def platoon(rng, lane_y, n, x_start, gap_range, speed_range, forward):
    """n cars in one lane, bumper gaps drawn from gap_range (m) and speeds from speed_range (m/s),
    starting at x_start and going ahead (forward) or back. Speeds are capped so that no car closes
    in on the one ahead to within 3 m during the prediction (constant velocity)."""
    horizon = (STEPS - 1) * DT
    cars = []
    x, v = x_start, rng.uniform(*speed_range)
    cars.append((x, v))
    for _ in range(n - 1):
        gap = rng.uniform(*gap_range)
        closing = (gap - 3.0) / horizon  # max speed difference the gap can absorb
        u = rng.uniform(*speed_range)
        if forward:  # the new car leads the previous one
            x, v = x + CAR_L + gap, max(u, v - closing)
        else:  # the new car follows the previous one
            x, v = x - CAR_L - gap, min(u, v + closing)
        cars.append((x, v))
    return [(x, lane_y, v) for x, v in cars]


def dense_multilane():
    """Three-lane carriageway, all lanes in one direction and in the area; the ego drives in the
    middle lane at 20 m/s among 55 cars at 15-25 m/s (slow right, fast left). The middle lane is
    free for > 30 m ahead of the ego's front bumper. The area reaches 170 m ahead since 7.2 s at
    20-25 m/s covers up to 180 m."""
    ahead = 170.0
    rng = random.Random(20240603)
    cars = platoon(rng, -LANE, 19, 228.0, (9.0, 19.0), (15.0, 19.0), forward=False)
    cars += platoon(rng, 0.0, 10, 40.0, (10.0, 20.0), (20.0, 22.0), forward=True)
    cars += platoon(rng, 0.0, 6, -25.0, (10.0, 20.0), (18.0, 21.0), forward=False)
    cars += platoon(rng, LANE, 20, 235.0, (9.0, 18.0), (21.0, 25.0), forward=False)
    obstacles = [moving(f"car_{i + 1}", round(x, 2), y, 0.0, round(v, 2))
                 for i, (x, y, v) in enumerate(sorted(cars, key=lambda c: (c[1], c[0])))]
    area = [rect(-BEHIND, ahead, -1.5 * LANE, 1.5 * LANE)]
    return snapshot(ego(20.0), obstacles, area, straight(-BEHIND, ahead, 0.0), mode(22.2, 27.8))


def blocked_lane():
    """A broken-down car stands in the ego lane 40 m ahead, slightly askew; the lane to the left
    (same direction) is part of the area and free, so the planner should pass it."""
    obstacles = [parked("broken_down", 40.0, 0.2, 0.05)]
    area = [rect(-BEHIND, AHEAD, -0.5 * LANE, 1.5 * LANE)]
    return snapshot(ego(10.0), obstacles, area, straight(-BEHIND, AHEAD, 0.0), mode(13.9, 13.9))


def infeasible():
    """The ego already overlaps a standing car (its front is 1.75 m into the car's rear): no
    trajectory is collision-free, the planner must return its flagged fallback."""
    obstacles = [parked("wreck", 4.0, 0.3, 0.1)]
    area = [rect(-BEHIND, AHEAD, -0.5 * LANE, 0.5 * LANE)]
    return snapshot(ego(3.0), obstacles, area, straight(-BEHIND, AHEAD, 0.0), mode(13.9, 13.9))


SCENES = {
    "free_road": (free_road, {"min_obstacles": 2, "ego_overlaps": False}),
    "parked_cars": (parked_cars, {"min_obstacles": 20, "ego_overlaps": False}),
    "junction": (junction, {"min_obstacles": 5, "ego_overlaps": False}),
    "dense_multilane": (dense_multilane, {"min_obstacles": 50, "ego_overlaps": False}),
    "blocked_lane": (blocked_lane, {"min_obstacles": 1, "ego_overlaps": False}),
    "infeasible": (infeasible, {"min_obstacles": 1, "ego_overlaps": True}),
}


# --------------------------------------------------------------------------------------------
# Sanity checks (plain geometry, independent of the C++ code)


def to_world(pose, points):
    x, y, yaw = pose
    c, s = math.cos(yaw), math.sin(yaw)
    return [(x + c * px - s * py, y + s * px + c * py) for px, py in points]


def ego_polygon(e):
    sh = e["shape"]
    rear, front = -sh["rear_overhang_m"], sh["length_m"] - sh["rear_overhang_m"]
    hw = 0.5 * sh["width_m"]
    return to_world(e["pose"], [(front, -hw), (front, hw), (rear, hw), (rear, -hw)])


def ego_circles(e):
    """Circle cover as geometry::make_circle_cover: count slices, circumscribed circles."""
    sh = e["shape"]
    n, length = EGO_CIRCLES, sh["length_m"]
    radius = math.hypot(length / (2 * n), 0.5 * sh["width_m"])
    offsets = [-sh["rear_overhang_m"] + length / (2 * n) * (2 * i + 1) for i in range(n)]
    return to_world(e["pose"], [(o, 0.0) for o in offsets]), radius


def convex_overlap(a, b):
    """Separating-axis test for two convex polygons (touching counts as no overlap)."""
    for poly in (a, b):
        for i in range(len(poly)):
            (x0, y0), (x1, y1) = poly[i], poly[(i + 1) % len(poly)]
            nx, ny = y0 - y1, x1 - x0
            pa = [nx * x + ny * y for x, y in a]
            pb = [nx * x + ny * y for x, y in b]
            if max(pa) <= min(pb) or max(pb) <= min(pa):
                return False
    return True


def segment_distance(p, a, b):
    ax, ay = a
    dx, dy = b[0] - ax, b[1] - ay
    t = ((p[0] - ax) * dx + (p[1] - ay) * dy) / (dx * dx + dy * dy)
    t = min(1.0, max(0.0, t))
    return math.hypot(p[0] - ax - t * dx, p[1] - ay - t * dy)


def polygon_distance(p, poly):
    return min(segment_distance(p, poly[i], poly[(i + 1) % len(poly)]) for i in range(len(poly)))


def inside(p, rings):
    """Even-odd rule over all rings."""
    count = 0
    for ring in rings:
        for i in range(len(ring)):
            (x0, y0), (x1, y1) = ring[i], ring[(i + 1) % len(ring)]
            if (y0 > p[1]) != (y1 > p[1]) and p[0] < x0 + (p[1] - y0) * (x1 - x0) / (y1 - y0):
                count += 1
    return count % 2 == 1


def obstacle_polygon(o, k):
    pose = o["predicted"][min(k, len(o["predicted"]) - 1)]
    return to_world(pose, o["shape"])


def check(name, snap, min_obstacles, ego_overlaps):
    e, obstacles, area = snap["ego"], snap["obstacles"], snap["area"]
    rings = area["rings"]
    fail = f"{name}: "
    assert len(obstacles) >= min_obstacles, fail + f"only {len(obstacles)} obstacles"
    assert len({o["id"] for o in obstacles}) == len(obstacles), fail + "duplicate obstacle ids"
    for o in obstacles:
        expected = 1 if o["static"] else STEPS
        assert len(o["predicted"]) == expected, fail + f"{o['id']}: wrong prediction length"
    ref = area["reference"]
    for a, b in zip(ref, ref[1:]):
        assert math.dist(a, b) > 1e-6, fail + "repeated reference point"

    # The ego starts inside the area, its circles too.
    ego_poly = ego_polygon(e)
    assert all(inside(p, rings) for p in ego_poly), fail + "ego footprint leaves the area"
    centres, radius = ego_circles(e)
    for c in centres:
        d = min(polygon_distance(c, r) for r in rings)
        assert inside(c, rings) and d >= radius, fail + f"ego circle too close to the edge ({d:.2f})"
    # The lane centre keeps the ego's circles inside the area (away from the area's two ends).
    s_ref = [0.0]
    for a, b in zip(ref, ref[1:]):
        s_ref.append(s_ref[-1] + math.dist(a, b))
    for p, s in zip(ref, s_ref):
        if radius <= s <= s_ref[-1] - radius:
            d = min(polygon_distance(p, r) for r in rings)
            assert inside(p, rings) and d >= radius, fail + f"reference point {p} near the edge"

    # Nothing overlaps the ego at t = 0, nor comes within the safety margin of its circles.
    overlaps = [o["id"] for o in obstacles if convex_overlap(ego_poly, obstacle_polygon(o, 0))]
    if ego_overlaps:
        assert overlaps, fail + "the ego should overlap an obstacle"
    else:
        assert not overlaps, fail + f"ego overlaps {overlaps}"
        for o in obstacles:
            poly = obstacle_polygon(o, 0)
            clearance = min(polygon_distance(c, poly) - radius for c in centres)
            assert clearance >= SAFETY_MARGIN, fail + f"{o['id']} {clearance:.2f} m from the ego"

    # Obstacles never overlap one another.
    for k in range(STEPS):
        polys = [obstacle_polygon(o, k) for o in obstacles]
        for i in range(len(polys)):
            for j in range(i + 1, len(polys)):
                assert not convex_overlap(polys[i], polys[j]), (
                    fail + f"{obstacles[i]['id']} overlaps {obstacles[j]['id']} at step {k}")

    stop = snap["mode"]["stop_line"]
    if stop is not None:
        length = sum(math.dist(a, b) for a, b in zip(ref, ref[1:]))
        assert 0.0 <= stop["s_m"] <= length, fail + "stop line beyond the reference"


# --------------------------------------------------------------------------------------------
# Output: compact, diff-friendly JSON (number arrays on one line, pose lists packed per line).


def clean(v):
    """Rounds to 0.1 mm / 1 µrad-ish precision and removes negative zeros."""
    if isinstance(v, bool) or v is None or isinstance(v, str):
        return v
    if isinstance(v, (int, float)):
        return round(float(v), 6) + 0.0
    if isinstance(v, dict):
        return {k: clean(x) for k, x in v.items()}
    return [clean(x) for x in v]


def is_numbers(v):
    return isinstance(v, list) and all(isinstance(x, float) for x in v)


def encode(v, indent=0, width=100):
    pad = " " * indent
    if isinstance(v, dict):
        if not v:
            return "{}"
        items = [f'{pad}  {json.dumps(k)}: {encode(x, indent + 2, width)}' for k, x in v.items()]
        return "{\n" + ",\n".join(items) + "\n" + pad + "}"
    if isinstance(v, list):
        if not v:
            return "[]"
        if is_numbers(v):
            return "[" + ", ".join(json.dumps(x) for x in v) + "]"
        if all(is_numbers(x) for x in v):  # e.g. a list of poses: pack several per line
            lines, line = [], ""
            for x in v:
                item = encode(x)
                if line and len(pad) + 2 + len(line) + len(item) + 2 > width:
                    lines.append(line)
                    line = ""
                line += ("" if not line else " ") + item + ","
            lines.append(line)
            body = "\n".join(pad + "  " + ln for ln in lines)
            return "[\n" + body.rstrip(",") + "\n" + pad + "]"
        items = [pad + "  " + encode(x, indent + 2, width) for x in v]
        return "[\n" + ",\n".join(items) + "\n" + pad + "]"
    return json.dumps(v)


def main():
    root = pathlib.Path(__file__).resolve().parent.parent
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=pathlib.Path, default=root / "tests" / "data",
                        help="output directory (default: tests/data)")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    for name, (build, expect) in SCENES.items():
        snap = clean(build())
        check(name, snap, **expect)
        text = encode(snap) + "\n"
        assert json.loads(text) == snap
        (args.out / f"{name}.json").write_text(text)
        print(f"{name}.json: {len(snap['obstacles'])} obstacles")


if __name__ == "__main__":
    main()
