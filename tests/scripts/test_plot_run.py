#!/usr/bin/python3
"""Tests of scripts/plot_run.py: cycles.csv handling, cost normalisation, errors and figures."""
import math
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import support  # noqa: E402
from support import CYCLES_HEADER, cycles_row, write_csv  # noqa: E402

import plot_common  # noqa: E402
import plot_run  # noqa: E402

COSTS_A = [1.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 5.0, 2.0]  # total 10
COSTS_B = [4.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 2.0, 0.0]  # total 8


class NormaliseCosts(unittest.TestCase):
    def costs(self, *rows):
        return {t: [r[k] for r in rows] for k, t in enumerate(plot_common.COST_TERMS)}

    def test_share_is_the_fraction_of_the_cycle_total(self):
        n = plot_run.normalise_costs(self.costs(COSTS_A, COSTS_B), "share")
        self.assertAlmostEqual(n["velocity"][0], 0.1)
        self.assertAlmostEqual(n["obstacle"][0], 0.5)
        self.assertAlmostEqual(n["velocity"][1], 0.5)
        self.assertAlmostEqual(n["acceleration"][1], 0.125)
        for i in range(2):
            self.assertAlmostEqual(sum(n[t][i] for t in n), 1.0)

    def test_share_of_a_non_finite_or_zero_cycle_is_a_gap(self):
        inf_row = [math.inf] + [0.0] * 8
        n = plot_run.normalise_costs(self.costs(COSTS_A, inf_row, [0.0] * 9), "share")
        self.assertAlmostEqual(n["obstacle"][0], 0.5)
        self.assertTrue(all(math.isnan(n[t][1]) for t in n))
        self.assertTrue(all(math.isnan(n[t][2]) for t in n))

    def test_max_divides_each_term_by_its_run_maximum(self):
        n = plot_run.normalise_costs(self.costs(COSTS_A, COSTS_B), "max")
        self.assertEqual(n["velocity"], [0.25, 1.0])
        self.assertEqual(n["obstacle"], [1.0, 0.4])
        self.assertEqual(n["lateral_bias"], [1.0, 0.0])
        self.assertEqual(n["halting"], [0.0, 0.0])  # zero over the run stays zero

    def test_max_ignores_non_finite_values(self):
        row = list(COSTS_B)
        row[0] = math.inf
        n = plot_run.normalise_costs(self.costs(COSTS_A, row), "max")
        self.assertEqual(n["velocity"][0], 1.0)
        self.assertTrue(math.isnan(n["velocity"][1]))


class LoadCycles(support.TempDirMixin, unittest.TestCase):
    def test_rows_without_a_plan_are_left_out_of_the_plan_series(self):
        path = os.path.join(self.tmp, "cycles.csv")
        write_csv(path, CYCLES_HEADER, [cycles_row(0.05, costs=COSTS_A, valid=(40, 45)),
                                        cycles_row(0.1, speed=9.0),
                                        cycles_row(0.15, costs=COSTS_B, valid=(30, 20),
                                                   fallback=1)])
        c = plot_run.load_cycles(path)
        self.assertEqual(c["time"], [0.05, 0.1, 0.15])
        self.assertEqual(c["speed"], [10.0, 9.0, 10.0])
        self.assertEqual(c["plan"]["time"], [0.05, 0.15])
        self.assertEqual(c["plan"]["valid_initial"], [40.0, 30.0])
        self.assertEqual(c["plan"]["valid_final"], [45.0, 20.0])
        self.assertEqual(c["plan"]["costs"]["obstacle"], [5.0, 2.0])
        self.assertEqual(c["plan"]["total"], [10.0, 8.0])
        self.assertEqual(c["plan"]["fallback"], [False, True])

    def test_inf_total_is_read(self):
        path = os.path.join(self.tmp, "cycles.csv")
        row = cycles_row(0.05, costs=COSTS_A)
        row["total_cost"] = "inf"
        write_csv(path, CYCLES_HEADER, [row])
        self.assertEqual(plot_run.load_cycles(path)["plan"]["total"], [math.inf])

    def test_missing_column_names_file_and_column(self):
        path = os.path.join(self.tmp, "cycles.csv")
        header = [c for c in CYCLES_HEADER if c != "cost_jolt"]
        row = cycles_row(0.05, costs=COSTS_A)
        del row["cost_jolt"]
        write_csv(path, header, [row])
        with self.assertRaises(plot_common.InputError) as e:
            plot_run.load_cycles(path)
        self.assertEqual(str(e.exception), f"{path}: missing column 'cost_jolt'")

    def test_malformed_number_names_line_and_column(self):
        path = os.path.join(self.tmp, "cycles.csv")
        rows = [cycles_row(0.05, costs=COSTS_A), cycles_row(0.1, costs=COSTS_A)]
        rows[1]["speed_mps"] = "fast"
        write_csv(path, CYCLES_HEADER, rows)
        with self.assertRaises(plot_common.InputError) as e:
            plot_run.load_cycles(path)
        self.assertEqual(str(e.exception),
                         f"{path}: line 3, column speed_mps: expected a number, got 'fast'")

    def test_half_empty_plan_columns_are_malformed(self):
        path = os.path.join(self.tmp, "cycles.csv")
        row = cycles_row(0.05, costs=COSTS_A)
        row["total_cost"] = ""
        write_csv(path, CYCLES_HEADER, [row])
        with self.assertRaisesRegex(plot_common.InputError, r"line 2, column total_cost: empty"):
            plot_run.load_cycles(path)


class Cli(support.TempDirMixin, unittest.TestCase):
    def write_run(self, rows, dumps=()):
        run = os.path.join(self.tmp, "run")
        os.makedirs(run)
        write_csv(os.path.join(run, "cycles.csv"), CYCLES_HEADER, rows)
        support.write_json(os.path.join(run, "summary.json"),
                           {"scenario": "synthetic", "driver": "swarmdrive", "seed": 1,
                            "outcome": "completed"})
        for d in dumps:
            support.write_json(os.path.join(run, "snapshots", f"cycle_{d['cycle']:06d}.json"), d)
        return run

    def plan_rows(self, n=40):
        return [cycles_row(0.05 * (i + 1), speed=8 + 0.05 * i, accel=math.sin(0.2 * i),
                           jerk=math.cos(0.2 * i), costs=COSTS_A if i % 2 else COSTS_B,
                           valid=(50 - i % 7, 55 - i % 5), fallback=int(i % 13 == 5))
                if i % 10 != 3 else
                cycles_row(0.05 * (i + 1)) for i in range(n)]

    def test_writes_every_figure_and_a_scene_per_dump(self):
        run = self.write_run(self.plan_rows(),
                             [support.make_dump(0), support.make_dump(20)])
        r = support.run_script("plot_run.py", run)
        self.assertEqual(r.returncode, 0, r.stderr)
        plots = os.path.join(run, "plots")
        self.assertEqual(sorted(os.listdir(plots)),
                         ["cost_terms.png", "motion.png", "scene_000000.png", "scene_000020.png",
                          "valid_particles.png"])
        for name in os.listdir(plots):
            self.assertPng(os.path.join(plots, name))
        self.assertIn(os.path.join(plots, "cost_terms.png"), r.stdout)

    def test_out_folder_and_max_normalisation(self):
        run = self.write_run(self.plan_rows())
        out = os.path.join(self.tmp, "figs")
        r = support.run_script("plot_run.py", run, "--out", out, "--cost-norm", "max")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(sorted(os.listdir(out)),
                         ["cost_terms.png", "motion.png", "valid_particles.png"])
        self.assertFalse(os.path.exists(os.path.join(run, "plots")))

    def test_run_without_plans_writes_motion_only(self):
        run = self.write_run([cycles_row(0.05 * (i + 1), speed=i) for i in range(20)])
        r = support.run_script("plot_run.py", run)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(os.listdir(os.path.join(run, "plots")), ["motion.png"])
        self.assertIn("no cycle with a plan", r.stderr)
        self.assertPng(os.path.join(run, "plots", "motion.png"))

    def test_missing_column_exits_2_with_one_line(self):
        run = os.path.join(self.tmp, "run")
        os.makedirs(run)
        header = [c for c in CYCLES_HEADER if c != "valid_final"]
        row = cycles_row(0.05, costs=COSTS_A)
        del row["valid_final"]
        write_csv(os.path.join(run, "cycles.csv"), header, [row])
        r = support.run_script("plot_run.py", run)
        self.assertEqual(r.returncode, 2)
        self.assertEqual(r.stderr, f"plot_run.py: error: {os.path.join(run, 'cycles.csv')}: "
                         "missing column 'valid_final'\n")

    def test_missing_cycles_csv_exits_2(self):
        r = support.run_script("plot_run.py", self.tmp)
        self.assertEqual(r.returncode, 2)
        self.assertIn(os.path.join(self.tmp, "cycles.csv") + ": no such file", r.stderr)

    def test_missing_run_folder_exits_2(self):
        r = support.run_script("plot_run.py", os.path.join(self.tmp, "nope"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("no such run folder", r.stderr)

    def test_header_only_exits_2(self):
        run = self.write_run([])
        r = support.run_script("plot_run.py", run)
        self.assertEqual(r.returncode, 2)
        self.assertIn("no rows", r.stderr)

    def test_malformed_summary_exits_2(self):
        run = self.write_run(self.plan_rows(5))
        with open(os.path.join(run, "summary.json"), "w") as f:
            f.write("{\"scenario\": ")
        r = support.run_script("plot_run.py", run)
        self.assertEqual(r.returncode, 2)
        self.assertIn(os.path.join(run, "summary.json") + ": malformed JSON", r.stderr)

    def test_a_bad_dump_is_named_and_the_others_are_still_drawn(self):
        bad = support.make_dump(40)
        del bad["plan"]["final_swarm"]
        run = self.write_run(self.plan_rows(), [support.make_dump(0), bad])
        r = support.run_script("plot_run.py", run)
        self.assertEqual(r.returncode, 2)
        self.assertIn("cycle_000040.json: /plan/final_swarm: missing key", r.stderr)
        plots = os.listdir(os.path.join(run, "plots"))
        self.assertIn("scene_000000.png", plots)
        self.assertIn("cost_terms.png", plots)
        self.assertNotIn("scene_000040.png", plots)


if __name__ == "__main__":
    unittest.main()
