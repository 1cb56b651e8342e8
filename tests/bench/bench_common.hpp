#pragma once
/// Helpers shared by the benchmark executables (tests/bench/bench_*.cpp): percentiles as
/// Google Benchmark statistics and counters, snapshot loading, a synthetic multi-lane road.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <map>
#include <string>
#include <vector>

#include "swarmdrive/geometry/polygon.hpp"
#include "swarmdrive/planner/options.hpp"
#include "swarmdrive/world/snapshot.hpp"
#include "swarmdrive/world/snapshot_json.hpp"

namespace swarmdrive::bench {

/// The planner's defaults at the start of issue 13's termination work ("today's plan" of the
/// issue): all 50 iterations (no stagnation rule, no budget), random initial velocities (±5 %),
/// per-coordinate velocity clamp with absorbing walls, final positions remembered.
inline planner::Options pre_issue13(planner::Options o = {}) {
  o.pso.initial_velocity_fraction = 0.05;
  o.warm_initial_velocity_fraction = 0.05;
  o.pso.scale_velocity = false;
  o.pso.stagnation_after_recovery = false;
  o.pso.time_budget_ms = 0.0;
  o.pso.stagnation_iterations = 0;
  o.pso.min_diversity = 0.0;
  o.remember_personal_bests = false;
  return o;
}

/// Nearest-rank percentile (q in [0, 100]) of the values; 0 for none.
inline double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double rank = std::ceil(q / 100.0 * static_cast<double>(v.size()));
  const auto i = static_cast<std::size_t>(std::clamp(rank, 1.0, static_cast<double>(v.size())));
  return v[i - 1];
}

/// Statistics over --benchmark_repetitions (added next to mean/median/stddev).
inline double p50_stat(const std::vector<double>& v) {
  return percentile(v, 50.0);
}
inline double p99_stat(const std::vector<double>& v) {
  return percentile(v, 99.0);
}

/// Minimum time per benchmark case (s): `normal`, or SWARMDRIVE_BENCH_MIN_TIME when set to a
/// positive number (scripts/bench.sh --quick sets 0.3). A benchmark's own MinTime() wins over
/// Google Benchmark's --benchmark_min_time flag, hence the variable.
inline double min_time_s(double normal) {
  const char* env = std::getenv("SWARMDRIVE_BENCH_MIN_TIME");
  const double v = env != nullptr ? std::atof(env) : 0.0;
  return v > 0.0 ? v : normal;
}

/// CPU time of the calling thread (ms): with one thread close to the uncontended wall time when
/// other processes compete for the CPUs.
inline double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

inline double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// tests/data/bench_<name>.json, loaded once per process (nullptr + message if missing).
inline const world::Snapshot* bench_snapshot(const std::string& name, std::string* error) {
  static std::map<std::string, world::Snapshot> cache;
  static std::map<std::string, std::string> errors;
  if (auto it = cache.find(name); it != cache.end()) return &it->second;
  if (auto it = errors.find(name); it != errors.end()) {
    *error = it->second;
    return nullptr;
  }
  const std::string path = std::string(SWARMDRIVE_TEST_DATA) + "/bench_" + name + ".json";
  try {
    return &cache.emplace(name, world::load_snapshot(path)).first->second;
  } catch (const std::exception& e) {
    *error = errors[name] = std::string(e.what()) + " (run scripts/record_bench_snapshots.sh)";
    return nullptr;
  }
}

/// A straight three-lane road along +x (lane width 3.5 m, ego lane centred on y = 0, lanes at
/// y = −3.5, 0, 3.5) with `obstacles` cars (4.5 × 1.8 m): the even ones static, parked beyond the
/// kerbs (y = ±6.4, just outside the driving area), the odd ones moving at 12 m/s in the two
/// side lanes. All are spread evenly over x in [5, 125] m (−15 .. 125 for the moving ones), i.e.
/// inside the 7.2 s horizon, so the density near the ego grows with the count (the planner's
/// culling grid would hide obstacles placed far away). The ego is at the origin at 12 m/s.
inline world::Snapshot synthetic_road(int obstacles, int poses = 25, double dt_s = 0.3) {
  world::Snapshot s;
  s.time_s = 0.0;
  s.ego.pose = {0.0, 0.0, 0.0};
  s.ego.speed_mps = 12.0;
  const double x0 = -30.0, x1 = 260.0, half_width = 5.25;
  s.area.rings.push_back(
      {{{x0, -half_width}, {x1, -half_width}, {x1, half_width}, {x0, half_width}}});
  s.area.reference.points = {{x0, 0.0}, {x1, 0.0}};
  s.mode.desired_speed_mps = 13.9;
  s.mode.speed_limit_mps = 13.9;
  const geometry::Polygon car = geometry::oriented_box({0.0, 0.0, 0.0}, 4.5, 1.8);
  const int n_static = (obstacles + 1) / 2;
  const int n_moving = obstacles / 2;
  for (int i = 0; i < obstacles; ++i) {
    world::Obstacle o;
    o.shape = car;
    o.prediction_dt_s = dt_s;
    if (i % 2 == 0) {
      const int k = i / 2;
      o.id = "static_" + std::to_string(k);
      o.is_static = true;
      const double x = 5.0 + 120.0 * (k + 0.5) / n_static;
      o.predicted = {{x, k % 2 == 0 ? 6.4 : -6.4, 0.0}};
    } else {
      const int k = i / 2;
      o.id = "moving_" + std::to_string(k);
      o.speed_mps = 12.0;
      const double x = -15.0 + 140.0 * (k + 0.5) / n_moving;
      const double y = k % 2 == 0 ? 3.5 : -3.5;
      for (int p = 0; p < poses; ++p) o.predicted.push_back({x + o.speed_mps * p * dt_s, y, 0.0});
    }
    s.obstacles.push_back(std::move(o));
  }
  return s;
}

/// Adds `count` cars far from every candidate trajectory (the 7.2 s horizon reaches < 200 m at
/// the synthetic road's 13.9 m/s limit): spread over x in [600, 1800] m on the three lanes'
/// lines, every other one moving away at 12 m/s with its predictions, the rest static. The
/// planner's culling should make them cost almost nothing.
inline void add_far_obstacles(world::Snapshot& s, int count, int poses = 25, double dt_s = 0.3) {
  const geometry::Polygon car = geometry::oriented_box({0.0, 0.0, 0.0}, 4.5, 1.8);
  for (int i = 0; i < count; ++i) {
    world::Obstacle o;
    o.id = "far_" + std::to_string(i);
    o.shape = car;
    o.prediction_dt_s = dt_s;
    const double x = 600.0 + 1200.0 * (i + 0.5) / count;
    const double y = 3.5 * static_cast<double>(i % 3 - 1);
    if (i % 2 == 0) {
      o.is_static = true;
      o.predicted = {{x, y, 0.0}};
    } else {
      o.speed_mps = 12.0;
      for (int p = 0; p < poses; ++p) o.predicted.push_back({x + o.speed_mps * p * dt_s, y, 0.0});
    }
    s.obstacles.push_back(std::move(o));
  }
}

}  // namespace swarmdrive::bench
