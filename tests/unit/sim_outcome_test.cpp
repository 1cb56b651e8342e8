// sim::Outcome: one table of summary.json names and exit codes (docs/cli.md, docs/outputs.md).
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "swarmdrive/sim/outcome.hpp"

namespace {

using swarmdrive::ExitCode;
using swarmdrive::sim::exit_code;
using swarmdrive::sim::Outcome;
using swarmdrive::sim::outcome_from_name;
using swarmdrive::sim::outcome_name;

constexpr Outcome kAll[] = {Outcome::kCompleted,       Outcome::kCollision,
                            Outcome::kLeftDrivingArea, Outcome::kStuck,
                            Outcome::kGoalNotReached,  Outcome::kEgoLost,
                            Outcome::kSimulationError, Outcome::kInterrupted};

TEST(SimOutcome, EveryOutcomeHasItsOwnNameThatReadsBack) {
  std::set<std::string> names;
  for (const Outcome o : kAll) {
    const std::string name(outcome_name(o));
    EXPECT_TRUE(names.insert(name).second) << "duplicate name " << name;
    ASSERT_TRUE(outcome_from_name(name).has_value()) << name;
    EXPECT_EQ(*outcome_from_name(name), o) << name;
  }
  EXPECT_FALSE(outcome_from_name("Completed").has_value());
  EXPECT_FALSE(outcome_from_name("").has_value());
}

TEST(SimOutcome, NamesAreThoseOfSummaryJson) {
  EXPECT_EQ(outcome_name(Outcome::kCompleted), "completed");
  EXPECT_EQ(outcome_name(Outcome::kCollision), "collision");
  EXPECT_EQ(outcome_name(Outcome::kLeftDrivingArea), "left_driving_area");
  EXPECT_EQ(outcome_name(Outcome::kStuck), "stuck");
  EXPECT_EQ(outcome_name(Outcome::kGoalNotReached), "goal_not_reached");
  EXPECT_EQ(outcome_name(Outcome::kEgoLost), "ego_lost");
  EXPECT_EQ(outcome_name(Outcome::kSimulationError), "simulation_error");
  EXPECT_EQ(outcome_name(Outcome::kInterrupted), "interrupted");
}

TEST(SimOutcome, ExitCodesAreTheDocumentedOnes) {
  EXPECT_EQ(to_int(exit_code(Outcome::kCompleted)), 0);
  EXPECT_EQ(to_int(exit_code(Outcome::kCollision)), 1);
  EXPECT_EQ(to_int(exit_code(Outcome::kLeftDrivingArea)), 1);
  EXPECT_EQ(to_int(exit_code(Outcome::kEgoLost)), 3);
  EXPECT_EQ(to_int(exit_code(Outcome::kSimulationError)), 3);
  EXPECT_EQ(to_int(exit_code(Outcome::kStuck)), 4);
  EXPECT_EQ(to_int(exit_code(Outcome::kGoalNotReached)), 5);
  EXPECT_EQ(to_int(exit_code(Outcome::kInterrupted)), 130);
  // Only a run that reached its destination without a violation exits 0.
  for (const Outcome o : kAll) {
    EXPECT_EQ(exit_code(o) == ExitCode::kOk, o == Outcome::kCompleted) << outcome_name(o);
  }
}

}  // namespace
