// planner.time_budget_ms: a budget that runs out stops the PSO early with a valid anytime plan
// and flags it; no budget (the default) runs every iteration and flags nothing. Nothing here
// measures time: a 1 µs budget is exhausted before the PSO starts on any machine.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/planner/planner.hpp"
#include "swarmdrive/world/snapshot_json.hpp"

namespace swarmdrive::test {
namespace {

world::Snapshot parked_cars() {
  return world::load_snapshot(std::string(SWARMDRIVE_TEST_DATA) + "/parked_cars.json");
}

TEST(PlannerBudget, TinyBudgetStopsEarlyWithAValidAnytimePlan) {
  const world::Snapshot snap = parked_cars();
  planner::Options options;
  options.pso.time_budget_ms = 0.001;
  planner::Planner planner(options);
  const planner::Plan plan = planner.plan(snap);
  EXPECT_TRUE(plan.budget_exceeded);
  EXPECT_EQ(plan.stop_reason, planner::StopReason::kTimeBudget);
  EXPECT_EQ(plan.iterations, 1) << "the engine runs one iteration on a spent budget";
  EXPECT_LT(plan.evaluations, (options.pso.max_iterations + 1) * options.particles);
  // The anytime result is the best valid particle so far: optimised, safe, within the limits.
  ASSERT_EQ(plan.status, planner::PlanStatus::kOptimised);
  EXPECT_TRUE(plan.warnings.empty());
  EXPECT_GE(plan.min_clearance_m, options.safety_margin_m);
  EXPECT_TRUE(std::isfinite(plan.total_cost));
  for (const auto& k : plan.trajectory.kinematics) {
    EXPECT_LE(k.accel_mps2, snap.ego.limits.max_accel_mps2 * (1.0 + 1e-6));
    EXPECT_GE(k.accel_mps2, -snap.ego.limits.max_decel_mps2 * (1.0 + 1e-6));
  }
}

TEST(PlannerBudget, NoBudgetRunsEveryIterationUnflagged) {
  planner::Options options;  // time_budget_ms = 0: off
  ASSERT_EQ(options.pso.time_budget_ms, 0.0);
  planner::Planner planner(options);
  const planner::Plan plan = planner.plan(parked_cars());
  EXPECT_FALSE(plan.budget_exceeded);
  EXPECT_EQ(plan.stop_reason, planner::StopReason::kMaxIterations);
  EXPECT_EQ(plan.iterations, options.pso.max_iterations);
}

TEST(PlannerBudget, InvalidBudgetsAreRejectedWithTheKey) {
  for (const double bad :
       {-1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    planner::Options options;
    options.pso.time_budget_ms = bad;
    try {
      options.validate();
      ADD_FAILURE() << "accepted time_budget_ms = " << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("time_budget_ms"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace swarmdrive::test
