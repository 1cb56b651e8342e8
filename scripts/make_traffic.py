#!/usr/bin/python3
"""Writes the scenario route files and SUMO configurations (stdlib only, deterministic).

For every scenario <s> (scenarios/<s>.ini must exist) it writes
  scenarios/<s>.rou.xml                  ego (vType ego_type, explicit route start -> goal) and the parked cars
  scenarios/traffic/<s>.<d>.rou.xml      background traffic for each density d (veh/h/lane), d = 0 is empty
  scenarios/<s>.sumocfg                  plain-SUMO configuration equivalent to the .ini (default density)

Background traffic = <flow> elements (vehsPerHour = density * per-stream factor * lanes) entering at the
network fringe, plus "prefill" vehicles inserted at t=0 along each stream's route at the stream's
free-flow spacing, so that the network is in a steady state from the first step (the ego departs at t=0).
Prefill positions avoid the ego's start zone and the parked cars.

Usage: scripts/make_traffic.py [scenario ...]      (default: all)
The networks must exist (scripts/make_nets.sh); edge lengths, lane permissions and connections are read
from the .net.xml files.
"""
import configparser
import os
import random
import sys
import xml.etree.ElementTree as ET

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCEN_DIR = os.path.join(ROOT, "scenarios")

# --------------------------------------------------------------------------------------------------------
# Vehicle types
# --------------------------------------------------------------------------------------------------------
# ego_type: speedFactor 1, so that in plain-SUMO runs the ego keeps the speed limits like any car (and
# departs at the lane's speed); swarmdrive's takeover raises the factor itself (sumo::Bridge::take_over)
# so that SUMO never caps the speed the planner commands. maxSpeed = ego.desired_speed.
EGO_VTYPE = ('<vType id="ego_type" vClass="passenger" length="4.50" width="1.80" minGap="2.00" '
             'accel="2.6" decel="4.5" emergencyDecel="9.0" sigma="0" tau="1.0" speedFactor="1" speedDev="0" '
             'maxSpeed="{vmax}" carFollowModel="Krauss" latAlignment="center" color="1,0,0" guiShape="passenger"/>')
# Parked cars: vClass custom1 (the only class allowed on the suburban_main parking lanes); they never move.
# latAlignment="arbitrary" keeps the lateral offset they were inserted with.
PARKED_VTYPE = ('<vType id="parked_car" vClass="custom1" length="4.50" width="1.80" minGap="1.00" '
                'accel="2.6" decel="4.5" sigma="0" latAlignment="arbitrary" color="0.6,0.6,0.6" '
                'guiShape="passenger"/>')
BG_VTYPES = {
    "car": ('<vType id="car" vClass="passenger" length="4.50" width="1.80" minGap="2.50" accel="2.6" '
            'decel="4.5" sigma="0.5" tau="1.0" speedFactor="1.0" speedDev="0.1" latAlignment="center" '
            'color="1,1,0"/>'),
    "truck": ('<vType id="truck" vClass="truck" length="12.00" width="2.50" minGap="3.00" accel="1.0" '
              'decel="4.0" sigma="0.5" tau="1.2" maxSpeed="22.22" speedFactor="1.0" speedDev="0.05" '
              'latAlignment="center" color="0.2,0.4,1" guiShape="truck"/>'),
}
VCLASS = {"car": "passenger", "truck": "truck", "ego_type": "passenger", "parked_car": "custom1"}
VLENGTH = {"car": 4.5, "truck": 12.0}

PREFILL_MIN_GAP = 15.0     # minimum front-to-front distance between two prefill vehicles on one lane [m]
PREFILL_EDGE_MARGIN = 8.0  # no prefill vehicle closer than this to either end of an edge [m]

# --------------------------------------------------------------------------------------------------------
# Scenario definitions
#   stream: (id, vType, factor, route edges, lane preference)
#     factor  -> vehsPerHour = density * factor
#     lane preference ('left', k) = k-th lane counted from the leftmost allowed lane,
#                     ('right', k) = k-th lane counted from the rightmost allowed lane;
#                     used for the flow's departLane and the prefill lanes (only lanes that connect to the
#                     next route edge are candidates).
#   ego: route edges, departLane, departPos, departSpeed; goal = last route edge.
#   parked: list of (edge, lane index, front position, lateral offset posLat (+ = left)).
#   exclude: prefill-free zones (edge, lane or None for all lanes, from pos, to pos).
# --------------------------------------------------------------------------------------------------------


def _suburban_parked(net):
    """Cars parked along both kerbs of suburban_main: ~60 % occupancy of 6.5 m slots, deterministic."""
    rng = random.Random("suburban_main:parked")
    out = []
    for edge in ("eb1", "eb2", "eb3", "wb3", "wb2", "wb1"):
        pos = 12.0 + 4.5  # keep 12 m free after the junction (front position of the first car)
        while pos < net.length(edge) - 12.0:
            if rng.random() < 0.6:
                out.append((edge, 0, round(pos, 2), 0.0))
            pos += 6.5 + rng.choice((0.0, 0.0, 0.5, 1.0))
    return out


SCENARIOS = {
    "suburban_main": {
        "densities": [0, 300, 600, 900],
        "ego": {"route": ["eb1", "eb2", "eb3"], "departLane": 1, "departPos": 15.0, "departSpeed": "max"},
        "parked": _suburban_parked,  # called with the Net
        "streams": [
            ("eb_through", "car", 0.8, ["eb1", "eb2", "eb3"], ("left", 0)),
            ("eb_to_s", "car", 0.1, ["eb1", "s_out"], ("left", 0)),
            ("eb_to_n", "car", 0.1, ["eb1", "eb2", "n_out"], ("left", 0)),
            ("wb_through", "car", 0.8, ["wb3", "wb2", "wb1"], ("left", 0)),
            ("wb_to_n", "car", 0.1, ["wb3", "n_out"], ("left", 0)),
            ("wb_to_s", "car", 0.1, ["wb3", "wb2", "s_out"], ("left", 0)),
            ("s_to_e", "car", 0.1, ["s_in", "eb2", "eb3"], ("left", 0)),
            ("s_to_w", "car", 0.1, ["s_in", "wb1"], ("left", 0)),
            ("n_to_e", "car", 0.1, ["n_in", "eb3"], ("left", 0)),
            ("n_to_w", "car", 0.1, ["n_in", "wb2", "wb1"], ("left", 0)),
        ],
        "exclude": [("eb1", None, 0.0, 60.0)],
    },
    "side_street_junction": {
        "densities": [0, 150, 300, 450],
        "ego": {"route": ["side_in", "eb_e1", "eb_e2"], "departLane": 0, "departPos": 110.0,
                "departSpeed": "max"},
        # front at 32.5 m -> the car occupies [28, 32.5] m of eb_e1, which starts 7 m east of the junction
        # centre, i.e. ~30 m after the corner; 0.6 m towards the kerb (0.25 m kerb clearance).
        "parked": [("eb_e1", 0, 32.5, -0.6)],
        # Eastbound traffic is light on purpose: every eastbound car that goes straight has to pass the
        # parked car through the westbound lane, waiting for an oncoming gap; a queue there would put
        # the ego behind SUMO cars instead of in front of the parked car.  Half of the eastbound cars turn
        # right into the side street before the parked car.
        "streams": [
            ("eb_through", "car", 0.3, ["eb_w", "eb_e1", "eb_e2"], ("left", 0)),
            ("eb_to_side", "car", 0.3, ["eb_w", "side_out"], ("left", 0)),
            # no westbound left turns into the side street: with junction type priority_stop SUMO makes
            # every minor link a stop link, the main-street left turn included.
            ("wb_through", "car", 1.0, ["wb_e2", "wb_e1", "wb_w"], ("left", 0)),
            ("side_to_w", "car", 0.15, ["side_in", "wb_w"], ("left", 0)),
            ("side_to_e", "car", 0.05, ["side_in", "eb_e1", "eb_e2"], ("left", 0)),
        ],
        # the ego's approach stays free (it meets main-street traffic at the stop line), as does the stretch
        # just behind and beside the parked car.
        "exclude": [("side_in", None, 0.0, 1000.0), ("eb_e1", None, 0.0, 50.0)],
    },
    "multilane": {
        "densities": [0, 500, 1000, 1500],
        "ego": {"route": ["ramp", "mw_merge", "mw_main", "mw_exit"], "departLane": 0, "departPos": 20.0,
                "departSpeed": "max"},
        "parked": [],
        "streams": [
            ("mw_l0_car", "car", 0.5, ["mw_in", "mw_merge", "mw_main", "mw_exit"], ("left", 2)),
            ("mw_l0_truck", "truck", 0.5, ["mw_in", "mw_merge", "mw_main", "mw_exit"], ("left", 2)),
            ("mw_l1_car", "car", 1.0, ["mw_in", "mw_merge", "mw_main", "mw_exit"], ("left", 1)),
            ("mw_l2_car", "car", 1.0, ["mw_in", "mw_merge", "mw_main", "mw_exit"], ("left", 0)),
            ("ramp_car", "car", 0.25, ["ramp", "mw_merge", "mw_main", "mw_exit"], ("right", 0)),
            ("ramp_truck", "truck", 0.05, ["ramp", "mw_merge", "mw_main", "mw_exit"], ("right", 0)),
        ],
        "exclude": [("ramp", None, 0.0, 120.0)],
    },
    "urban_grid": None,  # filled in below (generated grid routes)
}


def _grid_streams():
    """Streams of urban_grid: from every fringe entry 60 % straight through, 20 % right turn at the 2nd
    intersection, 20 % left turn at the 3rd intersection.  Arterial entries (2 lanes) carry
    2 * density, local entries 0.5 * density."""
    n, art_row, art_col = 4, 1, 2
    dirs = {"E": (1, 0), "W": (-1, 0), "N": (0, 1), "S": (0, -1)}
    right_of = {"E": "S", "S": "W", "W": "N", "N": "E"}
    left_of = {v: k for k, v in right_of.items()}

    def node(i, j):
        if i < 0:
            return "W%d" % j
        if i >= n:
            return "E%d" % j
        if j < 0:
            return "S%d" % i
        if j >= n:
            return "N%d" % i
        return "J%d%d" % (i, j)

    def walk(i, j, d, turns):
        """Start at the fringe just outside the grid, heading d; turns = {k: 'R'|'L'} at the k-th junction."""
        edges, k = [], 0
        prev = node(i, j)
        while True:
            i, j = i + dirs[d][0], j + dirs[d][1]
            cur = node(i, j)
            edges.append("%s_%s" % (prev, cur))
            if not cur.startswith("J"):
                return edges
            k += 1
            if k in turns:
                d = right_of[d] if turns[k] == "R" else left_of[d]
            prev = cur

    entries = []
    for j in range(n):
        entries.append(("W%d" % j, -1, j, "E", j == art_row))
        entries.append(("E%d" % j, n, j, "W", j == art_row))
    for i in range(n):
        entries.append(("S%d" % i, i, -1, "N", i == art_col))
        entries.append(("N%d" % i, i, n, "S", i == art_col))
    streams = []
    for name, i, j, d, arterial in entries:
        f = 1.0 if arterial else 0.5
        lanes = 2 if arterial else 1
        straight = walk(i, j, d, {})
        if arterial:
            streams.append(("%s_straight_l0" % name, "car", 0.6 * f, straight, ("right", 0)))
            streams.append(("%s_straight_l1" % name, "car", 0.6 * f, straight, ("right", 1)))
        else:
            streams.append(("%s_straight" % name, "car", 0.6 * f, straight, ("right", 0)))
        streams.append(("%s_right" % name, "car", 0.2 * f * lanes, walk(i, j, d, {2: "R"}), ("right", 0)))
        streams.append(("%s_left" % name, "car", 0.2 * f * lanes, walk(i, j, d, {3: "L"}), ("left", 0)))
    return streams


SCENARIOS["urban_grid"] = {
    "densities": [0, 200, 400, 600],
    "ego": {"route": ["W1_J01", "J01_J11", "J11_J21", "J21_J22", "J22_J23", "J23_N2"], "departLane": 1,
            "departPos": 10.0, "departSpeed": "max"},
    "parked": [],
    "streams": _grid_streams(),
    "exclude": [("W1_J01", None, 0.0, 60.0)],
}


# --------------------------------------------------------------------------------------------------------
# Network reading
# --------------------------------------------------------------------------------------------------------
class Net:
    def __init__(self, path):
        root = ET.parse(path).getroot()
        self.lanes = {}   # edge -> list of (index, length, speed, allow, disallow)
        self.conns = set()  # (from edge, from lane, to edge)
        for e in root.findall("edge"):
            if e.get("function") == "internal":
                continue
            lanes = []
            for ln in e.findall("lane"):
                lanes.append((int(ln.get("index")), float(ln.get("length")), float(ln.get("speed")),
                              ln.get("allow"), ln.get("disallow")))
            self.lanes[e.get("id")] = sorted(lanes)
        for c in root.findall("connection"):
            if c.get("from").startswith(":"):
                continue
            self.conns.add((c.get("from"), int(c.get("fromLane")), c.get("to")))

    @staticmethod
    def allows(lane, vclass):
        allow, disallow = lane[3], lane[4]
        if allow is not None:
            return vclass in allow.split() or "all" in allow.split()
        if disallow is not None:
            return vclass not in disallow.split()
        return True

    def length(self, edge):
        return self.lanes[edge][0][1]

    def speed(self, edge):
        return max(ln[2] for ln in self.lanes[edge])

    def pick_lane(self, edge, nxt, vclass, pref):
        cands = [ln[0] for ln in self.lanes[edge] if self.allows(ln, vclass)
                 and (nxt is None or (edge, ln[0], nxt) in self.conns)]
        if not cands:
            raise SystemExit("make_traffic: no lane on %s for %s towards %s" % (edge, vclass, nxt))
        side, k = pref
        order = sorted(cands, reverse=(side == "left"))
        return order[min(k, len(order) - 1)]


# --------------------------------------------------------------------------------------------------------
# Writers
# --------------------------------------------------------------------------------------------------------
HEADER = ('<?xml version="1.0" encoding="UTF-8"?>\n<!-- generated by scripts/make_traffic.py - do not edit, '
          'edit the generator instead -->\n')
ROUTES_OPEN = ('<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" '
               'xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">\n')


def read_ini(name):
    cp = configparser.ConfigParser(inline_comment_prefixes=("#",), comment_prefixes=("#",),
                                   interpolation=None)
    with open(os.path.join(SCEN_DIR, name + ".ini")) as f:
        cp.read_file(f)
    return cp


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", newline="\n") as f:
        f.write(text)


def write_static(name, spec, ini):
    ego = spec["ego"]
    vmax = ini.get("ego", "desired_speed")
    egoid = ini.get("ego", "id")
    goal = ini.get("ego", "goal_edge")
    if ego["route"][-1] != goal:
        raise SystemExit("make_traffic: %s: ego route must end on ego.goal_edge %s" % (name, goal))
    out = [HEADER, ROUTES_OPEN]
    out.append("    <!-- ego: driven by the planner (libsumo moveToXY) in the co-simulation, by SUMO in plain runs."
               " Goal edge = last route edge = ego.goal_edge. -->\n")
    out.append("    " + EGO_VTYPE.format(vmax=vmax) + "\n")
    if spec["parked"]:
        out.append("    <!-- parked cars: stopped for the whole run (stop with parking=\"false\": they stay on "
                   "their lane and block it) -->\n")
        out.append("    " + PARKED_VTYPE + "\n")
    out.append('    <route id="ego_route" edges="%s"/>\n' % " ".join(ego["route"]))
    out.append('    <vehicle id="%s" type="ego_type" route="ego_route" depart="0.00" departLane="%d" '
               'departPos="%.2f" departSpeed="%s"/>\n'
               % (egoid, ego["departLane"], ego["departPos"], ego["departSpeed"]))
    for k, (edge, lane, pos, lat) in enumerate(spec["parked"]):
        out.append('    <vehicle id="parked_%s_%02d" type="parked_car" depart="0.00" departLane="%d" '
                   'departPos="%.2f" departPosLat="%.2f" departSpeed="0">\n'
                   % (edge, k, lane, pos, lat))
        out.append('        <route edges="%s"/>\n' % edge)
        out.append('        <stop lane="%s_%d" startPos="%.2f" endPos="%.2f" posLat="%.2f" duration="1000000" '
                   'parking="false"/>\n' % (edge, lane, max(0.0, pos - 4.5), pos, lat))
        out.append("    </vehicle>\n")
    out.append("</routes>\n")
    write(os.path.join(SCEN_DIR, name + ".rou.xml"), "".join(out))


def write_traffic(name, spec, ini, net, density):
    duration = float(ini.get("sim", "duration"))
    rng = random.Random("%s:%d" % (name, density))
    used_types = sorted({s[1] for s in spec["streams"]})
    out = [HEADER, ROUTES_OPEN]
    out.append("    <!-- %s background traffic, density %d veh/h/lane -->\n" % (name, density))
    for t in used_types:
        out.append("    " + BG_VTYPES[t] + "\n")
    if density == 0:
        out.append("</routes>\n")
        return "".join(out)
    for sid, _vt, _f, edges, _p in spec["streams"]:
        out.append('    <route id="r_%s" edges="%s"/>\n' % (sid, " ".join(edges)))

    # prefill: one vehicle per free-flow spacing along each stream, random phase
    ego = spec["ego"]
    excl = list(spec["exclude"])
    excl.append((ego["route"][0], None, ego["departPos"] - 30.0, ego["departPos"] + 40.0))
    for edge, lane, pos, _lat in spec["parked"]:
        excl.append((edge, lane, pos - 4.5 - 20.0, pos + 10.0))
    occupied = {}  # (edge, lane) -> list of positions
    prefill = []
    for sid, vt, factor, edges, pref in spec["streams"]:
        rate = density * factor
        vclass = VCLASS[vt]
        speed = min(net.speed(edges[0]), 22.22 if vt == "truck" else 1e9)
        spacing = speed * 3600.0 / rate
        d = rng.uniform(0.0, spacing) + 15.0
        offset = 0.0
        count = 0
        for idx, edge in enumerate(edges):
            length = net.length(edge)
            nxt = edges[idx + 1] if idx + 1 < len(edges) else None
            lane = net.pick_lane(edge, nxt, vclass, pref)
            while d < offset + length:
                pos = d - offset
                d += spacing
                if pos < PREFILL_EDGE_MARGIN + VLENGTH[vt] or pos > length - PREFILL_EDGE_MARGIN:
                    continue
                if any(e == edge and (ln is None or ln == lane) and lo <= pos <= hi for e, ln, lo, hi in excl):
                    continue
                taken = occupied.setdefault((edge, lane), [])
                if any(abs(p - pos) < PREFILL_MIN_GAP + VLENGTH[vt] for p in taken):
                    continue
                taken.append(pos)
                prefill.append((sid, count, vt, edge, lane, pos, edges[idx:]))
                count += 1
            offset += length
    out.append("    <!-- prefill: vehicles already on the road at t=0 (steady-state spacing) -->\n")
    for sid, k, vt, edge, lane, pos, redges in prefill:
        out.append('    <vehicle id="pre_%s.%d" type="%s" depart="0.00" departLane="%d" departPos="%.2f" '
                   'departSpeed="max">\n' % (sid, k, vt, lane, pos))
        out.append('        <route edges="%s"/>\n' % " ".join(redges))
        out.append("    </vehicle>\n")
    out.append("    <!-- flows entering at the network fringe -->\n")
    for sid, vt, factor, edges, pref in spec["streams"]:
        lane = net.pick_lane(edges[0], edges[1] if len(edges) > 1 else None, VCLASS[vt], pref)
        out.append('    <flow id="%s" type="%s" route="r_%s" begin="0.00" end="%.2f" vehsPerHour="%.1f" '
                   'departLane="%d" departPos="base" departSpeed="max"/>\n'
                   % (sid, vt, sid, duration, density * factor, lane))
    out.append("</routes>\n")
    return "".join(out)


def write_sumocfg(name, ini):
    sim = ini["sim"]
    routes = [r.strip() for r in sim.get("routes", "").split(",") if r.strip()]
    traffic = ini.get("traffic", "routes").replace("{density}", ini.get("traffic", "density"))
    routes.append(traffic)
    additional = [a.strip() for a in sim.get("additional", "").split(",") if a.strip()]
    lines = [HEADER.replace("edit the generator instead", "edit scenarios/%s.ini and rerun the generator" % name),
             '<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" '
             'xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/sumoConfiguration.xsd">\n',
             "    <input>\n",
             '        <net-file value="%s"/>\n' % sim.get("net"),
             '        <route-files value="%s"/>\n' % ",".join(routes)]
    if additional:
        lines.append('        <additional-files value="%s"/>\n' % ",".join(additional))
    lines += ["    </input>\n",
              "    <time>\n",
              '        <begin value="0"/>\n',
              '        <end value="%s"/>\n' % sim.get("duration"),
              '        <step-length value="%s"/>\n' % sim.get("step_length"),
              "    </time>\n",
              "    <processing>\n"]
    if float(sim.get("lateral_resolution", "0")) > 0:
        lines.append('        <lateral-resolution value="%s"/>\n' % sim.get("lateral_resolution"))
    lines += ['        <collision.check-junctions value="true"/>\n',
              "    </processing>\n",
              "    <random_number>\n",
              '        <seed value="%s"/>\n' % sim.get("seed"),
              "    </random_number>\n",
              "    <report>\n",
              '        <no-step-log value="true"/>\n',
              '        <duration-log.statistics value="true"/>\n',
              "    </report>\n",
              "</configuration>\n"]
    write(os.path.join(SCEN_DIR, name + ".sumocfg"), "".join(lines))


def main(argv):
    names = argv or sorted(SCENARIOS)
    for name in names:
        spec = SCENARIOS[name]
        ini = read_ini(name)
        netpath = os.path.normpath(os.path.join(SCEN_DIR, ini.get("sim", "net")))
        net = Net(netpath)
        if callable(spec["parked"]):
            spec["parked"] = spec["parked"](net)
        write_static(name, spec, ini)
        default = int(ini.get("traffic", "density"))
        if default not in spec["densities"]:
            raise SystemExit("make_traffic: %s: traffic.density %d has no route file" % (name, default))
        pattern = ini.get("traffic", "routes")
        for dens in spec["densities"]:
            path = os.path.join(SCEN_DIR, pattern.replace("{density}", str(dens)))
            write(path, write_traffic(name, spec, ini, net, dens))
        write_sumocfg(name, ini)
        print("make_traffic: %s: densities %s" % (name, ", ".join(map(str, spec["densities"]))))


if __name__ == "__main__":
    main(sys.argv[1:])
