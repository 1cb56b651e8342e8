#!/usr/bin/env bash
# Builds the release preset, runs the Google Benchmark suite (tests/bench) with JSON output into
# build/bench/<benchmark>.json, runs every shipped scenario (scenarios/*.ini) headless for the
# co-simulation real-time factor (build/bench/cosim/<scenario>/summary.json) and writes
# build/bench/report.md: the machine and date, plan p50/p99 per snapshot and thread count, the
# pagmo2 comparison, quality against a 20× budget, one row per snapshot with issue 13's figures
# (valid initial / final / personal bests, iterations used, cost against today's plan and the 20×
# budget, p50/p99 on 1 and 2 threads), the scaling tables with their growth, culling of far
# obstacles, the engine overhead and the co-simulation table (with mean valid counts and
# iterations per scenario). docs/benchmarks.md.
# Usage: scripts/bench.sh [--quick] [extra Google Benchmark flags, e.g. --benchmark_filter=Cold]
#   --quick  ~3 min instead of ~7 min (measured on 2 CPUs at load average ~10; less when idle):
#            0.3 s per case instead of 1–3 s, 5 pagmo runs and 2 quality seeds per snapshot,
#            20 s of each scenario instead of its sim.duration
# Env: BUILD_DIR=DIR  build there (CMAKE_BUILD_TYPE=Release) instead of the release preset
#      OUT_DIR=DIR    results folder (default build/bench)
#      BENCHES="bench_plan bench_pagmo bench_quality bench_scaling bench_engine"  which to run
#      COSIM=0        skip the co-simulation runs (COSIM_DURATION=S: simulated s per scenario,
#                     default the scenario's own sim.duration, 20 with --quick)
#      REPORT_ONLY=1  no build, no runs: rewrite report.md from the JSON files in OUT_DIR
# Exit codes: 0 ok, 2 a benchmark executable is missing (Google Benchmark not found), else the
# failing command's. bench_pagmo is optional (skipped with a note when pagmo2 was not found).
set -euo pipefail
cd "$(dirname "$0")/.."
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
export CCACHE_NOHASHDIR=${CCACHE_NOHASHDIR:-1}
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
quick=0
if [[ ${1:-} == --quick ]]; then
  quick=1
  shift
fi
benches=${BENCHES:-bench_plan bench_pagmo bench_quality bench_scaling bench_engine}
out=${OUT_DIR:-build/bench}
cosim=${COSIM:-1}
cosim_duration=${COSIM_DURATION:-}
if ((quick)); then
  export SWARMDRIVE_BENCH_MIN_TIME=${SWARMDRIVE_BENCH_MIN_TIME:-0.3}
  export SWARMDRIVE_BENCH_RUNS=${SWARMDRIVE_BENCH_RUNS:-5}
  export SWARMDRIVE_BENCH_SEEDS=${SWARMDRIVE_BENCH_SEEDS:-2}
  cosim_duration=${cosim_duration:-20}
  gb_quick=(--benchmark_min_time=0.2)  # for the cases without their own MinTime (bench_engine)
else
  gb_quick=()
fi
mkdir -p "$out"
start_s=$SECONDS
if [[ -n ${REPORT_ONLY:-} ]]; then
  build=
elif [[ -n ${BUILD_DIR:-} ]]; then
  cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release >/dev/null
  core=(swarmdrive)
  for b in $benches; do [[ $b == bench_pagmo ]] || core+=("$b"); done
  cmake --build "$BUILD_DIR" -j "$(nproc)" --target "${core[@]}"
  # bench_pagmo is no target when pagmo2 was not found (CMake said so): not an error.
  if [[ " $benches " == *" bench_pagmo "* ]]; then
    cmake --build "$BUILD_DIR" -j "$(nproc)" --target bench_pagmo ||
      echo "note: bench_pagmo not built (pagmo2 not found?)" >&2
  fi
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
  if [[ ! -x $exe ]]; then
    if [[ $b == bench_pagmo ]]; then
      echo "note: $exe missing (pagmo2 not found at configure time): comparison skipped" >&2
      rm -f "$out/$b.json"
      continue
    fi
    echo "missing $exe (Google Benchmark not found at configure time?)" >&2
    exit 2
  fi
  echo "== $b" >&2
  "$exe" --benchmark_format=console --benchmark_out_format=json \
    --benchmark_out="$out/$b.json" "${gb_quick[@]}" "$@"
done

# Co-simulation: every shipped scenario headless, one planner thread (the default).
if [[ -z ${REPORT_ONLY:-} && $cosim != 0 ]]; then
  rm -rf "$out/cosim"
  mkdir -p "$out/cosim"
  for ini in scenarios/*.ini; do
    name=$(basename "$ini" .ini)
    echo "== co-simulation $name${cosim_duration:+ (${cosim_duration} s)}" >&2
    args=(run "$ini" --out "$out/cosim/$name" --overwrite)
    [[ -n $cosim_duration ]] && args+=(--duration "$cosim_duration")
    rc=0
    # /usr/bin/time: the process's CPU time (user + sys), the uncontended cost on a loaded machine
    if [[ -x /usr/bin/time ]]; then
      /usr/bin/time -f "%e %U %S" -o "$out/cosim/$name.time" \
        "$build/swarmdrive" "${args[@]}" >"$out/cosim/$name.log" 2>&1 || rc=$?
    else
      "$build/swarmdrive" "${args[@]}" >"$out/cosim/$name.log" 2>&1 || rc=$?
    fi
    echo "$rc" >"$out/cosim/$name.rc"
    tail -2 "$out/cosim/$name.log" | head -1 >&2
  done
fi
echo "benchmarks took $((SECONDS - start_s)) s" >&2

/usr/bin/python3 - "$out" "$quick" <<'EOF'
import datetime, glob, json, math, os, subprocess, sys

out, quick = sys.argv[1], sys.argv[2] == "1"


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


SCALE = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}


def ms(b):
    return b["real_time"] * SCALE[b.get("time_unit", "ns")]


def cpu_ms(b):
    return b["cpu_time"] * SCALE[b.get("time_unit", "ns")]


def slope(xs, ys):
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx else 0.0


def f(v, p=2):
    return "—" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.{p}f}"


lines = ["# swarmdrive benchmarks", ""]
cpu = "unknown"
with open("/proc/cpuinfo") as fh:
    for line in fh:
        if line.startswith("model name"):
            cpu = line.split(":", 1)[1].strip()
            break
mhz = subprocess.run(["sh", "-c", "lscpu | sed -n 's/^CPU max MHz: *//p;s/^CPU MHz: *//p' | head -1"],
                     capture_output=True, text=True).stdout.strip()
uptime = subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()
git = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True,
                     text=True).stdout.strip()
dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"],
                       capture_output=True, text=True).stdout.strip()
now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
lines += [f"- date: {now}{' (--quick)' if quick else ''}",
          f"- machine: {os.cpu_count()} CPUs (usable {len(os.sched_getaffinity(0))}), {cpu}"
          f"{f' ({float(mhz):.0f} MHz)' if mhz else ''}",
          f"- load when the report was written: `{uptime}`",
          f"- commit: {git or 'unknown'}{' + uncommitted changes' if dirty else ''}", "",
          "Wall times on a loaded machine include waiting for a CPU; the CPU columns (time the "
          "benchmark's main thread ran) are close to the uncontended single-thread time.", ""]

ctx, runs = load("bench_plan")
if runs:
    lines += ["## Planner::plan on the recorded snapshots (paper settings: 60 × 50, 25 poses)", "",
              "p50/p99: nearest rank over every plan of the run; speed-up = p50(1 thread) / "
              "p50(this).", "",
              "| snapshot | obstacles | start | threads | plans | p50 ms | p99 ms | mean ms | "
              "main-thread CPU ms | speed-up | valid initial | valid final | valid personal bests | "
              "iterations | evaluations | total cost | fallback |",
              "|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    p50_1 = {}
    for b in runs:
        if b["_args"].get("threads") == "1":
            p50_1[(b["_base"], b["_plain"][0])] = b["p50_ms"]
    for b in runs:
        scen = b["_plain"][0]
        start = "cold" if b["_base"] == "BM_PlanCold" else "warm"
        ref = p50_1.get((b["_base"], scen))
        sp = f"{ref / b['p50_ms']:.2f}×" if ref and b["p50_ms"] else "—"
        lines.append(f"| {scen} | {b.get('obstacles', float('nan')):.0f} | {start} | "
                     f"{b['_args'].get('threads')} | {b['iterations']} | "
                     f"{b['p50_ms']:.2f} | {b['p99_ms']:.2f} | {ms(b):.2f} | {cpu_ms(b):.2f} | {sp} | "
                     f"{b['valid_initial']:.1f} | {b['valid_final']:.1f} | "
                     f"{f(b.get('valid_personal_best'), 1)} | {f(b.get('pso_iterations'), 1)} | "
                     f"{b['evaluations']:.0f} | {b['total_cost']:.3f} | {b['fallback']:.2f} |")
    lines.append("")

ctx, runs = load("bench_pagmo")
vs = [b for b in runs if b["_base"] == "BM_VsPagmo"]
if vs:
    lines += ["## swarmdrive vs pagmo2 pso_gen: same problem, same initial swarm", "",
              "Cold-start problem of each snapshot as the planner builds it; both optimisers start "
              "from the planner's sampled 60 particles and run 50 generations (3,060 evaluations "
              "each), 1 thread, interleaved runs with the same seed index. Infeasible = penalty "
              "1e9 for pagmo (every invalid particle ranks below every valid one, as in "
              "swarmdrive's engine). *pagmo* = pso_gen with swarmdrive's settings (variant 3: "
              "inertia weight, r₁, r₂ per particle; gbest; ω 0.7298, η 1.49618, v_max 0.25); "
              "*pagmo default* = pso_gen's defaults (variant 5, lbest). Time = one optimisation "
              "(population/engine setup + 50 generations); cost = mean best Σ w·C over the runs "
              "(lower is better).", "",
              "| snapshot | obstacles | runs | ours p50 ms (CPU) | pagmo p50 ms (CPU) | pagmo default "
              "p50 ms (CPU) | ours cost | pagmo cost | pagmo default cost | ours ≤ pagmo | "
              "found ours / pagmo / default | feasible evals ours / pagmo / default | "
              "full plan p50 ms |",
              "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---|---:|"]
    for b in vs:
        lines.append(
            f"| {b['_plain'][0]} | {b['obstacles']:.0f} | {b['iterations']} | "
            f"{b['ours_p50_ms']:.2f} ({b['ours_cpu_p50_ms']:.2f}) | "
            f"{b['pagmo_p50_ms']:.2f} ({b['pagmo_cpu_p50_ms']:.2f}) | "
            f"{b['pagmo_default_p50_ms']:.2f} ({b['pagmo_default_cpu_p50_ms']:.2f}) | "
            f"{b['ours_cost']:.4f} | {b['pagmo_cost']:.4f} | {b['pagmo_default_cost']:.4f} | "
            f"{100 * b['ours_le_pagmo']:.0f} % | {b['ours_found']:.2f} / {b['pagmo_found']:.2f} / "
            f"{b['pagmo_default_found']:.2f} | {100 * b['ours_feasible']:.0f} / "
            f"{100 * b['pagmo_feasible']:.0f} / {100 * b['pagmo_default_feasible']:.0f} % | "
            f"{b['plan_ms_p50']:.2f} |")
    bad = [b["_plain"][0] for b in vs if b.get("same_as_planner", 1) != 1]
    lines.append("")
    if bad:
        lines += [f"**Warning**: the benchmark's replica of the cold start differs from "
                  f"Planner::plan on {', '.join(bad)} (planner.cpp changed?).", ""]
ov = [b for b in runs if b["_base"] == "BM_Overhead"]
if ov:
    lines += ["### Optimiser overhead per evaluation (trivial cost Σ x², d = 48, 60 × 50, 1 thread)",
              "", "| optimiser | time per run µs | CPU ns / evaluation |", "|---|---:|---:|"]
    for b in ov:
        lines.append(f"| {b.get('label', b['_args'].get('solver'))} | {b['real_time']:.0f} | "
                     f"{b['ns_per_eval']:.0f} |")
    lines.append("")

ctx, runs = load("bench_quality")
if runs:
    lines += ["## Quality: the paper's budget against a 20× budget", "",
              "Cold plans, 60 particles × 50 iterations against 240 × 250 (≈ 20× the "
              "evaluations), seeds 1 … S each. Ratio = cost(60 × 50) / the best cost of any "
              "240 × 250 run (1.000 = as good; lower cost is better).", "",
              "| snapshot | obstacles | seeds | ratio mean | ratio best | ratio worst | cost 60×50 "
              "(mean) | cost 240×250 (mean / best) | ms 60×50 | ms 240×250 | fallbacks |",
              "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for b in runs:
        lines.append(f"| {b['_plain'][0]} | {b['obstacles']:.0f} | {b['seeds']:.0f} | "
                     f"{b['ratio_mean']:.3f} | {b['ratio_min']:.3f} | {b['ratio_max']:.3f} | "
                     f"{b['small_cost_mean']:.4f} | {b['large_cost_mean']:.4f} / "
                     f"{b['reference']:.4f} | {b['small_ms']:.1f} | {b['large_ms']:.0f} | "
                     f"{b['small_fallback']:.0f} / {b['large_fallback']:.0f} |")
    lines.append("")

# Issue 13's done-when, one row per snapshot: the quality runs (cold, 60 × 50 with the current
# defaults, seeds 1 … S) for the valid counts, iterations and costs; bench_plan's cold plans for
# p50 / p99 on 1 and 2 threads.
_, qruns = load("bench_quality")
_, pruns = load("bench_plan")
if qruns:
    cold = {(b["_plain"][0], b["_args"].get("threads")): b for b in pruns
            if b["_base"] == "BM_PlanCold"}
    lines += ["## Per snapshot: valid particles, iterations used, cost against today and 20×", "",
              "Cold plans with the current defaults, seeds 1 … S (means). *vs today* = cost / "
              "cost of the session-start defaults before issue 13 (all 50 iterations, old swarm "
              "dynamics; same seed; ≤ 1.010 is the issue's bar), *vs 20×* = cost / best cost of "
              "240 × 250 (≤ 1.030). p50 / p99 from the cold plans of bench_plan (seed 1).", "",
              "| snapshot | obstacles | valid initial | valid final | valid personal bests | "
              "iterations used | cost | vs today mean (worst) | vs 20× mean (worst) | "
              "1 thread p50 / p99 ms | 2 threads p50 / p99 ms |",
              "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for b in qruns:
        name = b["_plain"][0]
        tt = []
        for t in ("1", "2"):
            c = cold.get((name, t))
            tt.append(f"{c['p50_ms']:.2f} / {c['p99_ms']:.2f}" if c else "—")
        lines.append(f"| {name} | {b['obstacles']:.0f} | {f(b.get('small_valid_initial'), 1)} | "
                     f"{f(b.get('small_valid_final'), 1)} | "
                     f"{f(b.get('small_valid_personal_best'), 1)} | "
                     f"{f(b.get('small_iterations'), 1)} | {b['small_cost_mean']:.4f} | "
                     f"{f(b.get('today_ratio_mean'), 3)} ({f(b.get('today_ratio_max'), 3)}) | "
                     f"{b['ratio_mean']:.3f} ({b['ratio_max']:.3f}) | {tt[0]} | {tt[1]} |")
    lines.append("")

ctx, runs = load("bench_scaling")
if runs:
    lines += ["## Scaling (synthetic three-lane road, cold start, 1 thread)", "",
              "Growth is read from the main thread's CPU time (robust against other load): "
              "*per unit* = CPU ms / x at the smallest and the largest x; *marginal* = ΔCPU ms / Δx "
              "between the first two and the last two points; *exponent* = ln(t_last / t_first) / "
              "ln(x_last / x_first) (1 = linear, < 1 = better than linear; with a fixed cost per "
              "plan it is below 1 even for a linear term).", ""]
    growth = []
    for base, arg, title in [("BM_Obstacles", "obstacles", "obstacle count"),
                             ("BM_Particles", "particles", "particles (20 obstacles)"),
                             ("BM_Iterations", "iterations", "iterations (20 obstacles)"),
                             ("BM_Poses", "poses", "poses (20 obstacles)")]:
        rows = [b for b in runs if b["_base"] == base]
        if not rows:
            continue
        xs = [int(b["_args"][arg]) for b in rows]
        ys = [ms(b) for b in rows]
        cs = [cpu_ms(b) for b in rows]
        lines += [f"### {title}", "", f"| {arg} | mean ms | p50 ms | CPU ms | evaluations | "
                  "µs/eval (wall) | valid final | fallback |", "|---:|---:|---:|---:|---:|---:|---:|---:|"]
        for x, y, c, b in zip(xs, ys, cs, rows):
            lines.append(f"| {x} | {y:.2f} | {b['p50_ms']:.2f} | {c:.2f} | {b['evaluations']:.0f} | "
                         f"{b['us_per_eval']:.2f} | {b['valid_final']:.1f} | {b['fallback']:.2f} |")
        lo = (cs[1] - cs[0]) / (xs[1] - xs[0]) if len(xs) > 1 else float("nan")
        hi = (cs[-1] - cs[-2]) / (xs[-1] - xs[-2]) if len(xs) > 1 else float("nan")
        ex = math.log(cs[-1] / cs[0]) / math.log(xs[-1] / xs[0]) if len(xs) > 1 and cs[0] > 0 else float("nan")
        lines += ["", f"Least-squares slope {slope(xs, cs):.4f} CPU ms per {arg[:-1]}; per unit "
                  f"{cs[0] / xs[0]:.4f} ms at {xs[0]}, {cs[-1] / xs[-1]:.4f} ms at {xs[-1]}; "
                  f"marginal {lo:.4f} → {hi:.4f} ms; exponent {ex:.2f}.", ""]
        growth.append((arg, xs[0], xs[-1], cs[0] / xs[0], cs[-1] / xs[-1], lo, hi, ex))
    if growth:
        lines += ["### Growth summary (CPU ms)", "",
                  "| variable | range | per unit small → large | marginal small → large | "
                  "exponent | no worse than linear |", "|---|---|---:|---:|---:|---|"]
        for arg, x0, x1, u0, u1, lo, hi, ex in growth:
            ok = "yes" if ex <= 1.1 else "no"
            lines.append(f"| {arg} | {x0} … {x1} | {u0:.4f} → {u1:.4f} | {lo:.4f} → {hi:.4f} | "
                         f"{ex:.2f} | {ok} |")
        lines.append("")
    far = [b for b in runs if b["_base"] == "BM_FarObstacles"]
    if far:
        base_c = cpu_ms(far[0])
        lines += ["### Culling: 20 obstacles near + N out of reach (600–1800 m ahead)", "",
                  "| far obstacles | mean ms | CPU ms | Δ CPU ms vs 0 | CPU µs per far obstacle | "
                  "valid final |", "|---:|---:|---:|---:|---:|---:|"]
        for b in far:
            n = int(b["_args"]["far"])
            d = cpu_ms(b) - base_c
            per = f"{1000 * d / n:.2f}" if n else "—"
            lines.append(f"| {n} | {ms(b):.2f} | {cpu_ms(b):.2f} | {d:+.2f} | {per} | "
                         f"{b['valid_final']:.1f} |")
        near = [b for b in runs if b["_base"] == "BM_Obstacles"]
        if len(near) > 1:
            xs = [int(b["_args"]["obstacles"]) for b in near]
            s = slope(xs, [cpu_ms(b) for b in near])
            lines += ["", f"For comparison, an obstacle within reach costs {1000 * s:.1f} CPU µs per "
                      "plan (least-squares slope of the obstacle-count table).", ""]
        else:
            lines.append("")

ctx, runs = load("bench_engine")
if runs:
    lines += ["## SwarmEngine overhead (Σx², d = 48, 60 particles, 50 iterations)", "",
              "ns/eval: wall (and main-thread CPU) time per evaluation of a whole run.", "",
              "| benchmark | draws | threads | time | main-thread CPU | ns/eval (CPU) or step |",
              "|---|---|---:|---:|---:|---|"]
    for b in runs:
        draws = "per particle" if b["_args"].get("per_particle") == "1" else "per dimension"
        if "ns_per_eval" in b and b.get("evaluations"):
            cpu_ns = b["cpu_time"] * SCALE[b.get("time_unit", "ns")] * 1e6 / b["evaluations"]
            extra = f"{b['ns_per_eval']:.0f} ({cpu_ns:.0f})"
        else:
            extra = b.get("label", "")
        lines.append(f"| {b['_base']} | {draws} | {b['_args'].get('threads')} | "
                     f"{b['real_time']:.1f} {b['time_unit']} | {b['cpu_time']:.1f} {b['time_unit']} | "
                     f"{extra} |")
    lines.append("")

cos = sorted(glob.glob(os.path.join(out, "cosim", "*", "summary.json")))
if cos:
    keys = ["sumo", "world", "plan", "safety", "record", "other", "startup"]
    lines += ["## Co-simulation (shipped scenarios, headless, 1 planner thread)", "",
              "Real-time factor = simulated s / wall s (target ≥ 20); RTF on CPU time = simulated "
              "s / the process's user + sys CPU s (SUMO runs in-process: with one planner thread "
              "this is the single-core figure without the waiting for a CPU). Time split from "
              "summary.json `timing_s` (wall s, share of the wall time).", "",
              "Valid counts and iterations: means over the plans of cycles.csv (valid initial → "
              "final / personal bests; stop: share of plans stopped by stagnation).", "",
              "| scenario | sim s | wall s | real-time factor | CPU s | RTF on CPU time | cycles | "
              "plan p50 / p99 ms | valid initial → final / personal bests | iterations | "
              "stagnation | outcome | goal | " + " | ".join(keys) + " |",
              "|---|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|---|---|" + "---:|" * len(keys)]
    for path in cos:
        with open(path) as fh:
            s = json.load(fh)
        name = os.path.basename(os.path.dirname(path))
        t = s.get("timing_s") or {}
        wall = s.get("wall_s") or 0.0
        split = [f"{t[k]:.2f} s ({100 * t[k] / wall:.0f} %)" if k in t and wall > 0 else "—"
                 for k in keys]
        pm = s.get("plan_ms", {})
        rtf = s.get("real_time_factor")
        cpu_s = None
        tpath = os.path.join(out, "cosim", name + ".time")
        if os.path.exists(tpath):
            try:
                with open(tpath) as fh:
                    e, u, sy = (float(v) for v in fh.read().split()[-3:])
                cpu_s = u + sy
            except ValueError:
                pass
        rtf_cpu = s.get("sim_time_s", 0) / cpu_s if cpu_s else None
        valid, iters, stag = "—", "—", "—"
        cpath = os.path.join(os.path.dirname(path), "cycles.csv")
        if os.path.exists(cpath):
            import csv
            with open(cpath, newline="") as fh:
                rows = [r for r in csv.DictReader(fh) if r.get("total_cost", "") != ""]
            if rows:
                def avg(col):
                    vals = [float(r[col]) for r in rows if r.get(col, "") != ""]
                    return sum(vals) / len(vals) if vals else None
                valid = f"{f(avg('valid_initial'), 1)} → {f(avg('valid_final'), 1)} / " \
                        f"{f(avg('valid_personal_best'), 1)}"
                iters = f(avg("iterations"), 1)
                if "stop_reason" in rows[0]:
                    stag = f"{100 * sum(r['stop_reason'] == 'stagnation' for r in rows) / len(rows):.0f} %"
        lines.append(f"| {name} | {s.get('sim_time_s', 0):.1f} | {wall:.1f} | "
                     f"{f(rtf, 1)} | {f(cpu_s, 1)} | {f(rtf_cpu, 1)} | {s.get('cycles', 0)} | {pm.get('p50', 0):.2f} / "
                     f"{pm.get('p99', 0):.2f} | {valid} | {iters} | {stag} | {s.get('outcome', '?')} | "
                     f"{'yes' if s.get('goal_reached') else 'no'} | " + " | ".join(split) + " |")
    lines.append("")

path = os.path.join(out, "report.md")
with open(path, "w") as fh:
    fh.write("\n".join(lines))
print(f"wrote {path}")
EOF
