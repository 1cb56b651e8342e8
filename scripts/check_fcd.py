#!/usr/bin/python3
"""Checks a run from what SUMO reports, independently of swarmdrive's own SafetyMonitor
(docs/corpus.md, issue 12 "Checks that do not trust our own monitor").

    check_fcd.py RUN_DIR NET --routes A.rou.xml[,B.rou.xml...] [--ego ego] [--fcd FILE]
                 [--tls-states FILE] [--json OUT] [--require-arrival] [--quiet]

Reads RUN_DIR/fcd.xml (`swarmdrive run ... --fcd`), RUN_DIR/collisions.xml and
RUN_DIR/tripinfo.xml, the network NET and the route files (vTypes, the ego's route), and reports:

* every footprint overlap of the ego with any vehicle: each vehicle is the oriented rectangle SUMO
  puts it in (FCD x, y = middle of the front bumper, angle = heading in degrees from north,
  clockwise; length and width from its vType), intersected exactly (separating axes); an episode
  is one vehicle overlapping in consecutive time steps; also the minimum clearance (m, the
  distance between the two rectangles; 0 when they overlap);
* SUMO's own collisions.xml entries in which the ego is collider or victim;
* red-light crossings: each time the ego's front leaves a lane for the next edge through a
  signal-controlled connection (the net's <connection tl linkIndex>), the link's signal state in
  force during that step (the state at the last FCD time before the crossing; SUMO switches
  signals before it moves the vehicles) must not be red ('r' or red-yellow 'u'). States are
  computed from the net's static <tlLogic> programs (time in cycle = (t - offset) mod cycle), or
  read from SUMO's SaveTLSStates output (`--tls-states`, needed for actuated programs);
* the route's length (its edges, without the junctions' internal lanes), the distance covered
  along it (route progress of the ego's front from its first to its furthest FCD sample; inside
  a junction the progress stays at the end of the edge before it), the driven path length, whether the ego arrived (tripinfo)
  and whether it reached the route's last edge.

Writes the report as JSON (RUN_DIR/fcd_check.json unless --json) and prints one verdict line.
Exit codes: 0 no overlap, no SUMO collision with the ego, no red crossing (and, with
--require-arrival, the ego reached its destination); 1 otherwise; 2 bad input (missing or
unreadable file, ego not in the FCD, vType unknown), named on stderr.
"""
import argparse
import bisect
import gzip
import json
import math
import os
import sys
import xml.etree.ElementTree as ET

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import run_files  # noqa: E402

# SUMO's default vehicle sizes by vClass (length, width in m; SUMO 1.15 vehicle type defaults).
VCLASS_SIZE = {"passenger": (5.0, 1.8), "private": (5.0, 1.8), "taxi": (5.0, 1.8),
               "truck": (7.1, 2.4), "trailer": (16.5, 2.55), "bus": (12.0, 2.5),
               "coach": (14.0, 2.6), "delivery": (6.5, 2.16), "motorcycle": (2.2, 0.9),
               "moped": (2.1, 0.8), "bicycle": (1.6, 0.65), "emergency": (6.5, 2.16),
               "custom1": (5.0, 1.8), "custom2": (5.0, 1.8)}
DEFAULT_TYPES = {"DEFAULT_VEHTYPE": (5.0, 1.8), "DEFAULT_BIKETYPE": (1.6, 0.65),
                 "DEFAULT_TAXITYPE": (5.0, 1.8)}
RED = ("r", "u")
CLEARANCE_WINDOW_M = 30.0  # clearances are measured to vehicles whose rectangles are this close


class InputError(Exception):
    pass


def open_xml(path):
    if not os.path.isfile(path):
        raise InputError(f"{path}: file not found")
    with open(path, "rb") as f:
        gz = f.read(2) == b"\x1f\x8b"
    return gzip.open(path) if gz else open(path, "rb")


def parse(path):
    try:
        with open_xml(path) as f:
            return ET.parse(f).getroot()
    except ET.ParseError as e:
        raise InputError(f"{path}: not well-formed XML ({e})")


# ------------------------------------------------------------------------------------------------
# Geometry: oriented rectangles, separating axes
# ------------------------------------------------------------------------------------------------
def footprint(x, y, angle_deg, length, width):
    """Corners (counter-clockwise) of the rectangle of a vehicle whose front bumper middle is at
    (x, y), heading angle_deg (SUMO: degrees from north, clockwise)."""
    a = math.radians(angle_deg)
    dx, dy = math.sin(a), math.cos(a)          # heading
    nx, ny = -dy * width / 2, dx * width / 2   # to the left, half width
    rx, ry = x - dx * length, y - dy * length  # rear bumper middle
    return [(x - nx, y - ny), (x + nx, y + ny), (rx + nx, ry + ny), (rx - nx, ry - ny)]


def _axes(poly):
    out = []
    for i in range(len(poly)):
        (x1, y1), (x2, y2) = poly[i], poly[(i + 1) % len(poly)]
        ex, ey = x2 - x1, y2 - y1
        n = math.hypot(ex, ey)
        if n > 0:
            out.append((-ey / n, ex / n))
    return out


def penetration(p, q):
    """Overlap depth of two convex polygons (m): the smallest overlap of their projections over
    every edge normal of both; <= 0 means a separating axis exists (they do not overlap)."""
    depth = math.inf
    for ax, ay in _axes(p) + _axes(q):
        pp = [ax * x + ay * y for x, y in p]
        qq = [ax * x + ay * y for x, y in q]
        depth = min(depth, min(max(pp), max(qq)) - max(min(pp), min(qq)))
        if depth <= 0:
            return depth
    return depth


def _point_segment(px, py, a, b):
    (x1, y1), (x2, y2) = a, b
    ex, ey = x2 - x1, y2 - y1
    l2 = ex * ex + ey * ey
    t = 0.0 if l2 == 0 else max(0.0, min(1.0, ((px - x1) * ex + (py - y1) * ey) / l2))
    return math.hypot(px - x1 - t * ex, py - y1 - t * ey)


def distance(p, q):
    """Distance between two convex polygons (m); 0 if they overlap or touch."""
    if penetration(p, q) > 0:
        return 0.0
    best = math.inf
    for a, b in ((p, q), (q, p)):
        for px, py in a:
            for i in range(len(b)):
                best = min(best, _point_segment(px, py, b[i], b[(i + 1) % len(b)]))
    return best


# ------------------------------------------------------------------------------------------------
# Inputs
# ------------------------------------------------------------------------------------------------
class Net:
    def __init__(self, path):
        root = parse(path)
        if root.tag != "net":
            raise InputError(f"{path}: not a SUMO network (root <{root.tag}>)")
        self.lane_length = {}
        self.edge_length = {}
        for e in root.iter("edge"):
            for lane in e.iter("lane"):
                self.lane_length[lane.get("id")] = float(lane.get("length"))
            first = e.find("lane")
            if first is not None:
                self.edge_length[e.get("id")] = float(first.get("length"))
        self.links = {}  # (from lane, via or to-edge) -> (tl, linkIndex)
        for c in root.iter("connection"):
            if c.get("tl") is None or c.get("from").startswith(":"):
                continue
            src = f"{c.get('from')}_{c.get('fromLane')}"
            link = (c.get("tl"), int(c.get("linkIndex")))
            if c.get("via"):
                self.links[(src, c.get("via"))] = link
            self.links.setdefault((src, c.get("to")), link)
        self.programs = {}  # tl id -> (type, offset, [cumulative end], [state])
        for t in root.iter("tlLogic"):
            if t.get("id") in self.programs:
                continue  # the first program of a signal is the one SUMO starts with
            ends, states, acc = [], [], 0.0
            for ph in t.iter("phase"):
                acc += float(ph.get("duration"))
                ends.append(acc)
                states.append(ph.get("state"))
            self.programs[t.get("id")] = (t.get("type", "static"), float(t.get("offset", "0")),
                                          ends, states)


class TlsStates:
    """Signal states over time: SUMO's SaveTLSStates output if given, else the net's static
    programs. state(tl, index, t) -> character or None (unknown)."""

    def __init__(self, net, tls_file=None):
        self.net = net
        self.recorded = None
        if tls_file:
            self.recorded = {}
            for s in parse(tls_file).iter("tlsState"):
                self.recorded.setdefault(s.get("id"), []).append((float(s.get("time")), s.get("state")))
            for v in self.recorded.values():
                v.sort(key=lambda e: e[0])

    def state(self, tl, index, t):
        if self.recorded is not None:
            seq = self.recorded.get(tl)
            if not seq:
                return None
            i = bisect.bisect_right([e[0] for e in seq], t + 1e-9) - 1
            return seq[max(i, 0)][1][index]
        prog = self.net.programs.get(tl)
        if prog is None or prog[0] != "static":
            return None
        _, offset, ends, states = prog
        tt = (t - offset) % ends[-1]
        i = bisect.bisect_right(ends, tt + 1e-9)
        return states[min(i, len(states) - 1)][index]


def read_routes(files, ego):
    """vType sizes and the ego's route edges (None if the ego is a trip/flow without a route)."""
    types, routes, ego_edges = dict(DEFAULT_TYPES), {}, None
    found = False
    for path in files:
        root = parse(path)
        for vt in root.iter("vType"):
            default = VCLASS_SIZE.get(vt.get("vClass", "passenger"), (5.0, 1.8))
            types[vt.get("id")] = (float(vt.get("length", default[0])),
                                   float(vt.get("width", default[1])))
        for r in root.iter("route"):
            if r.get("id"):
                routes[r.get("id")] = r.get("edges").split()
        for v in list(root.iter("vehicle")) + list(root.iter("trip")):
            if v.get("id") != ego:
                continue
            found = True
            child = v.find("route")
            if child is not None:
                ego_edges = child.get("edges").split()
            elif v.get("route"):
                ego_edges = v.get("route")
    if isinstance(ego_edges, str):
        ego_edges = routes.get(ego_edges)
    return types, (ego_edges if found else None)


def lane_edge(lane):
    return lane.rsplit("_", 1)[0]


# ------------------------------------------------------------------------------------------------
# The check
# ------------------------------------------------------------------------------------------------
def scan_fcd(path, ego, types, tol):
    """One pass over the FCD: the ego's samples, overlap episodes and the minimum clearance."""
    samples = []   # (t, x, y, angle, lane, pos)
    episodes = {}  # other id -> open episode
    done = []
    min_clear = (math.inf, None, None)
    steps = 0
    ego_size = None
    with open_xml(path) as f:
        for _, el in ET.iterparse(f, events=("end",)):
            if el.tag != "timestep":
                continue
            steps += 1
            t = float(el.get("time"))
            vehs = el.findall("vehicle")
            me = next((v for v in vehs if v.get("id") == ego), None)
            if me is not None:
                if ego_size is None:
                    ego_size = size_of(me, types)
                x, y, a = float(me.get("x")), float(me.get("y")), float(me.get("angle"))
                samples.append((t, x, y, a, me.get("lane", ""), float(me.get("pos", "nan"))))
                mine = footprint(x, y, a, *ego_size)
                r_me = math.hypot(*ego_size) / 2
                cx = sum(p[0] for p in mine) / 4
                cy = sum(p[1] for p in mine) / 4
                now = set()
                for v in vehs:
                    vid = v.get("id")
                    if vid == ego:
                        continue
                    size = size_of(v, types)
                    other = footprint(float(v.get("x")), float(v.get("y")), float(v.get("angle")), *size)
                    ox = sum(p[0] for p in other) / 4
                    oy = sum(p[1] for p in other) / 4
                    if math.hypot(ox - cx, oy - cy) > r_me + math.hypot(*size) / 2 + CLEARANCE_WINDOW_M:
                        continue
                    depth = penetration(mine, other)
                    clear = 0.0 if depth > 0 else distance(mine, other)
                    if clear < min_clear[0]:
                        min_clear = (clear, t, vid)
                    if depth > tol:
                        now.add(vid)
                        ep = episodes.get(vid)
                        if ep is None:
                            ep = episodes[vid] = {"vehicle": vid, "type": v.get("type"), "begin_s": t,
                                                  "end_s": t, "max_depth_m": depth,
                                                  "ego_xy": [round(x, 2), round(y, 2)],
                                                  "ego_lane": me.get("lane"), "other_lane": v.get("lane")}
                        ep["end_s"] = t
                        ep["max_depth_m"] = max(ep["max_depth_m"], depth)
                for vid in [k for k in episodes if k not in now]:
                    done.append(episodes.pop(vid))
            else:
                done.extend(episodes.values())
                episodes.clear()
            el.clear()
    done.extend(episodes.values())
    for ep in done:
        ep["max_depth_m"] = round(ep["max_depth_m"], 3)
    done.sort(key=lambda e: (e["begin_s"], e["vehicle"]))
    return steps, samples, done, min_clear


def size_of(v, types):
    t = v.get("type", "DEFAULT_VEHTYPE")
    if t not in types:
        raise InputError(f"vehicle '{v.get('id')}' has vType '{t}', defined in none of the --routes files")
    return types[t]


def route_progress(samples, route, net):
    """Distance covered along the route (m) and the route's length; None if no route is known."""
    if not route:
        return None, None
    cum, acc = [], 0.0
    for e in route:
        cum.append(acc)
        acc += net.edge_length.get(e, 0.0)
    idx, first, best = 0, None, None
    for _, _, _, _, lane, pos in samples:
        edge = lane_edge(lane)
        if edge.startswith(":"):  # inside a junction: the end of the last route edge
            prog = cum[idx] + net.edge_length.get(route[idx], 0.0)
        else:
            try:
                idx = route.index(edge, idx)
            except ValueError:
                continue  # off the route (e.g. mapped to a neighbouring edge): no progress
            prog = cum[idx] + pos
        first = prog if first is None else first
        best = prog if best is None else max(best, prog)
    return (None if first is None else max(0.0, best - first)), acc


def signal_crossings(samples, net, tls):
    out = []
    for prev, cur in zip(samples, samples[1:]):
        lane0, lane1 = prev[4], cur[4]
        if not lane0 or lane0.startswith(":") or lane_edge(lane0) == lane_edge(lane1):
            continue
        link = net.links.get((lane0, lane1)) or net.links.get((lane0, lane_edge(lane1)))
        if link is None:
            continue
        tl, index = link
        before, after = tls.state(tl, index, prev[0]), tls.state(tl, index, cur[0])
        out.append({"time_s": cur[0], "from_lane": lane0, "to_lane": lane1, "tl": tl,
                    "link_index": index, "state": before, "state_after": after,
                    "red": before in RED})
    return out


def sumo_collisions(path, ego):
    if not os.path.isfile(path):
        return None
    return [dict(c.attrib) for c in parse(path).iter("collision")
            if ego in (c.get("collider"), c.get("victim"))]


def tripinfo(path, ego):
    if not os.path.isfile(path):
        return None
    for t in parse(path).iter("tripinfo"):
        if t.get("id") == ego:
            return dict(t.attrib)
    return None


def check(run_dir, net_path, route_files, ego="ego", fcd=None, tls_file=None, tol=1e-3):
    net = Net(net_path)
    types, route = read_routes(route_files, ego)
    fcd = fcd or os.path.join(run_dir, run_files.FCD)
    steps, samples, overlaps, min_clear = scan_fcd(fcd, ego, types, tol)
    if not samples:
        raise InputError(f"{fcd}: vehicle '{ego}' is in no time step")
    covered, length = route_progress(samples, route, net)
    crossings = signal_crossings(samples, net, TlsStates(net, tls_file))
    trip = tripinfo(os.path.join(run_dir, run_files.TRIPINFO), ego)
    arrived = bool(trip) and float(trip.get("arrival", "-1")) >= 0 and not trip.get("vaporized")
    on_goal = bool(route) and lane_edge(samples[-1][4]) == route[-1]
    path_len = sum(math.hypot(b[1] - a[1], b[2] - a[2]) for a, b in zip(samples, samples[1:]))
    collisions = sumo_collisions(os.path.join(run_dir, run_files.COLLISIONS), ego)
    red = [c for c in crossings if c["red"]]
    report = {
        "run_dir": os.path.abspath(run_dir), "net": os.path.abspath(net_path), "ego": ego,
        "fcd_steps": steps, "ego_samples": len(samples),
        "first_time_s": samples[0][0], "last_time_s": samples[-1][0],
        "overlaps": len(overlaps), "overlap_episodes": overlaps,
        "min_clearance_m": None if min_clear[1] is None else round(min_clear[0], 3),
        "min_clearance_at": None if min_clear[1] is None else {"time_s": min_clear[1], "vehicle": min_clear[2]},
        "sumo_collisions": None if collisions is None else len(collisions),
        "sumo_collision_entries": collisions or [],
        "signal_crossings": len(crossings), "red_crossings": len(red),
        "unknown_signal_states": sum(1 for c in crossings if c["state"] is None),
        "crossings": crossings,
        "route_length_m": None if length is None else round(length, 2),
        "goal_edge_length_m": round(net.edge_length.get(route[-1], 0.0), 2) if route else None,
        "distance_covered_m": None if covered is None else round(covered, 2),
        "path_length_m": round(path_len, 2),
        "arrived": arrived, "reached_goal_edge": on_goal, "reached": arrived or on_goal,
        "travel_time_s": float(trip["duration"]) if arrived else None,
    }
    problems = []
    if overlaps:
        problems.append(f"{len(overlaps)} footprint overlap(s), first with {overlaps[0]['vehicle']} at t = {overlaps[0]['begin_s']:g} s")
    if collisions:
        problems.append(f"{len(collisions)} SUMO collision(s) with the ego")
    if red:
        problems.append(f"{len(red)} red-light crossing(s), first {red[0]['from_lane']} -> {red[0]['to_lane']} at t = {red[0]['time_s']:g} s")
    report["problems"] = problems
    return report


def verdict_line(r, require_arrival):
    bad = list(r["problems"])
    if require_arrival and not r["reached"]:
        bad.append("destination not reached")
    cov = "?" if r["distance_covered_m"] is None else f"{r['distance_covered_m']:.0f}"
    length = "?" if r["route_length_m"] is None else f"{r['route_length_m']:.0f}"
    clear = "-" if r["min_clearance_m"] is None else f"{r['min_clearance_m']:.2f} m"
    facts = (f"covered {cov} of {length} m, reached {str(r['reached']).lower()}, "
             f"overlaps {r['overlaps']}, SUMO collisions {r['sumo_collisions']}, "
             f"red crossings {r['red_crossings']}/{r['signal_crossings']}, min clearance {clear}")
    return ("FAIL: " + "; ".join(bad) + " | " if bad else "OK: ") + facts, not bad


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("net")
    ap.add_argument("--routes", required=True, help="comma-separated route files (vTypes, the ego's route)")
    ap.add_argument("--ego", default="ego")
    ap.add_argument("--fcd", help="FCD file (default RUN_DIR/fcd.xml)")
    ap.add_argument("--tls-states", help="SUMO SaveTLSStates output (default: the net's static programs)")
    ap.add_argument("--json", help="report file (default RUN_DIR/fcd_check.json)")
    ap.add_argument("--overlap-tolerance", type=float, default=1e-3,
                    help="overlaps shallower than this (m) are touching, not overlapping (default 0.001)")
    ap.add_argument("--require-arrival", action="store_true", help="also fail unless the ego reached its destination")
    ap.add_argument("--quiet", action="store_true", help="no verdict line")
    a = ap.parse_args(argv)
    try:
        r = check(a.run_dir, a.net, [p for p in a.routes.split(",") if p], a.ego, a.fcd,
                  a.tls_states, a.overlap_tolerance)
    except InputError as e:
        print(f"check_fcd: error: {e}", file=sys.stderr)
        return 2
    line, ok = verdict_line(r, a.require_arrival)
    r["verdict"] = line
    out = a.json or os.path.join(a.run_dir, run_files.FCD_CHECK)
    with open(out + ".tmp", "w") as f:
        json.dump(r, f, indent=1)
        f.write("\n")
    os.replace(out + ".tmp", out)
    if not a.quiet:
        print(f"check_fcd: {line}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
