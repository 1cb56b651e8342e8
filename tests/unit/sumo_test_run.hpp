#pragma once
// A headless SUMO run of one of the shipped test nets with a routes body written to a temp dir of
// its own, through sumo::Bridge (each TEST is its own process under ctest).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "swarmdrive/sumo/bridge.hpp"
#include "swarmdrive/sumo/world_builder.hpp"
#include "swarmdrive/world/snapshot.hpp"

namespace swarmdrive::sumo::test {

namespace fs = std::filesystem;

inline const std::string kSource = SWARMDRIVE_SOURCE_DIR;

inline std::string net(const std::string& name) {
  return kSource + "/sumo_nets/" + name + "/" + name + ".net.xml";
}

inline const char* kTypes = R"(
  <vType id="ego_type" vClass="passenger" length="4.50" width="1.80" minGap="2.00" accel="2.6"
         decel="4.5" sigma="0" tau="1.0" maxSpeed="13.9" latAlignment="center"/>
  <vType id="car" vClass="passenger" length="4.50" width="1.80" sigma="0" maxSpeed="10"/>
  <vType id="parked_car" vClass="custom1" length="4.50" width="1.80" sigma="0"
         latAlignment="arbitrary"/>
)";

/// side_street_junction: the scenario's parked car blocking eb_e1 around the corner (0.6 m
/// towards the kerb), as part of a routes body for SumoRun.
inline const std::string kParkedEbE1 = R"(
    <vehicle id="parked_eb_e1_00" type="parked_car" depart="0" departLane="0" departPos="32.50"
             departPosLat="-0.60" departSpeed="0">
      <route edges="eb_e1"/>
      <stop lane="eb_e1_0" startPos="28.00" endPos="32.50" posLat="-0.60" duration="1000000"
            parking="false"/>
    </vehicle>)";

/// side_street_junction: the ego on eb_e1 → eb_e2 and the parked car (kParkedEbE1).
inline const std::string kSideStreetParkedCar = R"(
    <route id="r" edges="eb_e1 eb_e2"/>
    <vehicle id="ego" type="ego_type" route="r" depart="0" departPos="8" departSpeed="0"/>)" +
                                                kParkedEbE1;

/// The ego as the co-simulation would track it, from SUMO's front-bumper pose.
inline EgoTrack track_of(Bridge& bridge, const std::string& id = "ego") {
  const VehicleInfo v = bridge.vehicle(id);
  EgoTrack t;
  t.id = id;
  const double front_len = t.shape.length_m - t.shape.rear_overhang_m;
  const Vec2 rear = v.front.position() - front_len * v.front.heading();
  t.rear_axle = {rear.x(), rear.y(), v.front.yaw_rad};
  t.speed_mps = v.speed_mps;
  return t;
}

/// The obstacle with this id in a snapshot, or nullptr.
inline const world::Obstacle* find_obstacle(const world::Snapshot& s, const std::string& id) {
  for (const auto& o : s.obstacles) {
    if (o.id == id) return &o;
  }
  return nullptr;
}

/// A SUMO run of `net_name` with the given <routes> body, in a temp dir of its own.
class SumoRun {
 public:
  SumoRun(const std::string& net_name, const std::string& routes_body,
          std::vector<std::string> extra = {}) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("swarmdrive_wb_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    const fs::path routes = dir_ / "routes.rou.xml";
    std::ofstream(routes) << "<routes>" << kTypes << routes_body << "</routes>\n";
    std::vector<std::string> args{
        "-n",   net(net_name),   "-r",           routes.string(), "--step-length",
        "0.05", "--no-step-log", "--no-warnings"};
    args.insert(args.end(), extra.begin(), extra.end());
    bridge_ = open_bridge(Bridge::Options{args, false});
  }
  ~SumoRun() {
    bridge_.reset();
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  Bridge& bridge() { return *bridge_; }
  void steps(int n) {
    for (int i = 0; i < n; ++i) bridge_->step();
  }

 private:
  fs::path dir_;
  std::unique_ptr<Bridge> bridge_;
};

}  // namespace swarmdrive::sumo::test
