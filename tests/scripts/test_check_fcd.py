#!/usr/bin/python3
"""Tests of scripts/check_fcd.py, the check of a run from SUMO's own outputs: footprint geometry
(separating axes), overlap episodes, clearance, red-light crossings, SUMO's collisions, route
progress and arrival, on synthetic FCD files - including control cases that must fail - and, when
SUMO is installed, the static signal programs against SUMO's own SaveTLSStates output."""
import gzip
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "scripts", "check_fcd.py")
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import check_fcd  # noqa: E402

PYTHON = "/usr/bin/python3"

# A straight road a (100 m) -> junction J (signal, link 0) -> b (100 m) along +x. Program of J:
# green 0-30 s, yellow 30-33 s, red 33-63 s (cycle 63 s), offset given per test.
NET = """<net version="1.9">
    <edge id=":J_0" function="internal"><lane id=":J_0_0" index="0" speed="13.9" length="10.00" shape="100,-1.6 110,-1.6"/></edge>
    <edge id="a" from="W" to="J"><lane id="a_0" index="0" speed="13.9" length="100.00" shape="0,-1.6 100,-1.6"/></edge>
    <edge id="b" from="J" to="E"><lane id="b_0" index="0" speed="13.9" length="100.00" shape="110,-1.6 210,-1.6"/></edge>
    <tlLogic id="J" type="static" programID="0" offset="{offset}">
        <phase duration="30" state="G"/>
        <phase duration="3" state="y"/>
        <phase duration="30" state="r"/>
    </tlLogic>
    <connection from="a" to="b" fromLane="0" toLane="0" via=":J_0_0" tl="J" linkIndex="0" dir="s" state="O"/>
    <connection from=":J_0" to="b" fromLane="0" toLane="0" dir="s" state="M"/>
</net>
"""
ROUTES = """<routes>
    <vType id="ego_type" vClass="passenger" length="4.50" width="1.80"/>
    <vType id="car" length="4.50" width="1.80"/>
    <vType id="truck" vClass="truck"/>
    <vehicle id="ego" type="ego_type" depart="0"><route edges="a b"/></vehicle>
</routes>
"""


def veh(vid, x, y, angle, vtype, lane, pos):
    return (f'<vehicle id="{vid}" x="{x:.3f}" y="{y:.3f}" angle="{angle:.2f}" type="{vtype}" '
            f'speed="10" pos="{pos:.3f}" lane="{lane}"/>')


def ego_at(x, lane=None, pos=None):
    """The ego driving east (angle 90) on lane y = -1.6 with its front at x."""
    if lane is None:
        lane, pos = ("a_0", x) if x <= 100 else ((":J_0_0", x - 100) if x <= 110 else ("b_0", x - 110))
    return veh("ego", x, -1.6, 90.0, "ego_type", lane, pos)


class Run:
    """A run folder with net, routes and FCD written from a list of (time, [vehicle lines])."""

    def __init__(self, test, steps, offset=0, collisions="", tripinfo="", gz=False):
        self.dir = tempfile.mkdtemp(prefix="check_fcd_")
        test.addCleanup(shutil.rmtree, self.dir)
        self.net = self.write("test.net.xml", NET.format(offset=offset))
        self.routes = self.write("test.rou.xml", ROUTES)
        body = "".join(f'<timestep time="{t:.2f}">' + "".join(v) + "</timestep>\n" for t, v in steps)
        fcd = f'<fcd-export>\n{body}</fcd-export>\n'
        if gz:
            with gzip.open(os.path.join(self.dir, "fcd.xml"), "wt") as f:
                f.write(fcd)
        else:
            self.write("fcd.xml", fcd)
        self.write("collisions.xml", f"<collisions>{collisions}</collisions>\n")
        self.write("tripinfo.xml", f"<tripinfos>{tripinfo}</tripinfos>\n")

    def write(self, name, text):
        path = os.path.join(self.dir, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    def cli(self, *extra):
        p = subprocess.run([PYTHON, SCRIPT, self.dir, self.net, "--routes", self.routes, *extra],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        report = None
        path = os.path.join(self.dir, "fcd_check.json")
        if os.path.exists(path):
            with open(path) as f:
                report = json.load(f)
        return p.returncode, p.stdout, p.stderr, report


def drive(x0, x1, t0=0.0, dt=0.5, speed=10.0, others=lambda t, x: []):
    """Ego samples from x0 to x1 at `speed`, every dt, with other vehicles from others(t, x)."""
    steps, t, x = [], t0, x0
    while x <= x1 + 1e-9:
        steps.append((t, [ego_at(x)] + others(t, x)))
        t += dt
        x += speed * dt
    return steps


class Geometry(unittest.TestCase):
    def test_footprint_extends_back_from_the_front_bumper_along_the_heading(self):
        east = check_fcd.footprint(10.0, 0.0, 90.0, 4.5, 1.8)
        xs, ys = [p[0] for p in east], [p[1] for p in east]
        self.assertAlmostEqual(min(xs), 5.5)
        self.assertAlmostEqual(max(xs), 10.0)
        self.assertAlmostEqual(min(ys), -0.9)
        self.assertAlmostEqual(max(ys), 0.9)
        north = check_fcd.footprint(0.0, 0.0, 0.0, 4.5, 1.8)
        self.assertAlmostEqual(min(p[1] for p in north), -4.5)
        self.assertAlmostEqual(max(p[1] for p in north), 0.0)
        self.assertAlmostEqual(max(p[0] for p in north), 0.9)

    def test_overlap_depth_and_distance_of_axis_aligned_boxes(self):
        a = check_fcd.footprint(10.0, 0.0, 90.0, 4.5, 1.8)
        b = check_fcd.footprint(15.0, 0.0, 90.0, 4.5, 1.8)  # rear at 10.5: 0.5 m gap
        c = check_fcd.footprint(14.0, 0.0, 90.0, 4.5, 1.8)  # rear at 9.5: 0.5 m overlap
        self.assertAlmostEqual(check_fcd.distance(a, b), 0.5)
        self.assertLess(check_fcd.penetration(a, b), 0)
        self.assertAlmostEqual(check_fcd.penetration(a, c), 0.5)
        self.assertEqual(check_fcd.distance(a, c), 0.0)

    def test_rotated_box_whose_bounding_boxes_overlap_but_which_does_not_touch(self):
        # A 2 x 2 square turned by 45 deg with its centre 2.0 m diagonally off the corner (1, 1)
        # of an axis-aligned 2 x 2 square: the bounding boxes overlap, the squares do not.
        a = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
        c = 1.0 + 2.0 / math.sqrt(2.0)
        h = math.sqrt(2.0)
        b = [(c + h, c), (c, c + h), (c - h, c), (c, c - h)]
        self.assertLess(check_fcd.penetration(a, b), 0)
        # Nearest points: corner (1, 1) of a and the edge of b facing it, at distance 2 - 1 = 1.
        self.assertAlmostEqual(check_fcd.distance(a, b), 1.0)
        b_in = [(x - 0.8, y - 0.8) for x, y in b]
        self.assertGreater(check_fcd.penetration(a, b_in), 0)


class Overlaps(unittest.TestCase):
    def test_a_car_overlapping_the_ego_fails_with_one_episode(self):
        # control case: a car 1 m behind the ego's front (its rear inside the ego) for t in [2, 3]
        def others(t, x):
            if 2.0 <= t <= 3.0:
                return [veh("c1", x + 3.5, -1.6, 90.0, "car", "a_0", x + 3.5)]
            return [veh("c1", x + 20.0, -1.6, 90.0, "car", "a_0", x + 20.0)]
        run = Run(self, drive(10.0, 60.0, others=others))
        rc, out, err, r = run.cli()
        self.assertEqual(rc, 1, out + err)
        self.assertEqual(r["overlaps"], 1)
        ep = r["overlap_episodes"][0]
        self.assertEqual((ep["vehicle"], ep["begin_s"], ep["end_s"]), ("c1", 2.0, 3.0))
        self.assertAlmostEqual(ep["max_depth_m"], 1.0)
        self.assertEqual(r["min_clearance_m"], 0.0)
        self.assertTrue(out.startswith("check_fcd: FAIL: 1 footprint overlap(s), first with c1"), out)

    def test_two_episodes_of_one_vehicle_and_a_truck_sized_from_its_vclass(self):
        # truck: vClass default 7.1 x 2.4; beside the ego with 0.2 m lateral overlap twice
        def others(t, x):
            y = -1.6 + 0.9 + 1.2 - 0.2 if t in (1.0, 2.5) else -1.6 + 3.5
            return [veh("tr", x + 2.0, y, 90.0, "truck", "a_0", x)]
        run = Run(self, drive(10.0, 40.0, others=others))
        rc, _, _, r = run.cli()
        self.assertEqual(rc, 1)
        self.assertEqual([(e["begin_s"], e["end_s"]) for e in r["overlap_episodes"]], [(1.0, 1.0), (2.5, 2.5)])
        self.assertAlmostEqual(r["overlap_episodes"][0]["max_depth_m"], 0.2)
        # between the episodes the truck is 3.5 - 0.9 - 1.2 = 1.4 m beside the ego
        r2 = Run(self, drive(10.0, 40.0, others=lambda t, x: [veh("tr", x + 2.0, -1.6 + 3.5, 90.0, "truck", "a_0", x)]))
        rc2, _, _, rep2 = r2.cli()
        self.assertEqual(rc2, 0)
        self.assertAlmostEqual(rep2["min_clearance_m"], 1.4)

    def test_a_car_keeping_its_distance_passes_with_the_exact_clearance(self):
        others = lambda t, x: [veh("c1", x + 6.5, -1.6, 90.0, "car", "a_0", x + 6.5)]  # 2 m gap
        run = Run(self, drive(10.0, 60.0, others=others))
        rc, out, _, r = run.cli()
        self.assertEqual(rc, 0, out)
        self.assertEqual(r["overlaps"], 0)
        self.assertAlmostEqual(r["min_clearance_m"], 2.0)
        self.assertEqual(r["min_clearance_at"]["vehicle"], "c1")
        self.assertTrue(out.startswith("check_fcd: OK:"), out)

    def test_touching_is_not_overlapping(self):
        others = lambda t, x: [veh("c1", x + 4.5, -1.6, 90.0, "car", "a_0", x + 4.5)]  # bumpers touch
        rc, _, _, r = Run(self, drive(10.0, 20.0, others=others)).cli()
        self.assertEqual(rc, 0)
        self.assertEqual(r["overlaps"], 0)

    def test_gzipped_fcd_is_read(self):
        others = lambda t, x: [veh("c1", x + 3.0, -1.6, 90.0, "car", "a_0", x + 3.0)]
        rc, _, _, r = Run(self, drive(10.0, 20.0, others=others), gz=True).cli()
        self.assertEqual(rc, 1)
        self.assertEqual(r["overlaps"], 1)


class RedLights(unittest.TestCase):
    def crossing_at(self, t_cross, offset=0):
        # the ego's front passes the stop line (x = 100) between t_cross - 0.5 and t_cross
        x0 = 100.0 - 10.0 * (t_cross - 0.5)
        return Run(self, drive(x0, 130.0, t0=0.0), offset=offset)

    def test_crossing_on_red_fails(self):
        rc, out, _, r = self.crossing_at(40.0).cli()  # red from 33 s
        self.assertEqual(rc, 1, out)
        self.assertEqual((r["signal_crossings"], r["red_crossings"]), (1, 1))
        c = r["crossings"][0]
        self.assertEqual((c["from_lane"], c["to_lane"], c["tl"], c["link_index"], c["state"]),
                         ("a_0", ":J_0_0", "J", 0, "r"))
        self.assertIn("red-light crossing", out)

    def test_crossing_on_green_or_yellow_passes(self):
        for t, state in ((10.0, "G"), (31.0, "y"), (64.0, "G")):
            rc, out, _, r = self.crossing_at(t).cli()
            self.assertEqual(rc, 0, f"t={t}: {out}")
            self.assertEqual(r["crossings"][0]["state"], state)

    def test_the_state_in_force_before_the_crossing_counts(self):
        # the light turns red at 33 s; the front crosses in the step 32.9 -> 33.4: yellow then
        x0 = 100.0 - 10.0 * 32.9
        rc, _, _, r = Run(self, drive(x0, 110.0, t0=0.0, dt=0.5)).cli()
        self.assertEqual(r["crossings"][0]["state"], "y")
        self.assertEqual(r["crossings"][0]["state_after"], "r")
        self.assertEqual(rc, 0)

    def test_the_program_offset_shifts_the_phases(self):
        # SUMO: time in cycle = (t - offset) mod cycle; with offset 20, t = 40 is 20 s: green
        rc, _, _, r = self.crossing_at(40.0, offset=20).cli()
        self.assertEqual(r["crossings"][0]["state"], "G")
        self.assertEqual(rc, 0)

    def test_recorded_states_take_precedence_over_the_program(self):
        run = self.crossing_at(10.0)  # green by the program
        tls = run.write("tls.xml", '<tlsStates><tlsState time="0.00" id="J" programID="0" phase="0" state="r"/></tlsStates>')
        rc, _, _, r = run.cli("--tls-states", tls)
        self.assertEqual(rc, 1)
        self.assertEqual(r["red_crossings"], 1)

    def test_skipping_the_internal_lane_still_finds_the_link(self):
        steps = [(40.0, [ego_at(99.0, "a_0", 99.0)]), (40.5, [ego_at(112.0, "b_0", 2.0)])]
        rc, _, _, r = Run(self, steps).cli()
        self.assertEqual((rc, r["red_crossings"]), (1, 1))


class OutcomeAndProgress(unittest.TestCase):
    def test_sumo_collision_with_the_ego_fails(self):
        col = '<collision time="3.00" type="collision" lane="a_0" pos="40" collider="c9" victim="ego"/>'
        other = '<collision time="3.00" type="collision" lane="a_0" pos="40" collider="c9" victim="c8"/>'
        rc, out, _, r = Run(self, drive(10.0, 30.0), collisions=col + other).cli()
        self.assertEqual(rc, 1)
        self.assertEqual(r["sumo_collisions"], 1)
        self.assertEqual(r["sumo_collision_entries"][0]["collider"], "c9")
        self.assertIn("1 SUMO collision(s) with the ego", out)

    def test_progress_along_the_route_and_arrival(self):
        trip = '<tripinfo id="ego" depart="0.00" arrival="19.50" duration="19.50" routeLength="190"/>'
        rc, _, _, r = Run(self, drive(10.0, 205.0), tripinfo=trip).cli("--require-arrival")
        self.assertEqual(rc, 0)
        self.assertEqual(r["route_length_m"], 200.0)
        # front from a at 10 m to b at 95 m: along the route's edges 100 - 10 + 95 (the
        # junction's internal lane is not part of the route); the driven path includes it
        self.assertAlmostEqual(r["distance_covered_m"], 185.0)
        self.assertAlmostEqual(r["path_length_m"], 195.0)
        self.assertTrue(r["arrived"])
        self.assertTrue(r["reached_goal_edge"])
        self.assertEqual(r["travel_time_s"], 19.5)

    def test_not_reaching_fails_only_with_require_arrival(self):
        run = Run(self, drive(10.0, 50.0))
        rc, _, _, r = run.cli()
        self.assertEqual(rc, 0)
        self.assertFalse(r["reached"])
        self.assertAlmostEqual(r["distance_covered_m"], 40.0)
        rc, out, _, _ = run.cli("--require-arrival")
        self.assertEqual(rc, 1)
        self.assertIn("destination not reached", out)

    def test_a_standing_ego_covers_nothing(self):
        steps = [(t * 0.5, [ego_at(4.5)]) for t in range(100)]
        rc, out, _, r = Run(self, steps).cli("--require-arrival")
        self.assertEqual(rc, 1)
        self.assertEqual(r["distance_covered_m"], 0.0)
        self.assertIn("covered 0 of 200 m", out)

    def test_bad_input_exits_2_naming_it(self):
        run = Run(self, drive(10.0, 20.0, others=lambda t, x: [veh("c1", 50, 0, 90, "bus_x", "a_0", 50)]))
        rc, _, err, _ = run.cli()
        self.assertEqual(rc, 2)
        self.assertIn("vType 'bus_x'", err)
        os.remove(os.path.join(run.dir, "fcd.xml"))
        rc, _, err, _ = run.cli()
        self.assertEqual(rc, 2)
        self.assertIn("fcd.xml: file not found", err)
        rc, _, err, _ = Run(self, [(0.0, [veh("x", 1, 1, 0, "car", "a_0", 1)])]).cli()
        self.assertEqual(rc, 2)
        self.assertIn("'ego' is in no time step", err)


@unittest.skipUnless(shutil.which("sumo") and shutil.which("netgenerate"), "SUMO not installed")
class AgainstSumo(unittest.TestCase):
    def test_static_programs_match_sumos_saved_signal_states(self):
        """The states check_fcd computes from the net are those SUMO reports (SaveTLSStates),
        including a program with an offset (--tls.half-offset)."""
        d = tempfile.mkdtemp(prefix="check_fcd_sumo_")
        self.addCleanup(shutil.rmtree, d)
        env = dict(os.environ, SUMO_HOME=os.environ.get("SUMO_HOME", "/usr/share/sumo"))
        subprocess.run(["netgenerate", "--grid", "--grid.number", "3", "-j", "traffic_light",
                        "--tls.half-offset", "B1", "--tls.quarter-offset", "A0", "-o", "g.net.xml"],
                       cwd=d, env=env, check=True, capture_output=True)
        with open(os.path.join(d, "tls.add.xml"), "w") as f:
            events = "".join(f'<timedEvent type="SaveTLSStates" source="{c}{r}" dest="tls.xml"/>'
                             for c in "ABC" for r in "012")  # one source per event
            f.write(f"<additional>{events}</additional>\n")
        subprocess.run(["sumo", "-n", "g.net.xml", "-a", "tls.add.xml", "--begin", "0", "--end", "300",
                        "--no-step-log"], cwd=d, env=env, check=True, capture_output=True)
        net = check_fcd.Net(os.path.join(d, "g.net.xml"))
        self.assertNotEqual(net.programs["B1"][1], 0.0)  # the offset case is really tested
        recorded = check_fcd.TlsStates(net, os.path.join(d, "tls.xml"))
        computed = check_fcd.TlsStates(net)
        compared = 0
        for tl in net.programs:
            n = len(net.programs[tl][3][0])
            for k in range(0, 3000):
                t = k * 0.1
                for i in range(n):
                    self.assertEqual(computed.state(tl, i, t), recorded.state(tl, i, t), f"{tl} link {i} t={t:.1f}")
                    compared += 1
        self.assertGreater(compared, 100000)


if __name__ == "__main__":
    unittest.main()
