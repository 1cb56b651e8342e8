// NeighbourLaneVisibility with real SUMO: a car in the neighbouring lane brakes for an ego that
// drifts over the lane boundary only because the loop re-inserts the ego (with sublanes on).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "swarmdrive/sim/ego_placement.hpp"

namespace swarmdrive::sim {
namespace {

namespace fs = std::filesystem;

std::string routes_file() {
  const fs::path p = fs::temp_directory_path() /
                     ("swarmdrive_neighbour_" + std::to_string(::getpid()) + ".rou.xml");
  std::ofstream(p)
      << "<routes>\n"
         R"(<vType id="car" length="4.5" width="1.8" minGap="2.5" accel="2.6" decel="4.5" sigma="0" )"
         R"(speedFactor="1" speedDev="0" lcStrategic="-1" lcSpeedGain="0" lcKeepRight="0"/>)"
         "\n<route id=\"e\" edges=\"east\"/>\n"
         R"(<vehicle id="ego" type="car" route="e" depart="0" departLane="1" departPos="100" departSpeed="5"/>)"
         "\n"
         R"(<vehicle id="n" type="car" route="e" depart="0" departLane="0" departPos="40" departSpeed="13.89"/>)"
         "\n</routes>\n";
  return p.string();
}

struct Outcome {
  double min_speed_n = 1e9;
  int reinsertions = 0;
};

/// The ego drives at 5 m/s and drifts from the centre of east_1 (y = -1.75) until 0.5 m of its
/// footprint lies in east_0, the loop's visibility rule applied after every step.
Outcome drift(bool sublanes) {
  sumo::Bridge::Options o;
  o.args = {"-n",
            std::string(SWARMDRIVE_SOURCE_DIR) + "/sumo_nets/straight_test/straight_test.net.xml",
            "-r",
            routes_file(),
            "--step-length",
            "0.05",
            "--no-step-log",
            "--seed",
            "1",
            "--collision.action",
            "warn"};
  if (sublanes) {
    o.args.insert(o.args.end(), {"--lateral-resolution", "0.8"});
  }
  const std::unique_ptr<sumo::Bridge> b_owner = sumo::open_bridge(o);
  sumo::Bridge& b = *b_owner;
  b.step();
  b.take_over("ego");
  NeighbourLaneVisibility visibility(sublanes);
  double x = b.vehicle("ego").front.x;
  double y = -1.75;
  Outcome out;
  for (int k = 0; k < 160; ++k) {
    x += 0.25;
    y = std::max(y - 0.05, -3.5 + 0.9 - 0.5);
    b.move_ego("ego", {x, y, 0.0}, 5.0, 3);
    b.step();
    visibility.update(b, b.vehicle("ego"), 1.8);
    out.min_speed_n = std::min(out.min_speed_n, b.vehicle("n").speed_mps);
  }
  out.reinsertions = visibility.reinsertions();
  return out;
}

TEST(NeighbourLaneVisibility, ReinsertsOnceAndTheNeighbourLaneCarBrakes) {
  const Outcome o = drift(true);
  EXPECT_EQ(o.reinsertions, 1) << "once, on the step the overlap starts";
  EXPECT_LT(o.min_speed_n, 8.0) << "the car behind in east_0 sees the ego";
}

TEST(NeighbourLaneVisibility, DoesNothingWithoutSublanes) {
  const Outcome o = drift(false);
  EXPECT_EQ(o.reinsertions, 0);
  EXPECT_NEAR(o.min_speed_n, 13.89, 1e-6) << "SUMO cannot see it there anyway";
}

}  // namespace
}  // namespace swarmdrive::sim
