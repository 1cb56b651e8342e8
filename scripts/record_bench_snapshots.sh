#!/usr/bin/env bash
# Records the four planner-benchmark snapshots (tests/data/bench_*.json) from the shipped
# scenarios: runs each with --snapshot-every, picks one cycle by a fixed rule and keeps its
# "snapshot" member only (the dumps also hold the plan and both swarms).
#   free_road   multilane at --traffic.density 0, early (on the ramp/merge, fewest obstacles)
#   parked_cars suburban_main (default density), the cycle with the most static obstacles
#   junction    side_street_junction, stop sign active, the closest approach still moving
#   dense_multilane  multilane at --traffic.density 1500, the cycle with the most obstacles
#   dense_traffic    suburban_main at --traffic.density 900 (its densest level), the cycle with the
#                    most obstacles while the ego still drives faster than 3 m/s (>= 50 obstacles:
#                    the multilane motorway never has more than ~22 within the 120 m neighbour
#                    radius, even at 3000 veh/h/lane, since SUMO cannot insert more than capacity)
# Usage: scripts/record_bench_snapshots.sh [SWARMDRIVE_BINARY]   (default build/release/swarmdrive)
# Env: WORK=DIR keeps the run folders there (default: a temporary folder, removed at the end).
#      CASES="free_road parked_cars junction dense_multilane dense_traffic"  which to (re)record
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/release/swarmdrive}
[[ -x $bin ]] || { echo "no executable $bin (build first: scripts/build.sh release)" >&2; exit 2; }
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
if [[ -n ${WORK:-} ]]; then
  work=$WORK
  mkdir -p "$work"
else
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
fi

run() {  # name scenario every args...
  local name=$1 scenario=$2 every=$3
  shift 3
  echo "== $name: $scenario $*" >&2
  "$bin" run "scenarios/$scenario.ini" --out "$work/$name" --overwrite \
    --snapshot-every "$every" "$@" >"$work/$name.log" 2>&1 || {
    echo "   (run ended with exit $?; using the snapshots written so far)" >&2
    tail -2 "$work/$name.log" >&2
  }
}

cases=${CASES:-free_road parked_cars junction dense_multilane dense_traffic}
for c in $cases; do
  case $c in
    free_road) run free_road multilane 10 --traffic.density 0 --duration 8 ;;
    parked_cars) run parked_cars suburban_main 10 --duration 32 ;;
    junction) run junction side_street_junction 5 --duration 16 ;;
    dense_multilane) run dense multilane 10 --traffic.density 1500 --duration 60 ;;
    dense_traffic) run dense_traffic suburban_main 10 --traffic.density 900 --duration 40 ;;
    *) echo "unknown case '$c' (expected free_road parked_cars junction dense_multilane dense_traffic)" >&2
       exit 2 ;;
  esac
done

/usr/bin/python3 - "$work" tests/data "$cases" <<'EOF'
import glob, json, math, os, sys

work, out_dir, cases = sys.argv[1], sys.argv[2], sys.argv[3].split()


def load(name):
    cycles = []
    for path in sorted(glob.glob(os.path.join(work, name, "snapshots", "cycle_*.json"))):
        with open(path) as f:
            d = json.load(f)
        cycles.append((d["cycle"], d["snapshot"]))
    if not cycles:
        sys.exit(f"{name}: no snapshots written")
    return cycles


def n_static(s):
    return sum(1 for o in s["obstacles"] if o.get("static"))


def stop_line(s):
    return s["mode"].get("stop_line")


def speed(s):
    return s["ego"]["speed_mps"]


def pick(name, cycles, key, note=""):
    cycle, snap = min(cycles, key=key)
    path = os.path.join(out_dir, f"bench_{name}.json")
    with open(path, "w") as f:
        json.dump(snap, f, indent=1)
        f.write("\n")
    sl = stop_line(snap)
    print(f"{path}: cycle {cycle} t={snap['time_s']:.2f} s, {len(snap['obstacles'])} obstacles "
          f"({n_static(snap)} static), ego speed {speed(snap):.2f} m/s, "
          f"stop line {sl['reason'] if sl else '-'}, {os.path.getsize(path) // 1024} KB{note}")
    return snap


if "free_road" in cases:
    # Free road: no stop line, fewest obstacles, then the earliest after the first 2 s (settled).
    free = load("free_road")
    pick("free_road", free, lambda c: (stop_line(c[1]) is not None, len(c[1]["obstacles"]),
                                       abs(c[1]["time_s"] - 3.0)))

if "parked_cars" in cases:
    # Parked cars: most static obstacles (ties: most obstacles, then earliest).
    parked = load("parked_cars")
    snap = pick("parked_cars", parked, lambda c: (-n_static(c[1]), -len(c[1]["obstacles"]), c[0]))
    if len(snap["obstacles"]) < 20:
        print(f"  WARNING: parked_cars has only {len(snap['obstacles'])} obstacles (< 20)")

if "junction" in cases:
    # Junction: stop sign active and ego still moving (> 1 m/s): the smallest stop-line distance
    # (s_m is measured along the reference line from its start at the ego).
    junction = load("junction")
    moving = [c for c in junction if stop_line(c[1]) is not None and speed(c[1]) > 1.0]
    pick("junction", moving or junction,
         lambda c: (stop_line(c[1])["s_m"] if stop_line(c[1]) else math.inf, c[0]))

if "dense_multilane" in cases:
    # Dense multi-lane: most obstacles.
    dense = load("dense")
    snap = pick("dense_multilane", dense, lambda c: (-len(c[1]["obstacles"]), c[0]))

if "dense_traffic" in cases:
    # Dense traffic: most obstacles while the ego drives > 3 m/s (ties: earliest).
    dense = load("dense_traffic")
    moving = [c for c in dense if speed(c[1]) > 3.0]
    snap = pick("dense_traffic", moving or dense, lambda c: (-len(c[1]["obstacles"]), c[0]))
    if len(snap["obstacles"]) < 50:
        print(f"  WARNING: dense_traffic has only {len(snap['obstacles'])} obstacles (< 50)")
EOF
