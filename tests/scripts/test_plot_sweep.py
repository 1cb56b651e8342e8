#!/usr/bin/python3
"""Tests of scripts/plot_sweep.py: jobs.csv reading, aggregation numbers, errors and figures."""
import csv
import math
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import support  # noqa: E402

import plot_common  # noqa: E402
import plot_sweep  # noqa: E402

# jobs.csv columns in the sweep's order, with one other varied key (planner.particles).
HEADER = ("job,scenario,driver,density,seed,planner.particles,status,exit_code,outcome,"
          "goal_reached,sim_time_s,travel_time_s,distance_m,mean_speed_mps,collisions,"
          "min_clearance_m,max_abs_accel_mps2,rms_jerk_mps3,plan_ms_p50,plan_ms_p99,"
          "fallback_cycles,real_time_factor,wall_s,dir").split(",")


def job(n, scenario="suburban_main", driver="swarmdrive", density=300, seed=1, particles="60",
        status="ok", outcome="completed", goal="1", speed=10.0, collisions=0, p50=20.0,
        p99=40.0):
    row = {c: "" for c in HEADER}
    row.update({"job": f"j{n:03d}", "scenario": scenario, "driver": driver, "density": density,
                "seed": seed, "planner.particles": particles, "status": status,
                "dir": f"jobs/j{n:03d}"})
    if status == "ok":
        row.update({"exit_code": 0 if collisions == 0 else 1, "outcome": outcome,
                    "goal_reached": goal, "mean_speed_mps": speed, "collisions": collisions,
                    "sim_time_s": 60, "wall_s": 30})
        if driver == "swarmdrive" or p50 == 0.0:  # the sweep writes 0 for SUMO's driver
            row.update({"plan_ms_p50": p50, "plan_ms_p99": p99})
    elif status in ("failed", "crashed"):
        row["exit_code"] = 3
    return row


def known_jobs():
    """suburban_main, density 300: swarmdrive seeds 1-3 ok (speeds 10/12/14, seed 3 misses the
    goal), seed 4 failed, seed 5 pending; sumo seeds 1-2 ok (speeds 9/11, seed 2 with a
    collision). Density 600: one swarmdrive job ok. multilane: one ok job."""
    return [
        job(1, seed=1, speed=10.0, p50=20.0, p99=40.0),
        job(2, seed=2, speed=12.0, p50=30.0, p99=50.0, goal="true"),
        job(3, seed=3, speed=14.0, p50=25.0, p99=90.0, goal="0"),
        job(4, seed=4, status="failed"),
        job(5, seed=5, status="pending"),
        job(6, driver="sumo", seed=1, speed=9.0, particles="60", p50=0.0, p99=0.0),
        job(7, driver="sumo", seed=2, speed=11.0, particles="120", collisions=1),
        job(8, density=600, seed=1, speed=8.0, p50=33.0, p99=66.0),
        job(9, scenario="multilane", density=0, speed=20.0),
    ]


class Aggregate(support.TempDirMixin, unittest.TestCase):
    def load(self, rows, header=HEADER):
        path = os.path.join(self.tmp, "jobs.csv")
        support.write_csv(path, header, rows)
        return path, plot_sweep.load_jobs(path)

    def group(self, rows, scenario, driver, density):
        found = [r for r in rows if (r["scenario"], r["driver"], r["density"]) ==
                 (scenario, driver, density)]
        self.assertEqual(len(found), 1, (scenario, driver, density))
        return found[0]

    def test_variant_columns_are_those_between_seed_and_status(self):
        self.assertEqual(plot_sweep.variant_columns(HEADER), ["planner.particles"])
        self.assertEqual(plot_sweep.variant_columns(list(plot_sweep.REQUIRED)), [])

    def test_known_numbers(self):
        _, (variants, jobs) = self.load(known_jobs())
        self.assertEqual(variants, ["planner.particles"])
        rows = plot_sweep.aggregate(jobs, "goal")
        self.assertEqual(len(rows), 4)
        sd = self.group(rows, "suburban_main", "swarmdrive", 300.0)
        self.assertEqual((sd["jobs"], sd["ok"], sd["successes"]), (5, 3, 2))
        self.assertEqual(sd["statuses"], {"ok": 3, "failed": 1, "pending": 1})
        self.assertAlmostEqual(sd["success_rate"], 2 / 3)
        self.assertAlmostEqual(sd["mean_speed_mps_mean"], 12.0)
        self.assertEqual((sd["mean_speed_mps_min"], sd["mean_speed_mps_max"]), (10.0, 14.0))
        self.assertAlmostEqual(sd["plan_ms_p50_mean"], 25.0)
        self.assertEqual((sd["plan_ms_p50_min"], sd["plan_ms_p50_max"]), (20.0, 30.0))
        self.assertAlmostEqual(sd["plan_ms_p99_mean"], 60.0)
        self.assertEqual(sd["variant"], (("planner.particles", "60"),))
        # SUMO's driver: planner.* does not split it, a collision is no success, no plan times
        base = self.group(rows, "suburban_main", "sumo", 300.0)
        self.assertEqual((base["ok"], base["successes"]), (2, 1))
        self.assertAlmostEqual(base["mean_speed_mps_mean"], 10.0)
        self.assertEqual(base["plan_ms_p50_n"], 0)
        self.assertTrue(math.isnan(base["plan_ms_p50_mean"]))
        self.assertEqual(self.group(rows, "suburban_main", "swarmdrive", 600.0)["ok"], 1)
        # swarmdrive lines come before the baseline within a scenario
        self.assertEqual([(r["scenario"], r["driver"], r["density"]) for r in rows],
                         [("multilane", "swarmdrive", 0.0),
                          ("suburban_main", "swarmdrive", 300.0),
                          ("suburban_main", "swarmdrive", 600.0),
                          ("suburban_main", "sumo", 300.0)])

    def test_safe_criterion_does_not_need_the_goal(self):
        _, (_, jobs) = self.load(known_jobs())
        sd = self.group(plot_sweep.aggregate(jobs, "safe"), "suburban_main", "swarmdrive", 300.0)
        self.assertEqual(sd["successes"], 3)

    def test_success_needs_no_collision_and_the_goal_or_a_completed_run(self):
        _, (_, jobs) = self.load([
            job(1, goal="1", collisions=0, outcome="left_driving_area"),
            job(2, seed=2, goal="1", collisions=2),
            job(3, seed=3, goal="0", collisions=0, outcome="completed"),
            job(4, seed=4, goal="1", collisions=0, outcome="completed")])
        self.assertEqual(plot_sweep.aggregate(jobs, "goal")[0]["successes"], 3 - 1)  # 1 and 4
        self.assertEqual(plot_sweep.aggregate(jobs, "safe")[0]["successes"], 2)  # 3 and 4
        self.assertEqual([plot_sweep.is_success(j, "goal") for j in jobs],
                         [True, False, False, True])
        self.assertEqual([plot_sweep.is_success(j, "safe") for j in jobs],
                         [False, False, True, True])

    def test_other_varied_values_are_separate_lines(self):
        rows = [job(1, particles="30", speed=5.0), job(2, particles="60", speed=7.0)]
        _, (_, jobs) = self.load(rows)
        agg = plot_sweep.aggregate(jobs)
        self.assertEqual([(r["variant"], r["mean_speed_mps_mean"]) for r in agg],
                         [((("planner.particles", "30"),), 5.0),
                          ((("planner.particles", "60"),), 7.0)])

    def test_sumo_jobs_differing_only_in_planner_keys_count_once(self):
        rows = [job(1, driver="sumo", particles="30", speed=9.0, status="failed"),
                job(2, driver="sumo", particles="30", speed=9.0),
                job(3, driver="sumo", particles="60", speed=9.0),
                job(4, driver="sumo", particles="60", seed=2, speed=11.0),
                job(5, driver="swarmdrive", particles="30", speed=12.0),
                job(6, driver="swarmdrive", particles="60", speed=13.0)]
        _, (_, jobs) = self.load(rows)
        agg = plot_sweep.aggregate(jobs)
        self.assertEqual(len(agg), 3)  # two swarmdrive lines, one baseline line
        base = [r for r in agg if r["driver"] == "sumo"][0]
        self.assertEqual(base["variant"], ())
        self.assertEqual((base["jobs"], base["ok"]), (2, 2))  # seeds 1 and 2
        self.assertAlmostEqual(base["mean_speed_mps_mean"], 10.0)

    def test_no_ok_job_gives_nan_rate(self):
        _, (_, jobs) = self.load([job(1, status="timeout"), job(2, seed=2, status="crashed")])
        (row,) = plot_sweep.aggregate(jobs)
        self.assertEqual((row["jobs"], row["ok"]), (2, 0))
        self.assertTrue(math.isnan(row["success_rate"]))

    def test_missing_column_names_file_and_column(self):
        header = [c for c in HEADER if c != "plan_ms_p50"]
        rows = [job(1)]
        del rows[0]["plan_ms_p50"]
        path = os.path.join(self.tmp, "jobs.csv")
        support.write_csv(path, header, rows)
        with self.assertRaises(plot_common.InputError) as e:
            plot_sweep.load_jobs(path)
        self.assertEqual(str(e.exception), f"{path}: missing column 'plan_ms_p50'")

    def test_bad_values_name_line_and_column(self):
        cases = [({"status": "done"}, "line 2, column status: expected one of ok|failed|crashed|"
                  "timeout|interrupted|pending, got 'done'"),
                 ({"density": "high"}, "line 2, column density: expected a number, got 'high'"),
                 ({"goal_reached": "maybe"},
                  "line 2, column goal_reached: expected true or false, got 'maybe'"),
                 ({"mean_speed_mps": "1,5"}, None)]  # quoted comma: a malformed number
        for change, message in cases:
            row = job(1)
            row.update(change)
            path = os.path.join(self.tmp, "jobs.csv")
            support.write_csv(path, HEADER, [row])
            with self.assertRaises(plot_common.InputError) as e:
                plot_sweep.load_jobs(path)
            if message:
                self.assertEqual(str(e.exception), f"{path}: {message}")
            else:
                self.assertIn("column mean_speed_mps: expected a number", str(e.exception))

    def test_values_of_failed_jobs_are_not_read(self):
        row = job(1, status="failed")
        row["mean_speed_mps"] = "garbage"
        _, (_, jobs) = self.load([row])
        self.assertEqual(plot_sweep.aggregate(jobs)[0]["ok"], 0)

    def test_aggregate_csv(self):
        _, (variants, jobs) = self.load(known_jobs())
        path = plot_sweep.write_aggregate_csv(plot_sweep.aggregate(jobs), variants,
                                              os.path.join(self.tmp, "out", "agg.csv"))
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
        sd = [r for r in rows if r["scenario"] == "suburban_main" and r["driver"] == "swarmdrive"
              and r["density"] == "300"][0]
        self.assertEqual(sd["planner.particles"], "60")
        self.assertEqual((sd["jobs"], sd["ok"], sd["successes"]), ("5", "3", "2"))
        self.assertEqual(sd["success_rate"], "0.666667")
        self.assertEqual(sd["mean_speed_mps_mean"], "12")
        base = [r for r in rows if r["driver"] == "sumo"][0]
        self.assertEqual(base["planner.particles"], "")
        self.assertEqual(base["plan_ms_p50_mean"], "")


class Cli(support.TempDirMixin, unittest.TestCase):
    def test_writes_a_figure_per_scenario(self):
        support.write_csv(os.path.join(self.tmp, "jobs.csv"), HEADER, known_jobs())
        r = support.run_script("plot_sweep.py", self.tmp)
        self.assertEqual(r.returncode, 0, r.stderr)
        plots = os.path.join(self.tmp, "plots")
        self.assertEqual(sorted(os.listdir(plots)),
                         ["sweep_aggregate.csv", "sweep_multilane.png", "sweep_suburban_main.png"])
        for name in ("sweep_multilane.png", "sweep_suburban_main.png"):
            w, h = self.assertPng(os.path.join(plots, name), min_width=1200, min_height=400)
            self.assertGreater(w, 2 * h)

    def test_out_and_safe(self):
        support.write_csv(os.path.join(self.tmp, "jobs.csv"), HEADER, known_jobs())
        out = os.path.join(self.tmp, "figs")
        r = support.run_script("plot_sweep.py", self.tmp, "--out", out, "--success", "safe")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("sweep_suburban_main.png", os.listdir(out))

    def test_missing_jobs_csv_exits_2(self):
        r = support.run_script("plot_sweep.py", self.tmp)
        self.assertEqual(r.returncode, 2)
        self.assertEqual(r.stderr, f"plot_sweep.py: error: {os.path.join(self.tmp, 'jobs.csv')}: "
                         "no such file\n")

    def test_missing_column_exits_2(self):
        header = [c for c in HEADER if c != "status"]
        rows = [job(1)]
        del rows[0]["status"]
        support.write_csv(os.path.join(self.tmp, "jobs.csv"), header, rows)
        r = support.run_script("plot_sweep.py", self.tmp)
        self.assertEqual(r.returncode, 2)
        self.assertEqual(r.stderr, f"plot_sweep.py: error: {os.path.join(self.tmp, 'jobs.csv')}: "
                         "missing column 'status'\n")

    def test_no_rows_exits_2(self):
        support.write_csv(os.path.join(self.tmp, "jobs.csv"), HEADER, [])
        r = support.run_script("plot_sweep.py", self.tmp)
        self.assertEqual(r.returncode, 2)
        self.assertIn("no job rows", r.stderr)


if __name__ == "__main__":
    unittest.main()
