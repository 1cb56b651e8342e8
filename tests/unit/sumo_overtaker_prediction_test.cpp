// WorldBuilder: a SUMO car overtaking through the opposite lane (SUMO reports it on the westbound
// lane, heading east) is predicted the way it drives, and it is marked as not reacting to the ego
// (the planner must not leave it out as a follower). Regression of side_street_junction density
// 300 seed 3: eb_through.0 was predicted to drive west at 12 m/s, away from the ego, and hit it.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "sumo_test_run.hpp"
#include "swarmdrive/sumo/bridge.hpp"
#include "swarmdrive/sumo/world_builder.hpp"
#include "swarmdrive/world/snapshot_json.hpp"

namespace swarmdrive::sumo {
namespace {

using test::find_obstacle;
using test::kParkedEbE1;
using test::SumoRun;
using test::track_of;

TEST(SumoOvertakerPrediction, CarOvertakingThroughTheOppositeLaneIsPredictedForwards) {
  // The ego stands on eb_e2 (x ≈ 120); an eastbound car reaches the parked car on eb_e1 and
  // overtakes it through wb_e1_0 (side_street_junction pairs the two lanes).
  SumoRun run("side_street_junction", R"(
    <route id="r_ego" edges="eb_e2"/>
    <vehicle id="ego" type="ego_type" route="r_ego" depart="0" departPos="20" departSpeed="0"/>)" +
                                          kParkedEbE1 +
                                          R"(
    <vehicle id="overtaker" type="car" depart="0" departPos="200" departSpeed="10">
      <route edges="eb_w eb_e1 eb_e2"/>
    </vehicle>)");
  run.steps(1);
  Bridge& b = run.bridge();
  b.take_over("ego");
  const VehicleInfo start = b.vehicle("ego");
  b.move_ego("ego", start.front, 0.0, 3);
  b.step();
  WorldBuilder wb(b, WorldOptions{});
  // Until SUMO has the car on the westbound lane, heading east.
  VehicleInfo car;
  bool overtaking = false;
  for (int i = 0; i < 400 && !overtaking; ++i) {
    b.move_ego("ego", start.front, 0.0, 3);
    b.step();
    car = b.vehicle("overtaker");
    overtaking = car.lane_id == "wb_e1_0";
  }
  ASSERT_TRUE(overtaking) << "SUMO did not overtake through wb_e1_0 (car on " << car.lane_id << ")";
  ASSERT_GT(car.speed_mps, 1.0);
  ASSERT_LT(std::abs(car.front.yaw_rad), 0.2);  // heading east on a westbound lane
  EgoTrack ego = track_of(b, "ego");
  ego.speed_mps = 0.0;
  const world::Snapshot snap = wb.build(ego);
  ASSERT_EQ(world::validate(snap), "");
  const world::Obstacle* o = find_obstacle(snap, "overtaker");
  ASSERT_NE(o, nullptr);
  EXPECT_FALSE(o->is_static);
  EXPECT_FALSE(o->reacts_to_ego);
  // Eastwards at its speed along the westbound lane's centre (y = +1.75), heading east.
  const double t_end = o->prediction_dt_s * static_cast<double>(o->predicted.size() - 1);
  EXPECT_NEAR(o->predicted.back().x - o->predicted.front().x, car.speed_mps * t_end, 1.0);
  for (const Pose2& p : o->predicted) {
    EXPECT_NEAR(p.y, 1.75, 0.3);
    EXPECT_LT(std::abs(p.yaw_rad), 0.1);
  }
  // The parked car is static; the flag survives the JSON round trip (written only when false).
  const nlohmann::json j = world::to_json(snap);
  const world::Snapshot back = world::snapshot_from_json(j);
  const world::Obstacle* o2 = find_obstacle(back, "overtaker");
  ASSERT_NE(o2, nullptr);
  EXPECT_FALSE(o2->reacts_to_ego);
  const world::Obstacle* parked = find_obstacle(back, "parked_eb_e1_00");
  ASSERT_NE(parked, nullptr);
  EXPECT_TRUE(parked->reacts_to_ego);
}

}  // namespace
}  // namespace swarmdrive::sumo
