#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "planner_swarm_test_problems.hpp"
#include "swarmdrive/planner/swarm_engine.hpp"
#include "thread_sync.hpp"

namespace swarmdrive::planner {
namespace {

using testing::ConstrainedSphere;
using testing::Flat;
using testing::Infeasible;
using testing::Rastrigin;
using testing::SlowSphere;
using testing::Sphere;
using testing::uniform_positions;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

PsoResult solve(const Problem& problem, int particles, PsoOptions options, int threads = 1,
                Swarm* final_swarm = nullptr) {
  ThreadPool pool(threads);
  SwarmEngine engine(problem, options, pool);
  engine.initialise(uniform_positions(problem, particles, options.seed));
  PsoResult result = engine.run();
  if (final_swarm != nullptr) {
    *final_swarm = engine.swarm();
  }
  return result;
}

PsoOptions iterations(int n, std::uint64_t seed = 1) {
  PsoOptions o;
  o.max_iterations = n;
  o.seed = seed;
  return o;
}

// --- validation ---------------------------------------------------------------------------

struct BadOption {
  const char* field;
  std::function<void(PsoOptions&)> set;
};

TEST(PsoOptionsTest, DefaultsAreValid) {
  EXPECT_EQ(PsoOptions{}.validate(), "");
}

TEST(PsoOptionsTest, EveryBadFieldIsNamedWithItsValue) {
  const std::vector<BadOption> cases = {
      {"w_v", [](PsoOptions& o) { o.w_v = kNaN; }},
      {"w_v", [](PsoOptions& o) { o.w_v = -0.1; }},
      {"w_p", [](PsoOptions& o) { o.w_p = kInf; }},
      {"w_p", [](PsoOptions& o) { o.w_p = -1.0; }},
      {"w_g", [](PsoOptions& o) { o.w_g = -kInf; }},
      {"w_g", [](PsoOptions& o) { o.w_g = -2.0; }},
      {"max_velocity_fraction", [](PsoOptions& o) { o.max_velocity_fraction = 0.0; }},
      {"max_velocity_fraction", [](PsoOptions& o) { o.max_velocity_fraction = 1.5; }},
      {"max_velocity_fraction", [](PsoOptions& o) { o.max_velocity_fraction = kNaN; }},
      {"initial_velocity_fraction", [](PsoOptions& o) { o.initial_velocity_fraction = -0.1; }},
      {"initial_velocity_fraction", [](PsoOptions& o) { o.initial_velocity_fraction = 2.0; }},
      {"max_iterations", [](PsoOptions& o) { o.max_iterations = -1; }},
      {"target_fitness", [](PsoOptions& o) { o.target_fitness = kNaN; }},
      {"time_budget_ms", [](PsoOptions& o) { o.time_budget_ms = -5.0; }},
      {"time_budget_ms", [](PsoOptions& o) { o.time_budget_ms = kNaN; }},
      {"stagnation_iterations", [](PsoOptions& o) { o.stagnation_iterations = -3; }},
      {"stagnation_iterations", [](PsoOptions& o) { o.stagnation_iterations = 2000000000; }},
      {"stagnation_tolerance", [](PsoOptions& o) { o.stagnation_tolerance = -1e-6; }},
      {"min_diversity", [](PsoOptions& o) { o.min_diversity = -0.5; }},
  };
  const Sphere sphere(3);
  ThreadPool pool(1);
  for (const auto& c : cases) {
    PsoOptions o;
    c.set(o);
    const std::string message = o.validate();
    EXPECT_NE(message.find(std::string("pso.") + c.field + ":"), std::string::npos) << message;
    EXPECT_NE(message.find("got "), std::string::npos) << message;
    try {
      SwarmEngine engine(sphere, o, pool);
      ADD_FAILURE() << "no throw for " << c.field;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), message);
    }
  }
}

TEST(PsoOptionsTest, MessageCarriesTheValue) {
  PsoOptions o;
  o.w_p = -0.5;
  EXPECT_EQ(o.validate(), "pso.w_p: must be finite and >= 0, got -0.5");
  o = {};
  o.max_iterations = -7;
  EXPECT_EQ(o.validate(), "pso.max_iterations: must be >= 0, got -7");
}

TEST(PsoOptionsTest, FirstInvalidNamesTheFieldApartFromTheMessage) {
  PsoOptions o;
  EXPECT_FALSE(o.first_invalid().has_value());
  o.max_iterations = -7;
  o.min_diversity = -1.0;  // checked after max_iterations: not the first
  const auto invalid = o.first_invalid();
  ASSERT_TRUE(invalid.has_value());
  EXPECT_EQ(invalid->field, "max_iterations");
  EXPECT_EQ(invalid->message, "must be >= 0, got -7");
  EXPECT_EQ(o.validate(), "pso." + invalid->field + ": " + invalid->message);
}

TEST(PsoOptionsTest, BoundaryValuesAreValid) {
  PsoOptions o;
  o.w_v = 0.0;
  o.w_p = 0.0;
  o.w_g = 0.0;
  o.max_velocity_fraction = 1.0;
  o.initial_velocity_fraction = 0.0;
  o.max_iterations = 0;
  o.target_fitness = kInf;
  o.time_budget_ms = 0.0;
  o.stagnation_iterations = 0;
  o.stagnation_tolerance = 0.0;
  o.min_diversity = 0.0;
  EXPECT_EQ(o.validate(), "");
}

class BadBounds : public Problem {
 public:
  BadBounds(int d, double lo, double hi) : d_(d), lo_(lo), hi_(hi) {}
  int dimension() const override { return d_; }
  void bounds(std::span<double> lower, std::span<double> upper) const override {
    for (int k = 0; k < d_; ++k) {
      lower[k] = k == d_ - 1 ? lo_ : -1.0;
      upper[k] = k == d_ - 1 ? hi_ : 1.0;
    }
  }
  bool evaluate(std::span<const double>, int, double* f) const override {
    *f = 0.0;
    return true;
  }

 private:
  int d_;
  double lo_, hi_;
};

TEST(SwarmEngineTest, RejectsBadProblems) {
  ThreadPool pool(1);
  const PsoOptions o;
  EXPECT_THROW(SwarmEngine(BadBounds(0, -1.0, 1.0), o, pool), std::invalid_argument);
  EXPECT_THROW(SwarmEngine(BadBounds(-2, -1.0, 1.0), o, pool), std::invalid_argument);
  EXPECT_THROW(SwarmEngine(BadBounds(3, 1.0, 1.0), o, pool), std::invalid_argument);
  EXPECT_THROW(SwarmEngine(BadBounds(3, 2.0, 1.0), o, pool), std::invalid_argument);
  EXPECT_THROW(SwarmEngine(BadBounds(3, kNaN, 1.0), o, pool), std::invalid_argument);
  EXPECT_THROW(SwarmEngine(BadBounds(3, -1.0, kInf), o, pool), std::invalid_argument);
  try {
    SwarmEngine engine(BadBounds(3, 2.0, 1.0), o, pool);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bounds[2]"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(SwarmEngine(BadBounds(3, -1.0, 1.0), o, pool));
}

TEST(SwarmEngineTest, RejectsBadInitialSwarms) {
  const Sphere sphere(3);
  ThreadPool pool(1);
  SwarmEngine engine(sphere, PsoOptions{}, pool);
  EXPECT_THROW(engine.run(), std::logic_error);  // not initialised
  EXPECT_THROW(engine.initialise(Eigen::MatrixXd::Zero(2, 5)), std::invalid_argument);
  EXPECT_THROW(engine.initialise(Eigen::MatrixXd::Zero(4, 5)), std::invalid_argument);
  EXPECT_THROW(engine.initialise(Eigen::MatrixXd::Zero(3, 0)), std::invalid_argument);
  Eigen::MatrixXd nan_swarm = Eigen::MatrixXd::Zero(3, 5);
  nan_swarm(1, 2) = kNaN;
  EXPECT_THROW(engine.initialise(nan_swarm), std::invalid_argument);
  EXPECT_NO_THROW(engine.initialise(Eigen::MatrixXd::Zero(3, 1)));
}

// --- convergence --------------------------------------------------------------------------

TEST(SwarmEngineTest, SphereConverges) {
  // d = 10 on [-5, 5], 40 particles, 300 iterations: f < 1e-6 (observed ~1e-14).
  for (const std::uint64_t seed : {1, 2, 3, 4, 5}) {
    const PsoResult r = solve(Sphere(10), 40, iterations(300, seed));
    EXPECT_TRUE(r.found);
    EXPECT_LT(r.best_fitness, 1e-6) << "seed " << seed;
    EXPECT_EQ(r.iterations, 300);
    EXPECT_EQ(r.stop_reason, StopReason::kMaxIterations);
    EXPECT_EQ(r.evaluations, 40 * 301);
    ASSERT_EQ(r.best_position.size(), 10);
    EXPECT_LT(r.best_position.norm(), 1e-3);
  }
}

TEST(SwarmEngineTest, Rastrigin2dFindsTheGlobalOptimum) {
  // d = 2, 40 particles, 200 iterations: f < 1e-4 for seeds 1..5 (observed <= 2e-15).
  for (const std::uint64_t seed : {1, 2, 3, 4, 5}) {
    const PsoResult r = solve(Rastrigin(2), 40, iterations(200, seed));
    EXPECT_LT(r.best_fitness, 1e-4) << "seed " << seed;
    EXPECT_LT(r.best_position.cwiseAbs().maxCoeff(), 1e-3) << "seed " << seed;
  }
}

TEST(SwarmEngineTest, Rastrigin3dFindsTheGlobalOptimum) {
  // d = 3, 60 particles, 500 iterations: f < 1e-6 for seeds 1..4 (observed 0).
  for (const std::uint64_t seed : {1, 2, 3, 4}) {
    EXPECT_LT(solve(Rastrigin(3), 60, iterations(500, seed)).best_fitness, 1e-6) << seed;
  }
}

TEST(SwarmEngineTest, Rastrigin5dMostlyFindsTheGlobalOptimum) {
  // d = 5, 60 particles, 500 iterations, seeds 1..8: every run ends within the first rings of
  // local optima (f < 2.5, observed <= 0.995) and at least half reach f < 1e-6 (observed 4/8).
  int global = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const double f = solve(Rastrigin(5), 60, iterations(500, seed)).best_fitness;
    EXPECT_LT(f, 2.5) << "seed " << seed;
    global += f < 1e-6 ? 1 : 0;
  }
  EXPECT_GE(global, 4);
}

// --- constraints --------------------------------------------------------------------------

TEST(SwarmEngineTest, ConstrainedSphereReportsOnlyValidBests) {
  const ConstrainedSphere problem(5);
  ThreadPool pool(2);
  SwarmEngine engine(problem, iterations(200, 3), pool);
  engine.initialise(uniform_positions(problem, 30, 3));
  const Swarm& s = engine.swarm();
  const int n = 30;

  std::vector<bool> ever_valid(n);
  const auto check_memory = [&] {
    for (int i = 0; i < n; ++i) {
      ever_valid[i] = ever_valid[i] || s.valid[i] != 0;
      EXPECT_EQ(std::isinf(s.best_fitness[i]), !ever_valid[i]) << "particle " << i;
      EXPECT_EQ(s.valid[i] != 0, std::isfinite(s.fitness[i])) << "particle " << i;
      if (ever_valid[i]) {
        EXPECT_GE(s.best_position(0, i), 1.0) << "a personal best violates x0 >= 1";
      }
    }
    if (s.global_best >= 0) {
      EXPECT_GE(s.best_position(0, s.global_best), 1.0);
    }
  };
  check_memory();
  const int initially_invalid = n - s.count_valid();
  ASSERT_GT(initially_invalid, 0);
  ASSERT_GT(s.count_valid(), 0);

  for (int t = 0; t < 50; ++t) {
    const Eigen::MatrixXd before = s.position;
    const std::vector<std::uint8_t> was_valid = s.valid;
    const Eigen::VectorXd best_before = s.best_fitness;
    engine.update_velocities();
    engine.update_positions();
    engine.evaluate();
    for (int i = 0; i < n; ++i) {
      if (!was_valid[i]) {  // invalid particles keep moving
        EXPECT_NE((s.position.col(i) - before.col(i)).norm(), 0.0) << "t " << t << " i " << i;
      }
    }
    engine.update_memory();
    for (int i = 0; i < n; ++i) {
      if (!s.valid[i]) {  // an invalid position never touches the memory
        EXPECT_EQ(s.best_fitness[i], best_before[i]);
      }
    }
    check_memory();
  }

  const PsoResult r = engine.run();
  EXPECT_TRUE(r.found);
  EXPECT_EQ(r.valid_initial, n - initially_invalid);
  EXPECT_GE(r.best_position[0], 1.0);
  EXPECT_GE(r.best_fitness, 1.0);
  EXPECT_LT(r.best_fitness, 1.0 + 1e-4);
}

TEST(SwarmEngineTest, NeverValidSwarmKeepsMovingAndReportsNothing) {
  const Infeasible problem(4);
  PsoOptions o = iterations(10);
  o.w_v = 1.0;  // without memories only the inertia moves the particles
  ThreadPool pool(1);
  SwarmEngine engine(problem, o, pool);
  engine.initialise(Eigen::MatrixXd::Zero(4, 8));
  const Eigen::MatrixXd start = engine.swarm().position;
  const PsoResult r = engine.run();
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.valid_initial, 0);
  EXPECT_EQ(r.valid_final, 0);
  EXPECT_EQ(r.best_fitness, kInf);
  EXPECT_EQ(r.best_position.size(), 0);
  EXPECT_EQ(engine.swarm().global_best, -1);
  EXPECT_TRUE((engine.swarm().best_fitness.array() == kInf).all());
  EXPECT_GT((engine.swarm().position - start).norm(), 0.0);
}

TEST(SwarmEngineTest, MissingMemoriesContributeNothing) {
  // w_v = 0 and no personal or global best: the new velocity is exactly 0.
  PsoOptions o;
  o.w_v = 0.0;
  ThreadPool pool(1);
  const Infeasible problem(3);
  SwarmEngine engine(problem, o, pool);
  engine.initialise(uniform_positions(problem, 6, 1));
  engine.update_velocities();
  EXPECT_TRUE((engine.swarm().velocity.array() == 0.0).all());
}

TEST(SwarmEngineTest, GlobalBestParticleWithoutInertiaStaysAtRest) {
  // Particle at x = x_p = x_g with w_v = 0 gets v = 0; ties go to the lowest index.
  PsoOptions o;
  o.w_v = 0.0;
  ThreadPool pool(1);
  const Flat problem(3);
  SwarmEngine engine(problem, o, pool);
  engine.initialise(uniform_positions(problem, 6, 2));
  EXPECT_EQ(engine.swarm().global_best, 0);  // all fitnesses tie
  engine.update_velocities();
  EXPECT_TRUE((engine.swarm().velocity.col(0).array() == 0.0).all());
  EXPECT_GT(engine.swarm().velocity.col(1).norm(), 0.0);
}

TEST(SwarmEngineTest, GlobalBestIsTheLowestBestFitness) {
  ThreadPool pool(1);
  const Sphere problem(2);
  SwarmEngine engine(problem, PsoOptions{}, pool);
  Eigen::MatrixXd x(2, 4);
  x << 3, 1, -1, 2,  //
      0, 0, 0, 0;
  engine.initialise(x);
  EXPECT_EQ(engine.swarm().global_best, 1);  // particles 1 and 2 tie at f = 1
}

// --- movement -----------------------------------------------------------------------------

TEST(SwarmEngineTest, VelocitiesAreClampedAndWallsAbsorb) {
  PsoOptions o;
  o.w_v = 1.0;
  o.w_p = 4.0;
  o.w_g = 4.0;
  o.max_velocity_fraction = 0.3;
  o.initial_velocity_fraction = 1.0;
  const Sphere problem(6, 2.0);  // range 4: |v| <= 1.2
  ThreadPool pool(1);
  SwarmEngine engine(problem, o, pool);
  engine.initialise(uniform_positions(problem, 20, 9) * 1.5);  // some start clamped
  const Swarm& s = engine.swarm();
  EXPECT_LE(s.position.cwiseAbs().maxCoeff(), 2.0);
  EXPECT_LE(s.velocity.cwiseAbs().maxCoeff(), 4.0);  // initial: within ±1·range
  int walls = 0;
  for (int t = 0; t < 30; ++t) {
    engine.update_velocities();
    EXPECT_LE(s.velocity.cwiseAbs().maxCoeff(), 1.2 + 1e-12);
    const Eigen::MatrixXd moved = s.position + s.velocity;
    const Eigen::MatrixXd v = s.velocity;
    engine.update_positions();
    for (Eigen::Index i = 0; i < moved.size(); ++i) {
      if (std::abs(moved(i)) > 2.0) {
        ++walls;
        EXPECT_EQ(s.position(i), std::copysign(2.0, moved(i)));
        EXPECT_EQ(s.velocity(i), 0.0);
      } else {
        EXPECT_EQ(s.position(i), moved(i));
        EXPECT_EQ(s.velocity(i), v(i));
      }
    }
    engine.evaluate();
    engine.update_memory();
  }
  EXPECT_GT(walls, 0);
}

TEST(SwarmEngineTest, InitialVelocitiesFollowTheFraction) {
  PsoOptions o;
  o.initial_velocity_fraction = 0.1;
  const Sphere problem(5, 5.0);  // range 10: |v0| <= 1
  ThreadPool pool(1);
  SwarmEngine engine(problem, o, pool);
  engine.initialise(uniform_positions(problem, 50, 4));
  EXPECT_LE(engine.swarm().velocity.cwiseAbs().maxCoeff(), 1.0);
  EXPECT_GT(engine.swarm().velocity.cwiseAbs().maxCoeff(), 0.5);
  o.initial_velocity_fraction = 0.0;
  SwarmEngine at_rest(problem, o, pool);
  at_rest.initialise(uniform_positions(problem, 50, 4));
  EXPECT_TRUE((at_rest.swarm().velocity.array() == 0.0).all());
}

TEST(SwarmEngineTest, InitialPositionsAreClamped) {
  ThreadPool pool(1);
  const Sphere problem(2, 1.0);
  SwarmEngine engine(problem, PsoOptions{}, pool);
  Eigen::MatrixXd x(2, 2);
  x << 5, -0.5,  //
      -7, 0.25;
  engine.initialise(x);
  Eigen::MatrixXd expected(2, 2);
  expected << 1, -0.5,  //
      -1, 0.25;
  EXPECT_EQ(engine.swarm().position, expected);
}

// --- determinism --------------------------------------------------------------------------

TEST(SwarmEngineTest, BitIdenticalForAnyThreadCount) {
  PsoOptions o = iterations(80, 7);
  o.stagnation_iterations = 30;
  Swarm s1;
  const PsoResult r1 = solve(Rastrigin(5), 33, o, 1, &s1);
  for (const int threads : {2, 3, 4}) {
    Swarm s;
    const PsoResult r = solve(Rastrigin(5), 33, o, threads, &s);
    EXPECT_EQ(r.best_fitness, r1.best_fitness) << threads;
    EXPECT_EQ(r.best_position, r1.best_position) << threads;
    EXPECT_EQ(r.iterations, r1.iterations) << threads;
    EXPECT_EQ(r.stop_reason, r1.stop_reason) << threads;
    EXPECT_EQ(s.position, s1.position) << threads;
    EXPECT_EQ(s.velocity, s1.velocity) << threads;
    EXPECT_EQ(s.best_fitness, s1.best_fitness) << threads;
  }
}

TEST(SwarmEngineTest, ReinitialisingRestartsTheStreams) {
  const Rastrigin problem(3);
  ThreadPool pool(2);
  SwarmEngine engine(problem, iterations(40, 5), pool);
  const Eigen::MatrixXd x0 = uniform_positions(problem, 20, 5);
  engine.initialise(x0);
  const PsoResult a = engine.run();
  engine.initialise(x0);
  const PsoResult b = engine.run();
  EXPECT_EQ(a.best_fitness, b.best_fitness);
  EXPECT_EQ(a.best_position, b.best_position);
}

TEST(SwarmEngineTest, DifferentSeedsDiffer) {
  const Rastrigin problem(5);
  const Eigen::MatrixXd x0 = uniform_positions(problem, 30, 1);
  ThreadPool pool(1);
  PsoResult r[2];
  for (int k = 0; k < 2; ++k) {
    SwarmEngine engine(problem, iterations(30, 100 + k), pool);
    engine.initialise(x0);  // same start: only the particle streams differ
    r[k] = engine.run();
  }
  EXPECT_NE(r[0].best_position, r[1].best_position);
  EXPECT_NE(r[0].best_fitness, r[1].best_fitness);
}

// --- termination --------------------------------------------------------------------------

TEST(SwarmEngineTest, StopsAtTargetFitness) {
  PsoOptions o = iterations(1000);
  o.target_fitness = 1e-3;
  const PsoResult r = solve(Sphere(4), 20, o);
  EXPECT_EQ(r.stop_reason, StopReason::kTargetFitness);
  EXPECT_LE(r.best_fitness, 1e-3);
  EXPECT_GT(r.iterations, 0);
  EXPECT_LT(r.iterations, 1000);
}

TEST(SwarmEngineTest, TargetReachedAtInitialisationRunsNoIteration) {
  PsoOptions o = iterations(50);
  o.target_fitness = 0.0;
  ThreadPool pool(1);
  const Sphere problem(3);
  SwarmEngine engine(problem, o, pool);
  Eigen::MatrixXd x = uniform_positions(problem, 10, 1);
  x.col(4).setZero();
  engine.initialise(x);
  const PsoResult r = engine.run();
  EXPECT_EQ(r.stop_reason, StopReason::kTargetFitness);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(r.evaluations, 10);
  EXPECT_EQ(r.best_fitness, 0.0);
  EXPECT_EQ(r.best_position, Eigen::VectorXd::Zero(3));
}

TEST(SwarmEngineTest, StopsAtMaxIterations) {
  const PsoResult r = solve(Sphere(4), 10, iterations(7));
  EXPECT_EQ(r.stop_reason, StopReason::kMaxIterations);
  EXPECT_EQ(r.iterations, 7);
  EXPECT_EQ(r.evaluations, 80);
  const PsoResult none = solve(Sphere(4), 10, iterations(0));
  EXPECT_EQ(none.stop_reason, StopReason::kMaxIterations);
  EXPECT_EQ(none.iterations, 0);
}

TEST(SwarmEngineTest, TargetIsCheckedBeforeMaxIterations) {
  PsoOptions o = iterations(0);
  o.target_fitness = kInf;  // any valid particle
  EXPECT_EQ(solve(Sphere(2), 5, o).stop_reason, StopReason::kTargetFitness);
}

TEST(SwarmEngineTest, StopsAtTimeBudgetWithTheBestSoFar) {
  PsoOptions o = iterations(1000000);
  o.time_budget_ms = 30.0;
  const SlowSphere problem(3, std::chrono::microseconds(500));
  ThreadPool pool(2);
  SwarmEngine engine(problem, o, pool);
  engine.initialise(uniform_positions(problem, 10, 1));
  const double initial_best = engine.swarm().best_fitness.minCoeff();
  const auto start = std::chrono::steady_clock::now();
  const PsoResult r = engine.run();
  const std::chrono::duration<double, std::milli> took = std::chrono::steady_clock::now() - start;
  EXPECT_EQ(r.stop_reason, StopReason::kTimeBudget);
  EXPECT_GE(took.count(), 30.0);
  EXPECT_LT(took.count(), 1000.0);  // generous: one iteration takes ~2.5 ms
  EXPECT_GE(r.iterations, 1);
  EXPECT_LT(r.iterations, 1000000);
  EXPECT_TRUE(r.found);
  const Swarm& s = engine.swarm();
  EXPECT_EQ(r.best_fitness, s.best_fitness.minCoeff());
  EXPECT_LE(r.best_fitness, initial_best);
  EXPECT_EQ(r.best_position, s.best_position.col(s.global_best));
}

TEST(SwarmEngineTest, StopsOnStagnation) {
  PsoOptions o = iterations(100);
  o.stagnation_iterations = 5;
  const PsoResult r = solve(Flat(3), 10, o);
  EXPECT_EQ(r.stop_reason, StopReason::kStagnation);
  EXPECT_EQ(r.iterations, 5);
}

TEST(SwarmEngineTest, ImprovingSwarmDoesNotStagnate) {
  PsoOptions o = iterations(60);
  o.stagnation_iterations = 10;
  o.stagnation_tolerance = 1e-3;
  EXPECT_EQ(solve(Sphere(10), 40, o).stop_reason, StopReason::kMaxIterations);
}

TEST(SwarmEngineTest, StopsOnLostDiversity) {
  // Every particle at one point, at rest: the diversity is 0 after the first iteration.
  PsoOptions o = iterations(100);
  o.min_diversity = 1e-6;
  o.initial_velocity_fraction = 0.0;
  ThreadPool pool(1);
  const Flat problem(3);
  SwarmEngine engine(problem, o, pool);
  engine.initialise(Eigen::MatrixXd::Constant(3, 8, 0.5));
  const PsoResult r = engine.run();
  EXPECT_EQ(r.stop_reason, StopReason::kLostDiversity);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_EQ(engine.diversity(), 0.0);
}

TEST(SwarmEngineTest, ConvergingSwarmLosesDiversity) {
  PsoOptions o = iterations(2000);
  o.min_diversity = 1e-4;
  Swarm s;
  const PsoResult r = solve(Sphere(5), 20, o, 1, &s);
  EXPECT_EQ(r.stop_reason, StopReason::kLostDiversity);
  EXPECT_LT(r.iterations, 2000);
  EXPECT_LT(r.best_fitness, 1e-4);
}

TEST(SwarmEngineTest, DiversityIsMeanDistanceToCentroidOverRangeNorm) {
  ThreadPool pool(1);
  const Sphere problem(2, 1.0);  // ||ub − lb|| = 2√2
  SwarmEngine engine(problem, PsoOptions{}, pool);
  Eigen::MatrixXd x(2, 2);
  x << -1, 1,  //
      0, 0;
  engine.initialise(x);
  EXPECT_DOUBLE_EQ(engine.diversity(), 1.0 / (2.0 * std::sqrt(2.0)));
}

TEST(SwarmEngineTest, TerminationNames) {
  EXPECT_STREQ(to_string(StopReason::kMaxIterations), "max_iterations");
  EXPECT_STREQ(to_string(StopReason::kTargetFitness), "target_fitness");
  EXPECT_STREQ(to_string(StopReason::kTimeBudget), "time_budget");
  EXPECT_STREQ(to_string(StopReason::kStagnation), "stagnation");
  EXPECT_STREQ(to_string(StopReason::kLostDiversity), "lost_diversity");
}

// --- worker ids ---------------------------------------------------------------------------

/// Records the workers that evaluate; each worker's first evaluation waits until every worker
/// has started one, so the test needs all of them in the first parallel call, not luck with the
/// scheduler.
class WorkerRecorder : public Sphere {
 public:
  explicit WorkerRecorder(int threads) : Sphere(2), seen_(static_cast<std::size_t>(threads)) {}
  bool evaluate(std::span<const double> x, int worker, double* f) const override {
    bool first = false;
    monitor_.update([&] {
      first = seen_.at(static_cast<std::size_t>(worker)) == 0;
      seen_[static_cast<std::size_t>(worker)] = 1;
    });
    if (first && !monitor_.wait([&] { return all_seen(); })) timed_out_ = true;
    return Sphere::evaluate(x, worker, f);
  }
  bool all_seen() const {
    return std::all_of(seen_.begin(), seen_.end(), [](std::uint8_t s) { return s == 1; });
  }
  mutable std::vector<std::uint8_t> seen_;
  mutable std::atomic<bool> timed_out_{false};

 private:
  mutable test::Monitor monitor_;
};

TEST(SwarmEngineTest, EvaluatesOnEveryWorker) {
  // 9 particles on 3 workers: the first claims are of 1 index (9 / (2·3)), so a worker waiting
  // in its first evaluation leaves enough for the others to join.
  const WorkerRecorder problem(3);
  ThreadPool pool(3);
  SwarmEngine engine(problem, iterations(3), pool);
  engine.initialise(uniform_positions(problem, 9, 1));
  engine.run();
  EXPECT_FALSE(problem.timed_out_.load()) << "not every worker evaluated in the first call";
  EXPECT_EQ(problem.seen_, (std::vector<std::uint8_t>{1, 1, 1}));
}

}  // namespace
}  // namespace swarmdrive::planner
