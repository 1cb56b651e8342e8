// The SwarmEngine's own overhead, with a trivial Problem (Σ x², always feasible) of the planner's
// size: d = 48 (24 controls × 2), 60 particles, 50 iterations. The argument selects the draws of
// u₁, u₂ (PsoOptions::per_particle_draws: 0 = per dimension, 1 = per particle); the second the
// pool size. Counter ns_per_eval = time / evaluations is the engine cost per particle update
// (velocity + position + memory + the parallel_for dispatch), i.e. what the planner pays on
// top of its evaluator.
//   BM_EngineRun:   initialise() + run() (51 evaluations per particle)
//   BM_EngineSteps: one iteration's steps separately (label says which); step 4 is iterate(),
//     the fused iteration run() uses (all four steps per particle in one pool batch)
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <chrono>
#include <cstdint>
#include <span>

#include "swarmdrive/common/random.hpp"
#include "swarmdrive/common/thread_pool.hpp"
#include "swarmdrive/planner/problem.hpp"
#include "swarmdrive/planner/swarm_engine.hpp"

namespace {

using swarmdrive::ThreadPool;
using swarmdrive::planner::PsoOptions;
using swarmdrive::planner::SwarmEngine;

constexpr int kDim = 48;
constexpr int kParticles = 60;
constexpr int kIterations = 50;

class Sphere : public swarmdrive::planner::Problem {
 public:
  int dimension() const override { return kDim; }
  void bounds(std::span<double> lower, std::span<double> upper) const override {
    for (int k = 0; k < kDim; ++k) {
      lower[k] = -5.0;
      upper[k] = 5.0;
    }
  }
  bool evaluate(std::span<const double> x, int, double* fitness) const override {
    double s = 0.0;
    for (const double v : x) s += v * v;
    *fitness = s;
    return true;
  }
};

Eigen::MatrixXd initial_positions() {
  auto rng = swarmdrive::make_stream(7, 0);
  Eigen::MatrixXd x(kDim, kParticles);
  for (int j = 0; j < kParticles; ++j) {
    for (int i = 0; i < kDim; ++i) x(i, j) = swarmdrive::uniform(rng, -5.0, 5.0);
  }
  return x;
}

PsoOptions options_for(const benchmark::State& state) {
  PsoOptions o;
  o.per_particle_draws = state.range(0) != 0;
  o.max_iterations = kIterations;
  return o;
}

void BM_EngineRun(benchmark::State& state) {
  const Sphere problem;
  ThreadPool pool(static_cast<int>(state.range(1)));
  SwarmEngine engine(problem, options_for(state), pool);
  const Eigen::MatrixXd x0 = initial_positions();
  double evaluations = 0, ns = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    engine.initialise(x0);
    const auto r = engine.run();
    ns += std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
    benchmark::DoNotOptimize(r.best_fitness);
    evaluations += r.evaluations;
  }
  state.counters["evaluations"] =
      benchmark::Counter(evaluations, benchmark::Counter::kAvgIterations);
  state.counters["ns_per_eval"] = evaluations > 0 ? ns / evaluations : 0.0;
  state.SetItemsProcessed(static_cast<std::int64_t>(evaluations));
}

void BM_EngineSteps(benchmark::State& state) {
  const Sphere problem;
  ThreadPool pool(static_cast<int>(state.range(1)));
  SwarmEngine engine(problem, options_for(state), pool);
  engine.initialise(initial_positions());
  const int step = static_cast<int>(state.range(2));
  static const char* const kNames[] = {"update_velocities", "update_positions", "evaluate",
                                       "update_memory", "iterate"};
  for (auto _ : state) {
    switch (step) {
      case 0:
        engine.update_velocities();
        break;
      case 1:
        engine.update_positions();
        break;
      case 2:
        engine.evaluate();
        break;
      case 3:
        engine.update_memory();
        break;
      default:
        engine.iterate();
        break;
    }
    benchmark::ClobberMemory();
  }
  state.SetLabel(kNames[step]);
  state.SetItemsProcessed(state.iterations() * kParticles);  // items/s = particle updates / s
}

}  // namespace

BENCHMARK(BM_EngineRun)
    ->ArgNames({"per_particle", "threads"})
    ->ArgsProduct({{0, 1}, {1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EngineSteps)
    ->ArgNames({"per_particle", "threads", "step"})
    ->ArgsProduct({{0, 1}, {1}, {0, 1, 2, 3, 4}})
    ->UseRealTime()
    ->Unit(benchmark::kNanosecond);

BENCHMARK(BM_EngineSteps)  // iterate() on the pool: the engine's dispatch cost per iteration
    ->ArgNames({"per_particle", "threads", "step"})
    ->ArgsProduct({{1}, {2}, {4}})
    ->UseRealTime()
    ->Unit(benchmark::kNanosecond);

BENCHMARK_MAIN();
