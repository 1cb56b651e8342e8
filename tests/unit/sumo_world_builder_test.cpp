// WorldBuilder against real SUMO runs on the shipped nets. Every TEST starts and closes its own
// Bridge (libsumo: one simulation per process; ctest runs each test in its own process).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "sumo_test_run.hpp"
#include "swarmdrive/road/lane_geometry.hpp"
#include "swarmdrive/sumo/bridge.hpp"
#include "swarmdrive/sumo/world_builder.hpp"

namespace swarmdrive::sumo {
namespace {

namespace fs = std::filesystem;
using test::find_obstacle;
using test::kSideStreetParkedCar;
using test::kSource;
using test::kTypes;
using test::net;
using test::SumoRun;
using test::track_of;

bool inside(const std::vector<Polygon>& rings, const Vec2& p) {
  bool in = false;
  for (const Polygon& r : rings) in = in != geometry::contains(r, p);
  return in;
}

/// Points of lane `lane_id` at lane arc lengths [s0, s1] (clamped), every metre.
std::vector<Vec2> lane_points(Bridge& bridge, const std::string& lane_id, double s0, double s1) {
  const Polyline line(bridge.lane(lane_id).shape);
  std::vector<Vec2> out;
  for (double s = std::max(s0, 0.05); s <= std::min(s1, line.length() - 0.05); s += 1.0) {
    out.push_back(line.point_at(s));
  }
  return out;
}

/// World options whose target lane is the lane SUMO has the ego on (no keep right, the lane
/// choice off): for the tests of that lane's area and reference line.
const WorldOptions kOwnLane = [] {
  WorldOptions o;
  o.lane_choice.enabled = false;
  return o;
}();

/// The point at arc length s_m (m) of a polyline.
Vec2 point_on(const std::vector<Vec2>& line, double s_m) {
  return Polyline(line).point_at(s_m);
}

TEST(SumoWorldBuilder, PredictionFollowsTheCurvedLane) {
  SumoRun run("curve_test", R"(
    <route id="r" edges="curve"/>
    <vehicle id="ego" type="ego_type" route="r" depart="0" departPos="20" departSpeed="0"/>
    <vehicle id="car" type="car" route="r" depart="0" departPos="85" departSpeed="10"/>)");
  run.steps(2);
  WorldBuilder wb(run.bridge(), WorldOptions{});
  const world::Snapshot snap = wb.build(track_of(run.bridge()));
  EXPECT_EQ(world::validate(snap), "");
  const world::Obstacle* car = find_obstacle(snap, "car");
  ASSERT_NE(car, nullptr);
  ASSERT_EQ(car->predicted.size(), 26u);
  EXPECT_FALSE(car->is_static);
  const Polyline lane(run.bridge().lane("curve_0").shape);
  double prev_s = -1.0;
  for (std::size_t k = 0; k < car->predicted.size(); ++k) {
    const Pose2& p = car->predicted[k];
    const auto proj = lane.project(p.position());
    EXPECT_LT(std::abs(proj.d_m), 0.05) << "pose " << k;  // on the lane centre
    EXPECT_LT(std::abs(geometry::wrap_angle(p.yaw_rad - lane.segment_yaw(proj.segment))), 0.06)
        << "pose " << k;
    if (k > 0) {
      EXPECT_NEAR(proj.s_m - prev_s, 10.0 * 0.3, 0.05) << "pose " << k;
    }
    prev_s = proj.s_m;
  }
  // The car's centre is half a length behind SUMO's front bumper.
  const VehicleInfo v = run.bridge().vehicle("car");
  EXPECT_NEAR((car->predicted.front().position() - v.front.position()).norm(), 2.25, 1e-6);
  // Through the arc (centre (100, 30), radius 30 m) and out heading north.
  EXPECT_GT(car->predicted.back().y, 30.0);
  EXPECT_NEAR(car->predicted.back().x, 130.0, 0.05);
}

TEST(SumoWorldBuilder, FollowersArePredictedToStopBehindTheEgo) {
  // The ego stands on east_1; a car closes in from behind at 10 m/s, another one passes in
  // east_0. Constant speed would run the follower through the ego.
  SumoRun run("straight_test", R"(
    <route id="r" edges="east"/>
    <vehicle id="ego" type="ego_type" route="r" depart="0" departLane="1" departPos="100"
             departSpeed="0"/>
    <vehicle id="follower" type="car" route="r" depart="0" departLane="1" departPos="70"
             departSpeed="10"/>
    <vehicle id="neighbour" type="car" route="r" depart="0" departLane="0" departPos="70"
             departSpeed="10"/>)");
  run.steps(1);
  Bridge& b = run.bridge();
  b.take_over("ego");
  const VehicleInfo start = b.vehicle("ego");
  b.move_ego("ego", start.front, 0.0, 2);
  b.step();
  WorldBuilder wb(b, WorldOptions{});
  EgoTrack ego = track_of(b);
  ego.speed_mps = 0.0;
  const world::Snapshot snap = wb.build(ego);
  ASSERT_EQ(world::validate(snap), "");
  const double ego_rear_bumper_x = ego.rear_axle.x - ego.shape.rear_overhang_m;
  const world::Obstacle* follower = find_obstacle(snap, "follower");
  const world::Obstacle* neighbour = find_obstacle(snap, "neighbour");
  ASSERT_NE(follower, nullptr);
  ASSERT_NE(neighbour, nullptr);
  const Polygon ego_box = geometry::footprint_polygon(ego.shape, ego.rear_axle);
  for (const Pose2& p : follower->predicted) {
    EXPECT_LE(p.x, ego_rear_bumper_x - 2.0 - 2.25 + 1e-9);
    EXPECT_FALSE(geometry::intersects(geometry::to_world(p, follower->shape), ego_box));
  }
  EXPECT_GT(follower->predicted[1].x, follower->predicted[0].x);  // it still moves at first
  // The car in the other lane keeps its speed past the ego.
  EXPECT_NEAR(neighbour->predicted.back().x - neighbour->predicted.front().x, 10.0 * 7.5, 0.5);
  // Lane-based SUMO (no sublanes): the follower sees the ego on its lane, the car in east_0
  // does not (the planner may leave out only the first as a follower).
  EXPECT_TRUE(follower->reacts_to_ego);
  EXPECT_FALSE(neighbour->reacts_to_ego);
}

TEST(SumoWorldBuilder, KeepsRightOnAFreeRoadWithTheEgosLaneInTheArea) {
  // The ego stands in east_1 of the straight road, nothing else around: the lane choice keeps
  // right (the reference lies on east_0), and the area holds the lane the ego is on.
  SumoRun run("straight_test", R"(
    <route id="r" edges="east"/>
    <vehicle id="ego" type="ego_type" route="r" depart="0" departLane="1" departPos="60"
             departSpeed="0"/>)");
  run.steps(2);
  WorldOptions options;
  options.desired_speed_mps = 13.9;  // the scenario's wish, capped by the lane's 13.89 m/s
  WorldBuilder wb(run.bridge(), options);
  const EgoTrack ego = track_of(run.bridge());
  const world::Snapshot snap = wb.build(ego);
  ASSERT_EQ(world::validate(snap), "");
  EXPECT_EQ(wb.last_stats().ego_lane, "east_0");
  EXPECT_EQ(wb.last_stats().lane_reason, "keep_right");
  for (const Vec2& p : snap.area.reference.points) EXPECT_NEAR(p.y(), -5.25, 1e-9);
  for (const std::string l : {"east_0", "east_1"}) {
    for (const Vec2& p : lane_points(run.bridge(), l, 50.0, 100.0)) {
      EXPECT_TRUE(inside(snap.area.rings, p)) << l << " " << p.transpose();
    }
  }
}

TEST(SumoWorldBuilder, AreaHoldsTheRouteLanesAndNotTheOppositeLane) {
  SumoRun run("straight_test", R"(
    <route id="r" edges="east"/>
    <vehicle id="ego" type="ego_type" route="r" depart="0" departLane="1" departPos="60"
             departSpeed="0"/>)");
  run.steps(2);
  WorldOptions options = kOwnLane;
  options.desired_speed_mps = 13.9;  // the scenario's wish, capped by the lane's 13.89 m/s
  WorldBuilder wb(run.bridge(), options);
  const EgoTrack ego = track_of(run.bridge());
  const world::Snapshot snap = wb.build(ego);
  ASSERT_EQ(world::validate(snap), "");
  EXPECT_EQ(wb.last_stats().ego_lane, "east_1");
  EXPECT_FALSE(wb.last_stats().passing);
  const double x = ego.rear_axle.x;
  // Both eastbound lanes from 15 m behind to 60 m ahead, not the westbound lane.
  for (const std::string l : {"east_0", "east_1"}) {
    for (const Vec2& p : lane_points(run.bridge(), l, x - 15.0, x + 60.0)) {
      EXPECT_TRUE(inside(snap.area.rings, p)) << l << " " << p.transpose();
    }
  }
  for (const Vec2& p : lane_points(run.bridge(), "west_0", 400.0 - x - 60.0, 400.0 - x + 15.0)) {
    EXPECT_FALSE(inside(snap.area.rings, p)) << p.transpose();
  }
  // Reference: the ego lane's centre, from 15 m behind, points <= 2 m apart.
  const auto& ref = snap.area.reference.points;
  ASSERT_GE(ref.size(), 2u);
  EXPECT_NEAR(ref.front().x(), x - 15.0, 1e-6);
  EXPECT_GE(ref.back().x(), x + 60.0);
  for (std::size_t i = 0; i < ref.size(); ++i) {
    EXPECT_NEAR(ref[i].y(), -1.75, 1e-9);
    if (i > 0) {
      EXPECT_LE((ref[i] - ref[i - 1]).norm(), 2.0 + 1e-9);
    }
  }
  EXPECT_FALSE(snap.mode.stop_line);
  EXPECT_NEAR(snap.mode.speed_limit_mps, 13.89, 1e-9);
  EXPECT_NEAR(snap.mode.desired_speed_mps, 13.89, 1e-9);
  EXPECT_EQ(wb.route_ahead("ego"), std::vector<std::string>{"east"});
  EXPECT_EQ(wb.opposite_lane("east_1"), "west_0");
  EXPECT_EQ(wb.opposite_lane("west_0"), "east_1");
  EXPECT_EQ(wb.opposite_lane("east_0"), "");
}

TEST(SumoWorldBuilder, BlockedLaneWithFreeNeighbourLaneKeepsTheOppositeLaneOut) {
  SumoRun run("straight_test", R"(
    <route id="r" edges="east"/>
    <vehicle id="ego" type="ego_type" route="r" depart="0" departLane="1" departPos="60"
             departSpeed="0"/>
    <vehicle id="broken" type="car" route="r" depart="0" departLane="1" departPos="104.5"
             departSpeed="0">
      <stop lane="east_1" startPos="100" endPos="104.5" duration="1000" parking="false"/>
    </vehicle>)");
  run.steps(1);
  run.bridge().take_over("ego");  // no SUMO lane change away from the blocked lane
  run.steps(2);
  WorldBuilder wb(run.bridge(), WorldOptions{});
  const world::Snapshot snap = wb.build(track_of(run.bridge()));
  ASSERT_EQ(world::validate(snap), "");
  const world::Obstacle* broken = find_obstacle(snap, "broken");
  ASSERT_NE(broken, nullptr);
  EXPECT_TRUE(broken->is_static);
  EXPECT_TRUE(wb.last_stats().passing);  // east_0 is the passing lane (already in the area)
  for (const Vec2& p : lane_points(run.bridge(), "east_0", 50.0, 119.0)) {
    EXPECT_TRUE(inside(snap.area.rings, p));
  }
  for (const Vec2& p : lane_points(run.bridge(), "west_0", 0.0, 400.0)) {
    EXPECT_FALSE(inside(snap.area.rings, p)) << p.transpose();
  }
}

TEST(SumoWorldBuilder, BlockedSingleLaneOpensTheOppositeLane) {
  const std::string routes = R"(
    <route id="r" edges="west"/>
    <vehicle id="ego" type="ego_type" route="r" depart="0" departPos="60" departSpeed="0"/>
    <vehicle id="broken" type="car" route="r" depart="0" departPos="104.5" departSpeed="0">
      <stop lane="west_0" startPos="100" endPos="104.5" duration="1000" parking="false"/>
    </vehicle>)";
  SumoRun run("straight_test", routes);
  run.steps(1);
  run.bridge().take_over("ego");
  run.steps(2);
  for (bool opposite : {true, false}) {
    WorldOptions options;
    options.allow_opposite_lane = opposite;
    WorldBuilder wb(run.bridge(), options);
    const world::Snapshot snap = wb.build(track_of(run.bridge()));
    ASSERT_EQ(world::validate(snap), "");
    // west_0 runs from x = 400 to 0: the blocker is at x ≈ 296..300, the ego's rear axle at
    // x ≈ 343.5. The opposite lane east_1 (x = 0 → 400) opens from 40 m before the blocker
    // (x = 340, rounded to 10 m) to the end of the area ahead (x = 280).
    for (const Vec2& p : lane_points(run.bridge(), "east_1", 281.0, 339.0)) {
      EXPECT_EQ(inside(snap.area.rings, p), opposite) << p.transpose();
    }
    for (const Vec2& p : lane_points(run.bridge(), "east_1", 345.0, 400.0)) {
      EXPECT_FALSE(inside(snap.area.rings, p)) << p.transpose();
    }
    for (const Vec2& p : lane_points(run.bridge(), "east_0", 0.0, 400.0)) {
      EXPECT_FALSE(inside(snap.area.rings, p)) << p.transpose();
    }
    EXPECT_EQ(wb.last_stats().passing, opposite);
  }
}

TEST(SumoWorldBuilder, ParkedCarInSideStreetJunctionOpensTheWestboundLane) {
  // The scenario's parked car (0.6 m towards the kerb, 1.45 m of the lane left) on eb_e1.
  SumoRun run("side_street_junction", kSideStreetParkedCar);
  run.steps(3);
  WorldBuilder wb(run.bridge(), WorldOptions{});
  const world::Snapshot snap = wb.build(track_of(run.bridge()));
  ASSERT_EQ(world::validate(snap), "");
  EXPECT_EQ(wb.opposite_lane("eb_e1_0"), "wb_e1_0");
  EXPECT_TRUE(wb.last_stats().passing);
  const world::Obstacle* parked = find_obstacle(snap, "parked_eb_e1_00");
  ASSERT_NE(parked, nullptr);
  EXPECT_TRUE(parked->is_static);
  // wb_e1_0 runs x = 100 → 7.05; the parked car is at x ≈ 35..39.5.
  for (const Vec2& p : lane_points(run.bridge(), "wb_e1_0", 100.0 - 70.0, 100.0 - 10.0)) {
    EXPECT_TRUE(inside(snap.area.rings, p)) << p.transpose();
  }
}

TEST(SumoWorldBuilder, OppositeLaneFoundByNameWithoutNeighInTheNet) {
  // straight_test without its <neigh> elements: the builder falls back to the reverse edge name
  // ("east" ↔ "west") checked geometrically.
  const fs::path dir =
      fs::temp_directory_path() / ("swarmdrive_wb_noneigh_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    std::ifstream in(net("straight_test"));
    std::ofstream out(dir / "straight.net.xml");
    std::string line;
    while (std::getline(in, line)) {
      if (line.find("<neigh") == std::string::npos) out << line << "\n";
    }
    std::ofstream(dir / "r.rou.xml") << "<routes>" << kTypes << R"(
      <route id="r" edges="east"/>
      <vehicle id="ego" type="ego_type" route="r" depart="0" departLane="1" departPos="60"/>
    </routes>)";
  }
  {
    const std::unique_ptr<Bridge> bridge_owner =
        open_bridge(Bridge::Options{{"-n", (dir / "straight.net.xml").string(), "-r",
                                     (dir / "r.rou.xml").string(), "--no-step-log"},
                                    false});
    Bridge& bridge = *bridge_owner;
    bridge.step();
    WorldBuilder wb(bridge, WorldOptions{});
    EXPECT_EQ(wb.opposite_lane("east_1"), "west_0");
    EXPECT_EQ(wb.opposite_lane("west_0"), "east_1");
    EXPECT_EQ(wb.opposite_lane("east_0"), "");  // not the innermost lane
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
}

TEST(SumoWorldBuilder, ConstructionShapeIsAStaticObstacleThatOpensTheOppositeLane) {
  const fs::path add = fs::temp_directory_path() /
                       ("swarmdrive_wb_shape_" + std::to_string(::getpid()) + ".add.xml");
  // On west_0 (y in [0, 3.5]) at x 250..256, 2.5 m into the lane; a decoration polygon elsewhere.
  std::ofstream(add) << R"(<additional>
    <poly id="site" type="construction" color="1,0,0" fill="1" shape="250,0.5 256,0.5 256,3 250,3 250,0.5"/>
    <poly id="tree" type="decoration" color="0,1,0" fill="1" shape="240,10 242,10 242,12"/>
  </additional>)";
  SumoRun run("straight_test", R"(
    <route id="r" edges="west"/>
    <vehicle id="ego" type="ego_type" route="r" depart="0" departPos="100" departSpeed="0"/>)",
              {"-a", add.string()});
  run.steps(2);
  WorldOptions options;
  options.static_shape_types = {"construction"};
  WorldBuilder wb(run.bridge(), options);
  const world::Snapshot snap = wb.build(track_of(run.bridge()));
  fs::remove(add);
  ASSERT_EQ(world::validate(snap), "");
  const world::Obstacle* site = find_obstacle(snap, "shape:site");
  ASSERT_NE(site, nullptr);
  EXPECT_EQ(find_obstacle(snap, "shape:tree"), nullptr);
  EXPECT_TRUE(site->is_static);
  ASSERT_EQ(site->predicted.size(), 1u);
  EXPECT_EQ(site->predicted[0].x, 0.0);
  EXPECT_EQ(site->predicted[0].yaw_rad, 0.0);
  EXPECT_EQ(site->shape.vertices.size(), 4u);
  EXPECT_NEAR(std::abs(geometry::signed_area(site->shape)), 6.0 * 2.5, 1e-9);
  EXPECT_TRUE(wb.last_stats().passing);
  EXPECT_TRUE(inside(snap.area.rings, {260.0, -1.75}));  // east_1 next to the site
}

TEST(SumoWorldBuilder, EgoPassingThroughTheOppositeLaneStaysInsideTheArea) {
  // The ego is moved like the co-simulation does (moveToXY, keepRoute 2) around the parked car of
  // side_street_junction through the westbound lane; SUMO maps it onto wb_e1_0 meanwhile.
  SumoRun run("side_street_junction", kSideStreetParkedCar);
  Bridge& b = run.bridge();
  run.steps(1);
  b.take_over("ego");
  WorldBuilder wb(b, WorldOptions{});
  const Polyline lane(b.lane("eb_e1_0").shape);
  // Lateral offset (m, + = left) of the rear axle over its lane position (m). It returns late
  // (from 66 m on): after the parked car stops opening the lane (its end 30 m behind the ego)
  // the lane stays in the area while the ego still overlaps it.
  const auto offset = [](double s) {
    const auto ramp = [](double x) {
      return x <= 0.0 ? 0.0 : x >= 1.0 ? 1.0 : x * x * (3 - 2 * x);
    };
    return 3.5 * (ramp((s - 6.0) / 14.0) - ramp((s - 66.0) / 16.0));
  };
  bool saw_opposite_mapping = false;
  bool passing_seen = false;
  const double speed = 8.0;
  for (double s = 4.0; s < 90.0; s += speed * 0.05) {
    const Pose2 on_lane = lane.pose_at(s, offset(s));
    const double slope = (offset(s + 0.1) - offset(s - 0.1)) / 0.2;
    EgoTrack ego;
    ego.id = "ego";
    ego.rear_axle = {on_lane.x, on_lane.y, on_lane.yaw_rad + std::atan(slope)};
    ego.speed_mps = speed;
    const double front_len = ego.shape.length_m - ego.shape.rear_overhang_m;
    const Vec2 f = ego.rear_axle.position() + front_len * ego.rear_axle.heading();
    b.move_ego("ego", {f.x(), f.y(), ego.rear_axle.yaw_rad}, speed, 2);
    b.step();
    const world::Snapshot snap = wb.build(ego);
    ASSERT_EQ(world::validate(snap), "") << "s = " << s;
    saw_opposite_mapping = saw_opposite_mapping || b.vehicle("ego").lane_id == "wb_e1_0";
    passing_seen = passing_seen || wb.last_stats().passing;
    if (s > 64.0 && s < 76.0) {
      EXPECT_TRUE(wb.last_stats().passing) << "s = " << s;  // kept while the ego overlaps it
    }
    const std::string& l = wb.last_stats().ego_lane;
    EXPECT_TRUE(l == "eb_e1_0" || l == "eb_e2_0") << "s = " << s << " lane " << l;
    EXPECT_EQ(wb.route_ahead("ego").back(), "eb_e2");
    // The planner's constraint: the 3 circles covering the ego inside the area.
    const geometry::CircleCover cover = geometry::make_circle_cover(ego.shape, 3);
    for (int k = 0; k < cover.count; ++k) {
      const Vec2 centre = geometry::to_world(ego.rear_axle, Vec2(cover.offsets_m[k], 0.0));
      double clearance = std::numeric_limits<double>::infinity();
      for (const Polygon& r : snap.area.rings) {
        clearance = std::min(clearance, geometry::boundary_distance(r, centre));
      }
      ASSERT_TRUE(inside(snap.area.rings, centre) && clearance >= cover.radius_m)
          << "s = " << s << " circle " << k << " at " << centre.transpose() << " clearance "
          << clearance << " sumo lane " << b.vehicle("ego").lane_id;
    }
  }
  EXPECT_TRUE(passing_seen);
  EXPECT_TRUE(saw_opposite_mapping);  // SUMO did map the ego onto the opposite lane
}

TEST(SumoWorldBuilder, RedLightGivesTheStopLineAtTheLaneEnd) {
  // urban_grid J01: the arterial (W1 → E1) is red in [35, 66) s of each 70 s cycle.
  SumoRun run("urban_grid", R"(
    <route id="r" edges="W1_J01 J01_J11 J11_J21"/>
    <vehicle id="ego" type="ego_type" route="r" depart="40" departLane="1" departPos="80"
             departSpeed="0"/>)",
              {"--begin", "40"});
  run.steps(2);
  WorldBuilder wb(run.bridge(), kOwnLane);
  const EgoTrack ego = track_of(run.bridge());
  const world::Snapshot snap = wb.build(ego);
  ASSERT_EQ(world::validate(snap), "");
  EXPECT_EQ(wb.last_stats().ego_lane, "W1_J01_1");
  ASSERT_TRUE(snap.mode.stop_line);
  EXPECT_EQ(snap.mode.stop_line->reason, "red");
  // The stop line lies stop_line_margin_m before the end of W1_J01_1 at (-7.25, 148.38) (the
  // lane runs along +x).
  const double margin = kOwnLane.stop_line_margin_m;
  const Vec2 at = point_on(snap.area.reference.points, snap.mode.stop_line->s_m);
  EXPECT_NEAR(at.x(), -7.25 - margin, 0.01);
  EXPECT_NEAR(at.y(), 148.38, 0.01);
  // ... and the reference starts 15 m behind the rear axle.
  EXPECT_NEAR(snap.mode.stop_line->s_m, -7.25 - margin - (ego.rear_axle.x - 15.0), 0.01);
  // Both lanes of the two edges (the area reaches ~30 m into J01_J11) and the straight junction
  // lanes are in the area; the turning lanes and the crossing street are not.
  for (const std::string l : {"W1_J01_0", "W1_J01_1"}) {
    for (const Vec2& p : lane_points(run.bridge(), l, 65.0, 93.0)) {
      EXPECT_TRUE(inside(snap.area.rings, p)) << l << " " << p.transpose();
    }
  }
  for (const std::string l : {":J01_11_0", ":J01_11_1", "J01_J11_0", "J01_J11_1"}) {
    for (const Vec2& p : lane_points(run.bridge(), l, 0.0, 30.0)) {
      EXPECT_TRUE(inside(snap.area.rings, p)) << l << " " << p.transpose();
    }
  }
  EXPECT_FALSE(inside(snap.area.rings, {-1.62, 130.0}));   // J01_J00 (southbound)
  EXPECT_FALSE(inside(snap.area.rings, {-1.62, 170.0}));   // J02_J01 (southbound, north leg)
  EXPECT_FALSE(inside(snap.area.rings, {-20.0, 151.62}));  // J01_W1 (westbound)
}

TEST(SumoWorldBuilder, AreaReachesBackIntoTheJunctionFromALaneNoLinkLeadsTo) {
  // urban_grid J21: the left turn J11_J21 -> J21_J22 leads only to J21_J22_1 (via :J21_15_0,
  // :J21_19_0). An ego SUMO has on J21_J22_0 just after the junction (seen in the density
  // sweep: moveToXY maps a turning ego onto either lane) must still have the junction lane
  // behind it in the area, or its rear is "outside the driving area".
  SumoRun run("urban_grid", R"(
    <route id="r" edges="J11_J21 J21_J22"/>
    <vehicle id="ego" type="ego_type" route="r" depart="0" departEdge="1" departLane="0"
             departPos="3" departSpeed="0"/>)");
  run.steps(2);
  WorldBuilder wb(run.bridge(), WorldOptions{});
  const EgoTrack ego = track_of(run.bridge());
  ASSERT_EQ(run.bridge().vehicle("ego").lane_id, "J21_J22_0");
  const world::Snapshot snap = wb.build(ego);
  ASSERT_EQ(world::validate(snap), "");
  for (const Vec2& p : lane_points(run.bridge(), ":J21_19_0", 0.0, 50.0)) {
    EXPECT_TRUE(inside(snap.area.rings, p)) << p.transpose();
  }
  EXPECT_TRUE(inside(snap.area.rings, {301.62, 158.0}));  // 2.5 m before J21_J22_1 starts
}

TEST(SumoWorldBuilder, StopSignHoldsUntilAtRestAndTheFoeHasPassed) {
  // Ego standing 1 m before the side street's stop line (held there by moveToXY), a car on the
  // main street 40 m before the junction at 13.9 m/s.
  SumoRun run("side_street_junction", R"(
    <route id="r" edges="side_in eb_e1 eb_e2"/>
    <route id="main" edges="eb_w eb_e1 eb_e2"/>
    <vehicle id="ego" type="ego_type" route="r" depart="0" departPos="191.6" departSpeed="0"/>
    <vehicle id="foe" type="ego_type" route="main" depart="0" departPos="200"
             departSpeed="13.9"/>)");
  run.steps(1);
  Bridge& b = run.bridge();
  b.take_over("ego");
  const Polyline side(b.lane("side_in_0").shape);
  const Pose2 hold = side.pose_at(side.length() - 1.0);
  WorldBuilder wb(b, WorldOptions{});
  bool held_with_foe = false;
  double completed_at = -1.0;
  for (int i = 0; i < 200 && completed_at < 0.0; ++i) {
    b.move_ego("ego", hold, 0.0, 2);
    b.step();
    EgoTrack ego = track_of(b);
    ego.speed_mps = 0.0;
    const world::Snapshot snap = wb.build(ego);
    ASSERT_EQ(world::validate(snap), "");
    const double t = snap.time_s;
    if (snap.mode.stop_line) {
      EXPECT_EQ(snap.mode.stop_line->reason, "stop_sign");
      const Vec2 at = point_on(snap.area.reference.points, snap.mode.stop_line->s_m);
      EXPECT_NEAR((at - side.points().back()).norm(), WorldOptions{}.stop_line_margin_m, 0.01);
      if (t > 1.5) held_with_foe = true;  // rested > 1 s but the foe is still coming
    } else {
      completed_at = t;
    }
  }
  EXPECT_TRUE(held_with_foe);
  // The foe needs ~3 s to the junction and clears it ~1 s later.
  EXPECT_GT(completed_at, 2.5);
  EXPECT_LT(completed_at, 8.0);
}

TEST(SumoWorldBuilder, ParkedCarsInSuburbanMainAreStaticObstacles) {
  const std::string rou = kSource + "/scenarios/suburban_main.rou.xml";
  const std::vector<std::string> args{"-n",
                                      net("suburban_main"),
                                      "-r",
                                      rou,
                                      "--step-length",
                                      "0.05",
                                      "--no-step-log",
                                      "--lateral-resolution",
                                      "0.8"};
  const std::unique_ptr<Bridge> bridge_owner = open_bridge(Bridge::Options{args, false});
  Bridge& bridge = *bridge_owner;
  for (int i = 0; i < 3; ++i) bridge.step();
  WorldBuilder wb(bridge, WorldOptions{});
  const EgoTrack ego = track_of(bridge);
  const world::Snapshot snap = wb.build(ego);
  ASSERT_EQ(world::validate(snap), "");
  int parked = 0;
  for (const world::Obstacle& o : snap.obstacles) {
    if (o.id.rfind("parked_", 0) != 0) continue;
    ++parked;
    EXPECT_TRUE(o.is_static) << o.id;
    ASSERT_EQ(o.predicted.size(), 1u) << o.id;
    EXPECT_NEAR(std::abs(geometry::signed_area(o.shape)), 4.5 * 1.8, 1e-9);
    // On a parking lane: centre |y| = 4.6 m, heading along the street.
    EXPECT_NEAR(std::abs(o.predicted[0].y), 4.6, 0.05) << o.id;
    EXPECT_NEAR(std::abs(std::sin(o.predicted[0].yaw_rad)), 0.0, 1e-6) << o.id;
    // Outside the driving area (parking lanes are custom1 only).
    EXPECT_FALSE(inside(snap.area.rings, o.predicted[0].position())) << o.id;
  }
  EXPECT_GE(parked, 10);
  EXPECT_FALSE(wb.last_stats().passing);  // they do not reach into the driving lane
  for (const Vec2& p : lane_points(bridge, "eb1_1", 5.0, 70.0))
    EXPECT_TRUE(inside(snap.area.rings, p));
  for (const Vec2& p : lane_points(bridge, "wb1_1", 0.0, 220.0))
    EXPECT_FALSE(inside(snap.area.rings, p));
}

struct DriveStats {
  std::vector<double> total_ms;
  std::vector<double> rebuild_ms;
  std::vector<std::string> lanes;
  std::vector<std::string> stop_reasons;
  int cycles = 0;
  int circle_violations = 0;  ///< ego circles not inside the area (SUMO's ego cuts corners)
};

/// SUMO drives the ego through `net_name` with the given routes; build() every step; every
/// snapshot must validate and hold the ego's rear axle inside the area.
DriveStats drive(const std::string& net_name, const std::string& rou, int max_steps,
                 std::vector<std::string> extra = {}) {
  std::vector<std::string> args{"-n",   net(net_name),   "-r",           rou, "--step-length",
                                "0.05", "--no-step-log", "--no-warnings"};
  args.insert(args.end(), extra.begin(), extra.end());
  const std::unique_ptr<Bridge> bridge_owner = open_bridge(Bridge::Options{args, false});
  Bridge& bridge = *bridge_owner;
  bridge.step();
  WorldBuilder wb(bridge, WorldOptions{});
  DriveStats out;
  for (int i = 0; i < max_steps && bridge.has_vehicle("ego"); ++i) {
    bridge.step();
    if (!bridge.has_vehicle("ego")) break;
    const world::Snapshot snap = wb.build(track_of(bridge));
    const std::string problem = world::validate(snap);
    EXPECT_EQ(problem, "") << "t = " << snap.time_s;
    // (Unless SUMO itself put the ego onto a lane off its route, e.g. overtaking the parked car
    // in side_street_junction through the opposite lane with an instantaneous lane jump.)
    const std::string sumo_lane = bridge.vehicle("ego").lane_id;
    if (sumo_lane == wb.last_stats().ego_lane) {
      EXPECT_TRUE(inside(snap.area.rings, snap.ego.pose.position()))
          << "t = " << snap.time_s << " rear axle " << snap.ego.pose.position().transpose()
          << " lane " << sumo_lane;
      const geometry::CircleCover cover = geometry::make_circle_cover(snap.ego.shape, 3);
      for (int k = 0; k < cover.count; ++k) {
        const Vec2 c = geometry::to_world(snap.ego.pose, Vec2(cover.offsets_m[k], 0.0));
        double clearance = std::numeric_limits<double>::infinity();
        for (const Polygon& r : snap.area.rings) {
          clearance = std::min(clearance, geometry::boundary_distance(r, c));
        }
        if (!inside(snap.area.rings, c) || clearance < cover.radius_m) {
          ++out.circle_violations;
          if (out.circle_violations < 5) {
            std::cout << "circle " << k << " t = " << snap.time_s << " at " << c.transpose()
                      << " clearance " << clearance << " lane " << sumo_lane << "\n";
          }
        }
      }
    }
    if (!problem.empty()) break;
    ++out.cycles;
    out.total_ms.push_back(wb.last_stats().total_ms);
    if (!wb.last_stats().area_cached) out.rebuild_ms.push_back(wb.last_stats().area_ms);
    if (out.lanes.empty() || out.lanes.back() != wb.last_stats().ego_lane) {
      out.lanes.push_back(wb.last_stats().ego_lane);
    }
    const std::string reason = snap.mode.stop_line ? snap.mode.stop_line->reason : "-";
    if (out.stop_reasons.empty() || out.stop_reasons.back() != reason) {
      out.stop_reasons.push_back(reason);
    }
  }
  // SUMO's ego cuts corners a little and runs to the very end of the network, where its front
  // circle leaves the last lane: allow the latter.
  EXPECT_LE(out.circle_violations, 1);
  auto print = [](const char* what, std::vector<double> v) {
    if (v.empty()) return;
    std::sort(v.begin(), v.end());
    std::cout << what << ": n " << v.size() << ", median " << v[v.size() / 2] << " ms, p95 "
              << v[v.size() * 95 / 100] << " ms, max " << v.back() << " ms\n";
  };
  print("build()", out.total_ms);
  print("area rebuilds", out.rebuild_ms);
  std::cout << "lanes:";
  for (const auto& l : out.lanes) std::cout << " " << l;
  std::cout << "\ncircle violations: " << out.circle_violations << "\nstop lines:";
  for (const auto& r : out.stop_reasons) std::cout << " " << r;
  std::cout << "\n";
  return out;
}

TEST(SumoWorldBuilder, DriveThroughUrbanGridWithLights) {
  const std::string dir = ::testing::TempDir();
  const std::string rou = dir + "/urban_" + std::to_string(::getpid()) + ".rou.xml";
  std::ofstream(rou) << "<routes>" << kTypes << R"(
    <route id="r" edges="W1_J01 J01_J11 J11_J21 J21_J22 J22_J23 J23_N2"/>
    <vehicle id="ego" type="ego_type" route="r" depart="0" departLane="1" departPos="10"
             departSpeed="max"/></routes>)";
  const DriveStats s = drive("urban_grid", rou, 2400, {"--lateral-resolution", "0.8"});
  std::remove(rou.c_str());
  EXPECT_NE(std::find(s.stop_reasons.begin(), s.stop_reasons.end(), "red"), s.stop_reasons.end());
  EXPECT_TRUE(s.lanes.back() == "J23_N2_0" || s.lanes.back() == "J23_N2_1") << s.lanes.back();
}

TEST(SumoWorldBuilder, DriveAlongSuburbanMainInTraffic) {
  // The scenario's ego and 88 parked cars plus 600 veh/h each way and side-street traffic.
  const std::string flows =
      ::testing::TempDir() + "/suburban_flows_" + std::to_string(::getpid()) + ".rou.xml";
  std::ofstream(flows) << "<routes>"
                       << R"(
    <vType id="traffic" vClass="passenger" length="4.50" width="1.80" sigma="0.5"/>
    <route id="east_r" edges="eb1 eb2 eb3"/>
    <route id="west_r" edges="wb3 wb2 wb1"/>
    <route id="side_r" edges="s_in eb2 n_out"/>
    <flow id="east" type="traffic" begin="0" end="200" vehsPerHour="600" departLane="best"
          departSpeed="max" route="east_r"/>
    <flow id="west" type="traffic" begin="0" end="200" vehsPerHour="600" departLane="best"
          departSpeed="max" route="west_r"/>
    <flow id="side" type="traffic" begin="0" end="200" vehsPerHour="150" departSpeed="max"
          route="side_r"/>
  </routes>)";
  const std::string rou = kSource + "/scenarios/suburban_main.rou.xml," + flows;
  const DriveStats s = drive("suburban_main", rou, 1200, {"--lateral-resolution", "0.8"});
  std::remove(flows.c_str());
  EXPECT_GT(s.cycles, 500);
  EXPECT_EQ(s.lanes.back(), "eb3_1");
  ASSERT_FALSE(s.total_ms.empty());
  std::vector<double> t = s.total_ms;
  std::sort(t.begin(), t.end());
  EXPECT_LT(t[t.size() / 2], 5.0);  // generous for slow CI machines; measured ~0.1 ms
}

TEST(SumoWorldBuilder, DriveFromTheRampOntoTheMotorway) {
  const std::string rou = kSource + "/scenarios/multilane.rou.xml";
  const DriveStats s = drive("multilane", rou, 1400, {"--lateral-resolution", "0.8"});
  EXPECT_NE(std::find(s.lanes.begin(), s.lanes.end(), "mw_exit_0"), s.lanes.end());
}

TEST(SumoWorldBuilder, DriveThroughTheStopSignJunction) {
  const std::string rou = kSource + "/scenarios/side_street_junction.rou.xml";
  const DriveStats s = drive("side_street_junction", rou, 1200);
  EXPECT_NE(std::find(s.stop_reasons.begin(), s.stop_reasons.end(), "stop_sign"),
            s.stop_reasons.end());
}

}  // namespace
}  // namespace swarmdrive::sumo
