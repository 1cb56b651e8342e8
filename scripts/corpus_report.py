#!/usr/bin/python3
"""The corpus table of issue 12 from a corpus sweep (docs/corpus.md).

    corpus_report.py SWEEP_OUT [--corpus DIR] [--compress-fcd] [--recheck] [--strict]

Reads SWEEP_OUT/jobs.csv (`swarmdrive sweep scenarios/sweeps/corpus.ini`), runs the independent
check (scripts/check_fcd.py) on every run folder that has an fcd.xml (or fcd.xml.gz) - its
result is kept as <run>/fcd_check.json and reused unless --recheck - and prints, per network kind
x density x driver: runs, reached (the check's: arrived, or the ego's front on the route's last
edge), footprint overlaps, SUMO collisions and red-light crossings with the ego, the median
distance covered (share of the route), the median travel time and, for swarmdrive, the median
ratio of its travel time to SUMO's driver on the same scenario, density and seed (both reached),
and the outcomes (summary.json). The same table goes to SWEEP_OUT/corpus_report.md, one row per
run to SWEEP_OUT/corpus_checks.csv.

--compress-fcd gzips every checked fcd.xml (check_fcd.py reads both). --strict exits 1 unless the
swarmdrive runs meet the issue's bar: reached >= 95 %, 0 overlaps, 0 SUMO collisions, 0 red
crossings, median time ratio <= 1.25. Exit 2 on bad input.
"""
import argparse
import collections
import configparser
import csv
import gzip
import json
import os
import shutil
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import check_fcd  # noqa: E402
import run_files  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def scenario_files(ini_path, density):
    """(net, [route files]) of a scenario .ini at a density, paths as `run` resolves them."""
    cp = configparser.ConfigParser(comment_prefixes=("#",), inline_comment_prefixes=None,
                                   interpolation=None)
    with open(ini_path) as f:
        cp.read_string(f.read())
    d = os.path.dirname(os.path.abspath(ini_path))
    net = os.path.join(d, cp["sim"]["net"])
    routes = [os.path.join(d, r.strip()) for r in cp["sim"]["routes"].split(",") if r.strip()]
    routes.append(os.path.join(d, cp["traffic"]["routes"].replace("{density}", density)))
    return net, routes


def fcd_file(run_dir):
    for name in (run_files.FCD, run_files.FCD + ".gz"):
        if os.path.isfile(os.path.join(run_dir, name)):
            return os.path.join(run_dir, name)
    return None


def check_run(run_dir, ini, density, recheck, compress):
    """The check_fcd report of a run folder (cached in fcd_check.json), or None without FCD."""
    cached = os.path.join(run_dir, run_files.FCD_CHECK)
    fcd = fcd_file(run_dir)
    if os.path.isfile(cached) and not recheck and (
            fcd is None or os.path.getmtime(cached) >= os.path.getmtime(fcd)):
        with open(cached) as f:
            return json.load(f)
    if fcd is None:
        return None
    net, routes = scenario_files(ini, density)
    r = check_fcd.check(run_dir, net, routes, fcd=fcd)
    r["verdict"] = check_fcd.verdict_line(r, False)[0]
    with open(cached + ".tmp", "w") as f:
        json.dump(r, f, indent=1)
    os.replace(cached + ".tmp", cached)
    if compress and fcd.endswith(".xml"):
        with open(fcd, "rb") as src, gzip.open(fcd + ".gz", "wb", compresslevel=6) as dst:
            shutil.copyfileobj(src, dst)
        os.remove(fcd)
        os.utime(cached)  # newer than the .gz: the cache stays valid
    return r


def kind_of(scenario, manifest):
    m = manifest.get(scenario)
    return m["kind"] if m else scenario.split("_")[0]


def median(values):
    return statistics.median(values) if values else None


def fmt(v, spec="{:.0f}"):
    return "—" if v is None else spec.format(v)


def build_rows(jobs, checks, manifest):
    """One table row per (kind, density, driver)."""
    sumo_time = {}
    for j in jobs:
        c = checks.get(j["job"])
        if j["driver"] == "sumo" and c and c["reached"] and j.get("travel_time_s"):
            sumo_time[(j["scenario"], j["density"], j["seed"])] = float(j["travel_time_s"])
    groups = collections.OrderedDict()
    for j in jobs:
        key = (kind_of(j["scenario"], manifest), int(float(j["density"])), j["driver"])
        groups.setdefault(key, []).append(j)
    rank = {}  # kinds in the order they first appear (the corpus order)
    for j in jobs:
        rank.setdefault(kind_of(j["scenario"], manifest), len(rank))
    rows = []
    for (kind, density, driver), js in sorted(groups.items(), key=lambda kv: (rank[kv[0][0]], kv[0][1], kv[0][2] != "swarmdrive")):
        cs = [checks.get(j["job"]) for j in js]
        checked = [c for c in cs if c]
        times = [float(j["travel_time_s"]) for j, c in zip(js, cs) if c and c["reached"] and j.get("travel_time_s")]
        ratios = []
        if driver != "sumo":
            for j, c in zip(js, cs):
                base = sumo_time.get((j["scenario"], j["density"], j["seed"]))
                if c and c["reached"] and j.get("travel_time_s") and base:
                    ratios.append(float(j["travel_time_s"]) / base)
        shares = [c["distance_covered_m"] / c["route_length_m"] for c in checked
                  if c.get("route_length_m") and c.get("distance_covered_m") is not None]
        outcomes = collections.Counter(j.get("outcome") or j["status"] for j in js)
        rows.append({
            "kind": kind, "density": density, "driver": driver, "runs": len(js),
            "checked": len(checked), "reached": sum(1 for c in checked if c["reached"]),
            "overlaps": sum(c["overlaps"] for c in checked),
            "sumo_collisions": sum(c["sumo_collisions"] or 0 for c in checked),
            "red": sum(c["red_crossings"] for c in checked),
            "covered": median(shares), "time": median(times), "ratio": median(ratios),
            "outcomes": ", ".join(f"{k} {n}" for k, n in sorted(outcomes.items())),
        })
    return rows


def table(rows):
    out = ["| kind | density | driver | runs | checked | reached | overlaps | SUMO coll. | red | covered (median) | travel time (median, s) | time vs SUMO (median) | outcomes |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        out.append(f"| {r['kind']} | {r['density']} | {r['driver']} | {r['runs']} | {r['checked']} | "
                   f"{r['reached']} | {r['overlaps']} | {r['sumo_collisions']} | {r['red']} | "
                   f"{fmt(None if r['covered'] is None else 100 * r['covered'], '{:.0f} %')} | "
                   f"{fmt(r['time'], '{:.1f}')} | {fmt(r['ratio'], '{:.2f}')} | {r['outcomes']} |")
    return "\n".join(out)


def totals(jobs, checks):
    """Per driver: the issue's numbers over the whole corpus."""
    out = {}
    for driver in sorted({j["driver"] for j in jobs}):
        js = [j for j in jobs if j["driver"] == driver]
        cs = [checks[j["job"]] for j in js if checks.get(j["job"])]
        ratios = []
        by_key = {(j["scenario"], j["density"], j["seed"]): j for j in jobs if j["driver"] == "sumo"}
        for j in js:
            c, b = checks.get(j["job"]), by_key.get((j["scenario"], j["density"], j["seed"]))
            cb = checks.get(b["job"]) if b else None
            if driver != "sumo" and c and cb and c["reached"] and cb["reached"] and j.get("travel_time_s") and b.get("travel_time_s"):
                ratios.append(float(j["travel_time_s"]) / float(b["travel_time_s"]))
        out[driver] = {"runs": len(js), "checked": len(cs), "reached": sum(1 for c in cs if c["reached"]),
                       "overlaps": sum(c["overlaps"] for c in cs),
                       "sumo_collisions": sum(c["sumo_collisions"] or 0 for c in cs),
                       "red": sum(c["red_crossings"] for c in cs), "ratio": median(ratios)}
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("sweep_out")
    ap.add_argument("--corpus", default=os.path.join(ROOT, "scenarios", "corpus"),
                    help="corpus folder with corpus.json (network kinds; default scenarios/corpus)")
    ap.add_argument("--compress-fcd", action="store_true", help="gzip each fcd.xml once checked")
    ap.add_argument("--recheck", action="store_true", help="ignore cached fcd_check.json files")
    ap.add_argument("--strict", action="store_true", help="exit 1 unless swarmdrive meets the issue's bar")
    a = ap.parse_args(argv)
    jobs_csv = os.path.join(a.sweep_out, "jobs.csv")
    if not os.path.isfile(jobs_csv):
        print(f"corpus_report: error: {jobs_csv}: file not found (run the sweep first)", file=sys.stderr)
        return 2
    with open(jobs_csv, newline="") as f:
        jobs = list(csv.DictReader(f))
    manifest = {}
    mpath = os.path.join(a.corpus, "corpus.json")
    if os.path.isfile(mpath):
        with open(mpath) as f:
            manifest = {m["name"]: m for m in json.load(f)["networks"]}
    checks = {}
    for j in jobs:
        run_dir = os.path.join(a.sweep_out, j["dir"] or j["job"])
        rec = os.path.join(a.sweep_out, "logs", j["job"] + ".json")
        if not os.path.isdir(run_dir) or not os.path.isfile(rec):
            continue
        with open(rec) as f:
            ini = json.load(f)["args"][1]
        try:
            checks[j["job"]] = check_run(run_dir, ini, j["density"], a.recheck, a.compress_fcd)
        except check_fcd.InputError as e:
            print(f"corpus_report: {j['job']}: not checked: {e}", file=sys.stderr)
    rows = build_rows(jobs, checks, manifest)
    text = table(rows)
    tot = totals(jobs, checks)
    lines = []
    for driver, t in tot.items():
        share = 100.0 * t["reached"] / t["runs"] if t["runs"] else 0.0
        lines.append(f"{driver}: {t['runs']} runs, {t['checked']} checked, reached {t['reached']} "
                     f"({share:.0f} %), overlaps {t['overlaps']}, SUMO collisions "
                     f"{t['sumo_collisions']}, red crossings {t['red']}"
                     + ("" if driver == "sumo" else f", median time vs SUMO {fmt(t['ratio'], '{:.2f}')}"))
    print(text)
    print()
    print("\n".join(lines))
    with open(os.path.join(a.sweep_out, "corpus_report.md"), "w") as f:
        f.write(f"# Corpus report: {os.path.abspath(a.sweep_out)}\n\n{text}\n\n" + "\n".join(f"* {l}" for l in lines) + "\n")
    with open(os.path.join(a.sweep_out, "corpus_checks.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["job", "scenario", "kind", "density", "driver", "outcome", "exit_code", "reached",
                    "overlaps", "sumo_collisions", "red_crossings", "signal_crossings",
                    "distance_covered_m", "route_length_m", "min_clearance_m", "travel_time_s"])
        for j in jobs:
            c = checks.get(j["job"]) or {}
            w.writerow([j["job"], j["scenario"], kind_of(j["scenario"], manifest), j["density"],
                        j["driver"], j.get("outcome", ""), j.get("exit_code", ""),
                        c.get("reached", ""), c.get("overlaps", ""), c.get("sumo_collisions", ""),
                        c.get("red_crossings", ""), c.get("signal_crossings", ""),
                        c.get("distance_covered_m", ""), c.get("route_length_m", ""),
                        c.get("min_clearance_m", ""), j.get("travel_time_s", "")])
    if a.strict:
        t = tot.get("swarmdrive")
        ok = (t is not None and t["runs"] > 0 and t["checked"] == t["runs"]
              and t["reached"] >= 0.95 * t["runs"] and t["overlaps"] == 0
              and t["sumo_collisions"] == 0 and t["red"] == 0
              and t["ratio"] is not None and t["ratio"] <= 1.25)
        return 0 if ok else 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
