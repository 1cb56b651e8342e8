// Route-required lane changes with real SUMO, the planner driving (issue 12, item 4): a 3-lane
// motorway whose right lane leads only to an off-ramp, the ego departing on that lane with a
// route that stays on the motorway. The loop is the co-simulation's (snapshot → plan → move the
// ego along the plan → SUMO step) with the independent safety monitor; the net is built with
// netconvert from plain XML in a scratch dir of its own.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "sumo_test_run.hpp"
#include "swarmdrive/planner/planner.hpp"
#include "swarmdrive/sim/ego_motion.hpp"
#include "swarmdrive/sim/outcome.hpp"
#include "swarmdrive/sim/safety_monitor.hpp"
#include "swarmdrive/sumo/bridge.hpp"
#include "swarmdrive/sumo/world_builder.hpp"

namespace swarmdrive::sim {
namespace {

namespace fs = std::filesystem;

/// A scratch dir with the motorway net: mw1 (3 lanes, 414 m) splits at B into mw2 (2 lanes, the
/// motorway's continuation, fed by mw1_1 and mw1_2) and an off-ramp fed by mw1_0 only.
class Motorway {
 public:
  Motorway() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("swarmdrive_lanes_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    std::ofstream(dir_ / "m.nod.xml") << R"(<nodes>
  <node id="A" x="0" y="0"/> <node id="B" x="400" y="0"/>
  <node id="C" x="900" y="0"/> <node id="R" x="600" y="-80"/>
</nodes>
)";
    std::ofstream(dir_ / "m.edg.xml") << R"(<edges>
  <edge id="mw1" from="A" to="B" numLanes="3" speed="27.78"/>
  <edge id="mw2" from="B" to="C" numLanes="2" speed="27.78"/>
  <edge id="ramp" from="B" to="R" numLanes="1" speed="22.22"/>
</edges>
)";
    std::ofstream(dir_ / "m.con.xml") << R"(<connections>
  <connection from="mw1" to="ramp" fromLane="0" toLane="0"/>
  <connection from="mw1" to="mw2" fromLane="1" toLane="0"/>
  <connection from="mw1" to="mw2" fromLane="2" toLane="1"/>
</connections>
)";
    const std::string cmd = "cd '" + dir_.string() +
                            "' && netconvert -n m.nod.xml -e m.edg.xml -x m.con.xml "
                            "--no-turnarounds -o m.net.xml > netconvert.log 2>&1";
    ok_ = std::system(cmd.c_str()) == 0 && fs::exists(dir_ / "m.net.xml");
  }
  ~Motorway() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  bool ok() const { return ok_; }

  /// A SUMO run on the net with this <routes> body.
  std::unique_ptr<sumo::Bridge> start(const std::string& routes_body) const {
    const fs::path routes = dir_ / "routes.rou.xml";
    std::ofstream(routes) << "<routes>\n"
                             R"(<vType id="ego_type" vClass="passenger" length="4.5" width="1.8" )"
                             R"(accel="2.6" decel="4.5" sigma="0" maxSpeed="20"/>)"
                             "\n"
                             R"(<vType id="car" vClass="passenger" length="4.5" width="1.8" )"
                             R"(sigma="0" maxSpeed="12" lcStrategic="-1" lcKeepRight="0" )"
                             R"(lcSpeedGain="0"/>)"
                          << routes_body << "</routes>\n";
    const std::vector<std::string> args{"-n",
                                        (dir_ / "m.net.xml").string(),
                                        "-r",
                                        routes.string(),
                                        "--step-length",
                                        "0.05",
                                        "--no-step-log",
                                        "--no-warnings",
                                        "--collision.action",
                                        "warn"};
    return sumo::open_bridge(sumo::Bridge::Options{args, false});
  }

 private:
  fs::path dir_;
  bool ok_ = false;
};

/// How a drive ended.
struct Drive {
  bool reached = false;  ///< SUMO had the ego on mw2 (the route's continuation)
  double end_time_s = 0.0;
  double distance_m = 0.0;        ///< driven by the ego
  int collisions = 0;             ///< the safety monitor's collision episodes
  int area_exits = 0;             ///< ... and its exits from the driving area
  std::set<std::string> lanes;    ///< every lane SUMO had the ego on
  std::set<std::string> targets;  ///< every target lane of the world builder
  std::string events;             ///< the safety events, kind@time
};

/// The co-simulation's loop for `duration_s` of simulated time, or until SUMO has the ego 30 m into
/// a lane of `goal_edge`.
Drive drive(sumo::Bridge& b, bool lane_choice, double duration_s,
            const std::string& goal_edge = "mw2") {
  while (!b.has_vehicle("ego")) b.step();
  b.take_over("ego");
  planner::Options popt;
  planner::Planner planner(popt);
  sumo::WorldOptions wo;
  wo.prediction_steps = popt.controls();
  wo.prediction_dt_s = popt.dt_s;
  wo.lane_choice.enabled = lane_choice;
  sumo::WorldBuilder world(b, wo);
  const double step = b.step_length_s();
  EgoMotion ego(b.vehicle("ego"), popt.dt_s, step, b.time_s());
  SafetyMonitor monitor;
  Drive out;
  const double t_end = b.time_s() + duration_s;
  while (b.time_s() < t_end) {
    const world::Snapshot snap = world.build(ego.track());
    out.targets.insert(world.last_stats().ego_lane);
    const planner::Plan plan = planner.plan(snap);
    const EgoMotion::Step next = ego.advance(plan, b.time_s() + step);
    out.distance_m += next.distance_m;
    b.move_ego("ego", next.front, next.speed_mps, 3);
    b.step();
    if (!b.has_vehicle("ego")) break;
    const sumo::VehicleInfo v = b.vehicle("ego");
    out.lanes.insert(v.lane_id);
    std::vector<std::pair<std::string, world::Polygon>> others;
    for (const sumo::VehicleInfo& o : b.neighbours("ego"))
      others.emplace_back(o.id, footprint_of(o));
    monitor.check(b.time_s(), ego.footprint(), others, snap.area.rings);
    if (v.lane_id.rfind(goal_edge + "_", 0) == 0 && v.lane_pos_m > 30.0) {
      out.reached = true;
      break;
    }
  }
  out.end_time_s = b.time_s();
  out.collisions = monitor.collisions();
  for (const SafetyEvent& e : monitor.events()) {
    out.area_exits += e.kind == Outcome::kLeftDrivingArea;
    out.events += " " + std::string(outcome_name(e.kind)) + "@" + std::to_string(e.time_s);
  }
  return out;
}

std::string describe(const Drive& d) {
  std::string s =
      "t = " + std::to_string(d.end_time_s) + " s, " + std::to_string(d.distance_m) + " m, lanes:";
  for (const std::string& l : d.lanes) s += " " + l;
  s += "; targets:";
  for (const std::string& l : d.targets) s += " " + l;
  return s + "; events:" + d.events;
}

constexpr const char* kEgoOnTheExitLane = R"(
  <route id="stay" edges="mw1 mw2"/>
  <vehicle id="ego" type="ego_type" route="stay" depart="0" departLane="0" departPos="20"
           departSpeed="0"/>
)";

TEST(LaneChange, EgoLeavesALaneThatEndsInAnExitOffItsRoute) {
  const Motorway net;
  ASSERT_TRUE(net.ok()) << "netconvert failed";
  const auto bridge = net.start(kEgoOnTheExitLane);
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
  const Motorway net;
  ASSERT_TRUE(net.ok()) << "netconvert failed";
  std::string body = kEgoOnTheExitLane;
  for (int k = 0; k < 6; ++k) {
    body += R"(<vehicle id="c)" + std::to_string(k) + R"(" type="car" route="stay" depart="0" )" +
            R"(departLane="1" departPos=")" + std::to_string(10 + 25 * k) +
            R"(" departSpeed="8"/>)" + "\n";
  }
  const auto bridge = net.start(body);
  const Drive d = drive(*bridge, true, 80.0);
  EXPECT_TRUE(d.reached) << describe(d);
  EXPECT_EQ(d.collisions, 0) << describe(d);
  EXPECT_EQ(d.area_exits, 0) << describe(d);
}

TEST(LaneChange, WithoutLaneChoiceTheEgoIsStuckAtTheLaneEnd) {
  // The control: the route tracker follows the ego's own lane, whose chain ends at B.
  const Motorway net;
  ASSERT_TRUE(net.ok()) << "netconvert failed";
  const auto bridge = net.start(kEgoOnTheExitLane);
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
