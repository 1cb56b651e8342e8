// Behaviour of the whole planner on small scenes: free road, static obstacle, stop line,
// infeasible start, determinism across thread counts, continuity of successive plans.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "planner_test_scenes.hpp"
#include "swarmdrive/common/error.hpp"
#include "swarmdrive/geometry/footprint.hpp"
#include "swarmdrive/planner/planner.hpp"

namespace swarmdrive::test {
namespace {

using planner::Options;
using planner::PlanStatus;

bool all_finite(const trajectory::Trajectory& t) {
  for (const auto& p : t.poses) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.yaw_rad)) {
      return false;
    }
  }
  for (const auto& k : t.kinematics) {
    if (!std::isfinite(k.speed_mps) || !std::isfinite(k.accel_mps2) ||
        !std::isfinite(k.jerk_mps3)) {
      return false;
    }
  }
  return true;
}

/// True if the ego's exact footprint at `pose` overlaps any obstacle of the snapshot at time 0.
bool footprint_collides(const world::Snapshot& s, const Pose2& pose) {
  const Polygon ego = geometry::footprint_polygon(s.ego.shape, pose);
  for (const auto& o : s.obstacles) {
    if (geometry::intersects(ego, geometry::to_world(world::predicted_pose(o, 0.0), o.shape))) {
      return true;
    }
  }
  return false;
}

bool footprint_inside_area(const world::Snapshot& s, const Pose2& pose) {
  const Polygon ego = geometry::footprint_polygon(s.ego.shape, pose);
  for (const Vec2& v : ego.vertices) {
    bool inside = false;
    for (const auto& ring : s.area.rings) {
      inside = inside != geometry::contains(ring, v);
    }
    if (!inside) {
      return false;
    }
  }
  return true;
}

TEST(PlannerBehaviour, FreeRoadReachesDesiredSpeedAndKeepsLane) {
  ClosedLoop loop(straight_road(-20.0, 400.0, -1.75, 1.75, 5.0, 12.0), Options{}, 0.1);
  double max_offset = 0.0;
  for (int c = 0; c < 120; ++c) {
    const auto& plan = loop.step();
    ASSERT_EQ(plan.status, PlanStatus::kOptimised) << "cycle " << c;
    ASSERT_TRUE(all_finite(plan.trajectory));
    if (c > 20) {
      max_offset = std::max(max_offset, std::abs(loop.snapshot().ego.pose.y));
    }
  }
  EXPECT_NEAR(loop.snapshot().ego.speed_mps, 12.0, 0.6);
  EXPECT_LT(max_offset, 0.4);
  EXPECT_GT(loop.snapshot().ego.pose.x, 100.0);
}

TEST(PlannerBehaviour, PassesStaticObstacleWithClearanceInsideArea) {
  // Ego lane y in [-1.75, 1.75], left lane y in [1.75, 5.25] (free); a broken-down car in the
  // ego lane 40 m ahead.
  world::Snapshot s = straight_road(-20.0, 300.0, -1.75, 5.25, 8.0, 10.0);
  s.obstacles.push_back(parked_car("blocker", 40.0, 0.0));
  ClosedLoop loop(s, Options{}, 0.1);
  double min_clearance = 1e9;
  for (int c = 0; c < 120; ++c) {
    const auto& plan = loop.step();
    ASSERT_EQ(plan.status, PlanStatus::kOptimised)
        << "cycle " << c << " x " << loop.snapshot().ego.pose.x << " y "
        << loop.snapshot().ego.pose.y << ": "
        << (plan.warnings.empty() ? "" : plan.warnings.back());
    min_clearance = std::min(min_clearance, plan.min_clearance_m);
    const Pose2 ego = loop.snapshot().ego.pose;
    ASSERT_FALSE(footprint_collides(loop.snapshot(), ego)) << "cycle " << c << " x=" << ego.x;
    ASSERT_TRUE(footprint_inside_area(loop.snapshot(), ego)) << "cycle " << c << " x=" << ego.x;
  }
  EXPECT_GT(loop.snapshot().ego.pose.x, 60.0) << "the obstacle was passed";
  EXPECT_GE(min_clearance, Options{}.safety_margin_m - 1e-9);
}

TEST(PlannerBehaviour, StopsBeforeActiveStopLine) {
  world::Snapshot s = straight_road(-20.0, 200.0, -1.75, 1.75, 8.0, 12.0);
  s.mode.stop_line = world::StopLine{45.0, "red"};  // reference starts at x = -20: line at x = 25
  ClosedLoop loop(s, Options{}, 0.1);
  const double front = s.ego.shape.length_m - s.ego.shape.rear_overhang_m;
  for (int c = 0; c < 150; ++c) {
    const auto& plan = loop.step();
    ASSERT_TRUE(all_finite(plan.trajectory));
    ASSERT_LE(loop.snapshot().ego.pose.x + front, 25.0 + 1e-6) << "cycle " << c;
  }
  EXPECT_LT(std::abs(loop.snapshot().ego.speed_mps), 0.3);
  EXPECT_GT(loop.snapshot().ego.pose.x + front, 15.0) << "it stops near the line, not far before";
}

TEST(PlannerBehaviour, InfeasibleStartGivesFlaggedBrakingFallback) {
  world::Snapshot s = straight_road(-20.0, 200.0, -1.75, 1.75, 8.0, 12.0);
  s.obstacles.push_back(parked_car("overlapping", 2.0, 0.0));
  planner::Planner planner{Options{}};
  const planner::Plan plan = planner.plan(s);
  EXPECT_EQ(plan.status, PlanStatus::kFallback);
  EXPECT_FALSE(plan.warnings.empty());
  ASSERT_EQ(plan.trajectory.poses.size(), 25U);
  ASSERT_TRUE(all_finite(plan.trajectory));
  const auto& kin = plan.trajectory.kinematics;
  for (std::size_t i = 0; i < kin.size(); ++i) {
    EXPECT_GE(kin[i].speed_mps, 0.0);
    EXPECT_GE(kin[i].accel_mps2, -s.ego.limits.max_decel_mps2 - 1e-9);
    if (i > 0) {
      EXPECT_LE(kin[i].speed_mps, kin[i - 1].speed_mps + 1e-9) << "monotone braking";
    }
  }
  EXPECT_NEAR(kin.back().speed_mps, 0.0, 1e-9) << "7.2 s at 3 m/s² stop from 8 m/s";
}

TEST(PlannerBehaviour, AWarmFallbackKeepsTheFrozenHorizonUnchanged) {
  ClosedLoop loop(straight_road(-20.0, 400.0, -1.75, 1.75, 8.0, 10.0), Options{}, 0.05);
  planner::Plan previous = loop.step();
  for (int c = 0; c < 5; ++c) {
    previous = loop.step();
  }
  ASSERT_EQ(previous.status, PlanStatus::kOptimised);
  // A car appears across the lane 1 m ahead of the front bumper: at ~8 m/s the frozen part
  // (>= 0.3 s) already reaches it, so no trajectory is valid.
  const world::Snapshot& now = loop.snapshot();
  const double front = now.ego.pose.x + now.ego.shape.length_m - now.ego.shape.rear_overhang_m;
  loop.snapshot().obstacles.push_back(parked_car("sudden", front + 1.0 + 2.25, 0.0));
  const planner::Plan plan = loop.step();
  ASSERT_EQ(plan.status, PlanStatus::kFallback);
  ASSERT_TRUE(plan.warm_started);
  ASSERT_GE(plan.frozen_controls, 1);
  // The frozen controls are the previous plan's, exactly (the vehicle is executing them).
  const double shift = (plan.start_time_s - previous.start_time_s) / 0.3;
  const auto k = static_cast<std::size_t>(std::lround(shift));
  ASSERT_NEAR(shift, static_cast<double>(k), 1e-9);
  const auto& pc = previous.trajectory.controls;
  const auto& fc = plan.trajectory.controls;
  for (std::size_t i = 0; i < static_cast<std::size_t>(plan.frozen_controls); ++i) {
    EXPECT_EQ(fc[i].l_m, pc[i + k].l_m) << "frozen control " << i;
    EXPECT_EQ(fc[i].kappa_1pm, pc[i + k].kappa_1pm) << "frozen control " << i;
  }
  // Then it brakes: monotone from the end of the frozen part to a stop.
  const auto& kin = plan.trajectory.kinematics;
  ASSERT_TRUE(all_finite(plan.trajectory));
  for (std::size_t i = static_cast<std::size_t>(plan.frozen_controls) + 1; i < kin.size(); ++i) {
    EXPECT_LE(kin[i].speed_mps, kin[i - 1].speed_mps + 1e-9) << "monotone braking, pose " << i;
  }
  EXPECT_NEAR(kin.back().speed_mps, 0.0, 1e-9);
}

TEST(PlannerBehaviour, BitIdenticalAcrossThreadCounts) {
  world::Snapshot s = straight_road(-20.0, 300.0, -1.75, 5.25, 8.0, 10.0);
  s.obstacles.push_back(parked_car("a", 30.0, 0.0));
  s.obstacles.push_back(parked_car("b", 60.0, 3.5));
  std::vector<std::vector<trajectory::Control>> runs;
  for (const int threads : {1, 2, 3}) {
    Options o;
    o.threads = threads;
    planner::Planner planner(o);
    planner::Plan plan = planner.plan(s);
    // a second, warm-started cycle too
    s.time_s = 0.05;
    plan = planner.plan(s);
    s.time_s = 0.0;
    runs.push_back(plan.trajectory.controls);
  }
  for (std::size_t r = 1; r < runs.size(); ++r) {
    ASSERT_EQ(runs[r].size(), runs[0].size());
    for (std::size_t i = 0; i < runs[0].size(); ++i) {
      EXPECT_EQ(runs[r][i].l_m, runs[0][i].l_m);
      EXPECT_EQ(runs[r][i].kappa_1pm, runs[0][i].kappa_1pm);
    }
  }
}

TEST(PlannerBehaviour, DifferentSeedsExploreDifferently) {
  world::Snapshot s = straight_road(-20.0, 300.0, -1.75, 5.25, 8.0, 10.0);
  s.obstacles.push_back(parked_car("a", 30.0, 0.0));
  Options a;
  Options b;
  b.pso.seed = 99;
  const auto pa = planner::Planner(a).plan(s);
  const auto pb = planner::Planner(b).plan(s);
  bool differ = false;
  for (std::size_t i = 0; i < pa.trajectory.controls.size(); ++i) {
    differ = differ || pa.trajectory.controls[i].l_m != pb.trajectory.controls[i].l_m;
  }
  EXPECT_TRUE(differ);
}

TEST(PlannerBehaviour, FrozenHorizonKeepsSuccessivePlansContinuous) {
  ClosedLoop loop(straight_road(-20.0, 400.0, -1.75, 5.25, 6.0, 12.0), Options{}, 0.05);
  loop.snapshot().obstacles.push_back(parked_car("a", 45.0, 0.0));
  planner::Plan previous = loop.step();
  for (int c = 0; c < 40; ++c) {
    const planner::Plan& plan = loop.step();
    ASSERT_TRUE(plan.warm_started) << "cycle " << c;
    // Up to the frozen horizon after now, the new plan is the previous one, exactly.
    const double now = loop.snapshot().time_s - 0.05;  // the time this plan was made for
    for (double tau = 0.0; tau <= Options{}.frozen_horizon_s + 1e-9; tau += 0.025) {
      const auto& pt = previous.trajectory;
      const auto& nt = plan.trajectory;
      const Pose2 a =
          trajectory::pose_at(pt.start, pt.controls, 0.3, now + tau - previous.start_time_s);
      const Pose2 b =
          trajectory::pose_at(nt.start, nt.controls, 0.3, now + tau - plan.start_time_s);
      ASSERT_NEAR(a.x, b.x, 1e-9) << "cycle " << c << " tau " << tau;
      ASSERT_NEAR(a.y, b.y, 1e-9) << "cycle " << c << " tau " << tau;
      ASSERT_NEAR(geometry::wrap_angle(a.yaw_rad - b.yaw_rad), 0.0, 1e-9);
    }
    EXPECT_GE(plan.frozen_controls, 1);
    EXPECT_NEAR(plan.time_offset_s,
                std::fmod(0.05 * (c + 1), 0.3) < 0.299 ? std::fmod(0.05 * (c + 1), 0.3) : 0.0,
                1e-6);
    previous = plan;
  }
}

TEST(PlannerBehaviour, WarmStartCarriesParticlesAndCountsThem) {
  world::Snapshot s = straight_road(-20.0, 300.0, -1.75, 1.75, 8.0, 10.0);
  planner::Planner planner{Options{}};
  const planner::Plan cold = planner.plan(s);
  EXPECT_FALSE(cold.warm_started);
  EXPECT_GE(cold.valid_initial, Options{}.min_valid_initial);
  EXPECT_GT(cold.valid_final, 0);
  s.ego.pose = trajectory::pose_at(cold.trajectory.start, cold.trajectory.controls, 0.3, 0.05);
  s.ego.speed_mps = cold.trajectory.kinematics[0].speed_mps;
  s.time_s = 0.05;
  const planner::Plan warm = planner.plan(s);
  EXPECT_TRUE(warm.warm_started);
  EXPECT_EQ(warm.status, PlanStatus::kOptimised);
  EXPECT_LE(warm.total_cost, cold.total_cost * 1.5 + 1e-3);
}

TEST(PlannerBehaviour, SlowsDownToALowerSpeedLimitWithinTheLimits) {
  // The ego enters a 22.2 m/s road at 27.8 m/s: the limit must be reached by braking, not at
  // once; every cycle finds a valid plan and the speed converges to the limit.
  world::Snapshot s = straight_road(-20.0, 800.0, -1.75, 1.75, 27.8, 22.22);
  s.mode.speed_limit_mps = 22.22;
  ClosedLoop loop(s, Options{}, 0.1);
  for (int c = 0; c < 60; ++c) {
    const auto& plan = loop.step();
    ASSERT_EQ(plan.status, PlanStatus::kOptimised) << "cycle " << c;
  }
  EXPECT_LE(loop.snapshot().ego.speed_mps, 22.22 * 1.02 + 1e-6);
  EXPECT_GE(loop.snapshot().ego.speed_mps, 20.0);
}

TEST(PlannerBehaviour, FollowsASlowerLeaderAtATimeHeadway) {
  // Single lane, a leader 30 m ahead at 8 m/s, the ego wants 14 m/s: it must close in and then
  // follow at about the following distance 2 m + 1.2 s · v, never tailgating.
  world::Snapshot s = straight_road(-20.0, 1000.0, -1.75, 1.75, 10.0, 14.0);
  const double leader_v = 8.0;
  auto leader_at = [&](double t) {
    world::Obstacle o;
    o.id = "leader";
    o.shape = geometry::oriented_box({0.0, 0.0, 0.0}, 4.5, 1.8);
    o.speed_mps = leader_v;
    for (int k = 0; k <= 26; ++k) {
      o.predicted.push_back({35.0 + leader_v * (t + 0.3 * k), 0.0, 0.0});
    }
    return o;
  };
  s.obstacles = {leader_at(0.0)};
  ClosedLoop loop(s, Options{}, 0.1);
  const double front = s.ego.shape.length_m - s.ego.shape.rear_overhang_m;
  double min_headway = 1e9;
  for (int c = 0; c < 300; ++c) {
    const auto& plan = loop.step();
    ASSERT_EQ(plan.status, PlanStatus::kOptimised) << "cycle " << c;
    const double t = loop.snapshot().time_s;
    loop.snapshot().obstacles = {leader_at(t)};
    const double gap = 35.0 + leader_v * t - 2.25 - (loop.snapshot().ego.pose.x + front);
    ASSERT_GT(gap, 1.0) << "cycle " << c;
    if (c > 150) {
      min_headway = std::min(min_headway, gap / std::max(loop.snapshot().ego.speed_mps, 0.1));
    }
  }
  EXPECT_NEAR(loop.snapshot().ego.speed_mps, leader_v, 0.5) << "settled behind the leader";
  EXPECT_GT(min_headway, 0.8) << "s";
  EXPECT_LT(min_headway, 2.5) << "s: it closes in rather than hanging back";
}

TEST(PlannerBehaviour, MostParticlesStayValidOnAFreeRoad) {
  // Paper §Evaluation: in straight driving most particles are valid after the optimisation.
  const world::Snapshot s = straight_road(-20.0, 300.0, -1.75, 1.75, 8.0, 10.0);
  const planner::Plan plan = planner::Planner(Options{}).plan(s);
  EXPECT_GE(plan.valid_initial, 45);
  EXPECT_GE(plan.valid_final, 25) << "per-particle draws keep control sequences smooth";
}

TEST(PlannerBehaviour, InvalidOptionsAndSnapshotsAreRejectedWithNames) {
  Options o;
  o.particles = 0;
  try {
    planner::Planner p(o);
    FAIL() << "particles = 0 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("planner.particles"), std::string::npos) << e.what();
  }
  o = Options{};
  o.frozen_horizon_s = 10.0;
  EXPECT_THROW(planner::Planner{o}, InputError);
  o.frozen_horizon_s = 1e300;  // found by the scenario fuzzer: an undefined double -> int cast
  EXPECT_EQ(o.frozen_controls(), std::numeric_limits<int>::max());
  EXPECT_THROW(planner::Planner{o}, InputError);
  o = Options{};
  o.weights[3] = std::nan("");
  EXPECT_THROW(planner::Planner{o}, InputError);
  world::Snapshot s = straight_road(-20.0, 300.0, -1.75, 1.75, 8.0, 10.0);
  s.area.reference.points.resize(1);
  planner::Planner p{Options{}};
  EXPECT_THROW(p.plan(s), InputError);
}

}  // namespace
}  // namespace swarmdrive::test
