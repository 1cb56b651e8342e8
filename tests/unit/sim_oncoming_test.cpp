// Oncoming SUMO traffic and an ego in the opposite lane (side_street_junction, real SUMO): the ego
// pulls out around the parked car into the westbound lane, placed there as the loop does
// (OppositeLanePassing: keepRoute 2 onto wb_e1_0). A westbound SUMO car coming towards it brakes:
// it stops short of an ego standing in its lane, and brakes almost to a stop for an ego driving
// at it head-on; with keepRoute 3 alone it drives through the ego at full speed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sumo_test_run.hpp"
#include "swarmdrive/road/lane_geometry.hpp"
#include "swarmdrive/sim/ego_motion.hpp"
#include "swarmdrive/sim/ego_placement.hpp"
#include "swarmdrive/sim/safety_monitor.hpp"

namespace swarmdrive::sim {
namespace {

using geometry::Pose2;
using geometry::Vec2;

/// The parked-car scene plus a westbound car ("oncoming", 10 m/s) entering wb_e1 at x ≈ 95 m.
std::string scene() {
  return std::string(sumo::test::kSideStreetParkedCar) + R"(
    <vehicle id="oncoming" type="car" depart="0" departLane="0" departPos="5" departSpeed="10">
      <route edges="wb_e1 wb_w"/>
    </vehicle>)";
}

struct Observed {
  bool ego_on_opposite_lane = false;  ///< SUMO had the ego on wb_e1_0
  double oncoming_final_speed = -1.0;
  double min_clearance = 1e9;  ///< exact footprint distance ego ↔ oncoming (m)
  int collisions = 0;          ///< safety-monitor episodes ego ↔ oncoming
  double ego_front_x = 0.0;
  double oncoming_front_x = 0.0;
  double speed_at_contact = -1.0;  ///< the oncoming car's speed at the first contact (m/s)
  double time_at_contact = -1.0;
};

/// The ego drives eb_e1 at 8 m/s from s = 4 m, pulls out 3.5 m to the left over s = 6 … 20 m,
/// brakes at 4 m/s² from s = `brake_at` m and stands in the opposite lane; `seconds` of
/// simulation. `placement_on`: placed as the loop does (else keepRoute 3 throughout).
Observed ego_in_the_opposite_lane(double seconds, double brake_at, bool placement_on) {
  sumo::test::SumoRun run("side_street_junction", scene());
  sumo::Bridge& b = run.bridge();
  run.steps(1);
  b.take_over("ego");
  b.subscribe_neighbours("ego", 120.0);
  sumo::WorldBuilder world(b, sumo::WorldOptions{});
  OppositeLanePassing placement;
  SafetyMonitor monitor;
  const sumo::Polyline lane(b.lane("eb_e1_0").shape);
  const auto offset = [](double s) {
    const double x = std::clamp((s - 6.0) / 14.0, 0.0, 1.0);
    return 3.5 * x * x * (3 - 2 * x);
  };
  const geometry::VehicleShape shape = shape_from_sumo(4.5, 1.8);
  Observed out;
  double s = 4.0;
  double v = 8.0;
  const double dt = 0.05;
  for (double t = 0.0; t < seconds; t += dt) {
    if (s > brake_at) v = std::max(0.0, v - 4.0 * dt);
    s += v * dt;
    const Pose2 on_lane = lane.pose_at(s, offset(s));
    const double slope = (offset(s + 0.1) - offset(s - 0.1)) / 0.2;
    sumo::EgoTrack ego;
    ego.id = "ego";
    ego.rear_axle = {on_lane.x, on_lane.y, on_lane.yaw_rad + std::atan(slope)};
    ego.speed_mps = v;
    ego.shape = shape;
    const world::Snapshot snap = world.build(ego);
    const Vec2 centre = geometry::to_world(ego.rear_axle, Vec2(shape.centre_offset_m(), 0.0));
    const Vec2 f =
        geometry::to_world(ego.rear_axle, Vec2(shape.length_m - shape.rear_overhang_m, 0.0));
    OppositeLanePassing::Placement p;
    if (placement_on) p = placement.place(b, world, snap, centre, shape.width_m);
    b.move_ego("ego", {f.x(), f.y(), ego.rear_axle.yaw_rad}, v, p.keep_route, p.edge_hint,
               p.lane_hint);
    b.step();
    if (placement_on) placement.after_step(b, world, "ego");
    out.ego_on_opposite_lane = out.ego_on_opposite_lane || b.vehicle("ego").lane_id == "wb_e1_0";
    if (!b.has_vehicle("oncoming")) continue;
    const sumo::VehicleInfo o = b.vehicle("oncoming");
    const world::Polygon ego_poly = geometry::footprint_polygon(shape, ego.rear_axle);
    monitor.check(b.time_s(), ego_poly, {{o.id, footprint_of(o)}}, {});
    if (monitor.collisions() > 0 && out.speed_at_contact < 0.0) {
      out.speed_at_contact = o.speed_mps;
      out.time_at_contact = b.time_s();
    }
    out.oncoming_final_speed = o.speed_mps;
    out.oncoming_front_x = o.front.x;
    out.ego_front_x = f.x();
  }
  out.min_clearance = monitor.min_clearance_m();
  out.collisions = monitor.collisions();
  return out;
}

TEST(OncomingTraffic, BrakesAndStopsShortOfAnEgoStandingInItsLane) {
  const Observed o = ego_in_the_opposite_lane(14.0, 30.0, true);
  ASSERT_TRUE(o.ego_on_opposite_lane) << "the placement mapped the ego onto wb_e1_0";
  EXPECT_EQ(o.collisions, 0) << "min clearance " << o.min_clearance;
  EXPECT_GT(o.min_clearance, 0.5) << "it stops short of the ego (measured: 4.07 m)";
  EXPECT_LT(o.oncoming_final_speed, 0.01) << "and waits in front of it";
  EXPECT_GT(o.oncoming_front_x, o.ego_front_x) << "on its side of the ego (it came from the east)";
}

// Why the loop places the ego with keepRoute 2 there: with keepRoute 3 SUMO keeps the ego mapped
// onto its own eastbound lane and the oncoming car drives through it at full speed.
TEST(OncomingTraffic, WithoutThePlacementItDrivesThroughTheEgo) {
  const Observed o = ego_in_the_opposite_lane(14.0, 30.0, false);
  EXPECT_FALSE(o.ego_on_opposite_lane);
  EXPECT_EQ(o.collisions, 1);
  EXPECT_NEAR(o.speed_at_contact, 10.0, 1e-6) << "no braking at all";
}

// An ego that keeps driving towards it (8 m/s, head-on): SUMO's car-following takes the ego for
// a leader driving away at its speed, yet still brakes hard as the gap closes — almost to a stop
// (measured: 0.78 m/s at contact, 0.3 s later than without the placement). Avoiding the head-on
// contact is the ego's job (the planner predicts oncoming vehicles as obstacles).
TEST(OncomingTraffic, HeadOnItBrakesAlmostToAStop) {
  const Observed o = ego_in_the_opposite_lane(7.0, 1000.0, true);
  ASSERT_TRUE(o.ego_on_opposite_lane);
  ASSERT_EQ(o.collisions, 1) << "the scripted ego does not stop";
  EXPECT_LT(o.speed_at_contact, 2.0) << "braked from 10 m/s";
  EXPECT_LT(o.oncoming_final_speed, 0.01);
}

}  // namespace
}  // namespace swarmdrive::sim
