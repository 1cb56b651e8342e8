#!/usr/bin/python3
"""Plain-SUMO check of every scenario and traffic density (SUMO drives the ego itself).

For each scenario .ini and each traffic/<s>.<d>.rou.xml it runs
    sumo -c scenarios/<s>.sumocfg --route-files <ego+parked>,<traffic d> --step-length 0.05
         --collision.check-junctions --no-step-log --duration-log.statistics  (+ output files in a temp dir)
and reports: SUMO warnings/errors, ego depart time, time the ego enters its goal edge, ego travel time
(to the end of the goal edge), vehicles loaded/inserted/still waiting for insertion, teleports,
collisions, and whether every parked car stayed where it was inserted.

Usage: scenarios/verify.py [scenario ...] [--density D] [--markdown]
Exit code 1 if any check fails.  stdlib only; needs `sumo` in PATH.
"""
import configparser
import glob
import os
import re
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

HERE = os.path.dirname(os.path.abspath(__file__))
os.environ.setdefault("SUMO_HOME", "/usr/share/sumo")


def read_ini(path):
    cp = configparser.ConfigParser(inline_comment_prefixes=("#",), comment_prefixes=("#",), interpolation=None)
    with open(path) as f:
        cp.read_file(f)
    return cp


def run(name, density):
    ini = read_ini(os.path.join(HERE, name + ".ini"))
    routes = [r.strip() for r in ini.get("sim", "routes").split(",") if r.strip()]
    routes.append(ini.get("traffic", "routes").replace("{density}", str(density)))
    ego = ini.get("ego", "id")
    goal = ini.get("ego", "goal_edge")
    duration = float(ini.get("sim", "duration"))
    with tempfile.TemporaryDirectory() as tmp:
        out = {k: os.path.join(tmp, k + ".xml") for k in ("trip", "route", "stat", "coll", "stop")}
        cmd = ["sumo", "-c", os.path.join(HERE, name + ".sumocfg"),
               "--route-files", ",".join(os.path.join(HERE, r) for r in routes),
               "--step-length", ini.get("sim", "step_length"),
               "--collision.check-junctions", "--no-step-log", "--duration-log.statistics",
               "--tripinfo-output", out["trip"], "--tripinfo-output.write-unfinished",
               "--vehroute-output", out["route"], "--vehroute-output.exit-times",
               "--vehroute-output.internal", "--vehroute-output.write-unfinished",
               "--statistic-output", out["stat"], "--collision-output", out["coll"],
               "--stop-output", out["stop"], "--stop-output.write-unfinished"]
        p = subprocess.run(cmd, capture_output=True, text=True)
        msgs = [ln for ln in (p.stdout + p.stderr).splitlines() if re.match(r"^(Warning|Error)", ln)]
        res = {"scenario": name, "density": density, "rc": p.returncode, "messages": msgs}
        stat = ET.parse(out["stat"]).getroot()
        veh = stat.find("vehicles")
        res["loaded"] = int(veh.get("loaded"))
        res["inserted"] = int(veh.get("inserted"))
        res["waiting"] = int(veh.get("waiting"))
        res["teleports"] = int(stat.find("teleports").get("total"))
        res["collisions"] = int(stat.find("safety").get("collisions"))
        res["emergency_stops"] = int(stat.find("safety").get("emergencyStops"))
        for t in ET.parse(out["trip"]).getroot().findall("tripinfo"):
            if t.get("id") == ego:
                res["ego_depart"] = float(t.get("depart"))
                res["ego_arrival"] = float(t.get("arrival"))
                res["ego_duration"] = float(t.get("duration"))
                res["ego_waiting"] = float(t.get("waitingTime"))
        res["ego_goal_entry"] = None
        for v in ET.parse(out["route"]).getroot().findall("vehicle"):
            if v.get("id") != ego:
                continue
            r = v.find("route")
            edges = r.get("edges").split()
            exits = [float(x) for x in r.get("exitTimes").split()]
            if goal in edges:
                i = edges.index(goal)
                res["ego_goal_entry"] = exits[i - 1] if i > 0 else res.get("ego_depart")
        # parked cars: every parked_* vehicle must have reached its stop in the first step and still be
        # there at the end (stop-output.write-unfinished reports such stops with ended="-1")
        parked = [s for s in ET.parse(out["stop"]).getroot().findall("stopinfo")
                  if s.get("id").startswith("parked_")]
        res["parked_stops"] = len(parked)
        res["parked_moved"] = sum(1 for s in parked if float(s.get("started")) > 0.5 or float(s.get("ended")) != -1)
    with open(os.path.join(HERE, name + ".rou.xml")) as f:
        res["parked_expected"] = len(re.findall(r'<vehicle id="parked_', f.read()))
    ok = (res["rc"] == 0 and not msgs and res["teleports"] == 0 and res["collisions"] == 0
          and 0 <= res.get("ego_depart", -1) <= 2.0 and res["ego_goal_entry"] is not None
          and 0 <= res["ego_goal_entry"] < duration and res["parked_moved"] == 0
          and res["parked_stops"] == res["parked_expected"])
    res["ok"] = ok
    return res


def fmt(v, spec="%.2f"):
    return "-" if v is None or v < 0 else spec % v


def main(argv):
    markdown = "--markdown" in argv
    argv = [a for a in argv if a != "--markdown"]
    only_density = None
    if "--density" in argv:
        i = argv.index("--density")
        only_density = int(argv[i + 1])
        del argv[i:i + 2]
    names = argv or sorted(os.path.basename(p)[:-4] for p in glob.glob(os.path.join(HERE, "*.ini")))
    rows, all_ok = [], True
    for name in names:
        ini = read_ini(os.path.join(HERE, name + ".ini"))
        pattern = ini.get("traffic", "routes")
        rx = re.compile(re.escape(os.path.basename(pattern)).replace(re.escape("{density}"), r"(\d+)") + "$")
        dens = sorted(int(m.group(1)) for f in glob.glob(os.path.join(HERE, os.path.dirname(pattern), "*"))
                      for m in [rx.search(os.path.basename(f))] if m)
        for d in dens:
            if only_density is not None and d != only_density:
                continue
            r = run(name, d)
            all_ok &= r["ok"]
            rows.append(r)
            if not markdown:
                print("%-22s d=%-5d %s depart=%s goal_entry=%s travel=%s wait=%s loaded=%d inserted=%d "
                      "waiting=%d teleports=%d collisions=%d emergencyStops=%d parked=%d/%d moved=%d"
                      % (name, d, "OK  " if r["ok"] else "FAIL", fmt(r.get("ego_depart")),
                         fmt(r["ego_goal_entry"]), fmt(r.get("ego_duration")), fmt(r.get("ego_waiting")),
                         r["loaded"], r["inserted"], r["waiting"], r["teleports"], r["collisions"],
                         r["emergency_stops"], r["parked_stops"], r["parked_expected"], r["parked_moved"]))
                for m in r["messages"]:
                    print("    " + m)
                sys.stdout.flush()
    if markdown:
        print("| scenario | density | result | ego depart [s] | ego enters goal [s] | ego travel [s] | "
              "ego waiting [s] | loaded | inserted | waiting | teleports | collisions | parked (in place) | warnings |")
        print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
        for r in rows:
            print("| %s | %d | %s | %s | %s | %s | %s | %d | %d | %d | %d | %d | %d/%d | %d |"
                  % (r["scenario"], r["density"], "ok" if r["ok"] else "FAIL", fmt(r.get("ego_depart")),
                     fmt(r["ego_goal_entry"]), fmt(r.get("ego_duration")), fmt(r.get("ego_waiting")),
                     r["loaded"], r["inserted"], r["waiting"], r["teleports"], r["collisions"],
                     r["parked_expected"] - r["parked_moved"], r["parked_expected"], len(r["messages"])))
    return 0 if all_ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
