// The lead-out at the route's end with real SUMO (issue 12): the destination of a .sumocfg run is
// the end of the ego's route (arrivalPos), and SUMO's own vehicles drive through it at speed. The
// chain, the reference line and the last edge's lane strips run on straight past the route's end
// (WorldOptions::lead_out_max_m), so the planner keeps its speed up to and through the
// destination; with lead_out_max_m = 0 the area ends at the route's end and the plan stops short.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sumo_test_run.hpp"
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

/// straight_test: east_0 runs from x = 0 to 400 at y = −5.25 (east_1 at y = −1.75); the route is
/// this one edge, so it ends at x = 400. The ego departs 80 m before the end at 13 m/s.
constexpr const char* kEgoNearTheRouteEnd = R"(
    <route id="r" edges="east"/>
    <vehicle id="ego" type="ego_type" route="r" depart="0" departLane="0" departPos="320"
             departSpeed="13"/>)";
constexpr double kRouteEnd_x = 400.0;
constexpr double kLane0_y = -5.25;
constexpr double kLane1_y = -1.75;

bool inside(const std::vector<Polygon>& rings, const Vec2& p) {
  bool in = false;
  for (const Polygon& r : rings) in = in != geometry::contains(r, p);
  return in;
}

/// The world options the co-simulation derives from the planner's, with the given lead-out.
WorldOptions world_options_for(const planner::Options& p, double lead_out_max_m) {
  WorldOptions o;
  o.prediction_steps = p.controls();
  o.prediction_dt_s = p.dt_s;
  o.lead_out_max_m = lead_out_max_m;
  return o;
}

/// One snapshot and plan of the ego 80 m before its route's end, with this lead-out.
struct NearTheEnd {
  world::Snapshot snap;
  planner::Plan plan;
  WorldBuilder::Stats stats;
  EgoTrack ego;
};

NearTheEnd plan_near_the_end(double lead_out_max_m) {
  SumoRun run("straight_test", kEgoNearTheRouteEnd);
  run.steps(1);
  Bridge& b = run.bridge();
  EXPECT_TRUE(b.has_vehicle("ego"));
  b.take_over("ego");
  NearTheEnd r;
  r.ego = track_of(b);
  planner::Options po;
  po.threads = 1;
  planner::Planner planner(po);
  WorldBuilder wb(b, world_options_for(planner.options(), lead_out_max_m));
  r.snap = wb.build(r.ego);
  r.stats = wb.last_stats();
  r.plan = planner.plan(r.snap);
  return r;
}

TEST(SumoWorldLeadOut, NearTheRouteEndTheAreaAndReferenceReachPastIt) {
  const NearTheEnd r = plan_near_the_end(WorldOptions{}.lead_out_max_m);
  ASSERT_EQ(world::validate(r.snap), "");
  ASSERT_GT(r.ego.speed_mps, 12.0);
  EXPECT_GT(r.stats.lead_out_m, 0.0);
  EXPECT_LE(r.stats.lead_out_m, WorldOptions{}.lead_out_max_m);

  // The reference line runs on straight along east_0's direction past x = 400, as far as the
  // area's reach ahead (at 13 m/s: 13·7.5 + 20 = 117.5 m ahead of the rear axle, quantised).
  const auto& ref = r.snap.area.reference.points;
  ASSERT_GE(ref.size(), 2u);
  EXPECT_GT(ref.back().x(), r.ego.rear_axle.x + 110.0);
  EXPECT_GT(ref.back().x(), kRouteEnd_x + 30.0);
  for (const Vec2& p : ref) EXPECT_NEAR(p.y(), kLane0_y, 1e-6);
  // The strips of both lanes of the last edge run on too; the lead-out keeps the lanes' width.
  EXPECT_TRUE(inside(r.snap.area.rings, {kRouteEnd_x + 30.0, kLane0_y}));
  EXPECT_TRUE(inside(r.snap.area.rings, {kRouteEnd_x + 30.0, kLane1_y}));
  EXPECT_FALSE(inside(r.snap.area.rings, {kRouteEnd_x + 30.0, kLane0_y - 2.2}));
  EXPECT_FALSE(inside(r.snap.area.rings, {ref.back().x() + 12.0, kLane0_y})) << "ends at the reach";
  // No stop line at the route's end (the last lane has no link on the route).
  EXPECT_FALSE(r.snap.mode.stop_line.has_value());
  EXPECT_GT(r.snap.mode.speed_limit_mps, 13.0);

  // The plan keeps its speed and drives past the route's end within its horizon.
  ASSERT_EQ(r.plan.status, planner::PlanStatus::kOptimised);
  EXPECT_GT(r.plan.trajectory.poses.back().x, kRouteEnd_x);
  for (const auto& k : r.plan.trajectory.kinematics) EXPECT_GT(k.speed_mps, 10.0);
}

TEST(SumoWorldLeadOut, WithoutALeadOutTheAreaEndsAtTheRouteEndAndThePlanStopsShort) {
  const NearTheEnd r = plan_near_the_end(0.0);
  ASSERT_EQ(world::validate(r.snap), "");
  EXPECT_EQ(r.stats.lead_out_m, 0.0);
  const auto& ref = r.snap.area.reference.points;
  ASSERT_GE(ref.size(), 2u);
  EXPECT_NEAR(ref.back().x(), kRouteEnd_x, 1e-6);
  EXPECT_FALSE(inside(r.snap.area.rings, {kRouteEnd_x + 2.0, kLane0_y}));
  // The plan must stay inside the area: it slows down and ends before the route's end, where
  // the same ego with the lead-out drives on past it faster.
  const NearTheEnd with = plan_near_the_end(WorldOptions{}.lead_out_max_m);
  EXPECT_LT(r.plan.trajectory.poses.back().x, kRouteEnd_x);
  EXPECT_LT(r.plan.trajectory.poses.back().x, with.plan.trajectory.poses.back().x - 5.0);
  const auto& kin = r.plan.trajectory.kinematics;
  ASSERT_FALSE(kin.empty());
  ASSERT_FALSE(with.plan.trajectory.kinematics.empty());
  EXPECT_LT(kin.back().speed_mps, with.plan.trajectory.kinematics.back().speed_mps - 1.0)
      << "without " << kin.back().speed_mps << " m/s, with "
      << with.plan.trajectory.kinematics.back().speed_mps << " m/s at the horizon's end";
}

/// `swarmdrive run --sumocfg` of the ego's last 150 m: it arrives at its route's end (SUMO's
/// default arrivalPos) at speed, as SUMO's vehicles do.
TEST(SumoWorldLeadOut, ASumocfgRunArrivesAtItsDestinationAtSpeed) {
  const swarmdrive::test::ScratchDir dir;
  dir.write("routes.rou.xml", std::string("<routes>") + kTypes + R"(
    <route id="r" edges="east"/>
    <vehicle id="ego" type="ego_type" route="r" depart="0" departLane="0" departPos="250"
             departSpeed="13"/></routes>
)");
  const std::string cfg = dir.write(
      "run.sumocfg", "<configuration><input><net-file value=\"" + net("straight_test") +
                         "\"/><route-files value=\"routes.rou.xml\"/></input><time><begin "
                         "value=\"0\"/><end value=\"60\"/></time></configuration>\n");
  const std::string out = dir.path("out");
  const auto r = swarmdrive::test::run_swarmdrive("run --sumocfg " + swarmdrive::test::quote(cfg) +
                                                  " --ego ego --planner.threads 1 --out " +
                                                  swarmdrive::test::quote(out));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto summary = nlohmann::json::parse(swarmdrive::test::slurp(out + "/summary.json"));
  EXPECT_TRUE(summary.at("goal_reached").get<bool>()) << summary.dump();
  // ~150 m at ≤ 13.9 m/s: 11–12 s when driving through; braking to a stop before x = 400 took
  // longer and arrived at ~0 m/s.
  EXPECT_GT(summary.at("arrival_speed_mps").get<double>(), 10.0) << summary.dump();
  EXPECT_LT(summary.at("travel_time_s").get<double>(), 13.0) << summary.dump();
}

}  // namespace
}  // namespace swarmdrive::sumo
