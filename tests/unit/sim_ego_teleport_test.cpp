// Measured with real SUMO 1.15 (issue 12 item 5): a .sumocfg keeps its own --time-to-teleport, so
// can SUMO teleport the ego while the co-simulation moves it (Vehicle::moveToXY, speed mode 0)?
// Yes: standing still at the head of its lane it is teleported after time-to-teleport like any
// SUMO vehicle. SUMO 1.15 lets a vType opt out (timeToTeleport="-1"); TraCI/libsumo cannot set
// it. docs/outputs.md ("--time-to-teleport") says how the ego is protected.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "sumo_test_run.hpp"

namespace swarmdrive::sumo::test {
namespace {

bool contains(const std::vector<std::string>& ids, const std::string& id) {
  return std::find(ids.begin(), ids.end(), id) != ids.end();
}

/// What happened while the ego (of vType `ego_type`) stood at the head of east_1 for 30 s,
/// placed by moveToXY every step; the control "jam" crawls (< 0.1 m/s) at the head of east_0.
struct Outcome {
  double ego_teleported_at_s = -1.0;  ///< -1: never
  double jam_teleported_at_s = -1.0;
  int ego_missing_steps = 0;
};

Outcome stand_still(const std::string& ego_type_attributes) {
  SumoRun run("straight_test",
              R"(<vType id="crawler" vClass="passenger" length="4.5" maxSpeed="0.01" sigma="0"/>
    <vType id="still_ego" vClass="passenger" length="4.5" width="1.8" sigma="0" )" +
                  ego_type_attributes + R"(/>
    <route id="r" edges="east"/>
    <vehicle id="ego" type="still_ego" route="r" depart="0" departLane="1" departPos="200"
             departSpeed="0"/>
    <vehicle id="jam" type="crawler" route="r" depart="0" departLane="0" departPos="300"
             departSpeed="0"/>)",
              {"--time-to-teleport", "5"});
  Bridge& b = run.bridge();
  b.step();  // inserted
  EXPECT_TRUE(b.has_vehicle("ego"));
  b.take_over("ego");
  const Pose2 stand = b.vehicle("ego").front;
  Outcome out;
  for (int i = 0; i < 600; ++i) {  // 30 s: 6 × time-to-teleport
    if (b.has_vehicle("ego")) b.move_ego("ego", stand, 0.0, 3);
    b.step();
    const std::vector<std::string> teleported = b.teleport_ids();
    if (out.ego_teleported_at_s < 0.0 && contains(teleported, "ego")) {
      out.ego_teleported_at_s = b.time_s();
    }
    if (out.jam_teleported_at_s < 0.0 && contains(teleported, "jam")) {
      out.jam_teleported_at_s = b.time_s();
    }
    out.ego_missing_steps += b.has_vehicle("ego") ? 0 : 1;
  }
  return out;
}

TEST(EgoTeleport, SumoTeleportsAnEgoThatStandsStillUnderMoveToXY) {
  const Outcome o = stand_still("");
  EXPECT_GT(o.jam_teleported_at_s, 5.0) << "control: SUMO's time-to-teleport 5 s is in effect";
  EXPECT_LT(o.jam_teleported_at_s, 7.0);
  // The ego, remote-controlled with speed mode 0, is no exception.
  EXPECT_GT(o.ego_teleported_at_s, 5.0);
  EXPECT_LT(o.ego_teleported_at_s, 7.0);
  EXPECT_GT(o.ego_missing_steps, 0);
}

TEST(EgoTeleport, AnEgoTypeWithTimeToTeleportMinusOneIsNeverTeleported) {
  const Outcome o = stand_still("timeToTeleport=\"-1\"");
  EXPECT_GT(o.jam_teleported_at_s, 5.0) << "control: SUMO's time-to-teleport 5 s is in effect";
  EXPECT_EQ(o.ego_teleported_at_s, -1.0);
  EXPECT_EQ(o.ego_missing_steps, 0);
}

}  // namespace
}  // namespace swarmdrive::sumo::test
