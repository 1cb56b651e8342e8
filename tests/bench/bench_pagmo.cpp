// swarmdrive's SwarmEngine against pagmo2's generational PSO (pagmo::pso_gen) on the SAME
// problem from the SAME initial swarm. Built only when CMake finds pagmo (tests/bench/
// CMakeLists.txt); pagmo is linked into this executable only.
//
// The problem: the planner's cold-start problem of a recorded snapshot (tests/data/bench_*.json),
// prepared exactly as Planner::plan does on a cold start (build_scene with no frozen controls,
// TrajectoryProblem, the Sampler's initial swarm: slot 0 the nominal sample, the others drawn
// from their own streams, resampled until min_valid_initial are valid; the same cycle seed).
// Both optimisers start from these 60 positions and their fitness (valid: Σ w_k·C_k).
//
// Constraints: pagmo's pso_gen has no constraint handling, so an infeasible x gets the constant
// penalty kPenalty (1e9, far above any valid cost). That ranks particles the way SwarmEngine does
// (every invalid particle is worse than every valid one, invalid ones are not ordered among
// themselves), with one difference: pagmo keeps an invalid personal best (its memory starts at
// the initial position whatever its fitness), where SwarmEngine has no x_p until the particle was
// valid once. A result is "found" when its best cost < kPenalty.
//
// Settings, both 1 thread, 60 particles, 50 generations (3000 evaluations after the 60 initial):
//   swarmdrive:     the planner's PsoOptions (w_v 0.7298, w_p = w_g 1.49618, |v| <= 0.25 range,
//                   u₁, u₂ per particle, global best), seed varied per run.
//   pagmo matched:  pso_gen(omega 0.7298, eta1 = eta2 1.49618, max_vel 0.25, variant 3 = inertia
//                   weight with r₁, r₂ the same for all components (= per-particle draws),
//                   neighb_type 1 = gbest), seed varied per run.
//   pagmo default:  pso_gen's defaults (variant 5 constriction, eta 2.05, max_vel 0.5, lbest
//                   topology with 4 neighbours).
//
//   BM_VsPagmo/<snapshot>: every benchmark iteration runs the three solvers one after another
//     with the same seed index (interleaved, so machine load hits all alike). Counters per solver
//     s in {ours, pagmo, pagmo_default}: <s>_p50_ms, <s>_mean_ms (wall time of one optimisation:
//     setup + initial swarm + 50 generations, the time a planning cycle spends in the optimiser),
//     <s>_cpu_p50_ms (the same in the thread's CPU time: the better estimate on a loaded machine),
//     <s>_cost (mean best cost over the runs that found a valid trajectory), <s>_found (share of
//     runs with one), <s>_evals, <s>_feasible (share of the optimiser's evaluations that were
//     feasible: infeasible ones stop early, so this drives the time); ours_le_pagmo: share of runs
//     where ours reached a cost <= pagmo matched; obstacles; plan_ms_p50: a full cold Planner::plan
//     of the snapshot for reference.
//   SWARMDRIVE_BENCH_RUNS=N sets the runs per snapshot (default 20).
//   BM_Overhead/solver:{0,1}: the optimiser alone on a trivial cost (Σ x², d = 48, always
//     feasible), 60 particles × 50 generations; counter ns_per_eval (thread CPU time per
//     evaluation, setup included). 0 = swarmdrive, 1 = pagmo matched.
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <map>
#include <memory>
#include <pagmo/algorithms/pso_gen.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/types.hpp>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "bench_common.hpp"
#include "swarmdrive/common/random.hpp"
#include "swarmdrive/common/thread_pool.hpp"
#include "swarmdrive/planner/evaluator.hpp"
#include "swarmdrive/planner/options.hpp"
#include "swarmdrive/planner/planner.hpp"
#include "swarmdrive/planner/sampler.hpp"
#include "swarmdrive/planner/scene.hpp"
#include "swarmdrive/planner/swarm_engine.hpp"
#include "swarmdrive/trajectory/rollout.hpp"

namespace {

namespace sp = swarmdrive::planner;
using swarmdrive::bench::ms_since;
using swarmdrive::bench::percentile;
using Clock = std::chrono::steady_clock;

/// Fitness pagmo sees for an infeasible decision vector (far above any valid Σ w_k·C_k).
constexpr double kPenalty = 1e9;

/// Any swarmdrive Problem as a pagmo user-defined problem (default-constructible, cheap to copy).
struct PagmoUdp {
  const sp::Problem* problem = nullptr;
  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    double f = 0.0;
    const bool ok = problem->evaluate(std::span<const double>(x.data(), x.size()), 0, &f);
    return {ok && !std::isnan(f) ? f : kPenalty};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    const auto d = static_cast<std::size_t>(problem->dimension());
    pagmo::vector_double lo(d), hi(d);
    problem->bounds(lo, hi);
    return {lo, hi};
  }
  std::string get_name() const { return "swarmdrive problem"; }
};

/// A Problem that counts the feasible evaluations of another (single-threaded use). The share of
/// feasible evaluations explains time differences: an infeasible trajectory stops at its first
/// violated constraint, a feasible one computes every cost term.
class Counting : public sp::Problem {
 public:
  explicit Counting(const sp::Problem& inner) : inner_(inner) {}
  int dimension() const override { return inner_.dimension(); }
  void bounds(std::span<double> lower, std::span<double> upper) const override {
    inner_.bounds(lower, upper);
  }
  bool evaluate(std::span<const double> x, int worker, double* fitness) const override {
    ++calls;
    const bool ok = inner_.evaluate(x, worker, fitness);
    feasible += ok ? 1 : 0;
    return ok;
  }
  mutable long calls = 0, feasible = 0;

 private:
  const sp::Problem& inner_;
};

/// The planner's cold-start problem of one snapshot and its initial swarm (see the header).
struct ColdStart {
  sp::Options options;
  swarmdrive::world::Snapshot snapshot;
  sp::Scene scene;
  std::unique_ptr<sp::TrajectoryProblem> problem;
  Eigen::MatrixXd x0;      ///< d × N initial positions
  Eigen::VectorXd f0;      ///< N fitness (kPenalty if invalid)
  std::uint64_t seed = 0;  ///< the planner's seed of its first cycle
};

/// Planner.cpp's make_prefix (anonymous there): the two controls before pose 0.
swarmdrive::trajectory::Prefix make_prefix(const swarmdrive::world::EgoState& ego, double dt) {
  const std::size_t n = ego.past_poses.size();
  if (n >= 2 && std::abs(ego.past_dt_s - dt) < 1e-9) {
    return swarmdrive::trajectory::prefix_from_poses(ego.past_poses[n - 2], ego.past_poses[n - 1],
                                                     ego.pose);
  }
  const double v = ego.speed_mps;
  const double curvature = std::abs(v) > 0.1 ? ego.yaw_rate_radps / v : 0.0;
  return swarmdrive::trajectory::prefix_from_state(v, ego.accel_mps2, curvature, dt);
}

std::unique_ptr<ColdStart> make_cold_start(const swarmdrive::world::Snapshot& snap) {
  auto c = std::make_unique<ColdStart>();
  c->snapshot = snap;
  const sp::Options& opt = c->options;
  const int n = opt.controls();
  c->scene =
      sp::build_scene(c->snapshot, opt, snap.ego.pose, make_prefix(snap.ego, opt.dt_s), {}, 0.0);
  c->problem = std::make_unique<sp::TrajectoryProblem>(c->scene, 1);
  const sp::Sampler sampler(c->scene);
  const int d = c->problem->dimension();
  const int particles = opt.particles;
  c->seed = swarmdrive::splitmix64(opt.pso.seed + 0x5EEDULL * 1);  // Planner: cycle 0
  c->x0.resize(d, particles);
  c->f0.setConstant(particles, kPenalty);
  std::vector<swarmdrive::Rng> rngs;
  for (int k = 0; k < particles; ++k) {
    rngs.push_back(swarmdrive::make_stream(c->seed, static_cast<std::uint64_t>(k)));
  }
  std::vector<swarmdrive::trajectory::Control> buf(static_cast<std::size_t>(n));
  std::vector<std::uint8_t> valid(static_cast<std::size_t>(particles), 0);
  auto sample = [&](int k, bool first) {
    auto& r = rngs[static_cast<std::size_t>(k)];
    const sp::SampleSpec spec = first && k == 0 ? sampler.nominal() : sampler.draw(r);
    sampler.generate(spec, r, buf);
    c->problem->to_decision(buf,
                            std::span<double>(c->x0.col(k).data(), static_cast<std::size_t>(d)));
    double f = 0.0;
    valid[static_cast<std::size_t>(k)] = c->problem->evaluate(
        std::span<const double>(c->x0.col(k).data(), static_cast<std::size_t>(d)), 0, &f);
    c->f0[k] = valid[static_cast<std::size_t>(k)] ? f : kPenalty;
  };
  for (int k = 0; k < particles; ++k) sample(k, true);
  for (int round = 1; std::count(valid.begin(), valid.end(), 1) < opt.min_valid_initial &&
                      round < opt.max_sampling_rounds;
       ++round) {
    for (int k = 0; k < particles; ++k) {
      if (!valid[static_cast<std::size_t>(k)]) sample(k, false);
    }
  }
  return c;
}

/// The cold start of tests/data/bench_<name>.json, built once per process.
const ColdStart* cold_start(const std::string& name, std::string* error) {
  static std::map<std::string, std::unique_ptr<ColdStart>> cache;
  if (auto it = cache.find(name); it != cache.end()) return it->second.get();
  const swarmdrive::world::Snapshot* snap = swarmdrive::bench::bench_snapshot(name, error);
  if (snap == nullptr) return nullptr;
  return cache.emplace(name, make_cold_start(*snap)).first->second.get();
}

struct Outcome {
  double ms = 0.0;
  double cpu_ms = 0.0;                                    ///< calling thread's CPU time
  double cost = std::numeric_limits<double>::infinity();  ///< best cost, +inf: none valid
  double evals = 0.0;
};

Outcome run_ours(const sp::Problem& problem, const Eigen::MatrixXd& x0, sp::PsoOptions pso,
                 std::uint64_t seed, swarmdrive::ThreadPool& pool) {
  pso.seed = seed;
  const double c0 = swarmdrive::bench::thread_cpu_ms();
  const auto t0 = Clock::now();
  sp::SwarmEngine engine(problem, pso, pool);
  engine.initialise(x0);
  const sp::PsoResult r = engine.run();
  Outcome o;
  o.ms = ms_since(t0);
  o.cpu_ms = swarmdrive::bench::thread_cpu_ms() - c0;
  o.cost = r.found ? r.best_fitness : std::numeric_limits<double>::infinity();
  o.evals = r.evaluations;
  return o;
}

/// pso_gen from the given swarm (x0 columns, their fitness f0 counted as evaluations here too).
Outcome run_pagmo(const sp::Problem& problem, const Eigen::MatrixXd& x0, const Eigen::VectorXd& f0,
                  const pagmo::pso_gen& algo) {
  const double c0 = swarmdrive::bench::thread_cpu_ms();
  const auto t0 = Clock::now();
  pagmo::population pop{pagmo::problem{PagmoUdp{&problem}}};
  pagmo::vector_double x(static_cast<std::size_t>(x0.rows()));
  for (Eigen::Index k = 0; k < x0.cols(); ++k) {
    std::copy(x0.col(k).data(), x0.col(k).data() + x0.rows(), x.begin());
    pop.push_back(x, {f0[k]});
  }
  pop = algo.evolve(std::move(pop));
  Outcome o;
  o.ms = ms_since(t0);
  o.cpu_ms = swarmdrive::bench::thread_cpu_ms() - c0;
  double best = pop.champion_f()[0];
  for (const auto& f : pop.get_f()) best = std::min(best, f[0]);
  o.cost = best < kPenalty ? best : std::numeric_limits<double>::infinity();
  o.evals = static_cast<double>(pop.get_problem().get_fevals() + x0.cols());
  return o;
}

pagmo::pso_gen pagmo_matched(const sp::PsoOptions& p, unsigned seed) {
  return pagmo::pso_gen(static_cast<unsigned>(p.max_iterations), p.w_v, p.w_p, p.w_g,
                        p.max_velocity_fraction, 3u, 1u, 4u, false, seed);
}
pagmo::pso_gen pagmo_default(const sp::PsoOptions& p, unsigned seed) {
  return pagmo::pso_gen(static_cast<unsigned>(p.max_iterations), 0.7298, 2.05, 2.05, 0.5, 5u, 2u,
                        4u, false, seed);
}

struct Series {
  std::vector<double> ms, cpu;
  double cost_sum = 0, found = 0, evals = 0, calls = 0, feasible = 0;
  void add(const Outcome& o, const Counting& counts) {
    calls += static_cast<double>(counts.calls);
    feasible += static_cast<double>(counts.feasible);
    ms.push_back(o.ms);
    cpu.push_back(o.cpu_ms);
    if (std::isfinite(o.cost)) {
      cost_sum += o.cost;
      found += 1;
    }
    evals += o.evals;
  }
  void report(benchmark::State& state, const std::string& prefix) const {
    const double n = static_cast<double>(ms.size());
    double sum = 0;
    for (double v : ms) sum += v;
    state.counters[prefix + "_p50_ms"] = percentile(ms, 50.0);
    state.counters[prefix + "_mean_ms"] = n > 0 ? sum / n : 0.0;
    state.counters[prefix + "_cpu_p50_ms"] = percentile(cpu, 50.0);
    state.counters[prefix + "_cost"] = found > 0 ? cost_sum / found : -1.0;
    state.counters[prefix + "_found"] = n > 0 ? found / n : 0.0;
    state.counters[prefix + "_evals"] = n > 0 ? evals / n : 0.0;
    state.counters[prefix + "_feasible"] = calls > 0 ? feasible / calls : 0.0;
  }
};

void BM_VsPagmo(benchmark::State& state, const std::string& name) {
  std::string error;
  const ColdStart* c = cold_start(name, &error);
  if (c == nullptr) {
    state.SkipWithError(error.c_str());
    return;
  }
  swarmdrive::ThreadPool pool(1);
  // Reference: the full cold plan (its optimiser run equals "ours" with run index 0's seed
  // replaced by the planner's).
  sp::Planner planner(c->options);
  std::vector<double> plan_ms;
  for (int i = 0; i < 3; ++i) {
    planner.reset();
    const auto t0 = Clock::now();
    const sp::Plan p = planner.plan(c->snapshot);
    plan_ms.push_back(ms_since(t0));
    benchmark::DoNotOptimize(p.total_cost);
  }
  const Outcome check = run_ours(*c->problem, c->x0, c->options.pso, c->seed, pool);
  {
    planner.reset();
    const sp::Plan p = planner.plan(c->snapshot);
    const bool same = std::isfinite(check.cost) == (p.status == sp::PlanStatus::kOptimised) &&
                      (!std::isfinite(check.cost) || std::abs(check.cost - p.total_cost) <=
                                                         1e-6 * (1.0 + std::abs(p.total_cost)));
    state.counters["same_as_planner"] = same ? 1.0 : 0.0;  // the replica of the cold start holds
  }
  Series ours, pagmo_m, pagmo_d;
  double le = 0, pairs = 0;
  std::uint64_t run = 0;
  for (auto _ : state) {
    const std::uint64_t seed = swarmdrive::splitmix64(c->seed + run);
    const auto pseed = static_cast<unsigned>(seed & 0xffffffffU);
    ++run;
    Counting ca(*c->problem), cb(*c->problem), cd(*c->problem);
    const Outcome a = run_ours(ca, c->x0, c->options.pso, seed, pool);
    const Outcome b = run_pagmo(cb, c->x0, c->f0, pagmo_matched(c->options.pso, pseed));
    const Outcome d = run_pagmo(cd, c->x0, c->f0, pagmo_default(c->options.pso, pseed));
    ours.add(a, ca);
    pagmo_m.add(b, cb);
    pagmo_d.add(d, cd);
    if (std::isfinite(a.cost) || std::isfinite(b.cost)) {
      pairs += 1;
      le += a.cost <= b.cost ? 1.0 : 0.0;
    }
  }
  ours.report(state, "ours");
  pagmo_m.report(state, "pagmo");
  pagmo_d.report(state, "pagmo_default");
  state.counters["ours_le_pagmo"] = pairs > 0 ? le / pairs : 0.0;
  state.counters["obstacles"] = static_cast<double>(c->snapshot.obstacles.size());
  state.counters["plan_ms_p50"] = percentile(plan_ms, 50.0);
  state.counters["initial_valid"] = static_cast<double>((c->f0.array() < kPenalty).count());
}

constexpr int kSphereDim = 48;

class Sphere : public sp::Problem {
 public:
  int dimension() const override { return kSphereDim; }
  void bounds(std::span<double> lower, std::span<double> upper) const override {
    std::fill(lower.begin(), lower.end(), -5.0);
    std::fill(upper.begin(), upper.end(), 5.0);
  }
  bool evaluate(std::span<const double> x, int, double* fitness) const override {
    double s = 0.0;
    for (const double v : x) s += v * v;
    *fitness = s;
    return true;
  }
};

void BM_Overhead(benchmark::State& state) {
  const Sphere problem;
  const sp::Options opt;  // 60 particles, 50 iterations, the planner's PsoOptions
  auto rng = swarmdrive::make_stream(7, 0);
  Eigen::MatrixXd x0(kSphereDim, opt.particles);
  Eigen::VectorXd f0(opt.particles);
  for (int j = 0; j < opt.particles; ++j) {
    for (int i = 0; i < kSphereDim; ++i) x0(i, j) = swarmdrive::uniform(rng, -5.0, 5.0);
    f0[j] = x0.col(j).squaredNorm();
  }
  swarmdrive::ThreadPool pool(1);
  const bool pagmo = state.range(0) != 0;
  double ns = 0, evals = 0;
  unsigned seed = 1;
  for (auto _ : state) {
    const Outcome o = pagmo ? run_pagmo(problem, x0, f0, pagmo_matched(opt.pso, seed++))
                            : run_ours(problem, x0, opt.pso, seed++, pool);
    benchmark::DoNotOptimize(o.cost);
    ns += o.cpu_ms * 1e6;
    evals += o.evals;
  }
  state.counters["ns_per_eval"] = evals > 0 ? ns / evals : 0.0;
  state.counters["evaluations"] = benchmark::Counter(evals, benchmark::Counter::kAvgIterations);
  state.SetLabel(pagmo ? "pagmo pso_gen (variant 3, gbest)" : "swarmdrive SwarmEngine");
}

/// Runs per snapshot: SWARMDRIVE_BENCH_RUNS (default 20; scripts/bench.sh --quick uses 5).
int runs() {
  const char* env = std::getenv("SWARMDRIVE_BENCH_RUNS");
  const int n = env != nullptr ? std::atoi(env) : 0;
  return n > 0 ? n : 20;
}

void configure(benchmark::internal::Benchmark* b) {
  b->UseRealTime()->Unit(benchmark::kMillisecond)->Iterations(runs());
}

}  // namespace

BENCHMARK_CAPTURE(BM_VsPagmo, free_road, std::string("free_road"))->Apply(configure);
BENCHMARK_CAPTURE(BM_VsPagmo, parked_cars, std::string("parked_cars"))->Apply(configure);
BENCHMARK_CAPTURE(BM_VsPagmo, junction, std::string("junction"))->Apply(configure);
BENCHMARK_CAPTURE(BM_VsPagmo, dense_multilane, std::string("dense_multilane"))->Apply(configure);
BENCHMARK_CAPTURE(BM_VsPagmo, dense_traffic, std::string("dense_traffic"))->Apply(configure);
BENCHMARK(BM_Overhead)
    ->ArgName("solver")
    ->Arg(0)
    ->Arg(1)
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(swarmdrive::bench::min_time_s(1.0));

BENCHMARK_MAIN();
