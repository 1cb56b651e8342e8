// sumo::Bridge::best_lanes, speed_profile and arrive against real SUMO, over both backends
// (libsumo in process, libtraci to a `sumo` child), on small nets netconvert builds from plain
// XML in the test's scratch folder. The numbers asserted are the "SUMO facts" of
// docs/sumo_bridge.md (best lanes, speed profile, arrival).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <regex>
#include <string>
#include <vector>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/sumo/bridge.hpp"
#include "test_support.hpp"

namespace swarmdrive::sumo {
namespace {

// An approach edge `in` (3 lanes, 200 m) splitting at B into the route's `main` (2 lanes, 200 m)
// and an exit `ramp` (1 lane): in_0 leads only to the ramp, in_1 → main_0, in_2 → main_1.
// Lane speed 13.89 m/s everywhere.
const char* const kNodes = R"(<nodes>
  <node id="A" x="0" y="0"/> <node id="B" x="200" y="0"/>
  <node id="C" x="400" y="0"/> <node id="D" x="380" y="-80"/>
</nodes>
)";
const char* const kEdges = R"(<edges>
  <edge id="in" from="A" to="B" numLanes="3" speed="13.89"/>
  <edge id="main" from="B" to="C" numLanes="2" speed="13.89"/>
  <edge id="ramp" from="B" to="D" numLanes="1" speed="13.89"/>
</edges>
)";
const char* const kConnections = R"(<connections>
  <connection from="in" to="ramp" fromLane="0" toLane="0"/>
  <connection from="in" to="main" fromLane="1" toLane="0"/>
  <connection from="in" to="main" fromLane="2" toLane="1"/>
</connections>
)";

/// Fixture parameter: true = libtraci (a `sumo` process), false = libsumo (in process).
class SumoBridgeEgoCalls : public ::testing::TestWithParam<bool> {
 protected:
  void SetUp() override {
    const std::string nodes = dir_.write("split.nod.xml", kNodes);
    const std::string edges = dir_.write("split.edg.xml", kEdges);
    const std::string cons = dir_.write("split.con.xml", kConnections);
    net_ = dir_.path("split.net.xml");
    const std::string cmd = "netconvert --no-turnarounds true --no-internal-links false -n " +
                            test::quote(nodes) + " -e " + test::quote(edges) + " -x " +
                            test::quote(cons) + " -o " + test::quote(net_) + " >" +
                            test::quote(dir_.path("netconvert.log")) + " 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << test::slurp(dir_.path("netconvert.log"));
  }

  /// A Bridge on the split net with `vehicles` (vTypes, routes, vehicles: the inside of
  /// <routes>) and `extra` SUMO options, over this test's backend.
  std::unique_ptr<Bridge> open(const std::string& vehicles,
                               const std::vector<std::string>& extra = {}) const {
    const std::string routes = dir_.write(
        "t.rou.xml", "<routes>\n<route id=\"r\" edges=\"in main\"/>\n" + vehicles + "</routes>\n");
    Bridge::Options o;
    o.args = {"-n", net_, "-r", routes, "--step-length", "0.1", "--no-step-log", "--seed", "1"};
    o.args.insert(o.args.end(), extra.begin(), extra.end());
    o.libtraci = GetParam();
    return open_bridge(o);
  }

  const test::ScratchDir dir_;
  std::string net_;
};

// Deterministic cars that never change lanes on their own.
const std::string kCar =
    R"(<vType id="car" length="5" minGap="2.5" sigma="0" speedFactor="1" speedDev="0" )"
    R"(lcStrategic="-1" lcSpeedGain="0" lcKeepRight="0"/>)"
    "\n";

TEST_P(SumoBridgeEgoCalls, BestLanesRightmostFirstWithTheExitLaneOffTheRoute) {
  // The ego on in_1; `ahead` on in_2 (same edge) and `far` on main_1 (the next edge of in_2).
  const auto bridge = open(kCar + R"(<route id="m" edges="main"/>)"
                                  "\n"
                                  R"(<vehicle id="ego" type="car" route="r" depart="0" )"
                                  R"(departLane="1" departPos="20" departSpeed="0"/>)"
                                  "\n"
                                  R"(<vehicle id="ahead" type="car" route="r" depart="0" )"
                                  R"(departLane="2" departPos="100" departSpeed="0"/>)"
                                  "\n"
                                  R"(<vehicle id="far" type="car" route="m" depart="0" )"
                                  R"(departLane="1" departPos="50" departSpeed="0"/>)"
                                  "\n");
  bridge->step();
  bridge->step();
  const double in_len = bridge->lane("in_0").length_m;
  const double main_len = bridge->lane("main_0").length_m;
  ASSERT_GT(in_len, 150.0);
  const std::vector<BestLane> lanes = bridge->best_lanes("ego");
  ASSERT_EQ(lanes.size(), 3u);
  // Rightmost first, SUMO's own order.
  EXPECT_EQ(lanes[0].lane_id, "in_0");
  EXPECT_EQ(lanes[1].lane_id, "in_1");
  EXPECT_EQ(lanes[2].lane_id, "in_2");
  // in_0 leads only to the ramp: no way on along the route, one lane change to the left, and
  // its length ends with the lane.
  EXPECT_FALSE(lanes[0].allows_continuation);
  EXPECT_EQ(lanes[0].best_lane_offset, 1);
  EXPECT_NEAR(lanes[0].length_m, in_len, 1e-9);
  EXPECT_EQ(lanes[0].continuation, (std::vector<std::string>{"in_0"}));
  // in_1, in_2 continue onto main: the length is the lane's plus main's (junction-internal
  // lanes not counted), the continuation names the lane itself first.
  for (int i : {1, 2}) {
    EXPECT_TRUE(lanes[i].allows_continuation) << i;
    EXPECT_EQ(lanes[i].best_lane_offset, 0) << i;
    EXPECT_NEAR(lanes[i].length_m, in_len + main_len, 1e-9) << i;
  }
  EXPECT_EQ(lanes[1].continuation, (std::vector<std::string>{"in_1", "main_0"}));
  EXPECT_EQ(lanes[2].continuation, (std::vector<std::string>{"in_2", "main_1"}));
  // Occupation: vehicle lengths + minGaps (5 + 2.5 m) on the lanes *after* the vehicle's edge
  // (`far` on main_1); `ahead` on in_2 itself does not count.
  EXPECT_DOUBLE_EQ(lanes[0].occupation_m, 0.0);
  EXPECT_DOUBLE_EQ(lanes[1].occupation_m, 0.0);
  EXPECT_NEAR(lanes[2].occupation_m, 7.5, 1e-9);
  EXPECT_THROW(bridge->best_lanes("nobody"), SimulationError);
}

TEST_P(SumoBridgeEgoCalls, SpeedProfileKeepsTheValuesFromBeforeTakeOver) {
  // Lane speed 13.89 m/s; speedFactor 1.2 (no deviation). `s`: maxSpeed 10 below the lane's
  // speed; `f`: maxSpeed 30 above lane speed x factor.
  const auto bridge =
      open(R"(<vType id="slow" maxSpeed="10" speedFactor="1.2" speedDev="0" sigma="0"/>)"
           "\n"
           R"(<vType id="fast" maxSpeed="30" speedFactor="1.2" speedDev="0" sigma="0"/>)"
           "\n"
           R"(<vehicle id="s" type="slow" route="r" depart="0" departLane="0" departPos="20"/>)"
           "\n"
           R"(<vehicle id="f" type="fast" route="r" depart="0" departLane="1" departPos="20"/>)"
           "\n");
  bridge->step();
  const auto check = [&](const char* when) {
    const SpeedProfile s = bridge->speed_profile("s");
    EXPECT_DOUBLE_EQ(s.max_speed_mps, 10.0) << when;
    EXPECT_DOUBLE_EQ(s.speed_factor, 1.2) << when;
    // SUMO's allowed speed = min(maxSpeed, lane speed x speedFactor): maxSpeed binds here ...
    EXPECT_NEAR(s.allowed_speed_mps, 10.0, 1e-9) << when;
    const SpeedProfile f = bridge->speed_profile("f");
    EXPECT_DOUBLE_EQ(f.max_speed_mps, 30.0) << when;
    EXPECT_DOUBLE_EQ(f.speed_factor, 1.2) << when;
    // ... and here the speed factor is included: 13.89 x 1.2, not the lane's 13.89.
    EXPECT_NEAR(f.allowed_speed_mps, 13.89 * 1.2, 1e-9) << when;
  };
  check("before take_over");
  bridge->take_over("s");
  bridge->take_over("f");
  bridge->take_over("f");  // a second take_over keeps the first one's memory
  bridge->step();
  check("after take_over (which raised maxSpeed to 100 and speedFactor to 3)");
  EXPECT_THROW(bridge->speed_profile("nobody"), SimulationError);
}

TEST_P(SumoBridgeEgoCalls, ArriveWritesTheTripinfoAndListsTheEgoAsArrived) {
  const std::string tripinfo = dir_.path("tripinfo.xml");
  double route_end = 0.0;
  {
    const auto bridge = open(kCar +
                                 R"(<vehicle id="ego" type="car" route="r" depart="0" )"
                                 R"(departLane="1" departPos="20" departSpeed="5"/>)"
                                 "\n" +
                                 R"(<vehicle id="other" type="car" route="r" depart="0" )"
                                 R"(departLane="2" departPos="20" departSpeed="5"/>)"
                                 "\n",
                             {"--tripinfo-output", tripinfo});
    for (int k = 0; k < 10; ++k) {
      bridge->step();
    }
    route_end = bridge->lane("main_0").length_m;
    bridge->subscribe_neighbours("ego", 50.0);
    bridge->take_over("ego");
    bridge->arrive("ego");
    EXPECT_FALSE(bridge->has_vehicle("ego")) << "gone at once";
    bridge->step();  // no error for the ego's neighbour subscription: arrive dropped it
    EXPECT_EQ(bridge->arrived_ids(), (std::vector<std::string>{"ego"}));
    bridge->step();
    EXPECT_TRUE(bridge->arrived_ids().empty());
    bridge->subscribe_neighbours("other", 50.0);  // a new subscription; nothing to unsubscribe
    bridge->step();
    EXPECT_TRUE(bridge->neighbours("other").empty());
    EXPECT_THROW(bridge->arrive("ego"), SimulationError);
  }
  const std::string xml = test::slurp(tripinfo);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(xml, m, std::regex(R"(<tripinfo id="ego"[^>]*>)"))) << xml;
  const std::string line = m.str();
  // Arrival = the time of arrive() (after 10 steps of 0.1 s) on the lane it was on; but
  // arrivalPos is where the route would have ended (main's end: SUMO's planned arrivalPos, not
  // the ego's position on in_1), routeLength = that minus departPos 20 m, and SUMO 1.15 marks the
  // trip vaporized="end" all the same (measured; docs/sumo_bridge.md).
  EXPECT_NE(line.find(R"(arrival="1.00")"), std::string::npos) << line;
  EXPECT_NE(line.find(R"(arrivalLane="in_1")"), std::string::npos) << line;
  char pos[96];
  std::snprintf(pos, sizeof pos, R"(arrivalPos="%.2f")", route_end);
  EXPECT_NE(line.find(pos), std::string::npos) << pos << " in " << line;
  std::snprintf(pos, sizeof pos, R"(routeLength="%.2f")", route_end - 20.0);
  EXPECT_NE(line.find(pos), std::string::npos) << pos << " in " << line;
  EXPECT_NE(line.find(R"(vaporized="end")"), std::string::npos) << line;
}

INSTANTIATE_TEST_SUITE_P(Backends, SumoBridgeEgoCalls, ::testing::Values(false, true),
                         [](const auto& param_info) {
                           return param_info.param ? "Libtraci" : "Libsumo";
                         });

}  // namespace
}  // namespace swarmdrive::sumo
