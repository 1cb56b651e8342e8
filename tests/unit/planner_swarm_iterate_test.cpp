/// SwarmEngine::iterate() (the fused per-particle iteration that run() uses) against the four
/// public steps called one after the other: the same swarm bit for bit, for any thread count and
/// both kinds of draws, including iterations where the global best's owner improves its own
/// personal best (the batch must read x_g as it was before the batch).
#include <gtest/gtest.h>

#include <vector>

#include "planner_swarm_test_problems.hpp"
#include "swarmdrive/planner/swarm_engine.hpp"

namespace swarmdrive::planner {
namespace {

using testing::ConstrainedSphere;
using testing::uniform_positions;

/// Every field of the two swarms is equal (== on doubles: bit for bit up to ±0, inf == inf).
void expect_same_swarm(const Swarm& a, const Swarm& b, const std::string& what) {
  EXPECT_EQ(a.position, b.position) << what;
  EXPECT_EQ(a.velocity, b.velocity) << what;
  EXPECT_EQ(a.best_position, b.best_position) << what;
  EXPECT_EQ(a.best_fitness, b.best_fitness) << what;
  EXPECT_EQ(a.fitness, b.fitness) << what;
  EXPECT_EQ(a.valid, b.valid) << what;
  EXPECT_EQ(a.global_best, b.global_best) << what;
}

TEST(SwarmIterateTest, IterateEqualsTheFourStepsBitForBit) {
  const ConstrainedSphere problem(12);  // x0 >= 1: some particles are invalid at every step
  for (const bool per_particle : {false, true}) {
    PsoOptions o;
    o.per_particle_draws = per_particle;
    o.seed = 5;
    ThreadPool serial(1);
    SwarmEngine steps(problem, o, serial);
    steps.initialise(uniform_positions(problem, 25, 3));
    for (const int threads : {1, 2, 3}) {
      ThreadPool pool(threads);
      SwarmEngine fused(problem, o, pool);
      fused.initialise(uniform_positions(problem, 25, 3));
      SwarmEngine reference(problem, o, serial);
      reference.initialise(uniform_positions(problem, 25, 3));
      int owner_improved = 0;  // iterations in which x_g's owner found a better personal best
      int invalid_seen = 0;
      for (int t = 0; t < 40; ++t) {
        const int g = reference.swarm().global_best;
        const double owner_best = g >= 0 ? reference.swarm().best_fitness[g] : 0.0;
        reference.update_velocities();
        reference.update_positions();
        reference.evaluate();
        reference.update_memory();
        fused.iterate();
        if (g >= 0 && reference.swarm().best_fitness[g] < owner_best) {
          ++owner_improved;
        }
        invalid_seen +=
            static_cast<int>(reference.swarm().valid.size()) - reference.swarm().count_valid();
        expect_same_swarm(fused.swarm(), reference.swarm(),
                          "threads " + std::to_string(threads) + " per_particle " +
                              std::to_string(per_particle) + " t " + std::to_string(t));
        if (::testing::Test::HasFailure()) {
          return;
        }
      }
      EXPECT_GT(owner_improved, 0) << "the case the copy of x_g exists for never happened";
      EXPECT_GT(invalid_seen, 0);
    }
  }
}

TEST(SwarmIterateTest, RunIsInitialiseThenIterate) {
  const ConstrainedSphere problem(8);
  PsoOptions o;
  o.max_iterations = 30;
  for (const int threads : {1, 2}) {
    ThreadPool pool(threads);
    SwarmEngine by_run(problem, o, pool);
    by_run.initialise(uniform_positions(problem, 17, 9));
    const PsoResult r = by_run.run();
    SwarmEngine by_hand(problem, o, pool);
    by_hand.initialise(uniform_positions(problem, 17, 9));
    for (int t = 0; t < 30; ++t) {
      by_hand.iterate();
    }
    EXPECT_EQ(r.iterations, 30);
    expect_same_swarm(by_run.swarm(), by_hand.swarm(), "threads " + std::to_string(threads));
    ASSERT_GE(by_hand.swarm().global_best, 0);
    EXPECT_EQ(r.best_fitness, by_hand.swarm().best_fitness[by_hand.swarm().global_best]);
  }
}

}  // namespace
}  // namespace swarmdrive::planner
