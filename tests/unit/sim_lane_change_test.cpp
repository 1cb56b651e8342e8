// Route-required lane changes with real SUMO, the planner driving (issue 12, item 4): a 3-lane
// motorway whose right lane leads only to an off-ramp, the ego departing on that lane with a
// route that stays on the motorway. The loop is the co-simulation's (snapshot → plan → move the
// ego along the plan → SUMO step) with the independent safety monitor; the net is built with
// netconvert from plain XML in a scratch dir of its own.
#include <gtest/gtest.h>

#include <memory>
#include <set>
#include <string>

#include "sim_planner_drive.hpp"
#include "sumo_test_run.hpp"
#include "swarmdrive/sumo/bridge.hpp"
#include "swarmdrive/sumo/world_builder.hpp"

namespace swarmdrive::sim {
namespace {

using test::describe;
using test::Drive;
using test::into_edge;
using test::NetconvertNet;

/// The motorway net: mw1 (3 lanes, 414 m) splits at B into mw2 (2 lanes, the motorway's
/// continuation, fed by mw1_1 and mw1_2) and an off-ramp fed by mw1_0 only.
NetconvertNet motorway_net() {
  return NetconvertNet("swarmdrive_lanes_",
                       {{"m.nod.xml", R"(<nodes>
  <node id="A" x="0" y="0"/> <node id="B" x="400" y="0"/>
  <node id="C" x="900" y="0"/> <node id="R" x="600" y="-80"/>
</nodes>
)"},
                        {"m.edg.xml", R"(<edges>
  <edge id="mw1" from="A" to="B" numLanes="3" speed="27.78"/>
  <edge id="mw2" from="B" to="C" numLanes="2" speed="27.78"/>
  <edge id="ramp" from="B" to="R" numLanes="1" speed="22.22"/>
</edges>
)"},
                        {"m.con.xml", R"(<connections>
  <connection from="mw1" to="ramp" fromLane="0" toLane="0"/>
  <connection from="mw1" to="mw2" fromLane="1" toLane="0"/>
  <connection from="mw1" to="mw2" fromLane="2" toLane="1"/>
</connections>
)"}},
                       "-n m.nod.xml -e m.edg.xml -x m.con.xml --no-turnarounds");
}

/// The routes file: the ego's and the slower cars' vTypes (cars that do not change lanes) and
/// this body.
std::string motorway_routes(const std::string& body) {
  return "<routes>\n"
         R"(<vType id="ego_type" vClass="passenger" length="4.5" width="1.8" )"
         R"(accel="2.6" decel="4.5" sigma="0" maxSpeed="20"/>)"
         "\n"
         R"(<vType id="car" vClass="passenger" length="4.5" width="1.8" )"
         R"(sigma="0" maxSpeed="12" lcStrategic="-1" lcKeepRight="0" )"
         R"(lcSpeedGain="0"/>)" +
         body + "</routes>\n";
}

/// The co-simulation's loop for `duration_s` of simulated time, or until SUMO has the ego 30 m
/// into a lane of `goal_edge`.
Drive drive(sumo::Bridge& b, bool lane_choice, double duration_s,
            const std::string& goal_edge = "mw2") {
  sumo::WorldOptions wo;
  wo.lane_choice.enabled = lane_choice;
  return test::drive(b, wo, duration_s, into_edge(goal_edge));
}

constexpr const char* kEgoOnTheExitLane = R"(
  <route id="stay" edges="mw1 mw2"/>
  <vehicle id="ego" type="ego_type" route="stay" depart="0" departLane="0" departPos="20"
           departSpeed="0"/>
)";

TEST(LaneChange, EgoLeavesALaneThatEndsInAnExitOffItsRoute) {
  const NetconvertNet net = motorway_net();
  ASSERT_TRUE(net.ok()) << "netconvert failed";
  const auto bridge = net.start(motorway_routes(kEgoOnTheExitLane));
  const Drive d = drive(*bridge, true, 60.0);
  EXPECT_TRUE(d.reached) << describe(d);
  EXPECT_EQ(d.collisions, 0) << describe(d);
  EXPECT_EQ(d.area_exits, 0) << describe(d);
  EXPECT_TRUE(d.lanes.count("mw1_1")) << describe(d);
  EXPECT_FALSE(d.lanes.count("ramp_0")) << describe(d);
}

TEST(LaneChange, MergesIntoTheTrafficOfTheTargetLane) {
  // Slower cars (12 m/s) in mw1_1 that do not change lanes themselves: the ego must merge into a
  // gap between them.
  const NetconvertNet net = motorway_net();
  ASSERT_TRUE(net.ok()) << "netconvert failed";
  std::string body = kEgoOnTheExitLane;
  for (int k = 0; k < 6; ++k) {
    body += R"(<vehicle id="c)" + std::to_string(k) + R"(" type="car" route="stay" depart="0" )" +
            R"(departLane="1" departPos=")" + std::to_string(10 + 25 * k) +
            R"(" departSpeed="8"/>)" + "\n";
  }
  const auto bridge = net.start(motorway_routes(body));
  const Drive d = drive(*bridge, true, 80.0);
  EXPECT_TRUE(d.reached) << describe(d);
  EXPECT_EQ(d.collisions, 0) << describe(d);
  EXPECT_EQ(d.area_exits, 0) << describe(d);
}

TEST(LaneChange, WithoutLaneChoiceTheEgoIsStuckAtTheLaneEnd) {
  // The control: the route tracker follows the ego's own lane, whose chain ends at B.
  const NetconvertNet net = motorway_net();
  ASSERT_TRUE(net.ok()) << "netconvert failed";
  const auto bridge = net.start(motorway_routes(kEgoOnTheExitLane));
  const Drive d = drive(*bridge, false, 60.0);
  EXPECT_FALSE(d.reached) << describe(d);
  EXPECT_FALSE(d.lanes.count("mw2_0") || d.lanes.count("mw2_1")) << describe(d);
  EXPECT_EQ(d.targets, std::set<std::string>{"mw1_0"}) << describe(d);
}

TEST(LaneChange, UrbanGridLeftTurnFromTheRightLane) {
  // urban_grid J21: the left turn J11_J21 -> J21_J22 leaves from J11_J21_1 only; the ego departs
  // on J11_J21_0 (132 m before the junction).
  sumo::test::SumoRun run("urban_grid", R"(
    <route id="r" edges="J11_J21 J21_J22"/>
    <vehicle id="ego" type="ego_type" route="r" depart="0" departLane="0" departPos="10"
             departSpeed="0"/>)");
  const Drive d = drive(run.bridge(), true, 70.0, "J21_J22");
  EXPECT_TRUE(d.reached) << describe(d);
  EXPECT_TRUE(d.lanes.count("J11_J21_1")) << describe(d);
  EXPECT_EQ(d.collisions, 0) << describe(d);
  EXPECT_EQ(d.area_exits, 0) << describe(d);
}

}  // namespace
}  // namespace swarmdrive::sim
