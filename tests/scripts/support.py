"""Shared helpers of the plot script tests (tests/scripts/test_*.py)."""
import csv
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPTS = os.path.join(ROOT, "scripts")
sys.path.insert(0, SCRIPTS)

import plot_common  # noqa: E402,F401  (also selects the Agg backend)
import matplotlib.image  # noqa: E402

PYTHON = "/usr/bin/python3"

# cycles.csv header as written by sim::Recorder (docs/outputs.md).
CYCLES_HEADER = ("time_s,x_m,y_m,yaw_rad,speed_mps,accel_mps2,jerk_mps3,yaw_rate_radps,"
                 "cost_velocity,cost_acceleration,cost_jolt,cost_driving_area,cost_orientation,"
                 "cost_yaw_rate,cost_halting,cost_obstacle,cost_lateral_bias,total_cost,"
                 "valid_initial,valid_final,iterations,plan_ms,min_clearance_m,fallback,"
                 "stop_line,obstacles").split(",")


def cycles_row(t, speed=10.0, accel=0.5, jerk=0.1, costs=None, valid=(50, 55), fallback=0):
    """One cycles.csv row as a dict; costs=None gives a row without a plan (empty plan columns)."""
    row = {c: "" for c in CYCLES_HEADER}
    row.update({"time_s": t, "x_m": 10.0 * t, "y_m": 0, "yaw_rad": 0, "speed_mps": speed,
                "accel_mps2": accel, "jerk_mps3": jerk, "yaw_rate_radps": 0,
                "min_clearance_m": 3.0, "obstacles": 2})
    if costs is not None:
        for name, v in zip(plot_common.COST_TERMS, costs):
            row[f"cost_{name}"] = v
        row.update({"total_cost": sum(costs), "valid_initial": valid[0],
                    "valid_final": valid[1], "iterations": 50, "plan_ms": 20.0,
                    "fallback": fallback})
    return row


def write_csv(path, header, rows):
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=header)
        w.writeheader()
        for r in rows:
            w.writerow(r)


def box(length=4.5, width=1.8):
    return [[-length / 2, -width / 2], [length / 2, -width / 2], [length / 2, width / 2],
            [-length / 2, width / 2]]


def make_dump(cycle=40, stop_line=None, n_particles=6, steps=25):
    """A small cycle dump (docs/snapshot.md + plan_json.cpp): straight road along +x, ego at the
    origin at 10 m/s, one moving and one static obstacle, swarms fanning out."""
    def particle(k, spread):
        return [[3.0 * i, spread * k * (0.01 * i * i), 0.0] for i in range(steps)]
    initial = [particle(k - n_particles / 2, 1.0) for k in range(n_particles)]
    final = [particle(k - n_particles / 2, 0.2) for k in range(n_particles)]
    return {
        "cycle": cycle,
        "snapshot": {
            "schema": "swarmdrive.snapshot/1",
            "time_s": 2.0,
            "ego": {"pose": [0.0, 0.0, 0.0], "speed_mps": 10.0,
                    "past_poses": [[-6.0, 0.0, 0.0], [-3.0, 0.0, 0.0]],
                    "shape": {"length_m": 4.5, "width_m": 1.8, "rear_overhang_m": 1.0,
                              "wheelbase_m": 2.7},
                    "limits": {"max_accel_mps2": 2.0, "max_decel_mps2": 4.0,
                               "max_jerk_mps3": 4.0}},
            "obstacles": [
                {"id": "car", "shape": box(), "static": False, "prediction_dt_s": 0.3,
                 "predicted": [[30.0 + 3.0 * k, 3.5, 0.0] for k in range(26)],
                 "speed_mps": 10.0},
                {"id": "parked", "shape": box(), "static": True,
                 "predicted": [[40.0, -2.6, 0.0]]},
            ],
            "area": {"rings": [[[-10.0, -1.75], [120.0, -1.75], [120.0, 5.25], [-10.0, 5.25]]],
                     "reference": [[-10.0, 0.0], [120.0, 0.0]]},
            "mode": {"desired_speed_mps": 13.9, "speed_limit_mps": 13.9,
                     "stop_line": stop_line, "lateral_bias_m": 0.0},
        },
        "plan": {
            "status": "optimised", "valid_initial": 5, "valid_final": 6, "total_cost": 1.5,
            "trajectory": {"dt_s": 0.3, "poses": [[3.0 * i, 0.0, 0.0] for i in range(steps)]},
            "initial_swarm": initial,
            "final_swarm": final,
        },
    }


def write_json(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", encoding="utf-8") as f:
        json.dump(data, f)


def run_script(name, *args):
    """Runs scripts/<name> with /usr/bin/python3; returns the CompletedProcess (text)."""
    return subprocess.run([PYTHON, os.path.join(SCRIPTS, name)] + [str(a) for a in args],
                          capture_output=True, text=True, timeout=300)


class TempDirMixin:
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="swarmdrive-plots-")
        self.tmp = self._tmp.name

    def tearDown(self):
        self._tmp.cleanup()

    def assertPng(self, path, min_width=400, min_height=200):
        """The file is a PNG of at least the given size with more than one colour in it."""
        self.assertTrue(os.path.isfile(path), f"{path} not written")
        self.assertGreater(os.path.getsize(path), 5000, f"{path} is suspiciously small")
        w, h = plot_common.check_png(path)
        self.assertGreaterEqual(w, min_width, path)
        self.assertGreaterEqual(h, min_height, path)
        img = matplotlib.image.imread(path)
        self.assertEqual(img.shape[:2], (h, w))
        self.assertGreater(float(img[..., :3].std()), 0.02, f"{path} looks blank")
        return w, h
