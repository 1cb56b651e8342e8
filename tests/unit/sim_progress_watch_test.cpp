// sim::ProgressWatch and the stuck cause: no progress for N s is stuck, and why.
#include <gtest/gtest.h>

#include "swarmdrive/geometry/footprint.hpp"
#include "swarmdrive/sim/progress_watch.hpp"

namespace {

using swarmdrive::geometry::Pose2;
using swarmdrive::sim::kShortOfDestination_m;
using swarmdrive::sim::ProgressWatch;
using swarmdrive::sim::stuck_cause;
using swarmdrive::sim::stuck_cause_name;
using swarmdrive::sim::StuckCause;
using swarmdrive::sim::vehicle_ahead;
using swarmdrive::world::Polygon;
using swarmdrive::world::StopLine;

TEST(SimProgressWatch, StuckAfterTheGivenTimeWithoutProgress) {
  ProgressWatch w(10.0, 1.0, 5.0);  // from the takeover at 5 s
  double odometer = 0.0;
  for (double t = 5.05; t < 14.99; t += 0.05) EXPECT_FALSE(w.update(t, odometer)) << t;
  EXPECT_TRUE(w.update(15.0, odometer));
  EXPECT_DOUBLE_EQ(w.since_s(), 5.0);
}

TEST(SimProgressWatch, ProgressRestartsTheClockCreepingDoesNot) {
  ProgressWatch w(10.0, 1.0, 0.0);
  EXPECT_FALSE(w.update(8.0, 0.9));  // 0.9 m: not yet progress
  EXPECT_FALSE(w.update(9.0, 1.0));  // 1 m since 0 s: progress at 9 s
  EXPECT_DOUBLE_EQ(w.since_s(), 9.0);
  EXPECT_FALSE(w.update(18.9, 1.95));  // 0.95 m more: still creeping
  EXPECT_TRUE(w.update(19.0, 1.99));
  EXPECT_DOUBLE_EQ(w.since_s(), 9.0);
}

TEST(SimProgressWatch, ZeroNeverStuck) {
  ProgressWatch w(0.0, 1.0, 0.0);
  EXPECT_FALSE(w.update(1000.0, 0.0));
}

TEST(SimProgressWatch, WaitingAtASignalDoesNotCount) {
  // 10 s without progress allowed; a 75 s red (a guessed program's longest) is waited out.
  ProgressWatch w(10.0, 1.0, 0.0, 300.0);
  double t = 0.0;
  for (; t < 5.0 - 1e-9; t += 0.05) EXPECT_FALSE(w.update(t + 0.05, 0.0, false));
  for (; t < 80.0 - 1e-9; t += 0.05) EXPECT_FALSE(w.update(t + 0.05, 0.0, true)) << t;
  EXPECT_NEAR(w.signal_wait_s(), 75.0, 1e-6);
  // Green, but the ego does not move: 5 s before the red + 5 s after it make 10 s.
  for (; t < 84.9; t += 0.05) EXPECT_FALSE(w.update(t + 0.05, 0.0, false)) << t;
  EXPECT_TRUE(w.update(85.0, 0.0, false));
  EXPECT_DOUBLE_EQ(w.since_s(), 0.0);
}

TEST(SimProgressWatch, ControlWithoutTheSignalRuleTheSameWaitIsStuck) {
  ProgressWatch w(10.0, 1.0, 0.0);  // signal_after_s 0: a wait at a signal counts
  bool stuck = false;
  for (double t = 0.05; t < 80.0 && !stuck; t += 0.05) stuck = w.update(t, 0.0, true);
  EXPECT_TRUE(stuck);
}

TEST(SimProgressWatch, ASignalThatNeverTurnsGreenIsStuckAfterTheSignalLimit) {
  ProgressWatch w(10.0, 1.0, 0.0, 120.0);
  double t = 0.05;
  for (; t < 119.99; t += 0.05) EXPECT_FALSE(w.update(t, 0.0, true)) << t;
  EXPECT_TRUE(w.update(120.0, 0.0, true));
}

TEST(SimProgressWatch, ProgressClearsTheSignalWait) {
  ProgressWatch w(10.0, 1.0, 0.0, 300.0);
  EXPECT_FALSE(w.update(50.0, 0.0, true));
  EXPECT_FALSE(w.update(51.0, 5.0, false));  // drove on after the red
  EXPECT_DOUBLE_EQ(w.signal_wait_s(), 0.0);
  EXPECT_FALSE(w.update(60.9, 5.0, false));
  EXPECT_TRUE(w.update(61.0, 5.0, false));  // 10 s standing after the progress at 51 s
}

TEST(SimProgressWatch, CauseOrder) {
  const StopLine red{10.0, "red"};
  const StopLine yield{10.0, "yield"};
  EXPECT_EQ(stuck_cause(true, "car", red, 1.0), StuckCause::kNoValidTrajectory);
  EXPECT_EQ(stuck_cause(false, "car", red, 1.0), StuckCause::kBlockedByVehicle);
  EXPECT_EQ(stuck_cause(false, "", red, 1.0), StuckCause::kSignal);
  EXPECT_EQ(stuck_cause(false, "", StopLine{10.0, "yellow"}, std::nullopt), StuckCause::kSignal);
  EXPECT_EQ(stuck_cause(false, "", yield, 1.0), StuckCause::kRightOfWay);
  EXPECT_EQ(stuck_cause(false, "", std::nullopt, kShortOfDestination_m),
            StuckCause::kShortOfDestination);
  EXPECT_EQ(stuck_cause(false, "", std::nullopt, kShortOfDestination_m + 0.1),
            StuckCause::kUnknown);
  EXPECT_EQ(stuck_cause(false, "", std::nullopt, std::nullopt), StuckCause::kUnknown);
  EXPECT_EQ(stuck_cause_name(StuckCause::kBlockedByVehicle), "blocked_by_vehicle");
  EXPECT_EQ(stuck_cause_name(StuckCause::kNoValidTrajectory), "no_valid_trajectory");
}

/// A 4.5 × 1.8 m box with its rear axle at (x, y), heading +x (rear overhang 1 m).
Polygon box_at(double x, double y) {
  return swarmdrive::geometry::oriented_box(Pose2{x + 1.25, y, 0.0}, 4.5, 1.8);
}

TEST(SimProgressWatch, VehicleAheadIsTheNearestInFrontInTheLane) {
  const Pose2 ego{0.0, 0.0, 0.0};
  const Polygon fp = box_at(0.0, 0.0);
  const double front = 3.5;  // rear axle → front bumper
  // Gaps: 9.5 m ahead, 3 m ahead, one behind, one ahead-left in the next lane (1.7 m apart).
  const std::vector<std::pair<std::string, Polygon>> others = {{"far", box_at(14.0, 0.0)},
                                                               {"near", box_at(7.5, 0.3)},
                                                               {"behind", box_at(-7.0, 0.0)},
                                                               {"beside", box_at(6.0, 3.5)}};
  EXPECT_EQ(vehicle_ahead(ego, front, 0.9, fp, others, 5.0), "near");
  EXPECT_EQ(vehicle_ahead(ego, front, 0.9, fp, {others[0]}, 5.0), "") << "9.5 m: not blocking";
  EXPECT_EQ(vehicle_ahead(ego, front, 0.9, fp, {others[0]}, 12.0), "far");
  EXPECT_EQ(vehicle_ahead(ego, front, 0.9, fp, {others[2], others[3]}, 5.0), "");
  // Heading +y: the car at +x is beside, not ahead.
  EXPECT_EQ(vehicle_ahead(Pose2{0.0, 0.0, 1.5707963}, front, 0.9, fp, {others[1]}, 5.0), "");
}

}  // namespace
