// SUMO's desired speed with real SUMO (issue 12): without ego.desired_speed the ego wants what
// SUMO's driver would, min(vType maxSpeed, lane limit × speedFactor), read through
// Bridge::speed_profile before take_over's caps.
#include <gtest/gtest.h>

#include <string>

#include "sumo_test_run.hpp"
#include "swarmdrive/sumo/world_builder.hpp"

namespace swarmdrive::sumo {
namespace {

using test::SumoRun;
using test::track_of;

/// multilane: mw_in is a 3-lane motorway with a 27.8 m/s limit. The ego's vType has no speed
/// deviation, so its speedFactor is exactly the given one.
std::string ego_on_the_motorway(double max_speed, double speed_factor) {
  return R"(
    <vType id="ego_fast" vClass="passenger" length="4.50" width="1.80" sigma="0" maxSpeed=")" +
         std::to_string(max_speed) + R"(" speedFactor=")" + std::to_string(speed_factor) +
         R"(" speedDev="0"/>
    <route id="r" edges="mw_in"/>
    <vehicle id="ego" type="ego_fast" route="r" depart="0" departLane="1" departPos="100"
             departSpeed="20"/>)";
}

world::Snapshot first_snapshot(SumoRun& run, const WorldOptions& options) {
  run.steps(1);
  run.bridge().take_over("ego");
  WorldBuilder wb(run.bridge(), options);
  return wb.build(track_of(run.bridge()));
}

TEST(SumoWorldSpeed, UnsetDesiredSpeedIsTheLaneLimitTimesTheSpeedFactor) {
  SumoRun run("multilane", ego_on_the_motorway(50.0, 1.1));
  const world::Snapshot snap = first_snapshot(run, WorldOptions{});
  EXPECT_NEAR(snap.mode.desired_speed_mps, 27.8 * 1.1, 1e-6);
  EXPECT_NEAR(snap.mode.speed_limit_mps, 27.8 * 1.1, 1e-6) << "the limit as SUMO's driver sees it";
}

TEST(SumoWorldSpeed, TheVTypesMaxSpeedCapsIt) {
  SumoRun run("multilane", ego_on_the_motorway(22.0, 1.1));
  const world::Snapshot snap = first_snapshot(run, WorldOptions{});
  EXPECT_NEAR(snap.mode.desired_speed_mps, 22.0, 1e-6);
}

TEST(SumoWorldSpeed, ASetDesiredSpeedOverridesSumosRule) {
  SumoRun run("multilane", ego_on_the_motorway(50.0, 1.1));
  WorldOptions options;
  options.desired_speed_mps = 13.9;
  const world::Snapshot snap = first_snapshot(run, options);
  EXPECT_NEAR(snap.mode.desired_speed_mps, 13.9, 1e-9);
  EXPECT_NEAR(snap.mode.speed_limit_mps, 27.8, 1e-6) << "the lane's own limit";
}

}  // namespace
}  // namespace swarmdrive::sumo
