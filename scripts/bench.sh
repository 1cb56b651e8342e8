#!/usr/bin/env bash
# Builds the release preset, runs the Google Benchmark suite (tests/bench) with JSON output into
# build/bench/<benchmark>.json and writes build/bench/report.md (plan p50/p99 per snapshot and
# thread count, the scaling tables, the engine overhead, the machine). docs/benchmarks.md.
# Usage: scripts/bench.sh [extra Google Benchmark flags, e.g. --benchmark_filter=Cold]
# Env: BUILD_DIR=DIR  build there (CMAKE_BUILD_TYPE=Release) instead of the release preset
#      OUT_DIR=DIR    results folder (default build/bench)
#      BENCHES="bench_plan bench_scaling bench_engine"  which executables to run
#      REPORT_ONLY=1  no build, no runs: rewrite report.md from the JSON files in OUT_DIR
set -euo pipefail
cd "$(dirname "$0")/.."
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
export CCACHE_NOHASHDIR=${CCACHE_NOHASHDIR:-1}
benches=${BENCHES:-bench_plan bench_scaling bench_engine}
out=${OUT_DIR:-build/bench}
mkdir -p "$out"
if [[ -n ${REPORT_ONLY:-} ]]; then
  :
elif [[ -n ${BUILD_DIR:-} ]]; then
  cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DSWARMDRIVE_BUILD_BENCH=ON >/dev/null
  # shellcheck disable=SC2086
  cmake --build "$BUILD_DIR" -j "$(nproc)" --target $benches
  build=$BUILD_DIR
else
  cmake --preset release >/dev/null
  cmake --build --preset release
  build=build/release
fi
[[ -f tests/data/bench_parked_cars.json ]] ||
  echo "warning: tests/data/bench_*.json missing (scripts/record_bench_snapshots.sh)" >&2

for b in $benches; do
  [[ -n ${REPORT_ONLY:-} ]] && break
  exe=$build/tests/bench/$b
  [[ -x $exe ]] || { echo "missing $exe (Google Benchmark not found at configure time?)" >&2; exit 2; }
  echo "== $b" >&2
  "$exe" --benchmark_format=console --benchmark_out_format=json \
    --benchmark_out="$out/$b.json" "$@"
done

/usr/bin/python3 - "$out" <<'EOF'
import json, os, re, subprocess, sys

out = sys.argv[1]


def load(name):
    path = os.path.join(out, name + ".json")
    if not os.path.exists(path):
        return None, []
    with open(path) as f:
        d = json.load(f)
    runs = [b for b in d["benchmarks"] if b.get("run_type", "iteration") == "iteration"
            and not b.get("error_occurred")]
    for b in runs:
        parts = b["run_name"].split("/") if "run_name" in b else b["name"].split("/")
        b["_base"] = parts[0]
        b["_args"] = {k: v for k, v in (p.split(":", 1) for p in parts[1:] if ":" in p)}
        b["_plain"] = [p for p in parts[1:] if ":" not in p and p != "real_time"]
    return d["context"], runs


def ms(b):
    scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b.get("time_unit", "ns")]
    return b["real_time"] * scale


def cpu_ms(b):
    scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b.get("time_unit", "ns")]
    return b["cpu_time"] * scale


def slope(xs, ys):
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx else 0.0


lines = ["# swarmdrive benchmarks", ""]
cpu = "unknown"
with open("/proc/cpuinfo") as f:
    for line in f:
        if line.startswith("model name"):
            cpu = line.split(":", 1)[1].strip()
            break
uptime = subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()
git = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True,
                     text=True).stdout.strip()
lines += [f"- machine: {os.cpu_count()} CPUs (nproc {len(os.sched_getaffinity(0))}), {cpu}",
          f"- load when the report was written: `{uptime}`",
          f"- commit: {git or 'unknown'} (plus uncommitted changes, if any)", ""]

ctx, runs = load("bench_plan")
if runs:
    lines += ["## Planner::plan on the recorded snapshots (default options)", "",
              "p50/p99: nearest rank over every plan of the run; speed-up = p50(1 thread) / "
              "p50(this). Main-thread CPU ms: with 1 thread close to the uncontended wall time "
              "when other processes compete for the CPUs (wall ≫ CPU means preemption).", "",
              "| scenario | start | threads | plans | p50 ms | p99 ms | mean ms | main-thread CPU ms | "
              "speed-up | valid initial | valid final | evaluations | total cost | fallback |",
              "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    p50_1 = {}
    for b in runs:
        if b["_args"].get("threads") == "1":
            p50_1[(b["_base"], b["_plain"][0])] = b["p50_ms"]
    for b in runs:
        scen = b["_plain"][0]
        start = "cold" if b["_base"] == "BM_PlanCold" else "warm"
        ref = p50_1.get((b["_base"], scen))
        sp = f"{ref / b['p50_ms']:.2f}×" if ref and b["p50_ms"] else "—"
        lines.append(f"| {scen} | {start} | {b['_args'].get('threads')} | {b['iterations']} | "
                     f"{b['p50_ms']:.2f} | {b['p99_ms']:.2f} | {ms(b):.2f} | {cpu_ms(b):.2f} | {sp} | {b['valid_initial']:.1f} | "
                     f"{b['valid_final']:.1f} | {b['evaluations']:.0f} | {b['total_cost']:.3f} | "
                     f"{b['fallback']:.2f} |")
    lines.append("")

ctx, runs = load("bench_scaling")
if runs:
    lines += ["## Scaling (synthetic three-lane road, cold start, 1 thread)", ""]
    for base, arg, title in [("BM_Obstacles", "obstacles", "obstacle count"),
                             ("BM_Particles", "particles", "particles (20 obstacles)"),
                             ("BM_Iterations", "iterations", "iterations (20 obstacles)"),
                             ("BM_Poses", "poses", "poses (20 obstacles)")]:
        rows = [b for b in runs if b["_base"] == base]
        if not rows:
            continue
        xs = [int(b["_args"][arg]) for b in rows]
        ys = [ms(b) for b in rows]
        lines += [f"### {title}", "", f"| {arg} | mean ms | p50 ms | evaluations | µs/eval | "
                  "valid final | fallback |", "|---:|---:|---:|---:|---:|---:|---:|"]
        for x, y, b in zip(xs, ys, rows):
            lines.append(f"| {x} | {y:.2f} | {b['p50_ms']:.2f} | {b['evaluations']:.0f} | "
                         f"{b['us_per_eval']:.2f} | {b['valid_final']:.1f} | "
                         f"{b['fallback']:.2f} |")
        lines += ["", f"Least-squares slope: {slope(xs, ys):.4f} ms per {arg[:-1]}.", ""]

ctx, runs = load("bench_engine")
if runs:
    lines += ["## SwarmEngine overhead (Σx², d = 48, 60 particles, 50 iterations)", "",
              "| benchmark | draws | threads | time | ns/eval or label |", "|---|---|---:|---:|---|"]
    for b in runs:
        draws = "per particle" if b["_args"].get("per_particle") == "1" else "per dimension"
        extra = f"{b['ns_per_eval']:.0f} ns/eval" if "ns_per_eval" in b else b.get("label", "")
        lines.append(f"| {b['_base']} | {draws} | {b['_args'].get('threads')} | "
                     f"{b['real_time']:.1f} {b['time_unit']} | {extra} |")
    lines.append("")

path = os.path.join(out, "report.md")
with open(path, "w") as f:
    f.write("\n".join(lines))
print(f"wrote {path}")
EOF
