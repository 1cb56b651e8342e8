// Motorway ramps and a lane drop as netconvert --ramps.guess builds them (issue 12's corpus kinds
// `ramps` and `lanedrop`), with real SUMO: the route link through the off-ramp node that goes
// straight on, the planner passing that node at speed, and SUMO's own driver never leaving the
// driving area the world builder makes (acceleration lane, deceleration lane, lane drop).
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <memory>
#include <string>

#include "sim_planner_drive.hpp"
#include "swarmdrive/geometry/polygon.hpp"
#include "swarmdrive/planner/options.hpp"
#include "swarmdrive/sim/safety_monitor.hpp"
#include "swarmdrive/sumo/bridge.hpp"
#include "swarmdrive/sumo/network_cache.hpp"
#include "swarmdrive/sumo/route_tracker.hpp"
#include "swarmdrive/sumo/world_builder.hpp"

namespace swarmdrive::sim {
namespace {

using test::describe;
using test::Drive;
using test::NetconvertNet;

constexpr double kOffRampNodeX = 1300.0;  ///< off-ramp node (start of the deceleration lane), m
constexpr const char* kOffRampEdge = "m_d_off-AddedOffRampEdge";

/// A motorway along +x (27.78 m/s), as the corpus's (scripts/make_corpus.py): w → on (600 m, the
/// on-ramp r_on joins) → d (900 m: 3 lanes become 2, netconvert ends the rightmost) → off
/// (1400 m, the off-ramp r_off leaves) → e (1900 m); ramps 16.67 m/s. netconvert --ramps.guess
/// adds a 100 m acceleration lane after `on` (lane 0 of m_on_d-AddedOnRampEdge, which ends without
/// a link) and a 100 m deceleration lane before `off` (lane 0 of m_d_off-AddedOffRampEdge, from
/// kOffRampNodeX; it alone leads to r_off).
NetconvertNet ramps_net() {
  return NetconvertNet("swarmdrive_ramps_",
                       {{"m.nod.xml", R"(<nodes>
  <node id="w" x="0" y="0" type="priority"/> <node id="on" x="600" y="0" type="priority"/>
  <node id="d" x="1014" y="0" type="priority"/> <node id="off" x="1400" y="0" type="priority"/>
  <node id="e" x="1900" y="0" type="priority"/>
  <node id="s_on" x="450" y="-250" type="priority"/>
  <node id="s_off" x="1550" y="-250" type="priority"/>
</nodes>
)"},
                        {"m.edg.xml", R"(<edges>
  <edge id="m_w_on" from="w" to="on" numLanes="3" speed="27.78" priority="10"/>
  <edge id="m_on_d" from="on" to="d" numLanes="3" speed="27.78" priority="10"/>
  <edge id="m_d_off" from="d" to="off" numLanes="2" speed="27.78" priority="10"/>
  <edge id="m_off_e" from="off" to="e" numLanes="2" speed="27.78" priority="10"/>
  <edge id="r_on" from="s_on" to="on" numLanes="1" speed="16.67" priority="5"/>
  <edge id="r_off" from="off" to="s_off" numLanes="1" speed="16.67" priority="5"/>
</edges>
)"}},
                       "-n m.nod.xml -e m.edg.xml --ramps.guess --no-turnarounds "
                       "--offset.disable-normalization");
}

/// A routes file: the ego's vType as the corpus's (maxSpeed the motorway's) and this body.
std::string ramps_routes(const std::string& body) {
  return "<routes>\n"
         R"(<vType id="ego_type" vClass="passenger" length="4.5" width="1.8" minGap="2.0" )"
         R"(accel="2.6" decel="4.5" sigma="0" tau="1.0" maxSpeed="27.78"/>)"
         "\n" +
         body + "</routes>\n";
}

/// The world options of a drive with the motorway's desired speed.
sumo::WorldOptions motorway_options() {
  sumo::WorldOptions wo;
  wo.desired_speed_mps = 27.78;
  return wo;
}

TEST(Ramps, TheRouteLinkThroughTheOffRampNodeGoesStraightOn) {
  const NetconvertNet net = ramps_net();
  ASSERT_TRUE(net.ok()) << "netconvert failed";
  const auto bridge = net.start(ramps_routes(R"(
  <route id="r" edges="m_d_off m_d_off-AddedOffRampEdge r_off"/>
  <vehicle id="ego" type="ego_type" route="r" depart="0" departLane="0" departPos="300"/>
)"));
  bridge->step();
  ASSERT_TRUE(bridge->has_vehicle("ego"));
  const sumo::WorldOptions wo;
  sumo::NetworkCache cache(*bridge, wo);
  // The control: lane 0 has two straight links onto the deceleration lane's edge — one keeping
  // the lane index, shifted 3.2 m sideways within the 8 m junction, and one straight on.
  int to_edge = 0;
  for (const sumo::LinkInfo& l : cache.links("m_d_off_0"))
    to_edge += cache.edge_of(l.to_lane) == kOffRampEdge && l.direction == "s";
  ASSERT_EQ(to_edge, 2) << "the net has changed: no choice to make";
  EXPECT_NEAR(sumo::lateral_offset_m(cache.lane_info("m_d_off_0").shape,
                                     cache.lane_info(std::string(kOffRampEdge) + "_0").shape),
              3.2, 0.05);
  const sumo::LinkInfo* link = cache.link_to_edge("m_d_off_0", kOffRampEdge);
  ASSERT_NE(link, nullptr);
  EXPECT_EQ(link->to_lane, std::string(kOffRampEdge) + "_1");
  // Lane 1 keeps its line too (onto lane 2 of the wider edge).
  EXPECT_EQ(cache.link_to_edge("m_d_off_1", kOffRampEdge)->to_lane,
            std::string(kOffRampEdge) + "_2");

  // The route tracker's reference chain from lane 0 runs through that link's internal lane.
  sumo::RouteTracker tracker(cache, wo);
  const sumo::VehicleInfo v = bridge->vehicle("ego");
  ASSERT_EQ(v.lane_id, "m_d_off_0");
  tracker.localise(v, v.front.position());
  const sumo::Chain chain = tracker.build_chain(10.0, 500.0);
  std::string via;
  for (const sumo::ChainPiece& p : chain.pieces)
    if (p.internal && via.empty()) via = p.lane;
  EXPECT_EQ(via, link->via_lane);
  const double lane0_y = cache.lane_info("m_d_off_0").shape.back().y();
  EXPECT_NEAR(chain.line.project({kOffRampNodeX + 5.0, lane0_y}).distance_m, 0.0, 0.05)
      << "the reference line goes straight through the node";
}

TEST(Ramps, ThePlannerKeepsItsLineAndSpeedThroughTheOffRampNode) {
  // The ego on lane 0, staying on the motorway: through the off-ramp node straight on (onto
  // lane 1 of the deceleration lane's edge, which leads on) at the motorway's speed. Through the
  // other link of lane 0 (3.2 m sideways within the node, onto the exit lane) it would brake.
  const NetconvertNet net = ramps_net();
  ASSERT_TRUE(net.ok()) << "netconvert failed";
  const auto bridge = net.start(ramps_routes(R"(
  <route id="r" edges="m_d_off m_d_off-AddedOffRampEdge m_off_e"/>
  <vehicle id="ego" type="ego_type" route="r" depart="0" departLane="0" departPos="100"
           departSpeed="25"/>
)"));
  double min_speed = std::numeric_limits<double>::infinity();
  const Drive d = test::drive(*bridge, motorway_options(), 60.0, test::into_edge("m_off_e", 20.0),
                              [&](const sumo::VehicleInfo& v) {
                                const double x = v.front.x;
                                if (x > kOffRampNodeX - 30.0 && x < kOffRampNodeX + 100.0)
                                  min_speed = std::min(min_speed, v.speed_mps);
                              });
  EXPECT_TRUE(d.reached) << describe(d);
  EXPECT_EQ(d.collisions, 0) << describe(d);
  EXPECT_EQ(d.area_exits, 0) << describe(d);
  EXPECT_GT(min_speed, 24.0) << describe(d);
  EXPECT_TRUE(d.lanes.count(std::string(kOffRampEdge) + "_1")) << describe(d);
  EXPECT_FALSE(d.lanes.count(std::string(kOffRampEdge) + "_0")) << describe(d);
}

TEST(Ramps, ThePlannerTakesTheExitOverTheDecelerationLane) {
  // The ego on lane 0 with a route onto the off-ramp: straight on through the node (at speed:
  // through the shifted link it brakes to 8 m/s there), then over onto the deceleration lane
  // (the lane choice, once on that edge) and off.
  const NetconvertNet net = ramps_net();
  ASSERT_TRUE(net.ok()) << "netconvert failed";
  const auto bridge = net.start(ramps_routes(R"(
  <route id="r" edges="m_d_off m_d_off-AddedOffRampEdge r_off"/>
  <vehicle id="ego" type="ego_type" route="r" depart="0" departLane="0" departPos="100"
           departSpeed="25"/>
)"));
  double speed_at_node = 0.0;
  const Drive d = test::drive(*bridge, motorway_options(), 60.0, test::into_edge("r_off", 20.0),
                              [&](const sumo::VehicleInfo& v) {
                                if (v.front.x < kOffRampNodeX) speed_at_node = v.speed_mps;
                              });
  EXPECT_TRUE(d.reached) << describe(d);
  EXPECT_EQ(d.collisions, 0) << describe(d);
  EXPECT_EQ(d.area_exits, 0) << describe(d);
  EXPECT_TRUE(d.lanes.count(std::string(kOffRampEdge) + "_1")) << describe(d);
  EXPECT_TRUE(d.lanes.count(std::string(kOffRampEdge) + "_0")) << describe(d);
  EXPECT_GT(speed_at_node, 18.0) << describe(d);
}

/// SUMO's own driver drives the ego (the corpus's baseline) on the motorway options until it
/// arrives (test::drive with Driver::kSumo): every step the world builder builds the snapshot
/// from the observed ego and the safety monitor checks the footprint after the step against that
/// snapshot's area, as the co-simulation does.
Drive sumo_drive(sumo::Bridge& b, double duration_s) {
  const auto never = [](const sumo::VehicleInfo&) { return false; };
  return test::drive(b, motorway_options(), duration_s, never, {}, Driver::kSumo);
}

TEST(Ramps, SumosDriverStaysInTheAreaFromTheOnRampToTheOffRamp) {
  // Onto the acceleration lane (which ends without a link), over to lane 0, and out through the
  // deceleration lane: the area holds every pose SUMO's driver takes.
  const NetconvertNet net = ramps_net();
  ASSERT_TRUE(net.ok()) << "netconvert failed";
  const auto bridge = net.start(ramps_routes(R"(
  <trip id="ego" type="ego_type" depart="0" from="r_on" to="r_off"/>
)"),
                                {"--lateral-resolution", "0.8"});
  const Drive d = sumo_drive(*bridge, 120.0);
  EXPECT_TRUE(d.arrived) << d.lane_sequence;
  EXPECT_EQ(d.area_exits, 0) << d.events << "; lanes:" << d.lane_sequence;
}

TEST(Ramps, SumosDriverStaysInTheAreaThroughTheLaneDrop) {
  // From the rightmost lane, which ends at d: SUMO's driver changes to the middle lane before it.
  const NetconvertNet net = ramps_net();
  ASSERT_TRUE(net.ok()) << "netconvert failed";
  const auto bridge = net.start(ramps_routes(R"(
  <trip id="ego" type="ego_type" depart="0" from="m_w_on" to="m_off_e" departLane="0"/>
)"),
                                {"--lateral-resolution", "0.8"});
  const Drive d = sumo_drive(*bridge, 150.0);
  EXPECT_TRUE(d.arrived) << d.lane_sequence;
  EXPECT_EQ(d.area_exits, 0) << d.events << "; lanes:" << d.lane_sequence;
}

}  // namespace
}  // namespace swarmdrive::sim
