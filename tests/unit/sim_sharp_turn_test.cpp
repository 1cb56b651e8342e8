// A sharp turn at a junction with real SUMO, the planner driving (issue 12, the corpus's
// rand_1l_s11 / rand_1l_s14 and random-network-check seed 2): a 110° right turn whose internal
// lane (9.1 m, SUMO's speed 5.9 m/s, radius 2.8 m at its apex) is tighter than the ego's smallest
// turning circle (tan(0.6) / 2.7 m wheelbase: radius 3.95 m at the rear axle). Along that lane and
// inside its strip the ego cannot make it: it crept into the junction and stood there until the
// run ended as stuck. The lane's widest fillet as the line to drive and the junction's own shape
// in the driving area give it the line and the room a driver takes. The loop is the
// co-simulation's (snapshot → plan → move the ego along the plan → SUMO step) with the
// independent safety monitor; the net (the turn of rand_1l_s11's junction 4) is built with
// netconvert from plain XML in a scratch dir of its own.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <string>

#include "sim_planner_drive.hpp"
#include "swarmdrive/geometry/polygon.hpp"
#include "swarmdrive/sumo/bridge.hpp"
#include "swarmdrive/sumo/world_builder.hpp"

namespace swarmdrive::sim {
namespace {

using geometry::Vec2;
using test::describe;
using test::Drive;
using test::into_edge;
using test::NetconvertNet;

/// The net: a three-way priority junction B; AB (200 m, from the west) turns right into BC by
/// 110°, BD continues straight on; every road two-way, one lane, 13.89 m/s.
NetconvertNet sharp_turn_net() {
  return NetconvertNet("swarmdrive_turn_",
                       {{"t.nod.xml", R"(<nodes>
  <node id="A" x="-200" y="0"/> <node id="B" x="0" y="0" type="priority"/>
  <node id="C" x="-68.40" y="-187.94"/> <node id="D" x="150" y="100"/>
</nodes>
)"},
                        {"t.edg.xml", R"(<edges>
  <edge id="AB" from="A" to="B" numLanes="1" speed="13.89" priority="1"/>
  <edge id="BA" from="B" to="A" numLanes="1" speed="13.89" priority="1"/>
  <edge id="BC" from="B" to="C" numLanes="1" speed="13.89" priority="1"/>
  <edge id="CB" from="C" to="B" numLanes="1" speed="13.89" priority="1"/>
  <edge id="BD" from="B" to="D" numLanes="1" speed="13.89" priority="2"/>
  <edge id="DB" from="D" to="B" numLanes="1" speed="13.89" priority="2"/>
</edges>
)"}},
                       "-n t.nod.xml -e t.edg.xml --no-turnarounds");
}

/// The ego on AB → BC, departing at rest 20 m into AB.
constexpr const char* kTurnRoutes = R"(<routes>
  <vType id="ego_type" vClass="passenger" length="4.5" width="1.8" accel="2.6" decel="4.5"
         sigma="0" maxSpeed="13.89"/>
  <route id="turn" edges="AB BC"/>
  <vehicle id="ego" type="ego_type" route="turn" depart="0" departPos="20" departSpeed="0"/>
</routes>
)";

/// The co-simulation's loop for at most `duration_s`, until SUMO has the ego 30 m into BC.
/// drivable_turns: WorldOptions::junction_area and turn_min_radius_m as by default; false: both
/// off (the lanes' shapes and strips only, the behaviour before).
Drive drive(sumo::Bridge& b, bool drivable_turns, double duration_s) {
  sumo::WorldOptions wo;
  if (!drivable_turns) {
    wo.junction_area = false;
    wo.turn_min_radius_m = 0.0;
  }
  return test::drive(b, wo, duration_s, into_edge("BC"));
}

TEST(SharpTurn, TheEgoTurnsThroughTheJunction) {
  // 180 m to the junction, the turn and 30 m beyond (at the lanes' speed about 16 s).
  const NetconvertNet net = sharp_turn_net();
  ASSERT_TRUE(net.ok()) << "netconvert failed";
  const auto bridge = net.start(kTurnRoutes);
  const Drive d = drive(*bridge, true, 60.0);
  EXPECT_TRUE(d.reached) << describe(d);
  EXPECT_LT(d.end_time_s, 40.0) << describe(d);
  EXPECT_EQ(d.collisions, 0) << describe(d);
  EXPECT_EQ(d.area_exits, 0) << describe(d);
}

TEST(SharpTurn, AlongTheLaneShapesAloneTheEgoIsStuckInTheJunction) {
  // The control: along SUMO's lane shapes, inside their strips (the behaviour before), the ego
  // does not get round the corner.
  const NetconvertNet net = sharp_turn_net();
  ASSERT_TRUE(net.ok()) << "netconvert failed";
  const auto bridge = net.start(kTurnRoutes);
  const Drive d = drive(*bridge, false, 60.0);
  EXPECT_FALSE(d.reached) << describe(d);
}

/// The corners of junction B's shape, each moved 0.2 m towards the shape's centre where that
/// point is inside the shape, that the driving area built 30 m before B does not hold.
int junction_corners_outside_area(bool junction_area) {
  const NetconvertNet net = sharp_turn_net();
  EXPECT_TRUE(net.ok()) << "netconvert failed";
  const auto bridge = net.start(kTurnRoutes);
  sumo::Bridge& b = *bridge;
  while (!b.has_vehicle("ego")) b.step();
  b.take_over("ego");
  b.move_ego_to_lane("ego", "AB_0", b.lane("AB_0").length_m - 30.0);
  b.step();
  planner::Options popt;
  sumo::WorldOptions wo;
  wo.prediction_steps = popt.controls();
  wo.prediction_dt_s = popt.dt_s;
  wo.junction_area = junction_area;
  sumo::WorldBuilder world(b, wo);
  EgoMotion ego(b.vehicle("ego"), popt.dt_s, b.step_length_s(), b.time_s());
  const world::Snapshot snap = world.build(ego.track());
  const world::Polygon shape{b.junction_shape("B")};
  EXPECT_GE(shape.vertices.size(), 3u);
  Vec2 centre = Vec2::Zero();
  for (const Vec2& p : shape.vertices) centre += p;
  centre /= static_cast<double>(std::max<std::size_t>(shape.vertices.size(), 1));
  int outside = 0;
  for (const Vec2& p : shape.vertices) {
    const Vec2 q = p + 0.2 * (centre - p).normalized();
    if (!geometry::contains(shape, q)) continue;
    bool in = false;
    for (const world::Polygon& r : snap.area.rings) in = in != geometry::contains(r, q);
    outside += in ? 0 : 1;
  }
  return outside;
}

TEST(SharpTurn, TheAreaHoldsTheJunctionShape) {
  // Approaching B, the area holds the junction's whole shape; the lanes' strips alone leave
  // parts of it out (the control: the test sees the difference).
  EXPECT_EQ(junction_corners_outside_area(true), 0);
  EXPECT_GT(junction_corners_outside_area(false), 3);
}

}  // namespace
}  // namespace swarmdrive::sim
