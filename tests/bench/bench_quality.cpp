// Solution quality at the paper's budget against a 20× budget, on each recorded snapshot
// (tests/data/bench_*.json): cold Planner::plan with 60 particles × 50 iterations (3,060
// evaluations) and with 240 particles × 250 iterations (60,240 evaluations, ≈ 20×), for S seeds
// each (planner.pso.seed = 1 .. S; SWARMDRIVE_BENCH_SEEDS=S, default 4), plus the plan of the
// session-start defaults before issue 13 (bench::pre_issue13(): all 50 iterations, the old swarm
// dynamics) as "today's plan". One benchmark iteration does all 3·S plans (the timing itself is
// not the point).
// Reference = the lowest total cost of any large-budget plan. Counters (costs are Σ w_k·C_k of the
// returned plan):
//   ratio_mean, ratio_min, ratio_max: small-budget cost / reference over the seeds (1 = as good as
//     the 20× budget; > 1 worse); small_cost_mean, large_cost_mean, reference;
//   small_ms, large_ms: mean wall time of one plan; small_fallback, large_fallback: plans without
//   a valid trajectory (left out of the ratios); obstacles;
//   today_cost_mean, today_ratio_mean / _max: cost(60 × 50) / cost(today's plan), same seed
//   (< 1: better than today); small_iterations: mean PSO iterations used by the 60 × 50 plan;
//   small_valid_initial / _final / _personal_best: its mean valid counts.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "swarmdrive/planner/planner.hpp"

namespace {

using swarmdrive::planner::Options;
using swarmdrive::planner::Plan;
using swarmdrive::planner::Planner;
using swarmdrive::planner::PlanStatus;

int seeds() {
  const char* env = std::getenv("SWARMDRIVE_BENCH_SEEDS");
  const int n = env != nullptr ? std::atoi(env) : 0;
  return n > 0 ? n : 4;
}

struct Runs {
  std::vector<double> cost;  ///< +inf for a fallback
  double ms = 0, fallback = 0;
  double iterations = 0, valid_initial = 0, valid_final = 0, valid_personal_best = 0;  ///< means
};

Runs plan_seeds(const swarmdrive::world::Snapshot& snap, int particles, int iterations, int n,
                Options o = Options{}) {
  Runs r;
  for (int s = 1; s <= n; ++s) {
    o.particles = particles;
    o.pso.max_iterations = iterations;
    o.pso.seed = static_cast<std::uint64_t>(s);
    Planner planner(o);
    const auto t0 = std::chrono::steady_clock::now();
    const Plan p = planner.plan(snap);
    r.ms += swarmdrive::bench::ms_since(t0) / n;
    const bool ok = p.status == PlanStatus::kOptimised;
    r.cost.push_back(ok ? p.total_cost : std::numeric_limits<double>::infinity());
    r.fallback += ok ? 0.0 : 1.0;
    r.iterations += static_cast<double>(p.iterations) / n;
    r.valid_initial += static_cast<double>(p.valid_initial) / n;
    r.valid_final += static_cast<double>(p.valid_final) / n;
    r.valid_personal_best += static_cast<double>(p.valid_personal_best) / n;
  }
  return r;
}

double mean_finite(const std::vector<double>& v) {
  double s = 0, n = 0;
  for (double x : v) {
    if (x < std::numeric_limits<double>::infinity()) {
      s += x;
      n += 1;
    }
  }
  return n > 0 ? s / n : -1.0;
}

void BM_Quality(benchmark::State& state, const std::string& name) {
  std::string error;
  const swarmdrive::world::Snapshot* snap = swarmdrive::bench::bench_snapshot(name, &error);
  if (snap == nullptr) {
    state.SkipWithError(error.c_str());
    return;
  }
  const int n = seeds();
  Runs small, large, today;
  for (auto _ : state) {
    small = plan_seeds(*snap, 60, 50, n);
    large = plan_seeds(*snap, 240, 250, n);
    today = plan_seeds(*snap, 60, 50, n, swarmdrive::bench::pre_issue13());
  }
  std::vector<double> vs_today;
  for (std::size_t k = 0; k < small.cost.size(); ++k) {
    if (small.cost[k] < std::numeric_limits<double>::infinity() &&
        today.cost[k] < std::numeric_limits<double>::infinity() && today.cost[k] > 0.0) {
      vs_today.push_back(small.cost[k] / today.cost[k]);
    }
  }
  const double ref = *std::min_element(large.cost.begin(), large.cost.end());
  std::vector<double> ratio;
  for (double c : small.cost) {
    if (c < std::numeric_limits<double>::infinity() &&
        ref < std::numeric_limits<double>::infinity() && ref > 0.0) {
      ratio.push_back(c / ref);
    }
  }
  state.counters["seeds"] = n;
  state.counters["obstacles"] = static_cast<double>(snap->obstacles.size());
  state.counters["reference"] = ref < std::numeric_limits<double>::infinity() ? ref : -1.0;
  state.counters["small_cost_mean"] = mean_finite(small.cost);
  state.counters["large_cost_mean"] = mean_finite(large.cost);
  state.counters["ratio_mean"] = ratio.empty() ? -1.0 : mean_finite(ratio);
  state.counters["ratio_min"] =
      ratio.empty() ? -1.0 : *std::min_element(ratio.begin(), ratio.end());
  state.counters["ratio_max"] =
      ratio.empty() ? -1.0 : *std::max_element(ratio.begin(), ratio.end());
  state.counters["small_ms"] = small.ms;
  state.counters["large_ms"] = large.ms;
  state.counters["small_fallback"] = small.fallback;
  state.counters["today_cost_mean"] = mean_finite(today.cost);
  state.counters["today_ratio_mean"] = vs_today.empty() ? -1.0 : mean_finite(vs_today);
  state.counters["today_ratio_max"] =
      vs_today.empty() ? -1.0 : *std::max_element(vs_today.begin(), vs_today.end());
  state.counters["today_fallback"] = today.fallback;
  state.counters["small_iterations"] = small.iterations;
  state.counters["small_valid_initial"] = small.valid_initial;
  state.counters["small_valid_final"] = small.valid_final;
  state.counters["small_valid_personal_best"] = small.valid_personal_best;
  state.counters["large_fallback"] = large.fallback;
}

void configure(benchmark::internal::Benchmark* b) {
  b->UseRealTime()->Unit(benchmark::kMillisecond)->Iterations(1);
}

}  // namespace

BENCHMARK_CAPTURE(BM_Quality, free_road, std::string("free_road"))->Apply(configure);
BENCHMARK_CAPTURE(BM_Quality, parked_cars, std::string("parked_cars"))->Apply(configure);
BENCHMARK_CAPTURE(BM_Quality, junction, std::string("junction"))->Apply(configure);
BENCHMARK_CAPTURE(BM_Quality, dense_multilane, std::string("dense_multilane"))->Apply(configure);
BENCHMARK_CAPTURE(BM_Quality, dense_traffic, std::string("dense_traffic"))->Apply(configure);

BENCHMARK_MAIN();
