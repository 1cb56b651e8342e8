// sumo::Bridge against real SUMO (libsumo, headless) on the shipped test nets. Every TEST starts
// and closes its own Bridge (ctest runs each discovered TEST in its own process; running the binary
// directly runs them one after another in one process, which libsumo 1.15 supports:
// see CloseAndRestartInOneProcess). The numbers asserted here are the "SUMO facts" of
// docs/sumo_bridge.md.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/sumo/bridge.hpp"
#include "swarmdrive/sumo/start_error.hpp"

namespace swarmdrive::sumo {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;

std::string net_path(const std::string& name) {
  return std::string(SWARMDRIVE_SOURCE_DIR) + "/sumo_nets/" + name + "/" + name + ".net.xml";
}

// Deterministic SUMO cars that never change lanes on their own.
const std::string kCarType =
    R"(<vType id="car" length="4.5" width="1.8" minGap="2.5" accel="2.6" decel="4.5" sigma="0" )"
    R"(speedFactor="1" speedDev="0" lcStrategic="-1" lcSpeedGain="0" lcKeepRight="0"/>)"
    "\n";
// The scenarios' ego type (docs/scenarios.md): speedFactor 3, maxSpeed = desired speed.
const std::string kEgoType =
    R"(<vType id="ego_type" length="4.5" width="1.8" minGap="2" accel="2.6" decel="4.5" )"
    R"(emergencyDecel="9" sigma="0" tau="1" speedFactor="3" speedDev="0" maxSpeed="13.9"/>)"
    "\n";

std::string vehicle_xml(const std::string& id, const std::string& type, const std::string& route,
                        int lane, double pos, double speed, const std::string& inner = "") {
  std::string s = "<vehicle id=\"" + id + "\" type=\"" + type + "\" route=\"" + route +
                  "\" depart=\"0\" departLane=\"" + std::to_string(lane) + "\" departPos=\"" +
                  std::to_string(pos) + "\" departSpeed=\"" + std::to_string(speed) + "\"";
  return inner.empty() ? s + "/>\n" : s + ">" + inner + "</vehicle>\n";
}

std::string stop_xml(const std::string& lane, double end_pos) {
  return "<stop lane=\"" + lane + "\" endPos=\"" + std::to_string(end_pos) +
         "\" duration=\"1000\" parking=\"false\"/>";
}

class SumoBridge : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("swarmdrive_bridge_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  std::string routes(const std::string& body) const {
    return write("test.rou.xml", "<routes>\n" + body + "</routes>\n");
  }
  static Bridge::Options options(const std::string& net, const std::string& route_file,
                                 const std::vector<std::string>& extra = {}) {
    Bridge::Options o;
    o.args = {"-n", net_path(net), "--step-length", "0.05", "--no-step-log", "--seed", "1"};
    if (!route_file.empty()) {
      o.args.insert(o.args.end(), {"-r", route_file});
    }
    o.args.insert(o.args.end(), extra.begin(), extra.end());
    return o;
  }

  fs::path dir_;
};

std::map<std::string, VehicleInfo> by_id(const std::vector<VehicleInfo>& vs) {
  std::map<std::string, VehicleInfo> m;
  for (const auto& v : vs) {
    m.emplace(v.id, v);
  }
  return m;
}

/// Gap (m) from a follower's front bumper to a leader's rear on a straight lane along +x.
double gap_x(const VehicleInfo& leader, const VehicleInfo& follower) {
  return leader.front.x - leader.length_m - follower.front.x;
}

// ---------------------------------------------------------------- conversions (no SUMO)

TEST(SumoBridgeConversion, KnownAnglesAndRoundTrip) {
  EXPECT_NEAR(yaw_from_sumo_angle(0.0), kPi / 2, 1e-12);     // north
  EXPECT_NEAR(yaw_from_sumo_angle(90.0), 0.0, 1e-12);        // east
  EXPECT_NEAR(yaw_from_sumo_angle(180.0), -kPi / 2, 1e-12);  // south
  EXPECT_NEAR(yaw_from_sumo_angle(270.0), kPi, 1e-12);       // west, wrapped to (-pi, pi]
  EXPECT_NEAR(yaw_from_sumo_angle(45.0), kPi / 4, 1e-12);
  EXPECT_NEAR(yaw_from_sumo_angle(360.0 + 90.0), 0.0, 1e-12);
  EXPECT_NEAR(yaw_from_sumo_angle(-90.0), kPi, 1e-12);
  EXPECT_NEAR(sumo_angle_from_yaw(0.0), 90.0, 1e-12);
  EXPECT_NEAR(sumo_angle_from_yaw(kPi / 2), 0.0, 1e-12);
  EXPECT_NEAR(sumo_angle_from_yaw(-kPi / 2), 180.0, 1e-12);
  EXPECT_NEAR(sumo_angle_from_yaw(kPi), 270.0, 1e-12);
  EXPECT_NEAR(sumo_angle_from_yaw(-kPi), 270.0, 1e-12);
  EXPECT_NEAR(sumo_angle_from_yaw(3 * kPi / 4), 315.0, 1e-12);
  for (double yaw = -kPi + 1e-3; yaw <= kPi; yaw += 0.01) {
    const double a = sumo_angle_from_yaw(yaw);
    EXPECT_GE(a, 0.0);
    EXPECT_LT(a, 360.0);
    EXPECT_NEAR(yaw_from_sumo_angle(a), yaw, 1e-12);
  }
  for (double a = 0.0; a < 360.0; a += 0.7) {
    EXPECT_NEAR(sumo_angle_from_yaw(yaw_from_sumo_angle(a)), a, 1e-9);
    EXPECT_NEAR(sumo_angle_from_yaw(yaw_from_sumo_angle(a) + 2 * kPi), a, 1e-9);
  }
}

// ---------------------------------------------------------------- network

TEST_F(SumoBridge, LaneGeometryEdgeLanesAndDeadEnds) {
  const std::unique_ptr<Bridge> b_owner = open_bridge(options("straight_test", ""));
  Bridge& b = *b_owner;
  const LaneInfo& l = b.lane("east_1");
  EXPECT_EQ(l.id, "east_1");
  EXPECT_EQ(l.edge_id, "east");
  EXPECT_EQ(l.index, 1);
  EXPECT_FALSE(l.internal);
  ASSERT_EQ(l.shape.size(), 2u);
  EXPECT_NEAR(l.shape[0].x(), 0.0, 1e-9);
  EXPECT_NEAR(l.shape[0].y(), -1.75, 1e-9);
  EXPECT_NEAR(l.shape[1].x(), 400.0, 1e-9);
  EXPECT_NEAR(l.shape[1].y(), -1.75, 1e-9);
  EXPECT_NEAR(l.width_m, 3.5, 1e-9);
  EXPECT_NEAR(l.length_m, 400.0, 1e-9);
  EXPECT_NEAR(l.max_speed_mps, 13.89, 1e-9);
  EXPECT_TRUE(l.allowed.empty());  // every class allowed
  EXPECT_EQ(&b.lane("east_1"), &l) << "static geometry is cached";
  const LaneInfo& w = b.lane("west_0");
  EXPECT_NEAR(w.shape.front().x(), 400.0, 1e-9);  // driving direction: east -> west
  EXPECT_NEAR(w.shape.front().y(), 1.75, 1e-9);
  EXPECT_EQ(w.index, 0);

  EXPECT_EQ(b.edge_lanes("east"), (std::vector<std::string>{"east_0", "east_1"}));
  EXPECT_EQ(b.edge_lanes("west"), (std::vector<std::string>{"west_0"}));
  EXPECT_TRUE(b.links("east_0").empty());  // dead end, no turnarounds
  EXPECT_EQ(b.option("lateral-resolution"), "-1");
  EXPECT_TRUE(b.shapes({}).empty());
  EXPECT_TRUE(b.shapes({"construction"}).empty());

  try {
    (void)b.lane("nowhere_0");
    ADD_FAILURE() << "no exception";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("nowhere_0"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)b.edge_lanes("nowhere"), SimulationError);
  EXPECT_THROW((void)b.links("nowhere_0"), SimulationError);
}

TEST_F(SumoBridge, CurveLaneGeometryAndHeadingConversion) {
  const std::unique_ptr<Bridge> b_owner = open_bridge(
      options("curve_test", routes(kCarType + "<route id=\"r\" edges=\"curve\"/>\n" +
                                   vehicle_xml("mid_arc", "car", "r", 0, 123.56, 0.0))));
  Bridge& b = *b_owner;
  const LaneInfo& l = b.lane("curve_0");
  EXPECT_NEAR(l.length_m, 247.12, 0.01);
  EXPECT_NEAR(l.shape.front().x(), 0.0, 1e-6);
  EXPECT_NEAR(l.shape.back().x(), 130.0, 1e-6);
  EXPECT_NEAR(l.shape.back().y(), 130.0, 1e-6);
  b.step();
  // Half-way round the 90 deg left arc (centre (100,30), r 30): heading 45 deg north of east.
  const VehicleInfo v = b.vehicle("mid_arc");
  EXPECT_NEAR(v.front.x, 100.0 + 30.0 * std::cos(-kPi / 4), 0.05);
  EXPECT_NEAR(v.front.y, 30.0 + 30.0 * std::sin(-kPi / 4), 0.05);
  // SUMO's angle is the direction rear bumper -> front bumper (a chord of the arc), not the lane
  // tangent at the front: 45 deg minus half the arc angle of the 4.5 m vehicle (4.3 deg).
  EXPECT_NEAR(v.front.yaw_rad, kPi / 4 - 0.5 * 4.5 / 30.0, 0.005);
  EXPECT_NEAR(v.lane_pos_m, 123.56, 0.01);
}

TEST_F(SumoBridge, JunctionLinksAndInternalLanes) {
  const std::unique_ptr<Bridge> b_owner = open_bridge(options("side_street_junction", ""));
  Bridge& b = *b_owner;
  const auto side = b.links("side_in_0");
  ASSERT_EQ(side.size(), 2u);
  EXPECT_EQ(side[0].to_lane, "eb_e1_0");
  EXPECT_EQ(side[0].via_lane, ":J_2_0");
  EXPECT_EQ(side[0].state, 's');  // priority_stop: minor links stop
  EXPECT_EQ(side[0].direction, "r");
  EXPECT_NEAR(side[0].length_m, 9.48, 1e-6);
  EXPECT_EQ(side[1].to_lane, "wb_w_0");
  EXPECT_EQ(side[1].via_lane, ":J_3_0");
  EXPECT_EQ(side[1].direction, "l");
  const auto main = b.links("eb_w_0");
  ASSERT_EQ(main.size(), 2u);
  EXPECT_EQ(main[1].to_lane, "eb_e1_0");
  EXPECT_EQ(main[1].state, 'M');
  // The westbound left turn is split at an internal junction: :J_1_0 -> :J_6_0 -> side_out_0.
  const auto split = b.links(":J_1_0");
  ASSERT_EQ(split.size(), 1u);
  EXPECT_EQ(split[0].to_lane, "side_out_0");
  EXPECT_EQ(split[0].via_lane, ":J_6_0");
  EXPECT_EQ(split[0].state, 'm');

  const LaneInfo& in = b.lane(":J_2_0");
  EXPECT_TRUE(in.internal);
  EXPECT_EQ(in.edge_id, ":J_2");
  EXPECT_EQ(in.index, 0);
  EXPECT_NEAR(in.length_m, 9.48, 1e-6);
  EXPECT_NEAR(in.max_speed_mps, 6.80, 1e-6);
  EXPECT_EQ(in.shape.size(), 5u);
  EXPECT_EQ(b.edge_lanes(":J_2"), (std::vector<std::string>{":J_2_0"}));
}

TEST_F(SumoBridge, ParkingLanePermissions) {
  const std::unique_ptr<Bridge> b_owner = open_bridge(options("suburban_main", ""));
  Bridge& b = *b_owner;
  EXPECT_EQ(b.lane("eb1_0").allowed, (std::vector<std::string>{"custom1"}));
  EXPECT_NEAR(b.lane("eb1_0").width_m, 2.2, 1e-9);
  const auto& driving = b.lane("eb1_1").allowed;  // disallow="pedestrian custom1"
  EXPECT_NE(std::find(driving.begin(), driving.end(), "passenger"), driving.end());
  EXPECT_EQ(std::find(driving.begin(), driving.end(), "custom1"), driving.end());
  EXPECT_EQ(std::find(driving.begin(), driving.end(), "pedestrian"), driving.end());
  EXPECT_EQ(b.lane("eb1_1").index, 1);
}

TEST_F(SumoBridge, FoesApproachingStopJunction) {
  // side_in -> eb_e1 (right turn, :J_2_0) merges with eastbound through traffic (eb_w, :J_5_0);
  // the left turn side_in -> wb_w (:J_3_0) also crosses the westbound lane (wb_e1).
  const std::string r = routes(kCarType + kEgoType +
                               "<route id=\"ego_r\" edges=\"side_in eb_e1 eb_e2\"/>\n"
                               "<route id=\"eb\" edges=\"eb_w eb_e1\"/>\n"
                               "<route id=\"wb\" edges=\"wb_e1 wb_w\"/>\n" +
                               vehicle_xml("ego", "ego_type", "ego_r", 0, 185.0, 0.0) +
                               vehicle_xml("queued", "car", "ego_r", 0, 170.0, 0.0) +
                               vehicle_xml("east_near", "car", "eb", 0, 200.0, 0.0) +
                               vehicle_xml("east_far", "car", "eb", 0, 50.0, 0.0) +
                               vehicle_xml("west_near", "car", "wb", 0, 60.0, 0.0));
  const std::unique_ptr<Bridge> b_owner = open_bridge(options("side_street_junction", r));
  Bridge& b = *b_owner;
  b.step();
  const auto dist_to_stop_line = [&](const std::string& id) {
    const VehicleInfo v = b.vehicle(id);
    return b.lane(v.lane_id).length_m - v.lane_pos_m;
  };
  const auto right = b.foes_approaching(":J_2_0", 100.0);
  ASSERT_EQ(right.size(), 1u);  // not: ego and "queued" (same incoming lane), west_near, east_far
  EXPECT_EQ(right[0].first, "east_near");
  EXPECT_NEAR(right[0].second, dist_to_stop_line("east_near"), 1e-9);
  EXPECT_NEAR(right[0].second, 242.53 - 200.0, 0.05);

  const auto left = b.foes_approaching(":J_3_0", 100.0);
  ASSERT_EQ(left.size(), 2u);
  EXPECT_EQ(left[0].first, "west_near");  // sorted by distance: 32.9 m < 42.5 m
  EXPECT_NEAR(left[0].second, dist_to_stop_line("west_near"), 1e-9);
  EXPECT_EQ(left[1].first, "east_near");

  const auto wide = b.foes_approaching(":J_2_0", 250.0);
  ASSERT_EQ(wide.size(), 2u);
  EXPECT_EQ(wide[1].first, "east_far");
  EXPECT_THROW((void)b.foes_approaching("side_in_0", 100.0), InputError);
}

TEST_F(SumoBridge, FoesApproachingOnlyThoseComingThroughTheFoeLink) {
  // The side street's right turn (:J_2_0) merges with the eastbound through link (:J_5_0). Of two
  // eastbound cars on eb_w_0 only the one going straight comes through it; the one turning right
  // into side_out (:J_4_0, no conflict) is on the same incoming lane but no foe.
  const std::string r = routes(kCarType + kEgoType +
                               "<route id=\"ego_r\" edges=\"side_in eb_e1 eb_e2\"/>\n"
                               "<route id=\"eb\" edges=\"eb_w eb_e1\"/>\n"
                               "<route id=\"eb_right\" edges=\"eb_w side_out\"/>\n" +
                               vehicle_xml("ego", "ego_type", "ego_r", 0, 185.0, 0.0) +
                               vehicle_xml("east_straight", "car", "eb", 0, 200.0, 0.0) +
                               vehicle_xml("east_right", "car", "eb_right", 0, 180.0, 0.0));
  const std::unique_ptr<Bridge> b_owner = open_bridge(options("side_street_junction", r));
  Bridge& b = *b_owner;
  b.step();
  const auto right = b.foes_approaching(":J_2_0", 100.0);
  ASSERT_EQ(right.size(), 1u);
  EXPECT_EQ(right[0].first, "east_straight");
}

TEST_F(SumoBridge, FoesApproachingIgnoresFoesThatStopAtTheirRed) {
  // urban_grid J11, phase 0 (0-31 s): the northbound left turn J21_J11_1 -> J11_J10 (:J11_6_0,
  // 'g') yields to the southbound through traffic from J01_J11 (green); the eastbound through
  // link from J10_J11 (:J11_8_0) crosses it too but is red, and a car 52 m before that line at
  // 10 m/s stops there (10^2 / (2 * 4.5) = 11 m). Once its light is green (phase 3, 35-66 s)
  // the same car is a foe again.
  const std::string r = routes(kCarType + kEgoType +
                               "<route id=\"south\" edges=\"J01_J11 J11_J21\"/>\n"
                               "<route id=\"east\" edges=\"J10_J11 J11_J12\"/>\n" +
                               vehicle_xml("oncoming", "car", "south", 0, 85.0, 10.0) +
                               vehicle_xml("cross", "car", "east", 0, 80.0, 10.0));
  const std::unique_ptr<Bridge> b_owner = open_bridge(options("urban_grid", r));
  Bridge& b = *b_owner;
  b.step();
  const auto names = [&] {
    std::set<std::string> ids;
    for (const auto& [id, d] : b.foes_approaching(":J11_6_0", 200.0)) ids.insert(id);
    return ids;
  };
  const auto cross_state = [&] {
    for (const LinkInfo& l : b.links("J10_J11_0"))
      if (l.to_lane == "J11_J12_0") return l.state;
    return '?';
  };
  ASSERT_EQ(cross_state(), 'r');
  EXPECT_EQ(names(), (std::set<std::string>{"oncoming"}));
  while (b.time_s() < 30.0) b.step();
  ASSERT_EQ(cross_state(), 'r');
  EXPECT_NEAR(b.vehicle("cross").speed_mps, 0.0, 0.1);  // it waits at the line
  EXPECT_EQ(names().count("cross"), 0u);
  while (b.time_s() < 36.0) b.step();
  ASSERT_EQ(cross_state(), 'G');
  EXPECT_EQ(names().count("cross"), 1u);
}

TEST_F(SumoBridge, FoesApproachingFollowsTheJunctionRequest) {
  // urban_grid J11, phase 3 (35-66 s): the westbound left turn J12_J11_0 -> J11_J21 (:J11_2_0,
  // 'g', split at the internal junction :J11_14_0) yields to the eastbound through link
  // J10_J11 -> J11_J12 (:J11_8_0, 'G'). The eastbound right turn J10_J11 -> J11_J21 (:J11_7_0,
  // 'G') enters the other lane of J11_J21: getInternalFoes(":J11_2_0") lists it (the internal
  // junction's lanes), but J11's request does not (foes bit 7 of link 2 is 0), so a car taking
  // it is no foe. Both cars wait at the red first and drive off together at 35 s.
  const std::string r = routes(kCarType +
                               "<route id=\"east_r\" edges=\"J10_J11 J11_J21\"/>\n"
                               "<route id=\"east_s\" edges=\"J10_J11 J11_J12\"/>\n" +
                               vehicle_xml("east_right", "car", "east_r", 0, 60.0, 0.0) +
                               vehicle_xml("east_straight", "car", "east_s", 0, 40.0, 0.0));
  const std::unique_ptr<Bridge> b_owner = open_bridge(options("urban_grid", r));
  Bridge& b = *b_owner;
  b.step();
  const auto state = [&](const std::string& from, const std::string& to) {
    for (const LinkInfo& l : b.links(from))
      if (l.to_lane.rfind(to, 0) == 0) return l.state;
    return '?';
  };
  while (b.time_s() < 37.0) b.step();
  ASSERT_EQ(state("J12_J11_0", "J11_J21"), 'g');
  ASSERT_EQ(state("J10_J11_0", "J11_J21"), 'G');
  ASSERT_GT(b.vehicle("east_right").speed_mps, 0.5);  // both drive off
  ASSERT_GT(b.vehicle("east_straight").speed_mps, 0.5);
  std::set<std::string> names;
  for (const auto& [id, d] : b.foes_approaching(":J11_2_0", 200.0)) names.insert(id);
  EXPECT_EQ(names, (std::set<std::string>{"east_straight"}));
}

// ---------------------------------------------------------------- vehicles and persons

TEST_F(SumoBridge, NeighboursWithinRadiusParkedAndPersons) {
  const std::string r = routes(
      kCarType + kEgoType + "<route id=\"e\" edges=\"east\"/>\n<route id=\"w\" edges=\"west\"/>\n" +
      vehicle_xml("ego", "ego_type", "e", 1, 100.0, 0.0) +
      vehicle_xml("ahead_in", "car", "e", 1, 144.0, 0.0, stop_xml("east_1", 144.0)) +
      vehicle_xml("ahead_out", "car", "e", 1, 156.0, 0.0, stop_xml("east_1", 156.0)) +
      vehicle_xml("behind_in", "car", "e", 0, 60.0, 0.0) +
      vehicle_xml("behind_out", "car", "e", 0, 44.0, 0.0) +
      vehicle_xml("opposite", "car", "w", 0, 255.0, 0.0) +  // x = 145
      "<person id=\"ped\" depart=\"0\" departPos=\"110\"><walk edges=\"east\" "
      "arrivalPos=\"300\"/></person>\n"
      "<person id=\"ped_far\" depart=\"0\" departPos=\"300\"><walk edges=\"east\" "
      "arrivalPos=\"390\"/></person>\n");
  const std::unique_ptr<Bridge> b_owner = open_bridge(options("straight_test", r));
  Bridge& b = *b_owner;
  b.step();            // t = 0.05: departed
  b.take_over("ego");  // else it changes to east_0 (keep right) in the next step
  b.step();            // t = 0.10: stops reached
  EXPECT_EQ(b.vehicle("ego").lane_id, "east_1");
  b.subscribe_neighbours("ego", 50.0);
  auto n = by_id(b.neighbours("ego"));
  EXPECT_EQ(n.size(), 4u);
  for (const char* id : {"ahead_in", "behind_in", "opposite", "ped"}) {
    EXPECT_EQ(n.count(id), 1u) << id;
  }
  for (const char* id : {"ego", "ahead_out", "behind_out", "ped_far", "DEFAULT_PEDTYPE"}) {
    EXPECT_EQ(n.count(id), 0u) << id;
  }

  const VehicleInfo& a = n.at("ahead_in");
  EXPECT_FALSE(a.is_person);
  EXPECT_EQ(a.type_id, "car");
  EXPECT_EQ(a.vclass, "passenger");
  EXPECT_NEAR(a.front.x, 144.0, 1e-6);
  EXPECT_NEAR(a.front.y, -1.75, 1e-6);
  EXPECT_NEAR(a.front.yaw_rad, 0.0, 1e-9);
  EXPECT_NEAR(a.speed_mps, 0.0, 1e-9);
  EXPECT_NEAR(a.length_m, 4.5, 1e-9);
  EXPECT_NEAR(a.width_m, 1.8, 1e-9);
  EXPECT_EQ(a.lane_id, "east_1");
  EXPECT_NEAR(a.lane_pos_m, 144.0, 1e-6);
  EXPECT_NEAR(a.lateral_offset_m, 0.0, 1e-9);
  EXPECT_EQ(a.route, (std::vector<std::string>{"east"}));
  EXPECT_EQ(a.route_index, 0);
  EXPECT_TRUE(a.stopped);

  // The subscription's values equal the individual getters.
  const VehicleInfo g = b.vehicle("behind_in");
  const VehicleInfo& s = n.at("behind_in");
  EXPECT_FALSE(s.stopped);
  EXPECT_GT(s.speed_mps, 0.0);
  EXPECT_EQ(s.lane_id, g.lane_id);
  EXPECT_DOUBLE_EQ(s.lane_pos_m, g.lane_pos_m);
  EXPECT_DOUBLE_EQ(s.front.x, g.front.x);
  EXPECT_DOUBLE_EQ(s.front.y, g.front.y);
  EXPECT_DOUBLE_EQ(s.speed_mps, g.speed_mps);
  EXPECT_DOUBLE_EQ(s.accel_mps2, g.accel_mps2);
  EXPECT_EQ(s.route, g.route);

  const VehicleInfo& o = n.at("opposite");
  EXPECT_NEAR(std::abs(o.front.yaw_rad), kPi, 1e-9);
  EXPECT_NEAR(o.front.y, 1.75, 1e-6);
  EXPECT_EQ(o.route, (std::vector<std::string>{"west"}));

  const VehicleInfo& p = n.at("ped");
  EXPECT_TRUE(p.is_person);
  EXPECT_EQ(p.type_id, "DEFAULT_PEDTYPE");
  EXPECT_EQ(p.vclass, "pedestrian");
  EXPECT_NEAR(p.length_m, 0.215, 1e-9);  // SUMO's pedestrian defaults
  EXPECT_NEAR(p.width_m, 0.478, 1e-9);
  EXPECT_NEAR(p.front.x, 110.0, 0.2);
  EXPECT_EQ(p.lane_id, "east_0");
  EXPECT_TRUE(p.route.empty());
  EXPECT_FALSE(p.stopped);

  // The subscription moves with the ego.
  b.move_ego("ego", {200.0, -1.75, 0.0}, 0.0, 2);
  b.step();
  n = by_id(b.neighbours("ego"));
  EXPECT_EQ(n.size(), 1u);
  EXPECT_EQ(n.count("ahead_out"), 1u);

  EXPECT_THROW((void)b.neighbours("ahead_in"), SimulationError);  // not subscribed
  EXPECT_THROW(b.subscribe_neighbours("ego", 0.0), InputError);
}

TEST_F(SumoBridge, TakeOverPlacesEgoExactlyAndSumoReportsImpliedSpeed) {
  // ego and ego_ctl: the scenarios' type (speedFactor 3, maxSpeed 13.9); car_ctl: speedFactor 1.
  // All three are moved 2 m per 0.05 s step (40 m/s) on 13.89 m/s lanes; only ego is taken over.
  const std::string r = routes(
      kCarType + kEgoType + "<route id=\"e\" edges=\"east\"/>\n<route id=\"w\" edges=\"west\"/>\n" +
      vehicle_xml("ego", "ego_type", "e", 1, 20.0, 10.0) +
      vehicle_xml("ego_ctl", "ego_type", "e", 0, 20.0, 10.0) +
      vehicle_xml("car_ctl", "car", "w", 0, 300.0, 10.0));  // x = 100, westbound
  const std::unique_ptr<Bridge> b_owner =
      open_bridge(options("straight_test", r, {"--no-warnings"}));
  Bridge& b = *b_owner;
  b.step();
  b.take_over("ego");
  double x = b.vehicle("ego").front.x;
  double xw = b.vehicle("car_ctl").front.x;
  for (int k = 0; k < 40; ++k) {
    x += 2.0;
    xw -= 2.0;
    const Pose2 pose{x, -1.75 + 0.3 * std::sin(0.2 * k), 0.02 * std::cos(0.3 * k)};
    b.move_ego("ego", pose, 40.0, 2);
    if (k > 0) {  // the speed given with the pose SUMO shows now (setPreviousSpeed, at once)
      EXPECT_NEAR(b.vehicle("ego").speed_mps, 40.0, 1e-9);
    }
    EXPECT_NEAR(b.vehicle("ego").front.x, x - 2.0, 1e-9) << "applied by the next step";
    b.move_ego("ego_ctl", {x, -5.25, 0.0}, 40.0, 2);
    b.move_ego("car_ctl", {xw, 1.75, kPi}, 40.0, 2);
    b.step();
    const VehicleInfo e = b.vehicle("ego");
    ASSERT_NEAR(e.front.x, pose.x, 1e-3) << "k=" << k;
    ASSERT_NEAR(e.front.y, pose.y, 1e-3) << "k=" << k;
    ASSERT_NEAR(geometry::wrap_angle(e.front.yaw_rad - pose.yaw_rad), 0.0, 1e-3) << "k=" << k;
    EXPECT_EQ(e.lane_id, "east_1");
    EXPECT_NEAR(e.lateral_offset_m, pose.y + 1.75, 1e-3);
    // SUMO derives the speed from the move (|dp| / dt, here 2 m / 0.05 s incl. the lateral part)
    // and clips it to min(lane speed x speed factor, max speed): take_over lifts both caps.
    const double implied = k == 0 ? 0.0 : 40.0;
    if (k > 0) {
      EXPECT_NEAR(e.speed_mps, implied, 0.2) << "k=" << k;
      EXPECT_NEAR(b.vehicle("ego_ctl").speed_mps, 13.9, 1e-6) << "capped by its maxSpeed";
      EXPECT_NEAR(b.vehicle("car_ctl").speed_mps, 13.89, 1e-6) << "capped by lane x factor 1";
    }
    EXPECT_NEAR(b.vehicle("ego_ctl").front.x, x, 1e-3) << "the pose is exact regardless";
  }
}

TEST_F(SumoBridge, FollowerBrakesForMovedEgoAsForSumoLeader) {
  // Lane 1: ego (moved at 5 m/s) with follower f; lane 0: SUMO leader "lead" (maxSpeed 5) with
  // follower f_ref. Both followers start 55 m behind at 13.89 m/s.
  const std::string r =
      routes(kCarType + kEgoType +
             R"(<vType id="slow" length="4.5" width="1.8" minGap="2.5" sigma="0" maxSpeed="5" )"
             R"(speedDev="0" lcStrategic="-1" lcSpeedGain="0" lcKeepRight="0"/>)"
             "\n<route id=\"e\" edges=\"east\"/>\n" +
             vehicle_xml("ego", "ego_type", "e", 1, 100.0, 5.0) +
             vehicle_xml("f", "car", "e", 1, 40.0, 13.89) +
             vehicle_xml("lead", "slow", "e", 0, 100.0, 5.0) +
             vehicle_xml("f_ref", "car", "e", 0, 40.0, 13.89));
  const std::unique_ptr<Bridge> b_owner =
      open_bridge(options("straight_test", r, {"--collision.action", "warn"}));
  Bridge& b = *b_owner;
  b.step();
  b.take_over("ego");
  double x = b.vehicle("ego").front.x;
  double min_gap = 1e9, min_gap_ref = 1e9;
  for (int k = 0; k < 200; ++k) {
    x += 5.0 * 0.05;
    b.move_ego("ego", {x, -1.75, 0.0}, 5.0, 2);
    b.step();
    const double gap = gap_x(b.vehicle("ego"), b.vehicle("f"));
    const double gap_ref = gap_x(b.vehicle("lead"), b.vehicle("f_ref"));
    min_gap = std::min(min_gap, gap);
    min_gap_ref = std::min(min_gap_ref, gap_ref);
    ASSERT_TRUE(b.collisions().empty()) << "k=" << k;
    // Same reaction as to a SUMO car, step by step (measured: equal to 1e-9 m).
    ASSERT_NEAR(gap, gap_ref, 1e-6) << "k=" << k;
  }
  EXPECT_GT(min_gap, 2.5);  // never closer than its minGap
  EXPECT_NEAR(min_gap, min_gap_ref, 1e-6);
  const VehicleInfo f = b.vehicle("f");
  EXPECT_LT(f.speed_mps, 6.0);  // braked from 13.89 towards the ego's 5 m/s
  EXPECT_GT(f.speed_mps, 5.0);
  EXPECT_NEAR(f.speed_mps, b.vehicle("f_ref").speed_mps, 1e-6);
  EXPECT_EQ(f.lane_id, "east_1");
}

TEST_F(SumoBridge, FollowerSeesBrakingEgoExactlyAsTheSumoDrivenCar) {
  // Run 1: SUMO drives "ego" from 10 m/s into a stop 30 m ahead, "f" follows. Run 2 (same
  // process, same file minus the stop): the Bridge replays ego's recorded poses and speeds with
  // move_ego. f must do exactly the same.
  const auto file = [&](bool with_stop) {
    return routes(kCarType + kEgoType + "<route id=\"e\" edges=\"east\"/>\n" +
                  vehicle_xml("ego", "ego_type", "e", 1, 100.0, 10.0,
                              with_stop ? stop_xml("east_1", 130.0) : "") +
                  vehicle_xml("f", "car", "e", 1, 75.0, 10.0));
  };
  constexpr int kSteps = 120;
  std::vector<VehicleInfo> ego_run1, f_run1;
  {
    const std::unique_ptr<Bridge> b_owner = open_bridge(options("straight_test", file(true)));
    Bridge& b = *b_owner;
    for (int k = 0; k < kSteps; ++k) {
      b.step();
      ego_run1.push_back(b.vehicle("ego"));
      f_run1.push_back(b.vehicle("f"));
    }
  }
  EXPECT_LT(ego_run1.back().speed_mps, 1e-6) << "stopped";
  const std::unique_ptr<Bridge> b_owner = open_bridge(options("straight_test", file(false)));
  Bridge& b = *b_owner;
  b.step();  // departure step: SUMO's own, identical to run 1
  b.take_over("ego");
  double max_dev = 0.0;
  for (int k = 1; k < kSteps; ++k) {
    b.move_ego("ego", ego_run1[k].front, ego_run1[k].speed_mps, 2);
    b.step();
    const VehicleInfo f = b.vehicle("f");
    max_dev = std::max(max_dev, std::abs(f.front.x - f_run1[k].front.x));
    ASSERT_NEAR(f.speed_mps, f_run1[k].speed_mps, 1e-6) << "k=" << k;
    ASSERT_NEAR(b.vehicle("ego").speed_mps, ego_run1[k].speed_mps, 1e-6) << "k=" << k;
  }
  EXPECT_LT(max_dev, 1e-6);
  EXPECT_GT(gap_x(b.vehicle("ego"), b.vehicle("f")), 2.5);
}

/// Two egos drift from the centre of east_1 until 0.5 m of their footprint lies in east_0, each
/// with a SUMO car behind it on east_0. Only "ego" is re-inserted (moveTo onto east_0, then
/// moveToXY) on the step its footprint starts to overlap east_0; "ego2" is only moved.
struct StraddleResult {
  double min_speed_n = 1e9, min_gap_n = 1e9, min_speed_n2 = 1e9, min_gap_n2 = 1e9;
  int collisions = 0;
};

StraddleResult run_straddle(Bridge& b) {
  StraddleResult res;
  b.step();
  b.take_over("ego");
  b.take_over("ego2");
  double x = b.vehicle("ego").front.x;
  double x2 = b.vehicle("ego2").front.x;
  double y = -1.75;
  bool overlapping = false;
  for (int k = 0; k < 160; ++k) {
    x += 0.25;
    x2 += 0.25;
    y = std::max(y - 0.05, -3.5 + 0.9 - 0.5);  // right side at most 0.5 m into east_0
    const bool now_overlapping = y - 0.9 < -3.5;
    if (now_overlapping && !overlapping) {
      b.move_ego_to_lane("ego", "east_0", x);
    }
    overlapping = now_overlapping;
    b.move_ego("ego", {x, y, 0.0}, 5.0, 2);
    b.move_ego("ego2", {x2, y, 0.0}, 5.0, 2);
    b.step();
    const VehicleInfo n = b.vehicle("n");
    const VehicleInfo n2 = b.vehicle("n2");
    res.min_speed_n = std::min(res.min_speed_n, n.speed_mps);
    res.min_speed_n2 = std::min(res.min_speed_n2, n2.speed_mps);
    res.min_gap_n = std::min(res.min_gap_n, gap_x(b.vehicle("ego"), n));
    res.min_gap_n2 = std::min(res.min_gap_n2, gap_x(b.vehicle("ego2"), n2));
    res.collisions += static_cast<int>(b.collisions().size());
    EXPECT_EQ(b.vehicle("ego").lane_id, "east_1") << "the centre stays in east_1";
  }
  return res;
}

std::string straddle_routes() {
  return kCarType + kEgoType + "<route id=\"e\" edges=\"east\"/>\n" +
         vehicle_xml("ego", "ego_type", "e", 1, 100.0, 5.0) +
         vehicle_xml("n", "car", "e", 0, 40.0, 13.89) +
         vehicle_xml("ego2", "ego_type", "e", 1, 300.0, 5.0) +
         vehicle_xml("n2", "car", "e", 0, 240.0, 13.89);
}

TEST_F(SumoBridge, NeighbourLaneSeesStraddlingEgoWithSublanesAfterReinsertion) {
  const std::unique_ptr<Bridge> b_owner =
      open_bridge(options("straight_test", routes(straddle_routes()),
                          {"--lateral-resolution", "0.8", "--collision.action", "warn"}));
  Bridge& b = *b_owner;
  const StraddleResult r = run_straddle(b);
  // n brakes for the re-inserted ego and stays behind it ...
  EXPECT_LT(r.min_speed_n, 8.0);
  EXPECT_GT(r.min_gap_n, 5.0);
  // ... n2 does not see ego2 at all: full speed, drives past it (side by side, no contact).
  EXPECT_NEAR(r.min_speed_n2, 13.89, 1e-6);
  EXPECT_LT(r.min_gap_n2, -10.0);
  EXPECT_EQ(r.collisions, 0);
  RecordProperty("n_min_speed", std::to_string(r.min_speed_n));
}

TEST_F(SumoBridge, NeighbourLaneIgnoresStraddlingEgoWithoutSublanes) {
  const std::unique_ptr<Bridge> b_owner = open_bridge(
      options("straight_test", routes(straddle_routes()), {"--collision.action", "warn"}));
  Bridge& b = *b_owner;
  const StraddleResult r = run_straddle(b);
  EXPECT_NEAR(r.min_speed_n, 13.89, 1e-6) << "re-insertion does not help without sublanes";
  EXPECT_NEAR(r.min_speed_n2, 13.89, 1e-6);
  EXPECT_LT(r.min_gap_n, -10.0);
  EXPECT_EQ(r.collisions, 0);
}

TEST_F(SumoBridge, StraddleVisibilityEndsWhenEgoReturnsToItsLane) {
  // After a re-insertion the neighbour-lane car brakes; once the ego is back on its lane centre
  // (no further re-insertion) it accelerates again and drives past: no stale registration.
  const std::unique_ptr<Bridge> b_owner = open_bridge(
      options("straight_test", routes(straddle_routes()), {"--lateral-resolution", "0.8"}));
  Bridge& b = *b_owner;
  b.step();
  b.take_over("ego");
  double x = b.vehicle("ego").front.x;
  double min_speed_before = 1e9, min_speed_after = 1e9;
  for (int k = 0; k < 200; ++k) {
    x += 0.25;
    const bool straddling = k >= 20 && k < 60;
    if (k == 20) {
      b.move_ego_to_lane("ego", "east_0", x);
    }
    b.move_ego("ego", {x, straddling ? -3.5 + 0.9 - 0.6 : -1.75, 0.0}, 5.0, 2);
    b.step();
    const double v = b.vehicle("n").speed_mps;
    (k < 60 ? min_speed_before : min_speed_after) =
        std::min(k < 60 ? min_speed_before : min_speed_after, v);
  }
  EXPECT_LT(min_speed_before, 13.0);
  EXPECT_NEAR(b.vehicle("n").speed_mps, 13.89, 1e-6);
  EXPECT_LT(gap_x(b.vehicle("ego"), b.vehicle("n")), -10.0);  // passed the (unoverlapping) ego
}

// ---------------------------------------------------------------- keepRoute, off the network

class SumoBridgeJunction : public SumoBridge {
 protected:
  /// A pose `d` m to the left of the middle of the right-turn lane :J_2_0 (towards the eastbound
  /// straight :J_5_0 and the westbound left turn :J_6_0).
  Pose2 pose_off_right_turn(Bridge& b, double d) {
    const auto& s = b.lane(":J_2_0").shape;
    const geometry::Vec2 t = (s[3] - s[1]).normalized();
    const geometry::Vec2 p = s[2] + d * geometry::Vec2(-t.y(), t.x());
    return {p.x(), p.y(), std::atan2(t.y(), t.x())};
  }
  std::string junction_routes() {
    return routes(kEgoType + "<route id=\"r\" edges=\"side_in eb_e1 eb_e2\"/>\n" +
                  vehicle_xml("ego", "ego_type", "r", 0, 180.0, 5.0));
  }
  const std::vector<std::string> route_{"side_in", "eb_e1", "eb_e2"};
};

TEST_F(SumoBridgeJunction, KeepRoute2RemapsEgoOffInternalLaneAndRewritesRoute) {
  const std::unique_ptr<Bridge> b_owner =
      open_bridge(options("side_street_junction", junction_routes(), {"--no-warnings"}));
  Bridge& b = *b_owner;
  b.step();
  b.take_over("ego");
  const Pose2 on = pose_off_right_turn(b, 0.0);
  b.move_ego("ego", on, 5.0, 2);
  b.step();
  EXPECT_EQ(b.vehicle("ego").lane_id, ":J_2_0");
  EXPECT_EQ(b.vehicle("ego").route, route_);

  const Pose2 off = pose_off_right_turn(b, 2.0);
  b.move_ego("ego", off, 5.0, 2);
  b.step();
  const VehicleInfo e = b.vehicle("ego");
  EXPECT_NEAR(e.front.x, off.x, 1e-3);
  EXPECT_NEAR(e.front.y, off.y, 1e-3);
  EXPECT_EQ(e.lane_id, ":J_5_0");  // eastbound straight through the junction
  EXPECT_EQ(e.route, (std::vector<std::string>{"eb_w", "eb_e1"}));
}

TEST_F(SumoBridgeJunction, KeepRoute3KeepsRouteUntilOffTheNetwork) {
  const std::unique_ptr<Bridge> b_owner =
      open_bridge(options("side_street_junction", junction_routes(), {"--no-warnings"}));
  Bridge& b = *b_owner;
  b.step();
  b.take_over("ego");
  for (double d : {0.0, 1.0, 2.0, -2.0}) {
    const Pose2 p = pose_off_right_turn(b, d);
    b.move_ego("ego", p, 5.0, 3);
    b.step();
    const VehicleInfo e = b.vehicle("ego");
    EXPECT_EQ(e.lane_id, ":J_2_0") << d;
    EXPECT_EQ(e.route, route_) << d;
    EXPECT_NEAR(e.front.x, p.x, 1e-3) << d;
    EXPECT_NEAR(e.front.y, p.y, 1e-3) << d;
    EXPECT_NEAR(e.lateral_offset_m, d, 0.06) << d;
  }
  // 3 m > (3.5 m lane + 1.8 m vehicle) / 2 from the lane centre: off the network.
  const Pose2 far = pose_off_right_turn(b, 3.0);
  b.move_ego("ego", far, 5.0, 3);
  b.step();
  EXPECT_EQ(b.vehicle("ego").lane_id, "");
  EXPECT_EQ(b.vehicle("ego").route, route_);
  EXPECT_TRUE(b.has_vehicle("ego"));
  b.move_ego("ego", pose_off_right_turn(b, 0.0), 5.0, 3);
  b.step();
  EXPECT_EQ(b.vehicle("ego").lane_id, ":J_2_0");
}

TEST_F(SumoBridge, EgoLeavesNetworkBeyondHalfLaneWidthPlusHalfVehicleWidth) {
  const std::string r = routes(kEgoType + kCarType + "<route id=\"e\" edges=\"east\"/>\n" +
                               vehicle_xml("ego", "ego_type", "e", 0, 50.0, 0.0));
  const std::unique_ptr<Bridge> b_owner =
      open_bridge(options("straight_test", r, {"--no-warnings"}));
  Bridge& b = *b_owner;
  b.step();
  b.take_over("ego");
  // east_0: centre y = -5.25, 3.5 m wide, ego 1.8 m wide: threshold (3.5 + 1.8) / 2 = 2.65 m.
  b.move_ego("ego", {51.0, -5.25 - 2.6, 0.0}, 0.0, 2);
  b.step();
  EXPECT_EQ(b.vehicle("ego").lane_id, "east_0");
  EXPECT_NEAR(b.vehicle("ego").lateral_offset_m, -2.6, 1e-6);
  b.move_ego("ego", {52.0, -5.25 - 2.7, 0.0}, 0.0, 2);
  b.step();
  VehicleInfo e = b.vehicle("ego");
  EXPECT_EQ(e.lane_id, "");
  EXPECT_NEAR(e.front.y, -5.25 - 2.7, 1e-6) << "still placed exactly";
  EXPECT_TRUE(b.has_vehicle("ego")) << "off the network, but still listed";
  EXPECT_TRUE(b.teleport_ids().empty());
  EXPECT_TRUE(b.arrived_ids().empty());
  b.move_ego("ego", {53.0, -150.0, 0.0}, 0.0, 2);  // > 100 m from every lane: still accepted
  b.step();
  EXPECT_TRUE(b.has_vehicle("ego"));
  EXPECT_NEAR(b.vehicle("ego").front.y, -150.0, 1e-6);
  b.move_ego("ego", {54.0, -5.25, 0.0}, 0.0, 2);
  b.step();
  EXPECT_EQ(b.vehicle("ego").lane_id, "east_0") << "back on the lane";
  EXPECT_NEAR(b.vehicle("ego").lane_pos_m, 54.0, 1e-6);
}

TEST_F(SumoBridge, EgoMovedPastRouteEndLeavesNetworkAndNeverArrives) {
  const std::string r = routes(kEgoType + "<route id=\"e\" edges=\"east\"/>\n" +
                               vehicle_xml("ego", "ego_type", "e", 0, 390.0, 0.0));
  const std::unique_ptr<Bridge> b_owner =
      open_bridge(options("straight_test", r, {"--no-warnings"}));
  Bridge& b = *b_owner;
  b.step();
  b.take_over("ego");
  for (double x = 392.0; x <= 410.0; x += 2.0) {
    b.move_ego("ego", {x, -5.25, 0.0}, 10.0, 2);
    b.step();
    const VehicleInfo e = b.vehicle("ego");
    EXPECT_TRUE(b.arrived_ids().empty()) << x;
    EXPECT_TRUE(b.has_vehicle("ego")) << x;
    EXPECT_NEAR(e.front.x, x, 1e-6);
    // east_0 ends at x = 400 (dead end): on it up to its end, off the network beyond.
    EXPECT_EQ(e.lane_id, x <= 400.0 ? "east_0" : "") << x;
  }
}

// ---------------------------------------------------------------- collisions, teleports

class SumoBridgeCollision : public SumoBridge {
 protected:
  /// The ego drives into the rear of a car stopped on east_1 (rear at x = 145.5), 0.5 m per step.
  /// Returns the real gap (m) at the first reported collision (NaN if none) and fills `seen`.
  double ram(Bridge& b, std::vector<CollisionInfo>& seen) {
    b.step();
    b.step();
    b.take_over("ego");
    double first_gap = std::nan("");
    for (double x = 140.5; x <= 148.0; x += 0.5) {
      b.move_ego("ego", {x, -1.75, 0.0}, 10.0, 2);
      b.step();
      const auto cs = b.collisions();
      if (!cs.empty() && std::isnan(first_gap)) {
        first_gap = 145.5 - b.vehicle("ego").front.x;
      }
      seen.insert(seen.end(), cs.begin(), cs.end());
    }
    return first_gap;
  }
  std::string ram_routes() {
    return routes(kEgoType + kCarType + "<route id=\"e\" edges=\"east\"/>\n" +
                  vehicle_xml("ego", "ego_type", "e", 1, 140.0, 0.0) +
                  vehicle_xml("p", "car", "e", 1, 150.0, 0.0, stop_xml("east_1", 150.0)));
  }
};

TEST_F(SumoBridgeCollision, WarnActionReportsEveryStepFromMinGapOn) {
  const std::unique_ptr<Bridge> b_owner =
      open_bridge(options("straight_test", ram_routes(), {"--collision.action", "warn"}));
  Bridge& b = *b_owner;
  std::vector<CollisionInfo> seen;
  const double first_gap = ram(b, seen);
  // Default collision.mingap-factor: contact = gap below the collider's minGap (ego: 2 m).
  EXPECT_LT(first_gap, 2.0);
  EXPECT_GE(first_gap, 1.5);
  ASSERT_GE(seen.size(), 5u) << "reported again on every step of the overlap";
  EXPECT_EQ(seen[0].collider, "ego");
  EXPECT_EQ(seen[0].victim, "p");
  EXPECT_EQ(seen[0].type, "collision");
  EXPECT_EQ(seen[0].lane, "east_1");
  EXPECT_TRUE(b.has_vehicle("ego"));
  EXPECT_TRUE(b.has_vehicle("p"));
}

TEST_F(SumoBridgeCollision, MinGapFactorZeroReportsOnlyRealContact) {
  const std::unique_ptr<Bridge> b_owner =
      open_bridge(options("straight_test", ram_routes(),
                          {"--collision.action", "warn", "--collision.mingap-factor", "0"}));
  Bridge& b = *b_owner;
  std::vector<CollisionInfo> seen;
  const double first_gap = ram(b, seen);
  EXPECT_LT(first_gap, 0.0);
  EXPECT_GE(first_gap, -0.5);
}

TEST_F(SumoBridgeCollision, DefaultTeleportActionNeverReportsRemoteControlledEgo) {
  const std::unique_ptr<Bridge> b_owner = open_bridge(options("straight_test", ram_routes()));
  Bridge& b = *b_owner;  // --collision.action teleport (default)
  std::vector<CollisionInfo> seen;
  const double first_gap = ram(b, seen);
  EXPECT_TRUE(std::isnan(first_gap)) << "overlap of 2.5 m, yet no collision";
  EXPECT_TRUE(seen.empty());
  EXPECT_TRUE(b.has_vehicle("ego"));
  EXPECT_TRUE(b.has_vehicle("p"));
}

TEST_F(SumoBridge, JamTeleportAndArrivalAreReported) {
  const std::string r =
      routes(kCarType + "<route id=\"r\" edges=\"curve\"/>\n" +
             vehicle_xml("blk", "car", "r", 0, 100.0, 0.0, stop_xml("curve_0", 100.0)) +
             vehicle_xml("f", "car", "r", 0, 92.0, 0.0));
  const std::unique_ptr<Bridge> b_owner =
      open_bridge(options("curve_test", r, {"--time-to-teleport", "2", "--no-warnings"}));
  Bridge& b = *b_owner;
  double teleport_t = -1.0;
  bool arrived = false;
  while (b.time_s() < 10.0 && teleport_t < 0.0) {
    b.step();
    const auto t = b.teleport_ids();
    if (!t.empty()) {
      teleport_t = b.time_s();
      EXPECT_EQ(t, std::vector<std::string>{"f"});
      const auto a = b.arrived_ids();  // one-edge route: "teleports beyond arrival edge"
      arrived = std::find(a.begin(), a.end(), "f") != a.end();
      EXPECT_FALSE(b.has_vehicle("f"));
    }
  }
  EXPECT_GT(teleport_t, 2.0);
  EXPECT_TRUE(arrived);
  EXPECT_EQ(b.vehicle_ids(), std::vector<std::string>{"blk"});
  b.step();
  EXPECT_TRUE(b.teleport_ids().empty()) << "only the step it started";
  EXPECT_TRUE(b.arrived_ids().empty());
  RecordProperty("teleport_time_s", std::to_string(teleport_t));
}

// ---------------------------------------------------------------- start, errors

TEST_F(SumoBridge, MissingFilesAreInputErrorsNamingTheFile) {
  const std::string missing = (dir_ / "missing.net.xml").string();
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"-n", missing},
           {"--net-file", missing},
           {"--net-file=" + missing},
           {"-n", net_path("straight_test"), "-r", net_path("straight_test") + "," + missing},
           {"-c", missing},
           {"-n", net_path("straight_test"), "-a", missing}}) {
    try {
      open_bridge({args});
      ADD_FAILURE() << "no exception";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
    }
  }
  Bridge::Options gui = options("straight_test", "");
  gui.gui = true;
  const char* display = std::getenv("DISPLAY");
  const std::string saved_display = display != nullptr ? display : "";
  ::unsetenv("DISPLAY");
  try {
    const std::unique_ptr<Bridge> b = open_bridge(gui);
    ADD_FAILURE() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("DISPLAY"), std::string::npos) << e.what();
  }
  if (display != nullptr) {
    ::setenv("DISPLAY", saved_display.c_str(), 1);
  }
  const std::unique_ptr<Bridge> ok_owner = open_bridge(options("straight_test", ""));
  Bridge& ok = *ok_owner;  // none of the above left SUMO or the guard open
  EXPECT_NEAR(ok.step_length_s(), 0.05, 1e-12);
}

TEST_F(SumoBridge, FailedStartsNameSumoErrorAndLeaveNoHalfOpenSimulation) {
  const std::string bad_net = write("bad.net.xml", "<net><garbage");
  try {
    open_bridge({{"-n", bad_net}});
    ADD_FAILURE() << "no exception";
  } catch (const swarmdrive::sumo::StartError& e) {  // typed: SUMO refused its inputs
    const std::string what = e.what();
    EXPECT_NE(what.find(bad_net), std::string::npos) << what;
    EXPECT_NE(what.find("unexpected end of input"), std::string::npos) << "SUMO's own message";
    EXPECT_NE(what.find("command line: sumo -n"), std::string::npos) << what;
    // The parts as fields: the reason without the command line, the command line on its own.
    EXPECT_NE(e.reason().find("unexpected end of input"), std::string::npos) << e.reason();
    EXPECT_EQ(e.reason().find("command line"), std::string::npos) << e.reason();
    EXPECT_EQ(e.command_line().rfind("sumo -n ", 0), 0u) << e.command_line();
    EXPECT_NE(e.command_line().find(bad_net), std::string::npos) << e.command_line();
  }
  // Fails after the net loaded (libsumo is left "loaded" unless the Bridge closes it).
  const std::string bad_routes =
      write("bad.rou.xml",
            "<routes><vehicle id=\"v\" depart=\"0\"><route edges=\"nowhere\"/>"
            "</vehicle></routes>");
  try {
    open_bridge({{"-n", net_path("straight_test"), "-r", bad_routes}});
    ADD_FAILURE() << "no exception";
  } catch (const swarmdrive::sumo::StartError& e) {
    EXPECT_NE(std::string(e.what()).find("nowhere"), std::string::npos) << e.what();
    EXPECT_NE(e.reason().find("nowhere"), std::string::npos) << e.reason();
  }
  try {
    open_bridge({{"-n", net_path("straight_test"), "--no-such-option"}});
    ADD_FAILURE() << "no exception";
  } catch (const swarmdrive::sumo::StartError& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-option"), std::string::npos) << e.what();
  }
  const std::unique_ptr<Bridge> ok_owner =
      open_bridge(options("straight_test", routes(kCarType + "<route id=\"e\" edges=\"east\"/>\n" +
                                                  vehicle_xml("v", "car", "e", 0, 10.0, 0.0))));
  Bridge& ok = *ok_owner;
  ok.step();
  EXPECT_TRUE(ok.has_vehicle("v"));
}

TEST_F(SumoBridge, UnknownIdsAreSimulationErrorsNamingTheId) {
  const std::unique_ptr<Bridge> b_owner = open_bridge(options("straight_test", ""));
  Bridge& b = *b_owner;
  b.step();
  const auto expect_named = [](auto&& f, const std::string& prefix) {
    try {
      f();
      ADD_FAILURE() << "no exception for " << prefix;
    } catch (const SimulationError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(prefix, 0), 0u) << what;
      EXPECT_NE(what.find("'nobody'"), std::string::npos) << "SUMO's message: " << what;
    }
  };
  expect_named(
      [&] {
        b.move_ego("nobody", {1.0, -5.25, 0.0}, 1.0, 2);
      },
      "sumo: Vehicle::moveToXY(nobody): ");
  expect_named([&] { b.take_over("nobody"); }, "sumo: Vehicle::setSpeedMode(nobody): ");
  expect_named([&] { (void)b.vehicle("nobody"); }, "sumo: Vehicle::get*(nobody): ");
  expect_named([&] { b.subscribe_neighbours("nobody", 10.0); },
               "sumo: Vehicle::subscribeContext(nobody): ");
  expect_named([&] { b.move_ego_to_lane("nobody", "east_0", 5.0); },
               "sumo: Vehicle::moveTo(nobody): ");
  expect_named([&] { b.set_route("nobody", {"east"}); }, "sumo: Vehicle::setRoute(nobody): ");
  EXPECT_FALSE(b.has_vehicle("nobody"));
}

TEST_F(SumoBridge, OneBridgePerProcessAndCloseThenRestart) {
  const std::string r = routes(kCarType + "<route id=\"e\" edges=\"east\"/>\n" +
                               vehicle_xml("v", "car", "e", 0, 10.0, 10.0));
  double x_first = 0.0;
  {
    const std::unique_ptr<Bridge> a_owner = open_bridge(options("straight_test", r));
    Bridge& a = *a_owner;
    EXPECT_THROW(open_bridge(options("straight_test", r)), SimulationError);
    for (int k = 0; k < 20; ++k) {
      a.step();
    }
    EXPECT_NEAR(a.time_s(), 1.0, 1e-9);
    x_first = a.vehicle("v").front.x;
    a.subscribe_neighbours("v", 30.0);
  }
  // libsumo 1.15: close() then start() again in one process works; the new run starts afresh.
  const std::unique_ptr<Bridge> b_owner = open_bridge(options("straight_test", r));
  Bridge& b = *b_owner;
  EXPECT_NEAR(b.time_s(), 0.0, 1e-9);
  EXPECT_FALSE(b.has_vehicle("v"));
  for (int k = 0; k < 20; ++k) {
    b.step();
  }
  EXPECT_DOUBLE_EQ(b.vehicle("v").front.x, x_first) << "same run again";
  EXPECT_EQ(b.min_expected_vehicles(), 1);
  EXPECT_NE(Bridge::sumo_version().find("1.15"), std::string::npos) << Bridge::sumo_version();
}

}  // namespace
}  // namespace swarmdrive::sumo
