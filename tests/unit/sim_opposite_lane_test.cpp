// OppositeLanePassing with real SUMO (side_street_junction): while the ego passes the parked car
// through the opposite lane, the loop's placement gets SUMO to map it onto that lane (so oncoming
// traffic can see it) and restores its SUMO route once it is back; keepRoute 3 alone never does.
#include <gtest/gtest.h>

#include <cmath>

#include "sumo_test_run.hpp"
#include "swarmdrive/road/lane_geometry.hpp"
#include "swarmdrive/sim/ego_placement.hpp"

namespace swarmdrive::sim {
namespace {

using geometry::Pose2;
using geometry::Vec2;

struct Outcome {
  bool mapped_opposite = false;  ///< SUMO had the ego on wb_e1_0 at some step
  int episodes = 0;
  std::vector<std::string> route_after;  ///< the ego's SUMO route once it is back
  std::string lane_after;
};

Outcome pass_parked_car(bool use_placement) {
  sumo::test::SumoRun run("side_street_junction", sumo::test::kSideStreetParkedCar);
  sumo::Bridge& b = run.bridge();
  run.steps(1);
  b.take_over("ego");
  sumo::WorldBuilder world(b, sumo::WorldOptions{});
  OppositeLanePassing placement;
  const sumo::Polyline lane(b.lane("eb_e1_0").shape);
  // Out into the westbound lane (3.5 m left) around the parked car and back.
  const auto offset = [](double s) {
    const auto ramp = [](double x) {
      return x <= 0.0 ? 0.0 : x >= 1.0 ? 1.0 : x * x * (3 - 2 * x);
    };
    return 3.5 * (ramp((s - 6.0) / 14.0) - ramp((s - 50.0) / 14.0));
  };
  Outcome out;
  const double speed = 8.0;
  geometry::VehicleShape shape;
  for (double s = 4.0; s < 80.0; s += speed * 0.05) {
    const Pose2 on_lane = lane.pose_at(s, offset(s));
    const double slope = (offset(s + 0.1) - offset(s - 0.1)) / 0.2;
    sumo::EgoTrack ego;
    ego.id = "ego";
    ego.rear_axle = {on_lane.x, on_lane.y, on_lane.yaw_rad + std::atan(slope)};
    ego.speed_mps = speed;
    const world::Snapshot snap = world.build(ego);
    const Vec2 centre = geometry::to_world(ego.rear_axle, Vec2(shape.centre_offset_m(), 0.0));
    const Vec2 f =
        geometry::to_world(ego.rear_axle, Vec2(shape.length_m - shape.rear_overhang_m, 0.0));
    OppositeLanePassing::Placement p;
    if (use_placement) {
      p = placement.place(b, world, snap, centre, shape.width_m);
    }
    b.move_ego("ego", {f.x(), f.y(), ego.rear_axle.yaw_rad}, speed, p.keep_route, p.edge_hint,
               p.lane_hint);
    b.step();
    if (use_placement) {
      placement.after_step(b, world, "ego");
    }
    out.mapped_opposite = out.mapped_opposite || b.vehicle("ego").lane_id == "wb_e1_0";
  }
  out.episodes = placement.episodes();
  const sumo::VehicleInfo v = b.vehicle("ego");
  out.lane_after = v.lane_id;
  out.route_after = v.route;
  return out;
}

TEST(OppositeLanePassing, MapsTheEgoOntoTheOppositeLaneAndRestoresItsRoute) {
  const Outcome o = pass_parked_car(true);
  EXPECT_TRUE(o.mapped_opposite);
  EXPECT_EQ(o.episodes, 1);
  EXPECT_TRUE(o.lane_after == "eb_e1_0" || o.lane_after == "eb_e2_0") << o.lane_after;
  ASSERT_FALSE(o.route_after.empty());
  EXPECT_EQ(o.route_after.back(), "eb_e2") << "the route to the goal is back";
}

TEST(OppositeLanePassing, KeepRoute3AloneKeepsTheEgoOnItsOwnLane) {
  const Outcome o = pass_parked_car(false);
  EXPECT_FALSE(o.mapped_opposite) << "oncoming traffic would not see it";
}

}  // namespace
}  // namespace swarmdrive::sim
