// planner::Termination: each condition on hand-made Progress sequences, the order of `||`, the
// bad arguments, and the engine's run(Termination&). No test measures time: a time budget is
// either started an hour ago (spent) or is a day long (never spent).
#include <gtest/gtest.h>

#include <chrono>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "planner_swarm_test_problems.hpp"
#include "swarmdrive/planner/swarm_engine.hpp"
#include "swarmdrive/planner/termination.hpp"

namespace swarmdrive::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using Clock = Termination::Clock;

Progress at(int iteration, double best = kInf, int valid = 0, double diversity = kNaN) {
  Progress p;
  p.iteration = iteration;
  p.best_cost = best;
  p.valid = valid;
  p.diversity = diversity;
  return p;
}

/// Feeds best costs f[0], f[1], … as steps 0, 1, … and returns the first step at which `t`
/// stops (−1: never) and its reason.
std::pair<int, StopReason> first_stop(Termination t, const std::vector<double>& f) {
  t.reset();
  for (int i = 0; i < static_cast<int>(f.size()); ++i) {
    const StopReason r = t.check(at(i, f[static_cast<std::size_t>(i)]));
    if (r != StopReason::kNone) return {i, r};
  }
  return {-1, StopReason::kNone};
}

TEST(TerminationTest, EmptyNeverStops) {
  Termination t;
  EXPECT_TRUE(t.empty());
  EXPECT_EQ(t.check(at(1000000, -1e300, 1000)), StopReason::kNone);
}

TEST(TerminationTest, IterationsHoldFromTheLimitOn) {
  Termination t = Termination::iterations(3);
  EXPECT_EQ(t.check(at(0)), StopReason::kNone);
  EXPECT_EQ(t.check(at(2)), StopReason::kNone);
  EXPECT_EQ(t.check(at(3)), StopReason::kMaxIterations);
  EXPECT_EQ(t.check(at(4)), StopReason::kMaxIterations);
  Termination zero = Termination::iterations(0);
  EXPECT_EQ(zero.check(at(0)), StopReason::kMaxIterations);  // no step at all
}

TEST(TerminationTest, TargetCostNeedsAValidBest) {
  Termination t = Termination::target_cost(1.0);
  EXPECT_EQ(t.check(at(0, kInf)), StopReason::kNone);
  EXPECT_EQ(t.check(at(0, 1.5)), StopReason::kNone);
  EXPECT_EQ(t.check(at(0, 1.0)), StopReason::kTargetFitness);  // <=: the target itself counts
  Termination any = Termination::target_cost(kInf);
  EXPECT_EQ(any.check(at(0, kInf)), StopReason::kNone) << "nothing valid yet";
  EXPECT_EQ(any.check(at(0, 1e300)), StopReason::kTargetFitness);
  Termination never = Termination::target_cost(-kInf);
  EXPECT_EQ(never.check(at(0, -1e300)), StopReason::kNone);
}

TEST(TerminationTest, EnoughValid) {
  Termination t = Termination::enough_valid(6);
  EXPECT_EQ(t.check(at(1, kInf, 5)), StopReason::kNone);
  EXPECT_EQ(t.check(at(1, kInf, 6)), StopReason::kEnoughValid);
  EXPECT_EQ(t.check(at(0, kInf, 60)), StopReason::kEnoughValid);  // also before the first step
}

TEST(TerminationTest, TimeBudgetHoldsOnlyAfterAStep) {
  Termination spent = Termination::time_budget(1.0, Clock::now() - std::chrono::hours(1));
  EXPECT_EQ(spent.check(at(0)), StopReason::kNone) << "anytime, but at least one step";
  EXPECT_EQ(spent.check(at(1)), StopReason::kTimeBudget);
  Termination day = Termination::time_budget(86400e3);
  EXPECT_EQ(day.check(at(1)), StopReason::kNone);
  EXPECT_EQ(day.check(at(1000)), StopReason::kNone);
}

TEST(TerminationTest, RestartClockMovesEveryBudget) {
  Termination t = Termination::time_budget(86400e3) || Termination::time_budget(1.0);
  t.restart_clock(Clock::now() - std::chrono::hours(48));
  EXPECT_EQ(t.check(at(1)), StopReason::kTimeBudget);  // both spent now
  t.restart_clock(Clock::now() + std::chrono::hours(1));
  EXPECT_EQ(t.check(at(1)), StopReason::kNone);
}

TEST(TerminationTest, StagnationComparesWithKStepsAgo) {
  const Termination t = Termination::stagnation(3, 0.01);
  // 10 → 9 → 8 → 7.95 → 7.94 → 7.93: at step 5, (8 − 7.93) / 8 < 1 %; at 4, (9 − 7.94) / 9 > 1 %.
  EXPECT_EQ(first_stop(t, {10, 9, 8, 7.95, 7.94, 7.93, 7.9}),
            std::make_pair(5, StopReason::kStagnation));
  // Steady 10 % progress never stagnates.
  std::vector<double> f = {100};
  for (int i = 1; i < 50; ++i) f.push_back(f.back() * 0.9);
  EXPECT_EQ(first_stop(t, f).first, -1);
  // A constant best stagnates exactly k steps after the start.
  EXPECT_EQ(first_stop(t, {5, 5, 5, 5, 5}).first, 3);
}

TEST(TerminationTest, StagnationWaitsForAValidBestKStepsAgo) {
  const Termination t = Termination::stagnation(2, 0.5);
  EXPECT_EQ(first_stop(t, {kInf, kInf, 3, 3, 3}).first, 4);  // 3 first seen at step 2
}

TEST(TerminationTest, StagnationAfterRecoveryWaitsForTheStartingValidCount) {
  // Valid counts 40 at step 0, then 10, 20, 39, 40, 45 with a flat best: the plain rule stops at
  // step 2 (k = 2), the after-recovery rule only at step 4, where 40 >= 40 are valid again.
  const std::vector<int> valid = {40, 10, 20, 39, 40, 45};
  auto stop_at = [&](Termination t) {
    t.reset();
    for (int i = 0; i < static_cast<int>(valid.size()); ++i) {
      if (t.check(at(i, 1.0, valid[static_cast<std::size_t>(i)])) != StopReason::kNone) return i;
    }
    return -1;
  };
  EXPECT_EQ(stop_at(Termination::stagnation(2, 0.01)), 2);
  EXPECT_EQ(stop_at(Termination::stagnation(2, 0.01, true)), 4);
  // The starting count is that of each search's own step 0.
  Termination t = Termination::stagnation(1, 0.01, true);
  EXPECT_EQ(t.check(at(0, 1.0, 5)), StopReason::kNone);
  EXPECT_EQ(t.check(at(1, 1.0, 5)), StopReason::kStagnation);
  t.reset();
  EXPECT_EQ(t.check(at(0, 1.0, 50)), StopReason::kNone);
  EXPECT_EQ(t.check(at(1, 1.0, 5)), StopReason::kNone);
  EXPECT_EQ(t.check(at(2, 1.0, 50)), StopReason::kStagnation);
}

TEST(TerminationTest, StagnationToleranceZeroNeverStops) {
  // "Improved by less than 0" never holds (the best never gets worse): a rule that is checked
  // but cannot trigger.
  EXPECT_EQ(first_stop(Termination::stagnation(2, 0.0), {4, 3, 2, 1, 1, 1}).first, -1);
}

TEST(TerminationTest, StagnationOfNegativeCostsIsRelativeToTheirMagnitude) {
  // Step 1: (−10 − −12) / 10 = 20 %; step 2: (−12 − −12.5) / 12 ≈ 4 % < 10 %.
  EXPECT_EQ(first_stop(Termination::stagnation(1, 0.1), {-10, -12, -12.5}).first, 2);
}

TEST(TerminationTest, ResetForgetsTheHistory) {
  Termination t = Termination::stagnation(2, 0.01);
  EXPECT_EQ(t.check(at(0, 1.0)), StopReason::kNone);
  EXPECT_EQ(t.check(at(1, 1.0)), StopReason::kNone);
  EXPECT_EQ(t.check(at(2, 1.0)), StopReason::kStagnation);
  t.reset();  // a new search: step 2 has no valid step 0 behind it any more
  EXPECT_EQ(t.check(at(2, 1.0)), StopReason::kNone);
}

TEST(TerminationTest, LostDiversity) {
  Termination t = Termination::lost_diversity(1e-3);
  EXPECT_TRUE(t.needs_diversity());
  EXPECT_FALSE(Termination::iterations(3).needs_diversity());
  EXPECT_EQ(t.check(at(0, kInf, 0, 0.0)), StopReason::kNone) << "not before the first step";
  EXPECT_EQ(t.check(at(1, kInf, 0, 2e-3)), StopReason::kNone);
  EXPECT_EQ(t.check(at(1, kInf, 0, 5e-4)), StopReason::kLostDiversity);
  EXPECT_EQ(t.check(at(1, kInf, 0, kNaN)), StopReason::kNone) << "not filled: no decision";
}

TEST(TerminationTest, OrTakesTheFirstConditionThatHolds) {
  Termination a = Termination::target_cost(1.0) || Termination::iterations(5);
  Termination b = Termination::iterations(5) || Termination::target_cost(1.0);
  EXPECT_EQ(a.size(), 2U);
  EXPECT_EQ(a.check(at(5, 0.5)), StopReason::kTargetFitness);
  EXPECT_EQ(b.check(at(5, 0.5)), StopReason::kMaxIterations);
  EXPECT_EQ(a.check(at(4, 2.0)), StopReason::kNone);
  EXPECT_EQ(b.check(at(5, 2.0)), StopReason::kMaxIterations);
  // Stagnation records every step even when an earlier condition is tested first.
  Termination c = Termination::target_cost(-1.0) || Termination::stagnation(2, 0.01);
  EXPECT_EQ(first_stop(c, {3, 3, 3}), std::make_pair(2, StopReason::kStagnation));
  EXPECT_EQ(first_stop(c, {3, 3, -2}), std::make_pair(2, StopReason::kTargetFitness));
}

TEST(TerminationTest, AtMostEightConditions) {
  Termination t;
  for (int i = 0; i < 8; ++i) t = t || Termination::iterations(10 + i);
  EXPECT_EQ(t.size(), 8U);
  EXPECT_THROW(t = t || Termination::iterations(1), std::invalid_argument);
}

TEST(TerminationTest, BadArgumentsAreNamed) {
  const auto message = [](auto&& make) {
    try {
      make();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_EQ(message([] { Termination::iterations(-1); }),
            "Termination::iterations: must be >= 0, got -1");
  EXPECT_NE(message([] { Termination::target_cost(kNaN); }).find("target_cost"), std::string::npos);
  EXPECT_NE(message([] { Termination::enough_valid(-2); }).find("enough_valid"), std::string::npos);
  for (const double bad : {0.0, -1.0, kInf, kNaN}) {
    EXPECT_NE(message([bad] { Termination::time_budget(bad); }).find("time_budget"),
              std::string::npos)
        << bad;
    EXPECT_NE(message([bad] { Termination::lost_diversity(bad); }).find("lost_diversity"),
              std::string::npos)
        << bad;
  }
  EXPECT_NE(message([] { Termination::stagnation(0, 0.1); }).find("k must be"), std::string::npos);
  EXPECT_NE(message([] { Termination::stagnation(2000000, 0.1); }).find("k must be"),
            std::string::npos);
  EXPECT_NE(message([] { Termination::stagnation(3, -0.1); }).find("tolerance"), std::string::npos);
}

TEST(TerminationTest, ReasonNames) {
  EXPECT_STREQ(to_string(StopReason::kNone), "none");
  EXPECT_STREQ(to_string(StopReason::kEnoughValid), "enough_valid");
  EXPECT_STREQ(to_string(StopReason::kStagnation), "stagnation");
}

// --- make_termination and the engine ------------------------------------------------------

TEST(TerminationTest, MakeTerminationFollowsTheOptionsInOrder) {
  PsoOptions o;
  EXPECT_EQ(make_termination(o).size(), 1U);  // only the iteration limit by default
  o.target_fitness = 0.0;
  o.time_budget_ms = 5.0;
  o.stagnation_iterations = 4;
  o.min_diversity = 1e-3;
  Termination t = make_termination(o, Clock::now() - std::chrono::hours(1));
  EXPECT_EQ(t.size(), 5U);
  EXPECT_TRUE(t.needs_diversity());
  EXPECT_EQ(t.check(at(50, -1.0)), StopReason::kTargetFitness);  // target before iterations
  EXPECT_EQ(t.check(at(50, 1.0)), StopReason::kMaxIterations);
  EXPECT_EQ(t.check(at(1, 1.0)), StopReason::kTimeBudget);  // the budget is spent
}

TEST(TerminationTest, EngineRunsUntilTheGivenCondition) {
  const testing::Sphere problem(4);
  ThreadPool pool(1);
  SwarmEngine engine(problem, PsoOptions{}, pool);  // options: 50 iterations
  Termination stop = Termination::iterations(3) || Termination::target_cost(-1.0);
  engine.initialise(testing::uniform_positions(problem, 10, 1));
  PsoResult r = engine.run(stop);
  EXPECT_EQ(r.stop_reason, StopReason::kMaxIterations);
  EXPECT_EQ(r.iterations, 3);
  EXPECT_EQ(r.evaluations, 40);
  // The same Termination again: reset() by run(), so the stagnation history does not carry over.
  Termination stagnate = Termination::stagnation(2, 1e9) || Termination::iterations(100);
  engine.initialise(testing::uniform_positions(problem, 10, 1));
  EXPECT_EQ(engine.run(stagnate).iterations, 2);
  engine.initialise(testing::uniform_positions(problem, 10, 1));
  EXPECT_EQ(engine.run(stagnate).iterations, 2);
}

TEST(TerminationTest, EngineRunKeepsTheCallersClock) {
  const testing::Sphere problem(4);
  ThreadPool pool(1);
  SwarmEngine engine(problem, PsoOptions{}, pool);
  // A budget spent before run(): one iteration (anytime needs a step), then time_budget.
  Termination stop = Termination::iterations(50) ||
                     Termination::time_budget(1.0, Clock::now() - std::chrono::hours(1));
  engine.initialise(testing::uniform_positions(problem, 10, 1));
  const PsoResult r = engine.run(stop);
  EXPECT_EQ(r.stop_reason, StopReason::kTimeBudget);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_TRUE(r.found);
}

TEST(TerminationTest, EngineRefusesAConditionThatNeverHolds) {
  const testing::Sphere problem(2);
  ThreadPool pool(1);
  SwarmEngine engine(problem, PsoOptions{}, pool);
  engine.initialise(testing::uniform_positions(problem, 4, 1));
  Termination none;
  EXPECT_THROW(engine.run(none), std::invalid_argument);
}

}  // namespace
}  // namespace swarmdrive::planner
