// sim::OffNetworkWatch with real SUMO (straight_test): an ego moved far off every lane is kept
// by SUMO with an empty lane id; the watch counts every such step and warns once.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "sumo_test_run.hpp"
#include "swarmdrive/sim/off_network.hpp"

namespace swarmdrive::sim {
namespace {

constexpr const char* kEgoOnEast = R"(
    <route id="e" edges="east"/>
    <vehicle id="ego" type="ego_type" route="e" depart="0" departPos="50" departSpeed="0"/>)";

TEST(OffNetworkWatch, CountsEveryStepOffTheLanesAndWarnsOnce) {
  sumo::test::SumoRun run("straight_test", kEgoOnEast);
  sumo::Bridge& b = run.bridge();
  run.steps(1);
  b.take_over("ego");
  std::ostringstream warnings;
  OffNetworkWatch watch(warnings);
  // east_0: centre line y = −5.25 (docs/sumo_bridge.md). x advances 0.5 m per step.
  double x = 51.0;
  const auto drive = [&](double y, int steps) {
    int off = 0;
    for (int i = 0; i < steps; ++i, x += 0.5) {
      b.move_ego("ego", {x, y, 0.0}, 10.0, 2);
      b.step();
      EXPECT_TRUE(b.has_vehicle("ego")) << "SUMO keeps an off-network ego listed";
      if (!b.has_vehicle("ego")) return -1;
      off += watch.update("ego", b.vehicle("ego").lane_id, b.time_s()) ? 1 : 0;
    }
    return off;
  };
  EXPECT_EQ(drive(-5.25, 4), 0);
  EXPECT_EQ(watch.cycles(), 0);
  EXPECT_TRUE(warnings.str().empty());
  EXPECT_LT(watch.first_time_s(), 0.0);

  const double t_off = b.time_s() + 0.05;
  EXPECT_EQ(drive(-150.0, 3), 3) << "far off every lane";
  EXPECT_EQ(watch.cycles(), 3);
  EXPECT_NEAR(watch.first_time_s(), t_off, 1e-9);
  const std::string first = warnings.str();
  EXPECT_NE(first.find("swarmdrive: warning: t = "), std::string::npos) << first;
  EXPECT_NE(first.find("ego 'ego'"), std::string::npos) << first;
  EXPECT_NE(first.find("off the network"), std::string::npos) << first;
  EXPECT_EQ(std::count(first.begin(), first.end(), '\n'), 1) << "one line";

  EXPECT_EQ(drive(-5.25, 3), 0) << "back on east_0: re-inserted";
  EXPECT_EQ(b.vehicle("ego").lane_id, "east_0");
  EXPECT_EQ(drive(-5.25 - 2.7, 2), 2) << "just beyond (3.5 + 1.8) / 2 m off the centre line";
  EXPECT_EQ(watch.cycles(), 5);
  EXPECT_EQ(warnings.str(), first) << "warned once per run";
}

}  // namespace
}  // namespace swarmdrive::sim
