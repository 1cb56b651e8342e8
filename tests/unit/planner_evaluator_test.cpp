// Hard constraints and cost terms of the evaluator, one behaviour at a time.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "planner_test_scenes.hpp"
#include "swarmdrive/common/error.hpp"
#include "swarmdrive/planner/evaluator.hpp"
#include "swarmdrive/planner/sampler.hpp"

namespace swarmdrive::test {
namespace {

using planner::CostTerm;
using planner::Options;
using planner::Violation;
using trajectory::Control;

struct Fixture {
  world::Snapshot snapshot;
  Options options;
  planner::Scene scene;
  planner::Workspace ws{24};

  explicit Fixture(world::Snapshot s, double v0 = 10.0) : snapshot(std::move(s)) {
    const auto prefix = trajectory::prefix_from_state(v0, 0.0, 0.0, options.dt_s);
    scene = planner::build_scene(snapshot, options, snapshot.ego.pose, prefix, {});
  }
  planner::Evaluation eval(const std::vector<Control>& c, bool early = true) {
    planner::TrajectoryEvaluator ev(scene);
    return ev.evaluate(c, ws, early);
  }
};

/// Constant speed v, constant exact curvature k, for 24 steps of 0.3 s.
std::vector<Control> constant(double v, double k = 0.0) {
  return std::vector<Control>(24, planner::control_from_arc(v * 0.3, k));
}

double cost(const planner::Evaluation& e, CostTerm t) {
  return e.costs[static_cast<std::size_t>(t)];
}

TEST(Evaluator, StraightAtDesiredSpeedIsValidAndCheap) {
  Fixture f(straight_road(-20, 400, -1.75, 1.75, 10, 10));
  const auto e = f.eval(constant(10.0));
  ASSERT_EQ(e.violation, Violation::kNone);
  EXPECT_NEAR(cost(e, CostTerm::kVelocity), 0.0, 1e-12);
  EXPECT_NEAR(cost(e, CostTerm::kAcceleration), 0.0, 1e-12);
  EXPECT_NEAR(cost(e, CostTerm::kJolt), 0.0, 1e-12);
  EXPECT_NEAR(cost(e, CostTerm::kOrientation), 0.0, 1e-12);
  EXPECT_NEAR(cost(e, CostTerm::kLateralBias), 0.0, 1e-12);
  EXPECT_NEAR(cost(e, CostTerm::kHalting), 0.0, 1e-12);
  EXPECT_NEAR(cost(e, CostTerm::kObstacle), 0.0, 1e-12);
  EXPECT_GT(cost(e, CostTerm::kDrivingArea), 0.0) << "a 3.5 m lane is within the comfort band";
}

TEST(Evaluator, KinematicCostsUseComfortScalesNotHardLimits) {
  // Accelerating at 0.5 m/s² from 10 m/s (jerk 1.7 m/s³ on the first step), curving gently.
  std::vector<Control> c;
  for (int i = 0; i < 24; ++i) {
    c.push_back(planner::control_from_arc((10.0 + 0.5 * 0.3 * (i + 1)) * 0.3, 0.001));
  }
  Fixture f(straight_road(-20, 400, -10, 10, 20, 20));
  const auto base = f.eval(c, false);
  ASSERT_EQ(base.violation, Violation::kNone);
  ASSERT_GT(cost(base, CostTerm::kAcceleration), 0.0);
  ASSERT_GT(cost(base, CostTerm::kJolt), 0.0);
  ASSERT_GT(cost(base, CostTerm::kYawRate), 0.0);
  // Halving a comfort scale quadruples its (quadratic) term; the constraints do not change.
  f.options.shape.accel_scale_mps2 /= 2.0;
  f.options.shape.jerk_scale_mps3 /= 2.0;
  f.options.shape.yaw_rate_scale_radps /= 2.0;
  const auto scaled = f.eval(c, false);
  ASSERT_EQ(scaled.violation, Violation::kNone);
  EXPECT_NEAR(cost(scaled, CostTerm::kAcceleration), 4.0 * cost(base, CostTerm::kAcceleration),
              1e-12);
  EXPECT_NEAR(cost(scaled, CostTerm::kJolt), 4.0 * cost(base, CostTerm::kJolt), 1e-12);
  EXPECT_NEAR(cost(scaled, CostTerm::kYawRate), 4.0 * cost(base, CostTerm::kYawRate), 1e-12);
  // Wider hard limits leave the costs alone (they are no longer the scales).
  Fixture wide(straight_road(-20, 400, -10, 10, 20, 20));
  wide.snapshot.ego.limits.max_accel_mps2 = 3.0;
  wide.snapshot.ego.limits.max_jerk_mps3 = 8.0;
  wide.snapshot.ego.limits.max_yaw_rate_radps = 1.2;
  wide.scene = planner::build_scene(wide.snapshot, wide.options, wide.snapshot.ego.pose,
                                    trajectory::prefix_from_state(10.0, 0.0, 0.0, 0.3), {});
  const auto w = wide.eval(c, false);
  ASSERT_EQ(w.violation, Violation::kNone);
  EXPECT_EQ(w.total, base.total);
  // A bad scale is rejected with its key.
  Options o;
  o.shape.jerk_scale_mps3 = 0.0;
  try {
    o.validate();
    FAIL() << "jerk_scale = 0 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("planner.shape.jerk_scale"), std::string::npos);
  }
  o = Options{};
  o.warm_initial_velocity_fraction = 1.5;
  EXPECT_THROW(o.validate(), InputError);
}

TEST(Evaluator, EachInternalLimitIsDetected) {
  Fixture f(straight_road(-20, 400, -10, 10, 10, 10));
  // Too fast for the 13.9 m/s limit.
  EXPECT_EQ(f.eval(constant(16.0)).violation, Violation::kSpeedLimit);
  // A sudden jump of speed at step 5: acceleration (and jerk) beyond the limits.
  auto c = constant(10.0);
  for (std::size_t i = 5; i < c.size(); ++i) c[i] = planner::control_from_arc(12.0 * 0.3, 0.0);
  EXPECT_EQ(f.eval(c).violation, Violation::kAcceleration);
  // Reversing is not allowed.
  c = constant(10.0);
  c[3].l_m = -0.5;
  EXPECT_EQ(f.eval(c).violation, Violation::kReverse);
  // Curvature beyond tan(0.6)/2.7 = 0.253 1/m at low speed (yaw rate within limit).
  Fixture slow(straight_road(-20, 400, -30, 30, 1, 1), 1.0);
  EXPECT_EQ(slow.eval(constant(1.0, 0.3)).violation, Violation::kCurvature);
  // Yaw rate 10 m/s · 0.1 1/m = 1 rad/s > 0.8.
  EXPECT_EQ(f.eval(constant(10.0, 0.1)).violation, Violation::kYawRate);
  // A steering step from 0 to 0.1 1/m at step 4: steer rate atan(0.27) / 0.3 s = 0.88 rad/s.
  Fixture medium(straight_road(-20, 400, -10, 10, 5, 5), 5.0);
  c = constant(5.0);
  for (std::size_t i = 4; i < c.size(); ++i) c[i] = planner::control_from_arc(1.5, 0.1);
  EXPECT_EQ(medium.eval(c).violation, Violation::kSteerRate);
}

TEST(Evaluator, SteeringAccelerationLimitRejectsOnlyTrajectoriesOverIt) {
  // A steering ramp from step 4: κ rises by 0.006 1/m per step at 5 m/s, so δ changes by about
  // 0.0162 rad per 0.3 s step (0.054 rad/s, far within the steering-rate limit) and δ̈ at the
  // ramp's start is about 0.0162 / 0.09 = 0.18 rad/s², 0 along the ramp.
  std::vector<Control> c = constant(5.0);
  for (std::size_t i = 4; i < c.size(); ++i) {
    c[i] = planner::control_from_arc(1.5, 0.006 * static_cast<double>(i - 3));
  }
  const double wheelbase = straight_road(-20, 400, -30, 30, 5, 5).ego.shape.wheelbase_m;
  const double d4 = std::atan(wheelbase * trajectory::arc_curvature(c[4]));
  const double accel = d4 / (0.3 * 0.3);  // δ_3 = δ_2 = 0
  ASSERT_GT(accel, 0.1);
  ASSERT_LT(accel, 0.3);
  auto with_limit = [&](double limit) {
    Fixture f(straight_road(-20, 400, -30, 30, 5, 5), 5.0);
    f.options.max_steer_accel_radps2 = limit;
    f.options.validate();
    return f.eval(c, false);
  };
  const auto off = with_limit(0.0);
  ASSERT_EQ(off.violation, Violation::kNone) << planner::to_string(off.violation);
  const auto over = with_limit(0.9 * accel);
  EXPECT_EQ(over.violation, Violation::kSteerAcceleration);
  EXPECT_EQ(over.violation_step, 4);
  const auto under = with_limit(1.1 * accel);
  EXPECT_EQ(under.violation, Violation::kNone) << planner::to_string(under.violation);
  EXPECT_EQ(under.total, off.total) << "a constraint, not a cost";
  // The prefix counts: a ramp that starts at step 0 is judged against δ_{−1} = δ_{−2} = 0.
  std::vector<Control> early = constant(5.0);
  for (std::size_t i = 0; i < early.size(); ++i) {
    early[i] = planner::control_from_arc(1.5, 0.006 * static_cast<double>(i + 1));
  }
  Fixture g(straight_road(-20, 400, -30, 30, 5, 5), 5.0);
  g.options.max_steer_accel_radps2 = 0.9 * accel;
  const auto e = g.eval(early, false);
  EXPECT_EQ(e.violation, Violation::kSteerAcceleration);
  EXPECT_EQ(e.violation_step, 0);
  EXPECT_STREQ(planner::to_string(Violation::kSteerAcceleration), "steer_acceleration");
  Options bad;
  bad.max_steer_accel_radps2 = -1.0;
  try {
    bad.validate();
    FAIL() << "max_steer_accel = -1 accepted";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("planner.max_steer_accel"), std::string::npos);
  }
}

TEST(Evaluator, ReversingOnlyWhenAllowed) {
  world::Snapshot s = straight_road(-40, 400, -10, 10, 0, 0);
  Fixture f(s, 0.0);
  std::vector<Control> c(24, Control{-0.0001, 0.0});
  EXPECT_EQ(f.eval(c).violation, Violation::kReverse);
  s.ego.limits.allow_reverse = true;
  Fixture g(s, 0.0);
  EXPECT_NE(g.eval(c).violation, Violation::kReverse);
}

TEST(Evaluator, CollisionAndAreaAreHardConstraints) {
  world::Snapshot s = straight_road(-20, 400, -1.75, 1.75, 10, 10);
  s.obstacles.push_back(parked_car("p", 50.0, 0.0));
  Fixture f(s);
  auto e = f.eval(constant(10.0));
  EXPECT_EQ(e.violation, Violation::kCollision);
  EXPECT_GE(e.violation_step, 4) << "reached after about 45 m";
  // Leaving the lane sideways.
  Fixture g(straight_road(-20, 400, -1.75, 1.75, 10, 10));
  auto c = constant(10.0);
  for (std::size_t i = 2; i < 8; ++i) c[i] = planner::control_from_arc(3.0, 0.05);
  EXPECT_EQ(g.eval(c).violation, Violation::kDrivingArea);
}

TEST(Evaluator, ObstacleCostGrowsWhenPassingCloserAndFaster) {
  // A 300 m long barrier beside the lane, so every pose sees the same gap.
  auto barrier = [](double y) {
    world::Obstacle o;
    o.id = "barrier";
    o.is_static = true;
    o.shape = geometry::oriented_box({0.0, 0.0, 0.0}, 300.0, 1.0);
    o.predicted = {{140.0, y, 0.0}};
    return o;
  };
  world::Snapshot s = straight_road(-20, 400, -6, 6, 8, 8);
  s.obstacles.push_back(barrier(2.5));  // inner edge 2.0 m left of the lane centre
  Fixture f(s, 8.0);
  const auto near = f.eval(constant(8.0));
  ASSERT_EQ(near.violation, Violation::kNone);
  s.obstacles[0].predicted[0].y = 3.0;
  Fixture g(s, 8.0);
  const auto far = g.eval(constant(8.0));
  ASSERT_EQ(far.violation, Violation::kNone);
  EXPECT_GT(cost(near, CostTerm::kObstacle), cost(far, CostTerm::kObstacle));
  EXPECT_NEAR(far.min_clearance_m - near.min_clearance_m, 0.5, 1e-6);
  // Faster along the same barrier: the safe distance grows with speed, so does the cost.
  s.obstacles[0].predicted[0].y = 2.5;
  s.mode.speed_limit_mps = 20;
  Fixture h(s, 12.0);
  const auto fast = h.eval(constant(12.0));
  ASSERT_EQ(fast.violation, Violation::kNone);
  EXPECT_NEAR(fast.min_clearance_m, near.min_clearance_m, 1e-9);
  EXPECT_GT(cost(fast, CostTerm::kObstacle), cost(near, CostTerm::kObstacle));
}

TEST(Evaluator, LateralBiasOrientationAndStopLine) {
  world::Snapshot s = straight_road(-20, 400, -6, 6, 10, 10);
  s.ego.pose.y = 1.0;
  Fixture f(s);
  const auto off = f.eval(constant(10.0));
  ASSERT_EQ(off.violation, Violation::kNone);
  EXPECT_NEAR(cost(off, CostTerm::kLateralBias), 1.0, 1e-9) << "1 m off, scale 1 m";
  s.mode.lateral_bias_m = 1.0;
  Fixture g(s);
  EXPECT_NEAR(cost(g.eval(constant(10.0)), CostTerm::kLateralBias), 0.0, 1e-9);
  // Heading 0.1 rad against the lane.
  s.ego.pose.yaw_rad = 0.02;
  Fixture h(s);
  EXPECT_GT(cost(h.eval(constant(10.0), false), CostTerm::kOrientation), 0.0);
  // Stop line 40 m ahead of the start: constant 10 m/s crosses it.
  s = straight_road(-20, 400, -6, 6, 10, 10);
  s.mode.stop_line = world::StopLine{60.0, "red"};
  Fixture k(s);
  ASSERT_TRUE(k.scene.stop_line_enforced);
  const auto crossing = k.eval(constant(10.0));
  EXPECT_EQ(crossing.violation, Violation::kStopLine);
  const auto full = k.eval(constant(10.0), false);
  EXPECT_GT(cost(full, CostTerm::kHalting), 0.0);
}

TEST(Evaluator, StopLineTooCloseToStopIsNotEnforced) {
  world::Snapshot s = straight_road(-20, 400, -6, 6, 13, 13);
  s.mode.stop_line = world::StopLine{25.0, "yellow"};  // 1.5 m ahead of the bumper at 13 m/s
  Fixture f(s, 13.0);
  EXPECT_FALSE(f.scene.stop_line_enforced);
}

TEST(Sampler, SamplesRespectInternalLimits) {
  world::Snapshot s = straight_road(-20, 400, -1.75, 5.25, 8, 12);
  Fixture f(s, 8.0);
  const planner::Sampler sampler(f.scene);
  EXPECT_LE(sampler.lateral_min_m(), -0.5);
  EXPECT_GE(sampler.lateral_max_m(), 3.0);
  Rng rng = make_stream(7, 0);
  std::vector<Control> c(24);
  int valid = 0;
  for (int k = 0; k < 200; ++k) {
    const planner::SampleSpec spec = k == 0 ? sampler.nominal() : sampler.draw(rng);
    sampler.generate(spec, rng, c);
    const auto e = f.eval(c);
    EXPECT_TRUE(e.violation == Violation::kNone || e.violation == Violation::kDrivingArea ||
                e.violation == Violation::kCollision)
        << "sample " << k << " broke an internal limit: " << planner::to_string(e.violation)
        << " at step " << e.violation_step;
    valid += e.violation == Violation::kNone ? 1 : 0;
  }
  EXPECT_GT(valid, 120) << "most samples on an empty road are valid";
}

}  // namespace
}  // namespace swarmdrive::test

namespace swarmdrive::test {
namespace {

TEST(Evaluator, RectangleFastPathMatchesGeneralPolygon) {
  // The same rotated car, once as a rectangle (closed-form distance) and once with an extra
  // vertex on one edge (general polygon loop): identical clearances and costs.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> y(2.4, 4.0);
  std::uniform_real_distribution<double> yaw(-0.6, 0.6);
  for (int k = 0; k < 20; ++k) {
    world::Snapshot s = straight_road(-20, 400, -8, 8, 8, 8);
    world::Obstacle box = parked_car("car", 35.0, y(rng), yaw(rng));
    world::Obstacle poly = box;
    const Vec2 a = poly.shape.vertices[0];
    const Vec2 b = poly.shape.vertices[1];
    poly.shape.vertices.insert(poly.shape.vertices.begin() + 1, 0.5 * (a + b));
    s.obstacles = {box};
    Fixture f(s, 8.0);
    ASSERT_GE(f.scene.steps[1].half[0].x(), 0.0) << "detected as a rectangle";
    s.obstacles = {poly};
    Fixture g(s, 8.0);
    ASSERT_LT(g.scene.steps[1].half[0].x(), 0.0) << "general polygon";
    const auto e1 = f.eval(constant(8.0), false);
    const auto e2 = g.eval(constant(8.0), false);
    EXPECT_EQ(e1.violation, e2.violation);
    EXPECT_NEAR(e1.min_clearance_m, e2.min_clearance_m, 1e-9);
    EXPECT_NEAR(cost(e1, CostTerm::kObstacle), cost(e2, CostTerm::kObstacle), 1e-9);
  }
}

TEST(Evaluator, CheckModeCullingIsExactAmongManyObstacles) {
  // Crowded road (rectangles and general polygons on both sides and in the lane, so every pose
  // has many candidates and the culling bounds decide often): the check mode's verdict, costs
  // and total equal the full evaluation's bit for bit.
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> x(0.0, 160.0);
  std::uniform_real_distribution<double> y(-7.0, 7.0);
  std::uniform_real_distribution<double> yaw(-0.5, 0.5);
  std::uniform_real_distribution<double> speed(4.0, 13.0);
  std::uniform_real_distribution<double> curvature(-0.01, 0.01);
  int valid = 0;
  int collided = 0;
  int with_obstacle_cost = 0;
  for (int scene_k = 0; scene_k < 16; ++scene_k) {
    world::Snapshot s = straight_road(-20, 400, -8, 8, 8, 8);
    for (int o = 0; o < 40; ++o) {
      world::Obstacle car = parked_car("car" + std::to_string(o), x(rng), y(rng), yaw(rng));
      if (o % 5 == 0) {  // a general polygon: an extra vertex on one edge
        const Vec2 a = car.shape.vertices[0];
        const Vec2 b = car.shape.vertices[1];
        car.shape.vertices.insert(car.shape.vertices.begin() + 1, 0.5 * (a + b));
      }
      if (std::abs(car.predicted.front().y) < 2.5 && car.predicted.front().x < 12.0) {
        continue;  // not on top of the ego
      }
      s.obstacles.push_back(car);
    }
    const double v0 = speed(rng);  // constant speed from the start: internally valid
    Fixture f(s, v0);
    for (int k = 0; k < 60; ++k) {
      const auto c = constant(v0, curvature(rng));
      const auto early = f.eval(c, true);
      const auto full = f.eval(c, false);
      ASSERT_EQ(early.violation, full.violation) << "scene " << scene_k << " k " << k;
      ASSERT_EQ(early.violation_step, full.violation_step);
      collided += full.violation == Violation::kCollision ? 1 : 0;
      if (full.violation != Violation::kNone) {
        continue;
      }
      ++valid;
      with_obstacle_cost += cost(full, CostTerm::kObstacle) > 0.0 ? 1 : 0;
      for (std::size_t t = 0; t < planner::kNumCostTerms; ++t) {
        ASSERT_EQ(early.costs[t], full.costs[t]) << "term " << t;
      }
      ASSERT_EQ(early.total, full.total);
    }
  }
  EXPECT_GT(valid, 40);
  EXPECT_GT(collided, 20);
  EXPECT_GT(with_obstacle_cost, 40);
}

}  // namespace
}  // namespace swarmdrive::test

namespace swarmdrive::test {
namespace {

/// A car 10 m behind the ego in its lane, 2 m/s faster: its constant-speed prediction runs into
/// an ego holding 10 m/s after about 3.4 s.
world::Obstacle faster_car_behind(bool reacts_to_ego) {
  world::Obstacle o;
  o.id = "behind";
  o.shape = geometry::oriented_box({0.0, 0.0, 0.0}, 4.5, 1.8);
  o.speed_mps = 12.0;
  o.prediction_dt_s = 0.3;
  for (int k = 0; k <= 25; ++k) o.predicted.push_back({-10.0 + 12.0 * 0.3 * k, 0.0, 0.0});
  o.reacts_to_ego = reacts_to_ego;
  return o;
}

TEST(EvaluatorFollowers, OnlyRoadUsersThatReactToTheEgoAreLeftOut) {
  for (const bool reacts : {true, false}) {
    world::Snapshot s = straight_road(-60.0, 200.0, -1.75, 1.75, 10.0, 10.0);
    s.obstacles.push_back(faster_car_behind(reacts));
    Fixture f(s);
    const planner::Evaluation ev = f.eval(constant(10.0), false);
    if (reacts) {
      // A follower keeps its distance itself: left out, the trajectory is valid.
      ASSERT_EQ(f.scene.followers, std::vector<int>{0});
      EXPECT_EQ(ev.violation, Violation::kNone);
    } else {
      // It cannot see the ego (e.g. SUMO has the ego on another lane): it counts.
      EXPECT_TRUE(f.scene.followers.empty());
      EXPECT_EQ(ev.violation, Violation::kCollision);
      EXPECT_GT(ev.violation_step, 8);  // not before ~3.4 s (pose 11)
    }
  }
}

}  // namespace
}  // namespace swarmdrive::test
