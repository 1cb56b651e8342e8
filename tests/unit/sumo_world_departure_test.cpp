// Departure and re-entry with real SUMO (issue 12): an ego that departs where its route starts (a
// fringe edge, SUMO's default departPos: the rear bumper at the lane's start), or that SUMO holds
// partly off its lane, gets a driving area holding its footprint and the room behind it, and the
// planner's first plans are valid.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sumo_test_run.hpp"
#include "swarmdrive/geometry/footprint.hpp"
#include "swarmdrive/planner/planner.hpp"
#include "swarmdrive/sumo/world_builder.hpp"
#include "test_support.hpp"

namespace swarmdrive::sumo {
namespace {

using geometry::Polygon;
using test::kTypes;
using test::net;
using test::SumoRun;
using test::track_of;

/// The ego departs on east_0 of straight_test (x from 0 to 400 at y = −5.25, no lane before it
/// on the route) with SUMO's default departPos ("base": the rear bumper at x = 0).
constexpr const char* kEgoAtTheRouteStart = R"(
    <route id="r" edges="east"/>
    <vehicle id="ego" type="ego_type" route="r" depart="0" departLane="0" departSpeed="0"/>)";

bool inside(const std::vector<Polygon>& rings, const Vec2& p) {
  bool in = false;
  for (const Polygon& r : rings) in = in != geometry::contains(r, p);
  return in;
}

/// Smallest clearance (m) of the ego's circle cover (the planner's 3 circles) to the area's
/// boundary; negative if a circle sticks out.
double cover_clearance(const world::Snapshot& s, int circles = 3) {
  const geometry::CircleCover cc = geometry::make_circle_cover(s.ego.shape, circles);
  double gap = std::numeric_limits<double>::infinity();
  for (int j = 0; j < cc.count; ++j) {
    const Vec2 c = geometry::to_world(s.ego.pose, Vec2(cc.offsets_m[j], 0.0));
    double d = std::numeric_limits<double>::infinity();
    for (const Polygon& r : s.area.rings) d = std::min(d, geometry::boundary_distance(r, c));
    gap = std::min(gap, (inside(s.area.rings, c) ? d : -d) - cc.radius_m);
  }
  return gap;
}

/// The world options the co-simulation derives from the planner's.
WorldOptions world_options_for(const planner::Options& p) {
  WorldOptions o;
  o.prediction_steps = p.controls();
  o.prediction_dt_s = p.dt_s;
  return o;
}

TEST(SumoWorldDeparture, AtTheRouteStartTheAreaHoldsTheFootprintAndTheRoomBehind) {
  SumoRun run("straight_test", kEgoAtTheRouteStart);
  run.steps(1);
  Bridge& b = run.bridge();
  ASSERT_TRUE(b.has_vehicle("ego"));
  b.take_over("ego");
  const EgoTrack ego = track_of(b);
  ASSERT_NEAR(ego.rear_axle.x - ego.shape.rear_overhang_m, 0.0, 0.2) << "rear bumper at x ≈ 0";

  planner::Planner planner(planner::Options{});
  const WorldOptions options = world_options_for(planner.options());
  WorldBuilder wb(b, options);
  const world::Snapshot snap = wb.build(ego);
  ASSERT_EQ(world::validate(snap), "");
  EXPECT_GT(wb.last_stats().lead_in_m, 0.0);
  EXPECT_FALSE(wb.last_stats().ego_patch) << "the lead-in alone holds the ego";

  // The footprint's circles are inside, with room; the area and the reference line reach
  // area_behind_m behind the rear axle along the lane's direction.
  EXPECT_GT(cover_clearance(snap), 0.2);
  const double behind_x = ego.rear_axle.x - options.area_behind_m;
  EXPECT_TRUE(inside(snap.area.rings, {behind_x + 0.5, -5.25}));
  EXPECT_FALSE(inside(snap.area.rings, {behind_x - options.area_quantum_m - 1.0, -5.25}));
  ASSERT_GE(snap.area.reference.points.size(), 2u);
  EXPECT_NEAR(snap.area.reference.points.front().x(), behind_x, 1e-6);
  EXPECT_NEAR(snap.area.reference.points.front().y(), -5.25, 1e-6);
  // Lane 1 of the edge runs on backwards too (the area is the whole edge's width there).
  EXPECT_TRUE(inside(snap.area.rings, {behind_x + 0.5, -1.75}));

  // The planner finds valid plans from the first cycle on.
  const planner::Plan plan = planner.plan(snap);
  EXPECT_NE(plan.status, planner::PlanStatus::kFallback);
  EXPECT_GT(plan.valid_initial, 0);
  EXPECT_GT(plan.valid_final, 0);
}

TEST(SumoWorldDeparture, AnEgoPartlyOffItsLaneGetsAPatchAndValidPlans) {
  SumoRun run("straight_test", R"(
    <route id="r" edges="east"/>
    <vehicle id="ego" type="ego_type" route="r" depart="0" departLane="0" departPos="60"
             departSpeed="0"/>)");
  run.steps(1);
  Bridge& b = run.bridge();
  b.take_over("ego");
  // Front bumper at x = 64, 1.6 m right of east_0's centre: the right side is 0.75 m beyond the
  // lane (and the network's) edge at y = −7.0. SUMO keeps it on east_0.
  b.move_ego("ego", {64.0, -5.25 - 1.6, 0.0}, 0.0, 2);
  b.step();
  ASSERT_EQ(b.vehicle("ego").lane_id, "east_0");
  planner::Planner planner(planner::Options{});
  WorldBuilder wb(b, world_options_for(planner.options()));
  EgoTrack ego = track_of(b);
  ego.speed_mps = 0.0;
  const world::Snapshot snap = wb.build(ego);
  ASSERT_EQ(world::validate(snap), "");
  EXPECT_TRUE(wb.last_stats().ego_patch);
  EXPECT_EQ(wb.last_stats().lead_in_m, 0.0) << "the lane behind reaches far enough";
  EXPECT_GT(cover_clearance(snap), 0.0);
  const Polygon fp = geometry::footprint_polygon(ego.shape, ego.rear_axle);
  for (const Vec2& v : fp.vertices) EXPECT_TRUE(inside(snap.area.rings, v));
  // The patch is local: well ahead of the ego, the area ends at the lane's edge again.
  EXPECT_FALSE(inside(snap.area.rings, {64.0 + 20.0, -7.3}));
  EXPECT_TRUE(inside(snap.area.rings, {64.0 + 20.0, -6.8}));
  const planner::Plan plan = planner.plan(snap);
  EXPECT_NE(plan.status, planner::PlanStatus::kFallback);
  EXPECT_GT(plan.valid_final, 0);

  // Back on the lane, the patch is gone.
  b.move_ego("ego", {64.5, -5.25, 0.0}, 0.0, 2);
  b.step();
  EgoTrack back = track_of(b);
  back.speed_mps = 0.0;
  const world::Snapshot later = wb.build(back);
  EXPECT_FALSE(wb.last_stats().ego_patch);
  EXPECT_FALSE(inside(later.area.rings, {62.0, -7.3}));
}

TEST(SumoWorldDeparture, ASumocfgRunFromTheRouteStartDrivesOff) {
  // As a user would run it: `swarmdrive run --sumocfg` with the ego departing at the start of
  // the route's first edge; before issue 12 it braked as fallback in every cycle (0 m).
  const swarmdrive::test::ScratchDir dir;
  dir.write("routes.rou.xml",
            std::string("<routes>") + kTypes + kEgoAtTheRouteStart + "</routes>\n");
  const std::string cfg = dir.write(
      "run.sumocfg", "<configuration><input><net-file value=\"" + net("straight_test") +
                         "\"/><route-files value=\"routes.rou.xml\"/></input><time><begin "
                         "value=\"0\"/><end value=\"8\"/></time></configuration>\n");
  const std::string out = dir.path("out");
  const auto r = swarmdrive::test::run_swarmdrive("run --sumocfg " + swarmdrive::test::quote(cfg) +
                                                  " --ego ego --planner.threads 1 --out " +
                                                  swarmdrive::test::quote(out));
  // 8 s are not enough to reach the route's end: the run says so (exit 5, goal_not_reached).
  ASSERT_EQ(r.code, 5) << r.err;
  const auto summary = nlohmann::json::parse(swarmdrive::test::slurp(out + "/summary.json"));
  EXPECT_EQ(summary.at("outcome").get<std::string>(), "goal_not_reached") << summary.dump();
  EXPECT_GT(summary.at("distance_m").get<double>(), 20.0) << summary.dump();
  EXPECT_LT(summary.at("fallback_cycles").get<int>(), 10) << summary.dump();
}

}  // namespace
}  // namespace swarmdrive::sumo
