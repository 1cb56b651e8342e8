// How a cold-start Planner::plan scales, on a synthetic straight three-lane road built in code
// (bench_common.hpp: synthetic_road; half the obstacles static cars parked beyond the kerbs,
// half moving at 12 m/s in the side lanes, all within the horizon). One thread.
//   BM_Obstacles/N:   N = 5 .. 200 obstacles, default options
//   BM_Particles/N:   N = 15 .. 240 particles, 20 obstacles
//   BM_Iterations/N:  N = 10 .. 200 iterations, 20 obstacles
//   BM_Poses/N:       N = 10, 25, 50 poses per trajectory (Δt = 0.3 s), 20 obstacles
//   BM_FarObstacles/N: the 20-obstacle road plus N = 0 .. 1000 cars 600–1800 m ahead, out of
//                     reach of every candidate (bench_common.hpp: add_far_obstacles): culling
// Counter us_per_eval = plan time / evaluations: flat when the cost is linear in evaluations.
#include <benchmark/benchmark.h>

#include <chrono>

#include "bench_common.hpp"
#include "swarmdrive/planner/planner.hpp"

namespace {

using swarmdrive::planner::Options;
using swarmdrive::planner::Plan;
using swarmdrive::planner::Planner;
using swarmdrive::planner::PlanStatus;

constexpr int kDefaultObstacles = 20;

void run_plans(benchmark::State& state, const Options& options,
               const swarmdrive::world::Snapshot& snap) {
  Planner planner(options);
  double evaluations = 0, valid_final = 0, fallback = 0, ms_total = 0;
  std::vector<double> ms;
  for (auto _ : state) {
    planner.reset();
    const auto t0 = std::chrono::steady_clock::now();
    Plan p = planner.plan(snap);
    const double t = swarmdrive::bench::ms_since(t0);
    ms.push_back(t);
    ms_total += t;
    evaluations += p.evaluations;
    valid_final += p.valid_final;
    fallback += p.status == PlanStatus::kFallback ? 1.0 : 0.0;
  }
  const auto avg = benchmark::Counter::kAvgIterations;
  state.counters["p50_ms"] = swarmdrive::bench::percentile(ms, 50.0);
  state.counters["evaluations"] = benchmark::Counter(evaluations, avg);
  state.counters["us_per_eval"] = evaluations > 0 ? 1000.0 * ms_total / evaluations : 0.0;
  state.counters["valid_final"] = benchmark::Counter(valid_final, avg);
  state.counters["fallback"] = benchmark::Counter(fallback, avg);
}

void BM_Obstacles(benchmark::State& state) {
  run_plans(state, Options{}, swarmdrive::bench::synthetic_road(static_cast<int>(state.range(0))));
}

void BM_Particles(benchmark::State& state) {
  Options o;
  o.particles = static_cast<int>(state.range(0));
  run_plans(state, o, swarmdrive::bench::synthetic_road(kDefaultObstacles));
}

void BM_Iterations(benchmark::State& state) {
  Options o;
  o.pso.max_iterations = static_cast<int>(state.range(0));
  run_plans(state, o, swarmdrive::bench::synthetic_road(kDefaultObstacles));
}

void BM_Poses(benchmark::State& state) {
  Options o;
  o.poses = static_cast<int>(state.range(0));
  run_plans(state, o, swarmdrive::bench::synthetic_road(kDefaultObstacles, o.poses, o.dt_s));
}

void BM_FarObstacles(benchmark::State& state) {
  auto snap = swarmdrive::bench::synthetic_road(kDefaultObstacles);
  swarmdrive::bench::add_far_obstacles(snap, static_cast<int>(state.range(0)));
  run_plans(state, Options{}, snap);
}

void common(benchmark::internal::Benchmark* b) {
  b->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(swarmdrive::bench::min_time_s(1.0));
}

}  // namespace

BENCHMARK(BM_Obstacles)
    ->ArgName("obstacles")
    ->Arg(5)
    ->Arg(10)
    ->Arg(20)
    ->Arg(50)
    ->Arg(100)
    ->Arg(200)
    ->Apply(common);
BENCHMARK(BM_Particles)
    ->ArgName("particles")
    ->Arg(15)
    ->Arg(30)
    ->Arg(60)
    ->Arg(120)
    ->Arg(240)
    ->Apply(common);
BENCHMARK(BM_Iterations)
    ->ArgName("iterations")
    ->Arg(10)
    ->Arg(25)
    ->Arg(50)
    ->Arg(100)
    ->Arg(200)
    ->Apply(common);
BENCHMARK(BM_Poses)->ArgName("poses")->Arg(10)->Arg(25)->Arg(50)->Apply(common);
BENCHMARK(BM_FarObstacles)->ArgName("far")->Arg(0)->Arg(50)->Arg(200)->Arg(1000)->Apply(common);

BENCHMARK_MAIN();
