#!/usr/bin/python3
"""Tests of scripts/corpus_report.py: the corpus table from a sweep folder (jobs.csv, job records,
run folders), the check of a run's FCD through check_fcd.py with caching and --compress-fcd, the
time ratio to SUMO's driver on the same scenario/density/seed, and --strict."""
import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import test_check_fcd as tc  # noqa: E402  (the synthetic net, routes and FCD)

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "scripts", "corpus_report.py")
COLUMNS = ["job", "scenario", "driver", "density", "seed", "status", "exit_code", "outcome",
           "goal_reached", "travel_time_s", "dir"]


def check_json(reached=True, overlaps=0, red=0, collisions=0, covered=900.0, length=1000.0):
    return {"reached": reached, "overlaps": overlaps, "red_crossings": red,
            "sumo_collisions": collisions, "distance_covered_m": covered, "route_length_m": length}


class Sweep:
    """A sweep output folder: jobs.csv, logs/<job>.json records and run folders."""

    def __init__(self, test):
        self.dir = tempfile.mkdtemp(prefix="corpus_report_")
        test.addCleanup(shutil.rmtree, self.dir)
        self.rows = []

    def job(self, scenario, driver, density, travel, outcome="completed", check=None, ini="x.ini"):
        name = f"{scenario}/{driver}/d{density}_s1"
        run = os.path.join(self.dir, name)
        os.makedirs(run)
        os.makedirs(os.path.join(self.dir, "logs", os.path.dirname(name)), exist_ok=True)
        with open(os.path.join(self.dir, "logs", name + ".json"), "w") as f:
            json.dump({"job": name, "args": ["run", ini, "--out", run], "status": "ok"}, f)
        if check is not None:
            with open(os.path.join(run, "fcd_check.json"), "w") as f:
                json.dump(check, f)
        self.rows.append({"job": name, "scenario": scenario, "driver": driver, "density": density,
                          "seed": "1", "status": "ok", "exit_code": "0", "outcome": outcome,
                          "goal_reached": "1" if travel else "0",
                          "travel_time_s": "" if travel is None else str(travel), "dir": name})
        return run

    def report(self, *extra):
        with open(os.path.join(self.dir, "jobs.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=COLUMNS)
            w.writeheader()
            w.writerows(self.rows)
        corpus = os.path.join(self.dir, "no_corpus")  # kinds from the names' prefixes
        p = subprocess.run(["/usr/bin/python3", SCRIPT, self.dir, "--corpus", corpus, *extra],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        return p.returncode, p.stdout, p.stderr


def table_rows(out):
    rows = {}
    for line in out.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 13 and cells[0] not in ("kind", "---"):
            rows[(cells[0], cells[1], cells[2])] = cells
    return rows


class Table(unittest.TestCase):
    def test_rows_per_kind_density_driver_and_the_time_ratio_to_sumo(self):
        s = Sweep(self)
        for sc, t_sd, t_sumo in (("grid_a", 120.0, 100.0), ("grid_b", 150.0, 100.0)):
            s.job(sc, "swarmdrive", "15", t_sd, check=check_json())
            s.job(sc, "sumo", "15", t_sumo, check=check_json())
        s.job("grid_a", "swarmdrive", "40", None, outcome="stuck",
              check=check_json(reached=False, covered=0.0, overlaps=2, red=1))
        s.job("grid_a", "sumo", "40", 90.0, check=check_json())
        rc, out, err = s.report()
        self.assertEqual(rc, 0, err)
        rows = table_rows(out)
        sd15 = rows[("grid", "15", "swarmdrive")]
        self.assertEqual(sd15[3:9], ["2", "2", "2", "0", "0", "0"])  # runs checked reached ovl coll red
        self.assertEqual(sd15[9], "90 %")
        self.assertEqual(sd15[10], "135.0")   # median of 120, 150
        self.assertEqual(sd15[11], "1.35")    # median of 1.2, 1.5
        self.assertEqual(rows[("grid", "15", "sumo")][11], "—")
        sd40 = rows[("grid", "40", "swarmdrive")]
        self.assertEqual(sd40[5:9], ["0", "2", "0", "1"])
        self.assertEqual(sd40[9], "0 %")
        self.assertEqual(sd40[10], "—")
        self.assertEqual(sd40[12], "stuck 1")
        self.assertIn("swarmdrive: 3 runs, 3 checked, reached 2 (67 %), overlaps 2, SUMO collisions 0, "
                      "red crossings 1, median time vs SUMO 1.35", out)
        with open(os.path.join(s.dir, "corpus_checks.csv")) as f:
            per_run = list(csv.DictReader(f))
        self.assertEqual(len(per_run), 6)
        self.assertTrue(os.path.exists(os.path.join(s.dir, "corpus_report.md")))

    def test_strict_fails_below_the_bar_and_passes_above(self):
        s = Sweep(self)
        s.job("ramps_a", "swarmdrive", "15", 110.0, check=check_json())
        s.job("ramps_a", "sumo", "15", 100.0, check=check_json())
        self.assertEqual(s.report("--strict")[0], 0)
        s2 = Sweep(self)
        s2.job("ramps_a", "swarmdrive", "15", 130.0, check=check_json())  # 1.3 x SUMO
        s2.job("ramps_a", "sumo", "15", 100.0, check=check_json())
        self.assertEqual(s2.report("--strict")[0], 1)
        s3 = Sweep(self)
        s3.job("ramps_a", "swarmdrive", "15", 100.0, check=check_json(overlaps=1))
        s3.job("ramps_a", "sumo", "15", 100.0, check=check_json())
        self.assertEqual(s3.report("--strict")[0], 1)

    def test_a_run_with_fcd_is_checked_cached_and_compressed(self):
        s = Sweep(self)
        os.makedirs(os.path.join(s.dir, "scen", "traffic"))
        with open(os.path.join(s.dir, "scen", "t.net.xml"), "w") as f:
            f.write(tc.NET.format(offset=0))
        with open(os.path.join(s.dir, "scen", "t.rou.xml"), "w") as f:
            f.write(tc.ROUTES)
        with open(os.path.join(s.dir, "scen", "traffic", "t.15.rou.xml"), "w") as f:
            f.write("<routes/>\n")
        ini = os.path.join(s.dir, "scen", "t.ini")
        with open(ini, "w") as f:
            f.write("# test\n[sim]\nnet = t.net.xml\nroutes = t.rou.xml\n"
                    "[traffic]\ndensity = 15\nroutes = traffic/t.{density}.rou.xml\n")
        run = s.job("rand_t", "swarmdrive", "15", None, ini=ini)
        others = lambda t, x: [tc.veh("c1", x + 3.0, -1.6, 90.0, "car", "a_0", x + 3.0)]  # overlap
        body = "".join(f'<timestep time="{t:.2f}">' + "".join(v) + "</timestep>"
                       for t, v in tc.drive(10.0, 30.0, others=others))
        with open(os.path.join(run, "fcd.xml"), "w") as f:
            f.write(f"<fcd-export>{body}</fcd-export>\n")
        rc, out, err = s.report("--compress-fcd")
        self.assertEqual(rc, 0, err)
        self.assertEqual(table_rows(out)[("rand", "15", "swarmdrive")][6], "1")  # the overlap
        self.assertFalse(os.path.exists(os.path.join(run, "fcd.xml")))
        self.assertTrue(os.path.exists(os.path.join(run, "fcd.xml.gz")))
        with open(os.path.join(run, "fcd_check.json")) as f:
            self.assertEqual(json.load(f)["overlaps"], 1)
        rc, out, _ = s.report("--recheck")  # the .gz is checked again
        self.assertEqual(table_rows(out)[("rand", "15", "swarmdrive")][6], "1")

    def test_missing_jobs_csv_is_bad_input(self):
        d = tempfile.mkdtemp()
        self.addCleanup(shutil.rmtree, d)
        p = subprocess.run(["/usr/bin/python3", SCRIPT, d], capture_output=True, text=True)
        self.assertEqual(p.returncode, 2)
        self.assertIn("jobs.csv: file not found", p.stderr)


if __name__ == "__main__":
    unittest.main()
