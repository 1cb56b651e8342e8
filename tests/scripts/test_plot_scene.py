#!/usr/bin/python3
"""Tests of scripts/plot_scene.py: reading a cycle dump, geometry helpers, errors and the PNG."""
import math
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import support  # noqa: E402

import plot_common  # noqa: E402
import plot_scene  # noqa: E402


class LoadDump(support.TempDirMixin, unittest.TestCase):
    def load(self, data):
        path = os.path.join(self.tmp, "cycle_000040.json")
        support.write_json(path, data)
        return path, plot_scene.load_dump(path)

    def test_reads_the_fields(self):
        _, d = self.load(support.make_dump(40, stop_line={"s_m": 50.0, "reason": "red"}))
        self.assertEqual(d["cycle"], 40)
        self.assertEqual(d["time_s"], 2.0)
        self.assertEqual(d["ego_pose"], (0.0, 0.0, 0.0))
        self.assertEqual(len(d["obstacles"]), 2)
        self.assertTrue(d["obstacles"][1]["static"])
        self.assertEqual(len(d["obstacles"][0]["predicted"]), 26)
        self.assertEqual(len(d["initial_swarm"]), 6)
        self.assertEqual(len(d["trajectory"]), 25)
        self.assertEqual(d["stop_line"], {"s_m": 50.0, "reason": "red"})
        self.assertEqual((d["ego_length"], d["ego_width"], d["ego_rear"]), (4.5, 1.8, 1.0))

    def test_optional_keys_take_the_snapshot_defaults(self):
        data = support.make_dump()
        del data["snapshot"]["ego"]["shape"]
        del data["snapshot"]["mode"]
        del data["snapshot"]["obstacles"]
        _, d = self.load(data)
        self.assertEqual((d["ego_length"], d["ego_width"], d["ego_rear"]), (4.5, 1.8, 1.0))
        self.assertIsNone(d["stop_line"])
        self.assertEqual(d["obstacles"], [])

    def test_null_poses_are_dropped(self):
        data = support.make_dump()
        data["plan"]["final_swarm"][0][3] = [None, 0.0, 0.0]
        _, d = self.load(data)
        self.assertEqual(len(d["final_swarm"][0]), 24)

    def test_errors_name_the_file_and_the_json_pointer(self):
        cases = [
            (lambda j: j["snapshot"]["ego"].pop("pose"), "/snapshot/ego/pose: missing key"),
            (lambda j: j["snapshot"]["area"]["rings"][0].pop(), None),  # 3 points still valid
            (lambda j: j["snapshot"]["obstacles"][1].__setitem__("predicted", [[1, 2]]),
             "/snapshot/obstacles/1/predicted/0: expected [x, y, yaw] of 3 numbers"),
            (lambda j: j["plan"]["trajectory"].__setitem__("poses", {}),
             "/plan/trajectory/poses: expected an array"),
            (lambda j: j["snapshot"]["ego"].__setitem__("speed_mps", "fast"),
             "/snapshot/ego/speed_mps: expected a number, got \"fast\""),
            (lambda j: j["snapshot"]["area"].__setitem__("rings", [[[0, 0], [1, 0]]]),
             "/snapshot/area/rings/0: needs >= 3 points, got 2"),
            (lambda j: j.pop("plan"), "/plan: missing key"),
        ]
        for mutate, message in cases:
            data = support.make_dump()
            mutate(data)
            path = os.path.join(self.tmp, "cycle_000040.json")
            support.write_json(path, data)
            if message is None:
                plot_scene.load_dump(path)
                continue
            with self.assertRaises(plot_common.InputError) as e:
                plot_scene.load_dump(path)
            self.assertEqual(str(e.exception), f"{path}: {message}")

    def test_malformed_json(self):
        path = os.path.join(self.tmp, "bad.json")
        with open(path, "w") as f:
            f.write("{\"cycle\": 1,\n")
        with self.assertRaisesRegex(plot_common.InputError, r"bad.json: malformed JSON \(line 2"):
            plot_scene.load_dump(path)


class Geometry(unittest.TestCase):
    def test_transform_rotates_and_translates(self):
        pts = plot_scene.transform([(1.0, 0.0), (0.0, 2.0)], (10.0, 5.0, math.pi / 2))
        self.assertAlmostEqual(pts[0][0], 10.0)
        self.assertAlmostEqual(pts[0][1], 6.0)
        self.assertAlmostEqual(pts[1][0], 8.0)
        self.assertAlmostEqual(pts[1][1], 5.0)

    @staticmethod
    def filled(path, points):
        """Renders the path in black with Agg (as the figures do) and reads the pixel at each
        point of the 10 m x 10 m view: True where it is filled."""
        import matplotlib.pyplot as plt
        from matplotlib.patches import PathPatch
        fig = plt.figure(figsize=(1, 1), dpi=100)
        ax = fig.add_axes([0, 0, 1, 1])
        ax.set_xlim(0, 10)
        ax.set_ylim(0, 10)
        ax.axis("off")
        ax.add_patch(PathPatch(path, facecolor="black", edgecolor="none"))
        fig.canvas.draw()
        import numpy
        rgba = numpy.asarray(fig.canvas.buffer_rgba())
        plt.close(fig)
        return [rgba[99 - int(y * 10)][int(x * 10)][0] < 128 for x, y in points]

    def test_area_path_fills_even_odd_whatever_the_ring_orientation(self):
        outer = [(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)]  # ccw
        hole = [(3.0, 3.0), (7.0, 3.0), (7.0, 7.0), (3.0, 7.0)]  # ccw as well: must be a hole
        island = [(4.0, 4.0), (6.0, 4.0), (6.0, 6.0), (4.0, 6.0)]  # inside the hole: filled
        probes = [(1.0, 1.0), (3.5, 3.5), (5.0, 5.0)]
        self.assertEqual(self.filled(plot_scene.area_path([outer, hole, island]), probes),
                         [True, False, True])
        self.assertEqual(self.filled(plot_scene.area_path([outer[::-1], hole, island[::-1]]),
                                     probes), [True, False, True])
        self.assertEqual(self.filled(plot_scene.area_path([outer]), probes), [True, True, True])

    def test_point_at_arc_length(self):
        line = [(0.0, 0.0), (10.0, 0.0), (10.0, 10.0)]
        (p, t) = plot_scene.point_at_arc_length(line, 15.0)
        self.assertAlmostEqual(p[0], 10.0)
        self.assertAlmostEqual(p[1], 5.0)
        self.assertAlmostEqual(t[1], 1.0)
        (p, _) = plot_scene.point_at_arc_length(line, 99.0)  # clamped to the end
        self.assertEqual(p, (10.0, 10.0))

    def test_view_box_covers_the_swarms_with_a_margin_and_a_minimum_aspect(self):
        dump = {"ego_pose": (0.0, 0.0, 0.0), "trajectory": [(0.0, 0.0, 0.0), (150.0, 0.0, 0.0)],
                "initial_swarm": [[(70.0, 8.0, 0.0)]], "final_swarm": [[(60.0, -5.0, 0.0)]]}
        x0, x1, y0, y1 = plot_scene.view_box(dump)
        self.assertAlmostEqual(x0, -plot_scene.MARGIN_M)
        self.assertAlmostEqual(x1, 150.0 + plot_scene.MARGIN_M)
        # 13 m + margins is less than a third of the length: widened about the middle
        self.assertAlmostEqual((y1 - y0) / (x1 - x0), plot_scene.MIN_ASPECT)
        self.assertAlmostEqual(0.5 * (y0 + y1), 1.5)
        # a short view is widened to MIN_VIEW_M
        small = {"ego_pose": (5.0, 5.0, 0.0), "trajectory": [], "initial_swarm": [],
                 "final_swarm": []}
        x0, x1, y0, y1 = plot_scene.view_box(small)
        self.assertAlmostEqual(x1 - x0, plot_scene.MIN_VIEW_M)
        self.assertAlmostEqual(y1 - y0, plot_scene.MIN_VIEW_M)
        self.assertEqual(plot_scene.view_box(dump, extent=20.0), (-20.0, 20.0, -20.0, 20.0))


class Cli(support.TempDirMixin, unittest.TestCase):
    def test_renders_a_png_next_to_the_dump(self):
        path = os.path.join(self.tmp, "cycle_000040.json")
        support.write_json(path, support.make_dump(stop_line={"s_m": 60.0, "reason": "red"}))
        r = support.run_script("plot_scene.py", path)
        self.assertEqual(r.returncode, 0, r.stderr)
        png = os.path.join(self.tmp, "cycle_000040.png")
        self.assertEqual(r.stdout.strip(), png)
        w, h = self.assertPng(png, min_width=1000, min_height=300)
        self.assertGreater(w, h)  # a long straight road: a wide picture

    def test_out_and_extent(self):
        path = os.path.join(self.tmp, "d.json")
        support.write_json(path, support.make_dump())
        png = os.path.join(self.tmp, "sub", "scene.png")
        r = support.run_script("plot_scene.py", path, "--out", png, "--extent", "25")
        self.assertEqual(r.returncode, 0, r.stderr)
        w, h = self.assertPng(png, min_width=1000, min_height=800)  # square view
        self.assertGreater(h, 0.8 * w)

    def test_missing_file_exits_2(self):
        path = os.path.join(self.tmp, "none.json")
        r = support.run_script("plot_scene.py", path)
        self.assertEqual(r.returncode, 2)
        self.assertEqual(r.stderr, f"plot_scene.py: error: {path}: no such file\n")

    def test_malformed_dump_exits_2_naming_the_key(self):
        data = support.make_dump()
        del data["snapshot"]["area"]["reference"]
        path = os.path.join(self.tmp, "d.json")
        support.write_json(path, data)
        r = support.run_script("plot_scene.py", path)
        self.assertEqual(r.returncode, 2)
        self.assertEqual(r.stderr, f"plot_scene.py: error: {path}: /snapshot/area/reference: "
                         "missing key\n")
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "d.png")))

    def test_bad_extent_exits_2(self):
        path = os.path.join(self.tmp, "d.json")
        support.write_json(path, support.make_dump())
        r = support.run_script("plot_scene.py", path, "--extent", "-3")
        self.assertEqual(r.returncode, 2)
        self.assertIn("--extent: expected a number > 0", r.stderr)


if __name__ == "__main__":
    unittest.main()
