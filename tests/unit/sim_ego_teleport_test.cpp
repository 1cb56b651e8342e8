// Measured with real SUMO 1.15 (issue 12 item 5): a .sumocfg keeps its own --time-to-teleport, so
// can SUMO teleport the ego while the co-simulation moves it (Vehicle::moveToXY, speed mode 0)?
// Yes: standing still at the head of its lane it is teleported after time-to-teleport like any
// SUMO vehicle. SUMO 1.15 lets a vType opt out (timeToTeleport="-1"); TraCI/libsumo cannot set
// it, so Bridge::take_over gives the ego a copy of such a type (Bridge::kNoTeleportType, loaded
// as an additional file) with its own type's attributes. docs/sumo_bridge.md says how.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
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

/// `additional`: also load Bridge::no_teleport_type_xml() (as the co-simulation does for a
/// .sumocfg that teleports).
Outcome stand_still(const std::string& ego_type_attributes, bool additional = false) {
  std::vector<std::string> extra = {"--time-to-teleport", "5"};
  const fs::path add = fs::temp_directory_path() /
                       ("swarmdrive_no_teleport_" + std::to_string(::getpid()) + ".add.xml");
  if (additional) {
    std::ofstream(add) << Bridge::no_teleport_type_xml();
    extra.insert(extra.end(), {"-a", add.string()});
  }
  SumoRun run("straight_test",
              R"(<vType id="crawler" vClass="passenger" length="4.5" maxSpeed="0.01" sigma="0"/>
    <vType id="still_ego" vClass="passenger" length="4.5" width="1.8" sigma="0" maxSpeed="13.9" )" +
                  ego_type_attributes + R"(/>
    <route id="r" edges="east"/>
    <vehicle id="ego" type="still_ego" route="r" depart="0" departLane="1" departPos="200"
             departSpeed="0"/>
    <vehicle id="jam" type="crawler" route="r" depart="0" departLane="0" departPos="300"
             departSpeed="0"/>)",
              extra);
  Bridge& b = run.bridge();
  b.step();  // inserted
  EXPECT_TRUE(b.has_vehicle("ego"));
  const VehicleInfo before = b.vehicle("ego");
  b.take_over("ego");
  EXPECT_EQ(b.teleport_protected("ego"), additional);
  if (additional) {
    // The copy carries the ego's own attributes (those TraCI can read) under its own id.
    const VehicleInfo after = b.vehicle("ego");
    // "<copy>@ego": take_over's speed caps then give the vehicle a type of its own (SUMO).
    EXPECT_EQ(after.type_id.rfind(std::string(Bridge::kNoTeleportType) + ".ego", 0), 0u)
        << after.type_id;
    EXPECT_EQ(after.length_m, before.length_m);
    EXPECT_EQ(after.width_m, before.width_m);
    EXPECT_EQ(after.vclass, before.vclass);
    EXPECT_EQ(b.speed_profile("ego").max_speed_mps, 13.9) << "the vType's maxSpeed, remembered";
  }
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
  std::error_code ec;
  fs::remove(add, ec);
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

TEST(EgoTeleport, TakeOverProtectsTheEgoWhenTheNoTeleportTypeIsLoaded) {
  // An ego vType without timeToTeleport: take_over's copy protects it, the jam still teleports.
  const Outcome o = stand_still("", /*additional=*/true);
  EXPECT_GT(o.jam_teleported_at_s, 5.0) << "control: SUMO's time-to-teleport 5 s is in effect";
  EXPECT_LT(o.jam_teleported_at_s, 7.0);
  EXPECT_EQ(o.ego_teleported_at_s, -1.0);
  EXPECT_EQ(o.ego_missing_steps, 0);
}

}  // namespace
}  // namespace swarmdrive::sumo::test
