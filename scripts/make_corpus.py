#!/usr/bin/python3
"""Builds the test corpus of issue 12: SUMO networks nobody drew, made only with SUMO's own tools
from fixed seeds (docs/corpus.md).

For every corpus network <n> it writes into OUT (default scenarios/corpus/):
  nets/<n>.net.xml                     netgenerate (--rand/--grid/--spider) or netconvert (motorways)
  <n>.rou.xml                          the ego: vType ego_type, vehicle `ego` on a random route of
                                       >= 1 km that departs at a fringe edge (randomTrips.py,
                                       validated with duarouter)
  traffic/<n>.<d>.rou.xml              randomTrips.py traffic, d = insertion density in veh/h per km
                                       of lane (randomTrips --insertion-density), two densities
  <n>.ini                              the scenario for `swarmdrive run` / `swarmdrive sweep`
  <n>.sumocfg                          the same for plain `sumo -c` (low density)
  corpus.json                          the list: kind, lanes, junction type, seed, route length, ...

Nothing is tuned per network: every network of a kind is made by the same rule, only the seed and
the lane count / junction type of the table below differ. Two runs give byte-identical files
(time stamps of SUMO's tools are removed).

Usage: scripts/make_corpus.py [--out DIR] [--only NAME ...] [--jobs N] [--list]
Needs netgenerate, netconvert, duarouter and $SUMO_HOME/tools/randomTrips.py (SUMO 1.15).
"""
import argparse
import json
import math
import multiprocessing
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SUMO_HOME = os.environ.get("SUMO_HOME", "/usr/share/sumo")
RANDOM_TRIPS = os.path.join(SUMO_HOME, "tools", "randomTrips.py")

URBAN_SPEED = 13.89      # m/s, lane speed limit of the netgenerate networks (50 km/h)
MOTORWAY_SPEED = 27.78   # m/s, motorway lanes (100 km/h)
RAMP_SPEED = 16.67       # m/s, ramps and side roads (60 km/h)
EGO_DEPART = 60.0        # s: the ego departs once the random traffic has filled the network
MIN_ROUTE = 1000.0       # m: shortest ego route (sum of the route's edge lengths)
DENSITIES = (30, 120)    # veh/h per km of lane (randomTrips --insertion-density): low, high
STEP_LENGTH = 0.05       # s
LATERAL_RESOLUTION = 0.8  # m: sublane model, as the shipped scenarios (docs/scenarios.md says why)

# Ego vType as in the shipped scenarios (docs/scenarios.md), maxSpeed = ego.desired_speed.
EGO_VTYPE = ('<vType id="ego_type" vClass="passenger" length="4.50" width="1.80" minGap="2.00" '
             'accel="2.6" decel="4.5" emergencyDecel="9.0" sigma="0" tau="1.0" speedFactor="1" '
             'speedDev="0" maxSpeed="{vmax}" carFollowModel="Krauss" latAlignment="center" '
             'color="1,0,0"/>')
CAR_VTYPE = ('<vType id="car" vClass="passenger" length="4.50" width="1.80" minGap="2.50" '
             'accel="2.6" decel="4.5" sigma="0.5" tau="1.0" speedFactor="1.0" speedDev="0.1" '
             'latAlignment="center" color="1,1,0"/>')

# The corpus: (name, kind, seed, lanes, junction type / variant). Kinds:
#   rand     netgenerate --rand, --tls.guess (priority junctions, signals where guessed)
#   grid     netgenerate --grid 5x5 x 200 m with 100 m fringe stubs; junction type as given,
#            "+turn" adds one left-turn lane (--turn-lanes 1)
#   spider   netgenerate --spider plus one two-way fringe stub per outer node (netconvert)
#   ramps    a one-way 3-lane motorway with side roads, ramps by netconvert --ramps.guess
#   lanedrop the same with the motorway narrowing 3 -> 2 lanes at one node
CORPUS = [
    ("rand_1l_s11", "rand", 11, 1, "tls.guess"),
    ("rand_2l_s12", "rand", 12, 2, "tls.guess"),
    ("rand_3l_s13", "rand", 13, 3, "tls.guess"),
    ("rand_1l_s14", "rand", 14, 1, "tls.guess"),
    ("rand_2l_s15", "rand", 15, 2, "tls.guess"),
    ("rand_3l_s16", "rand", 16, 3, "tls.guess"),
    ("grid_1l_tls_s21", "grid", 21, 1, "traffic_light"),
    ("grid_2l_tls_turn_s22", "grid", 22, 2, "traffic_light+turn"),
    ("grid_3l_tls_s23", "grid", 23, 3, "traffic_light"),
    ("grid_1l_prio_s24", "grid", 24, 1, "priority"),
    ("grid_2l_prio_turn_s25", "grid", 25, 2, "priority+turn"),
    ("grid_1l_rbl_s26", "grid", 26, 1, "right_before_left"),
    ("spider_1l_tls_s31", "spider", 31, 1, "tls.guess"),
    ("spider_2l_prio_s32", "spider", 32, 2, "priority"),
    ("spider_1l_rbl_s33", "spider", 33, 1, "right_before_left"),
    ("spider_2l_tls_s34", "spider", 34, 2, "traffic_light"),
    ("ramps_3l_s41", "ramps", 41, 3, "ramps.guess"),
    ("ramps_3l_s42", "ramps", 42, 3, "ramps.guess"),
    ("ramps_2l_s43", "ramps", 43, 2, "ramps.guess"),
    ("ramps_3l_s44", "ramps", 44, 3, "ramps.guess"),
    ("lanedrop_3to2_s51", "lanedrop", 51, 3, "ramps.guess"),
    ("lanedrop_3to2_s52", "lanedrop", 52, 3, "ramps.guess"),
]


class CorpusError(Exception):
    """A tool failed or a network has no suitable ego route (the message says which)."""


def run(cmd, cwd):
    """Runs a SUMO tool; its output goes to the caller's log only on failure."""
    p = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                       env=dict(os.environ, SUMO_HOME=SUMO_HOME))
    if p.returncode != 0:
        raise CorpusError(f"{' '.join(cmd)} failed (exit {p.returncode}):\n{p.stdout}")
    return p.stdout


def strip_stamps(path):
    """Replaces the tools' header comment (time stamp, temporary paths) by a fixed line, so that
    two runs give byte-identical files."""
    with open(path) as f:
        text = f.read()
    stamp = ("<!-- generated by scripts/make_corpus.py with SUMO's tools (docs/corpus.md) - "
             "do not edit, rerun the generator -->\n")
    text = re.sub(r"(\n*<!-- generated on .*?-->\n)+", "\n" + stamp, text, flags=re.S)
    with open(path, "w") as f:
        f.write(text)


# ------------------------------------------------------------------------------------------------
# Networks
# ------------------------------------------------------------------------------------------------
def netgenerate_args(kind, seed, lanes, variant):
    common = ["--seed", str(seed), "-L", str(lanes), "--default.speed", str(URBAN_SPEED),
              "--no-turnarounds", "--offset.disable-normalization"]
    junction = variant.split("+")[0]
    if junction == "tls.guess":
        common += ["--tls.guess"]
    else:
        common += ["--default-junction-type", junction]
    if variant.endswith("+turn"):
        common += ["--turn-lanes", "1", "--turn-lanes.length", "40"]
    if kind == "rand":
        return ["--rand", "--rand.iterations", "80", "--rand.max-distance", "250",
                "--rand.min-distance", "100"] + common
    if kind == "grid":
        return ["--grid", "--grid.number", "5", "--grid.length", "200",
                "--grid.attach-length", "100"] + common
    if kind == "spider":
        rng = random.Random(seed)
        return ["--spider", "--spider.arm-number", str(rng.choice([5, 6, 7])),
                "--spider.circle-number", str(rng.choice([4, 5])),
                "--spider.space-radius", str(rng.choice([120, 150])), "--spider.omit-center"] + common
    raise ValueError(kind)


def spider_stubs(raw_net, lanes, tmp):
    """Plain-XML nodes/edges of one two-way 150 m stub outward from every outer-ring node, so the
    spider has fringe edges to depart from (netgenerate --spider has none)."""
    nodes = {}
    for j in ET.parse(raw_net).getroot().iter("junction"):
        if j.get("type") != "internal":
            nodes[j.get("id")] = (float(j.get("x")), float(j.get("y")))
    cx = sum(p[0] for p in nodes.values()) / len(nodes)
    cy = sum(p[1] for p in nodes.values()) / len(nodes)
    rmax = max(math.hypot(x - cx, y - cy) for x, y in nodes.values())
    outer = sorted(n for n, (x, y) in nodes.items() if math.hypot(x - cx, y - cy) > rmax - 1.0)
    nod = ['<nodes>']
    edg = ['<edges>']
    for n in outer:
        x, y = nodes[n]
        r = math.hypot(x - cx, y - cy)
        fx, fy = cx + (x - cx) * (r + 150.0) / r, cy + (y - cy) * (r + 150.0) / r
        nod.append(f'  <node id="fr_{n}" x="{fx:.2f}" y="{fy:.2f}" type="priority"/>')
        for a, b, eid in ((f"fr_{n}", n, f"in_{n}"), (n, f"fr_{n}", f"out_{n}")):
            edg.append(f'  <edge id="{eid}" from="{a}" to="{b}" numLanes="{lanes}" speed="{URBAN_SPEED}" priority="1"/>')
    nod.append('</nodes>')
    edg.append('</edges>')
    for name, lines in (("stubs.nod.xml", nod), ("stubs.edg.xml", edg)):
        with open(os.path.join(tmp, name), "w") as f:
            f.write("\n".join(lines) + "\n")


def motorway_plain(seed, lanes, drop, tmp):
    """Plain XML of a one-way motorway along +x with 4 interchanges (off-ramp, then on-ramp 300 m
    later, each with a 1-lane side road to the fringe), spacing drawn from the seed; with `drop`
    the motorway loses its leftmost lane at one node between two interchanges."""
    rng = random.Random(seed)
    xs, ids = [0.0], ["w"]
    for k in range(4):
        xs.append(xs[-1] + rng.uniform(500.0, 900.0))
        ids.append(f"off{k}")
        xs.append(xs[-1] + 300.0)
        ids.append(f"on{k}")
    xs.append(xs[-1] + rng.uniform(500.0, 900.0))
    ids.append("e")
    drop_after = rng.randrange(2, len(ids) - 2) if drop else None
    if drop_after is not None:  # the drop node sits half way along a segment
        xd = 0.5 * (xs[drop_after] + xs[drop_after + 1])
        xs.insert(drop_after + 1, xd)
        ids.insert(drop_after + 1, "drop")
    nod, edg = ['<nodes>'], ['<edges>']
    for i, x in zip(ids, xs):
        nod.append(f'  <node id="{i}" x="{x:.2f}" y="0.00" type="priority"/>')
    cur = lanes
    for a, b in zip(ids, ids[1:]):
        if a == "drop":
            cur = lanes - 1
        edg.append(f'  <edge id="m_{a}_{b}" from="{a}" to="{b}" numLanes="{cur}" '
                   f'speed="{MOTORWAY_SPEED}" priority="10"/>')
    for i, x in zip(ids, xs):
        if i.startswith("off") or i.startswith("on"):
            side = -1.0  # side roads south of the motorway (right-hand traffic: exits on the right)
            sx = x + (150.0 if i.startswith("off") else -150.0)
            nod.append(f'  <node id="s_{i}" x="{sx:.2f}" y="{side * 250.0:.2f}" type="priority"/>')
            a, b = (i, f"s_{i}") if i.startswith("off") else (f"s_{i}", i)
            edg.append(f'  <edge id="r_{i}" from="{a}" to="{b}" numLanes="1" speed="{RAMP_SPEED}" priority="5"/>')
    nod.append('</nodes>')
    edg.append('</edges>')
    for name, lines in (("mw.nod.xml", nod), ("mw.edg.xml", edg)):
        with open(os.path.join(tmp, name), "w") as f:
            f.write("\n".join(lines) + "\n")


def make_net(kind, seed, lanes, variant, out_net, tmp):
    if kind in ("rand", "grid", "spider"):
        raw = os.path.join(tmp, "raw.net.xml")
        run(["netgenerate"] + netgenerate_args(kind, seed, lanes, variant) + ["-o", raw], tmp)
        if kind != "spider":
            shutil.copyfile(raw, out_net)
            return
        # Back to plain XML (nodes keep their type, signals included), plus the stubs; the
        # connections are built anew so the stubs are connected.
        run(["netconvert", "--sumo-net-file", raw, "--plain-output-prefix", "plain",
             "--offset.disable-normalization"], tmp)
        spider_stubs(raw, lanes, tmp)
        run(["netconvert", "-n", "plain.nod.xml,stubs.nod.xml", "-e", "plain.edg.xml,stubs.edg.xml",
             "--no-turnarounds", "--offset.disable-normalization", "-o", out_net], tmp)
        return
    motorway_plain(seed, lanes, kind == "lanedrop", tmp)
    run(["netconvert", "-n", "mw.nod.xml", "-e", "mw.edg.xml", "--ramps.guess",
         "--no-turnarounds", "--offset.disable-normalization", "-o", out_net], tmp)


# ------------------------------------------------------------------------------------------------
# Routes
# ------------------------------------------------------------------------------------------------
def edge_lengths(net):
    lengths = {}
    for e in ET.parse(net).getroot().iter("edge"):
        if e.get("function") in (None, "normal"):
            lane = e.find("lane")
            lengths[e.get("id")] = float(lane.get("length"))
    return lengths


def signal_cycles(net, edges):
    """The cycle times (s) of the signals the route passes: for each pair of consecutive route
    edges, the tlLogic that controls their connection (its phases' durations summed), once per
    signal program and junction crossing."""
    root = ET.parse(net).getroot()
    cycle = {t.get("id"): sum(float(p.get("duration")) for p in t.iter("phase"))
             for t in root.iter("tlLogic")}
    controls = {}
    for c in root.iter("connection"):
        if c.get("tl") is not None and not c.get("from").startswith(":"):
            controls.setdefault((c.get("from"), c.get("to")), c.get("tl"))
    return [cycle[controls[(a, b)]] for a, b in zip(edges, edges[1:]) if (a, b) in controls]


def max_speed(net):
    return max(float(l.get("speed")) for e in ET.parse(net).getroot().iter("edge")
               if e.get("function") in (None, "normal") for l in e.iter("lane"))


def random_trips(net, out, seed, tmp, extra):
    """randomTrips.py with duarouter validation, run in `tmp` (its side files stay there); the
    routes are copied to `out`."""
    routes = os.path.join(tmp, "routes.rou.xml")
    run([sys.executable, RANDOM_TRIPS, "-n", net, "-o", os.path.join(tmp, "trips.xml"), "-r", routes,
         "--seed", str(seed), "--validate"] + extra, tmp)
    shutil.copyfile(routes, out)


def ego_route(net, seed, fringe, tmp, must_pass=None):
    """Of 40 random validated trips (randomTrips, fixed seed), the shortest that departs at a
    fringe edge, whose route is >= MIN_ROUTE long and (if given) has an edge whose id starts
    with `must_pass`; its edges."""
    lengths = edge_lengths(net)
    cand = os.path.join(tmp, "ego_cand.rou.xml")
    random_trips(net, cand, seed + 1000, tmp,
                 ["-b", "0", "-e", "40", "-p", "1", "--fringe-factor", "max",
                  "--min-distance", str(0.8 * MIN_ROUTE), "--prefix", "cand"])
    best = None
    for v in ET.parse(cand).getroot().iter("vehicle"):
        edges = v.find("route").get("edges").split()
        length = sum(lengths[e] for e in edges)
        passes = must_pass is None or any(e.startswith(must_pass) for e in edges)
        if edges[0] in fringe and length >= MIN_ROUTE and passes and (best is None or length < best[0]):
            best = (length, edges)
    if best:
        return best[1]
    raise CorpusError(f"no fringe ego route >= {MIN_ROUTE} m among 40 random trips of {net}")


def fringe_edges(net):
    """Edges no connection leads onto (nothing can drive onto them: the network's fringe)."""
    root = ET.parse(net).getroot()
    entered = {c.get("to") for c in root.iter("connection") if not c.get("from").startswith(":")}
    return {e.get("id") for e in root.iter("edge")
            if e.get("function") in (None, "normal") and e.get("id") not in entered}


def write_ego(path, edges, vmax):
    with open(path, "w") as f:
        f.write('<?xml version="1.0" encoding="UTF-8"?>\n'
                '<!-- generated by scripts/make_corpus.py - do not edit, rerun the generator -->\n'
                '<routes>\n    ' + EGO_VTYPE.format(vmax=f"{vmax:.2f}") + '\n'
                f'    <route id="ego_route" edges="{" ".join(edges)}"/>\n'
                f'    <vehicle id="ego" type="ego_type" route="ego_route" depart="{EGO_DEPART:.2f}" '
                'departLane="best"/>\n</routes>\n')


def write_traffic(net, out, seed, density, duration, kind, tmp):
    types = os.path.join(tmp, "types.add.xml")
    with open(types, "w") as f:
        f.write("<additional>\n    " + CAR_VTYPE + "\n</additional>\n")
    fringe = "max" if kind in ("ramps", "lanedrop") else "10"
    random_trips(net, out, seed, tmp,
                 ["-b", "0", "-e", f"{duration:g}", "--insertion-density", str(density),
                  "--fringe-factor", fringe, "--min-distance", "300", "--prefix", f"t{density}_",
                  "-a", types, "-t", 'type="car" departLane="best" departSpeed="max"'])
    strip_stamps(out)


def write_configs(out_dir, name, goal, vmax, duration):
    ini = f"""# {name}: corpus scenario generated by scripts/make_corpus.py (docs/corpus.md) - do not edit.
[sim]
net = nets/{name}.net.xml
routes = {name}.rou.xml
step_length = {STEP_LENGTH}
duration = {duration:g}
seed = 1
lateral_resolution = {LATERAL_RESOLUTION}

[ego]
id = ego
goal_edge = {goal}
desired_speed = {vmax:.2f}

[traffic]
density = {DENSITIES[0]}
routes = traffic/{name}.{{density}}.rou.xml

[planner]
"""
    with open(os.path.join(out_dir, name + ".ini"), "w") as f:
        f.write(ini)
    cfg = f"""<?xml version="1.0" encoding="UTF-8"?>
<!-- generated by scripts/make_corpus.py - do not edit, rerun the generator -->
<configuration>
    <input>
        <net-file value="nets/{name}.net.xml"/>
        <route-files value="{name}.rou.xml,traffic/{name}.{DENSITIES[0]}.rou.xml"/>
    </input>
    <time>
        <begin value="0"/>
        <end value="{duration:g}"/>
        <step-length value="{STEP_LENGTH}"/>
    </time>
    <processing>
        <lateral-resolution value="{LATERAL_RESOLUTION}"/>
        <collision.check-junctions value="true"/>
    </processing>
    <random_number>
        <seed value="1"/>
    </random_number>
    <report>
        <no-step-log value="true"/>
    </report>
</configuration>
"""
    with open(os.path.join(out_dir, name + ".sumocfg"), "w") as f:
        f.write(cfg)


def make_one(out_dir, entry):
    name, kind, seed, lanes, variant = entry
    net = os.path.join(out_dir, "nets", name + ".net.xml")
    with tempfile.TemporaryDirectory(prefix="corpus_") as tmp:
        make_net(kind, seed, lanes, variant, net, tmp)
        strip_stamps(net)
        vmax = max_speed(net)
        # a lane-drop network's ego drives through the drop (the edge after node "drop")
        edges = ego_route(net, seed, fringe_edges(net), tmp, "m_drop_" if kind == "lanedrop" else None)
        length = sum(edge_lengths(net)[e] for e in edges)
        # Room for a slow drive: departure + twice the route at the speed limit + 60 s + one full
        # cycle of every signal on the route (SUMO's own driver waits up to one at each), in 10 s.
        cycles = signal_cycles(net, edges)
        duration = EGO_DEPART + 10.0 * math.ceil((2.0 * length / vmax + 60.0 + sum(cycles)) / 10.0)
        write_ego(os.path.join(out_dir, name + ".rou.xml"), edges, vmax)
        for d in DENSITIES:
            write_traffic(net, os.path.join(out_dir, "traffic", f"{name}.{d}.rou.xml"), seed, d,
                          duration, kind, tmp)
        write_configs(out_dir, name, edges[-1], vmax, duration)
    return {"name": name, "kind": kind, "seed": seed, "lanes": lanes, "junctions": variant,
            "route_edges": len(edges), "route_length_m": round(length, 1), "signals": len(cycles),
            "duration_s": duration,
            "desired_speed_mps": round(vmax, 2), "densities": list(DENSITIES),
            "depart_edge": edges[0], "goal_edge": edges[-1]}


def _make_one_args(args):
    return make_one(*args)


def print_made(m):
    print(f"make_corpus: {m['name']}: {m['kind']}, {m['lanes']} lane(s), {m['junctions']}, "
          f"seed {m['seed']}, ego route {m['route_length_m']:.0f} m ({m['route_edges']} edges), "
          f"{m['signals']} signal(s), duration {m['duration_s']:g} s", flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=os.path.join(ROOT, "scenarios", "corpus"),
                    help="output folder (default: scenarios/corpus)")
    ap.add_argument("--only", nargs="+", metavar="NAME", help="make only these networks")
    ap.add_argument("--jobs", type=int, default=1, help="networks made at a time (default 1)")
    ap.add_argument("--list", action="store_true", help="print the corpus table and exit")
    a = ap.parse_args()
    if a.list:
        for e in CORPUS:
            print(*e)
        return 0
    known = {e[0] for e in CORPUS}
    for n in a.only or []:
        if n not in known:
            sys.exit(f"make_corpus: --only: unknown network '{n}' (see --list)")
    out = os.path.abspath(a.out)
    for sub in ("nets", "traffic"):
        os.makedirs(os.path.join(out, sub), exist_ok=True)
    manifest_path = os.path.join(out, "corpus.json")
    manifest = {}
    if a.only and os.path.exists(manifest_path):
        manifest = {m["name"]: m for m in json.load(open(manifest_path))["networks"]}
    todo = [(out, e) for e in CORPUS if not a.only or e[0] in a.only]
    try:
        with multiprocessing.Pool(max(1, a.jobs)) as pool:
            for m in pool.imap(_make_one_args, todo):
                manifest[m["name"]] = m
                print_made(m)
    except CorpusError as e:
        sys.exit(f"make_corpus: {e}")
    order = [e[0] for e in CORPUS if e[0] in manifest]
    with open(manifest_path, "w") as f:
        json.dump({"generator": "scripts/make_corpus.py", "densities_veh_h_km": list(DENSITIES),
                   "networks": [manifest[n] for n in order]}, f, indent=1)
        f.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
