#!/usr/bin/python3
"""plot_run.py on real run folders: a short `swarmdrive run` with cycle dumps (and one with
SUMO's driver) in a temporary folder, then the figures.

Usage: tests/scripts/test_plot_real_run.py --swarmdrive PATH/TO/swarmdrive [unittest args]
(ctest passes the built executable; SWARMDRIVE_BINARY works too).
"""
import csv
import json
import os
import subprocess
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import support  # noqa: E402

import plot_run  # noqa: E402
import plot_scene  # noqa: E402

SWARMDRIVE = os.environ.get("SWARMDRIVE_BINARY", "")
if len(sys.argv) >= 3 and sys.argv[1] == "--swarmdrive":  # before the skip decorator reads it
    SWARMDRIVE = sys.argv[2]
    del sys.argv[1:3]
SCENARIO = os.path.join(support.ROOT, "scenarios", "suburban_main.ini")


# 2 s of simulated time do not reach the scenario's goal: `run` says so (docs/cli.md exit codes).
GOAL_NOT_REACHED = 5


def swarmdrive_run(out, *extra):
    env = dict(os.environ, SUMO_HOME=os.environ.get("SUMO_HOME", "/usr/share/sumo"))
    return subprocess.run([SWARMDRIVE, "run", SCENARIO, "--out", out, "--duration", "2"] +
                          list(extra), capture_output=True, text=True, timeout=600, env=env)


@unittest.skipUnless(SWARMDRIVE, "needs --swarmdrive PATH or SWARMDRIVE_BINARY")
class RealRun(support.TempDirMixin, unittest.TestCase):
    def test_planner_run_with_dumps(self):
        out = os.path.join(self.tmp, "run")
        r = swarmdrive_run(out, "--snapshot-every", "15")
        self.assertEqual(r.returncode, GOAL_NOT_REACHED, r.stderr)
        dumps = sorted(os.listdir(os.path.join(out, "snapshots")))
        self.assertGreaterEqual(len(dumps), 2)

        # The data the figures are made of matches cycles.csv and the dump.
        cycles = plot_run.load_cycles(os.path.join(out, "cycles.csv"))
        with open(os.path.join(out, "cycles.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(cycles["time"]), len(rows))
        self.assertEqual(len(cycles["plan"]["time"]), len(rows))  # every cycle planned
        for i in (0, len(rows) - 1):
            costs = [cycles["plan"]["costs"][t][i] for t in plot_run.COST_TERMS]
            self.assertAlmostEqual(sum(costs), cycles["plan"]["total"][i], places=9)
        share = plot_run.normalise_costs(cycles["plan"]["costs"], "share")
        self.assertAlmostEqual(sum(share[t][0] for t in share), 1.0)
        d = plot_scene.load_dump(os.path.join(out, "snapshots", dumps[0]))
        with open(os.path.join(out, "snapshots", dumps[0])) as f:
            raw = json.load(f)
        self.assertEqual(len(d["initial_swarm"]), len(raw["plan"]["initial_swarm"]))
        self.assertGreater(len(d["initial_swarm"]), 0)
        self.assertGreater(len(d["obstacles"]), 0)

        r = support.run_script("plot_run.py", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        plots = os.path.join(out, "plots")
        scenes = sorted(n for n in os.listdir(plots) if n.startswith("scene_"))
        self.assertEqual(scenes, [n.replace("cycle_", "scene_").replace(".json", ".png")
                                  for n in dumps])
        for name in ["cost_terms.png", "valid_particles.png", "motion.png"] + scenes:
            self.assertPng(os.path.join(plots, name))

    def test_baseline_run_gives_the_motion_figure(self):
        out = os.path.join(self.tmp, "sumo")
        r = swarmdrive_run(out, "--driver", "sumo")
        self.assertEqual(r.returncode, GOAL_NOT_REACHED, r.stderr)
        r = support.run_script("plot_run.py", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(os.listdir(os.path.join(out, "plots")), ["motion.png"])
        self.assertPng(os.path.join(out, "plots", "motion.png"))


@unittest.skipUnless(SWARMDRIVE, "needs --swarmdrive PATH or SWARMDRIVE_BINARY")
class RealSweep(support.TempDirMixin, unittest.TestCase):
    def test_sweep_help(self):
        # A given binary whose sweep command fails is a failure, not a reason to skip.
        r = subprocess.run([SWARMDRIVE, "sweep", "--help"], capture_output=True, text=True,
                           timeout=60)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("sweep options", r.stdout)

    def test_tiny_sweep(self):
        sweep_ini = os.path.join(self.tmp, "tiny.ini")
        with open(sweep_ini, "w") as f:
            f.write(f"[sweep]\nscenarios = {SCENARIO}\ndensity = 300\nseed = 1..2\n"
                    "driver = swarmdrive, sumo\n\n[sim]\nduration = 2\n")
        out = os.path.join(self.tmp, "sweep")
        env = dict(os.environ, SUMO_HOME=os.environ.get("SUMO_HOME", "/usr/share/sumo"))
        r = subprocess.run([SWARMDRIVE, "sweep", sweep_ini, "--jobs", "2", "--out", out],
                           capture_output=True, text=True, timeout=600, env=env)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        r = support.run_script("plot_sweep.py", out, "--success", "safe")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertPng(os.path.join(out, "plots", "sweep_suburban_main.png"))

        with open(os.path.join(out, "jobs.csv"), newline="") as f:
            jobs = list(csv.DictReader(f))
        with open(os.path.join(out, "plots", "sweep_aggregate.csv"), newline="") as f:
            agg = {row["driver"]: row for row in csv.DictReader(f)}
        self.assertEqual(sorted(agg), ["sumo", "swarmdrive"])
        for driver, row in agg.items():
            mine = [j for j in jobs if j["driver"] == driver and j["status"] == "ok"]
            self.assertEqual(int(row["ok"]), len(mine))
            self.assertEqual(int(row["ok"]), 2)
            speeds = [float(j["mean_speed_mps"]) for j in mine]
            self.assertAlmostEqual(float(row["mean_speed_mps_mean"]), sum(speeds) / 2, places=4)
            self.assertAlmostEqual(float(row["mean_speed_mps_min"]), min(speeds), places=4)
        self.assertEqual(agg["sumo"]["plan_ms_p50_n"], "0")
        self.assertEqual(agg["swarmdrive"]["plan_ms_p50_n"], "2")


if __name__ == "__main__":
    unittest.main()
