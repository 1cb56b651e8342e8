// Planner::plan on the five recorded snapshots (tests/data/bench_*.json, written by
// scripts/record_bench_snapshots.sh) at the paper's settings (default Options: 60 particles,
// 50 iterations, 25 poses), threads 1 and 2 (the benchmark argument).
//   BM_PlanCold: every plan a cold start (planner.reset() before each, untimed is negligible).
//   BM_PlanWarm: the co-simulation's steady state: the same scene replanned every 0.05 s with the
//     ego moved along the previous plan and the predictions advanced; restarts (untimed) from
//     the recorded snapshot every kWarmCycles cycles so the ego stays in the recorded area.
// Counters: obstacles (in the snapshot), p50_ms / p99_ms over the plans of the run (nearest rank),
// valid_initial, valid_final, valid_personal_best, pso_iterations (PSO iterations used),
// evaluations, total_cost, fallback (share of fallback plans), all per plan.
// With --benchmark_repetitions=N the p50/p99 statistics are also computed over repetitions.
#include <benchmark/benchmark.h>

#include <chrono>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "swarmdrive/planner/planner.hpp"
#include "swarmdrive/trajectory/rollout.hpp"

namespace {

using swarmdrive::bench::ms_since;
using swarmdrive::bench::percentile;
using swarmdrive::planner::Options;
using swarmdrive::planner::Plan;
using swarmdrive::planner::Planner;
using swarmdrive::planner::PlanStatus;
using swarmdrive::world::Snapshot;

constexpr double kCycleS = 0.05;  // co-simulation step (scenarios: step_length = 0.05)
constexpr int kWarmCycles = 40;   // 2 s of driving, then back to the recorded snapshot

struct Totals {
  std::vector<double> ms;
  double valid_initial = 0, valid_final = 0, valid_personal_best = 0, iterations = 0;
  double evaluations = 0, total_cost = 0, fallback = 0;

  void add(const Plan& p, double wall_ms) {
    ms.push_back(wall_ms);
    valid_initial += p.valid_initial;
    valid_final += p.valid_final;
    valid_personal_best += p.valid_personal_best;
    iterations += p.iterations;
    evaluations += p.evaluations;
    total_cost += p.total_cost;
    fallback += p.status == PlanStatus::kFallback ? 1.0 : 0.0;
  }
  void report(benchmark::State& state, const Snapshot& snap) const {
    const auto avg = benchmark::Counter::kAvgIterations;
    state.counters["obstacles"] = static_cast<double>(snap.obstacles.size());
    state.counters["p50_ms"] = percentile(ms, 50.0);
    state.counters["p99_ms"] = percentile(ms, 99.0);
    state.counters["valid_initial"] = benchmark::Counter(valid_initial, avg);
    state.counters["valid_final"] = benchmark::Counter(valid_final, avg);
    state.counters["valid_personal_best"] = benchmark::Counter(valid_personal_best, avg);
    state.counters["pso_iterations"] = benchmark::Counter(iterations, avg);
    state.counters["evaluations"] = benchmark::Counter(evaluations, avg);
    state.counters["total_cost"] = benchmark::Counter(total_cost, avg);
    state.counters["fallback"] = benchmark::Counter(fallback, avg);
  }
};

Options options_for(const benchmark::State& state) {
  Options o;  // the paper's settings
  o.threads = static_cast<int>(state.range(0));
  return o;
}

void BM_PlanCold(benchmark::State& state, const std::string& name) {
  std::string error;
  const Snapshot* snap = swarmdrive::bench::bench_snapshot(name, &error);
  if (snap == nullptr) {
    state.SkipWithError(error.c_str());
    return;
  }
  Planner planner(options_for(state));
  Totals totals;
  for (auto _ : state) {
    planner.reset();
    const auto t0 = std::chrono::steady_clock::now();
    Plan p = planner.plan(*snap);
    const double ms = ms_since(t0);
    totals.add(p, ms);
  }
  totals.report(state, *snap);
}

/// Moves `cur` forward by one cycle: time + 0.05 s, the ego where the previous plan puts it
/// (pose, speed, acceleration, yaw rate), moving obstacles' predictions re-based on the new time.
void advance(Snapshot& cur, const Snapshot& base, const Plan& prev) {
  cur.time_s += kCycleS;
  const auto& tr = prev.trajectory;
  const double t = cur.time_s - prev.start_time_s;
  const auto m =
      swarmdrive::trajectory::sample_motion(tr.start, tr.controls, tr.dt_s, tr.prefix, t);
  cur.ego.pose = m.pose;
  cur.ego.speed_mps = m.speed_mps;
  cur.ego.accel_mps2 = m.accel_mps2;
  const auto step = std::min(tr.kinematics.size() - 1, static_cast<std::size_t>(t / tr.dt_s));
  cur.ego.yaw_rate_radps = tr.kinematics[step].yaw_rate_radps;
  cur.ego.past_poses.clear();  // extrapolated from the state (the warm start keeps the history)
  const double elapsed = cur.time_s - base.time_s;
  for (std::size_t i = 0; i < cur.obstacles.size(); ++i) {
    const auto& o = base.obstacles[i];
    if (o.is_static) continue;
    auto& pred = cur.obstacles[i].predicted;
    for (std::size_t k = 0; k < pred.size(); ++k) {
      pred[k] = swarmdrive::world::predicted_pose(
          o, elapsed + static_cast<double>(k) * o.prediction_dt_s);
    }
  }
}

void BM_PlanWarm(benchmark::State& state, const std::string& name) {
  std::string error;
  const Snapshot* base = swarmdrive::bench::bench_snapshot(name, &error);
  if (base == nullptr) {
    state.SkipWithError(error.c_str());
    return;
  }
  Planner planner(options_for(state));
  Snapshot cur = *base;
  Plan prev = planner.plan(cur);
  int cycle = 0;
  Totals totals;
  double warm = 0;
  for (auto _ : state) {
    state.PauseTiming();
    if (++cycle > kWarmCycles) {
      planner.reset();
      cur = *base;
      prev = planner.plan(cur);
      cycle = 1;
    }
    advance(cur, *base, prev);
    state.ResumeTiming();
    const auto t0 = std::chrono::steady_clock::now();
    Plan p = planner.plan(cur);
    const double ms = ms_since(t0);
    totals.add(p, ms);
    warm += p.warm_started ? 1.0 : 0.0;
    prev = std::move(p);
  }
  totals.report(state, *base);
  state.counters["warm_started"] = benchmark::Counter(warm, benchmark::Counter::kAvgIterations);
}

void configure(benchmark::internal::Benchmark* b) {
  b->ArgName("threads")
      ->Arg(1)
      ->Arg(2)
      ->UseRealTime()
      ->Unit(benchmark::kMillisecond)
      ->MinTime(swarmdrive::bench::min_time_s(3.0))
      ->ComputeStatistics("p50", swarmdrive::bench::p50_stat)
      ->ComputeStatistics("p99", swarmdrive::bench::p99_stat);
}

}  // namespace

BENCHMARK_CAPTURE(BM_PlanCold, free_road, std::string("free_road"))->Apply(configure);
BENCHMARK_CAPTURE(BM_PlanCold, parked_cars, std::string("parked_cars"))->Apply(configure);
BENCHMARK_CAPTURE(BM_PlanCold, junction, std::string("junction"))->Apply(configure);
BENCHMARK_CAPTURE(BM_PlanCold, dense_multilane, std::string("dense_multilane"))->Apply(configure);
BENCHMARK_CAPTURE(BM_PlanCold, dense_traffic, std::string("dense_traffic"))->Apply(configure);
BENCHMARK_CAPTURE(BM_PlanWarm, free_road, std::string("free_road"))->Apply(configure);
BENCHMARK_CAPTURE(BM_PlanWarm, parked_cars, std::string("parked_cars"))->Apply(configure);
BENCHMARK_CAPTURE(BM_PlanWarm, junction, std::string("junction"))->Apply(configure);
BENCHMARK_CAPTURE(BM_PlanWarm, dense_multilane, std::string("dense_multilane"))->Apply(configure);
BENCHMARK_CAPTURE(BM_PlanWarm, dense_traffic, std::string("dense_traffic"))->Apply(configure);

BENCHMARK_MAIN();
