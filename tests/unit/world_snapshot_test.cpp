// world::validate and world::predicted_pose.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "swarmdrive/world/snapshot.hpp"

namespace swarmdrive::world {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;

Polygon square(double half) {
  return {{{-half, -half}, {half, -half}, {half, half}, {-half, half}}};
}

/// A small valid snapshot: ego on a straight lane, one moving and one static obstacle.
Snapshot valid_snapshot() {
  Snapshot s;
  s.ego.pose = {0.0, 0.0, 0.0};
  s.ego.speed_mps = 5.0;
  Obstacle moving;
  moving.id = "car";
  moving.shape = square(1.0);
  moving.predicted = {{20.0, 0.0, 0.0}, {21.5, 0.0, 0.0}, {23.0, 0.0, 0.0}};
  Obstacle parked;
  parked.id = "parked";
  parked.shape = square(1.0);
  parked.is_static = true;
  parked.predicted = {{30.0, -3.0, 0.0}};
  s.obstacles = {moving, parked};
  s.area.rings = {{{{-10.0, -2.0}, {100.0, -2.0}, {100.0, 2.0}, {-10.0, 2.0}}}};
  s.area.reference.points = {{-10.0, 0.0}, {100.0, 0.0}};
  return s;
}

/// Expects validate() to fail with a message that starts with `path` + ": ".
void expect_invalid(const Snapshot& s, const std::string& path) {
  const std::string message = validate(s);
  EXPECT_EQ(message.rfind(path + ": ", 0), 0U)
      << "expected a message about " << path << ", got \"" << message << "\"";
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

TEST(WorldValidate, AcceptsAValidSnapshot) {
  EXPECT_EQ(validate(valid_snapshot()), "");
}

TEST(WorldValidate, AcceptsDefaultsWithAreaAndReference) {
  Snapshot s;
  s.area = valid_snapshot().area;
  EXPECT_EQ(validate(s), "");
}

TEST(WorldValidate, RejectsBowTieObstacle) {
  Snapshot s = valid_snapshot();
  s.obstacles[1].shape = {{{0.0, 0.0}, {2.0, 2.0}, {2.0, 0.0}, {0.0, 2.0}}};
  expect_invalid(s, "obstacles[1].shape");
  EXPECT_NE(validate(s).find("self-intersects"), std::string::npos) << validate(s);
}

TEST(WorldValidate, RejectsPolygonsWithFewerThanThreeVertices) {
  for (const int n : {0, 1, 2}) {
    Snapshot s = valid_snapshot();
    s.obstacles[0].shape.vertices.resize(static_cast<std::size_t>(n), {1.0, 1.0});
    expect_invalid(s, "obstacles[0].shape");
    EXPECT_NE(validate(s).find(">= 3 vertices, got " + std::to_string(n)), std::string::npos);
  }
}

TEST(WorldValidate, RejectsZeroAreaPolygon) {
  Snapshot s = valid_snapshot();
  s.obstacles[0].shape = {{{0.0, 0.0}, {1.0, 0.0}, {2.0, 0.0}}};
  expect_invalid(s, "obstacles[0].shape");
}

TEST(WorldValidate, RejectsBadAreaRings) {
  Snapshot s = valid_snapshot();
  s.area.rings.push_back({{{0.0, 0.0}, {2.0, 2.0}, {2.0, 0.0}, {0.0, 2.0}}});
  expect_invalid(s, "area.rings[1]");
  s.area.rings.clear();
  expect_invalid(s, "area.rings");
}

TEST(WorldValidate, RejectsShortOrDegenerateReference) {
  Snapshot s = valid_snapshot();
  s.area.reference.points = {{0.0, 0.0}};
  expect_invalid(s, "area.reference");
  s.area.reference.points = {{0.0, 0.0}, {5.0, 0.0}, {5.0, 0.0}, {9.0, 0.0}};
  expect_invalid(s, "area.reference[2]");
  s.area.reference.points = {{0.0, 0.0}, {kNan, 0.0}};
  expect_invalid(s, "area.reference[1]");
}

TEST(WorldValidate, RejectsEmptyAndInconsistentPredictions) {
  Snapshot s = valid_snapshot();
  s.obstacles[0].predicted.clear();
  expect_invalid(s, "obstacles[0].predicted");
  s = valid_snapshot();
  s.obstacles[1].predicted.push_back({31.0, -3.0, 0.0});  // static with two poses
  expect_invalid(s, "obstacles[1].predicted");
}

TEST(WorldValidate, RejectsMissingAndDuplicateIds) {
  Snapshot s = valid_snapshot();
  s.obstacles[1].id = "car";
  expect_invalid(s, "obstacles[1].id");
  s.obstacles[1].id.clear();
  expect_invalid(s, "obstacles[1].id");
}

TEST(WorldValidate, NamesNonFiniteFields) {
  struct Case {
    std::string path;
    std::function<void(Snapshot&)> spoil;
  };
  const Case cases[] = {
      {"time_s", [](Snapshot& s) { s.time_s = kNan; }},
      {"ego.pose", [](Snapshot& s) { s.ego.pose.yaw_rad = kInf; }},
      {"ego.speed_mps", [](Snapshot& s) { s.ego.speed_mps = kNan; }},
      {"ego.accel_mps2", [](Snapshot& s) { s.ego.accel_mps2 = -kInf; }},
      {"ego.yaw_rate_radps", [](Snapshot& s) { s.ego.yaw_rate_radps = kNan; }},
      {"ego.past_poses[1]",
       [](Snapshot& s) {
         s.ego.past_poses = {{-2.0, 0.0, 0.0}, {kNan, 0.0, 0.0}};
       }},
      {"obstacles[0].predicted[2]", [](Snapshot& s) { s.obstacles[0].predicted[2].y = kNan; }},
      {"obstacles[1].shape[3]", [](Snapshot& s) { s.obstacles[1].shape.vertices[3].x() = kInf; }},
      {"obstacles[0].speed_mps", [](Snapshot& s) { s.obstacles[0].speed_mps = kNan; }},
      {"area.rings[0][2]", [](Snapshot& s) { s.area.rings[0].vertices[2].y() = kNan; }},
      {"mode.desired_speed_mps", [](Snapshot& s) { s.mode.desired_speed_mps = kInf; }},
      {"mode.lateral_bias_m", [](Snapshot& s) { s.mode.lateral_bias_m = kNan; }},
      {"mode.stop_line.s_m",
       [](Snapshot& s) {
         s.mode.stop_line = StopLine{kNan, "red"};
       }},
  };
  for (const Case& c : cases) {
    Snapshot s = valid_snapshot();
    c.spoil(s);
    SCOPED_TRACE(c.path);
    expect_invalid(s, c.path);
  }
}

TEST(WorldValidate, NamesNonPositiveDimensionsAndLimits) {
  struct Case {
    std::string path;
    std::function<void(Snapshot&)> spoil;
  };
  const Case cases[] = {
      {"ego.past_dt_s", [](Snapshot& s) { s.ego.past_dt_s = 0.0; }},
      {"ego.shape.length_m", [](Snapshot& s) { s.ego.shape.length_m = 0.0; }},
      {"ego.shape.width_m", [](Snapshot& s) { s.ego.shape.width_m = -1.8; }},
      {"ego.shape.wheelbase_m", [](Snapshot& s) { s.ego.shape.wheelbase_m = 0.0; }},
      {"ego.shape.rear_overhang_m", [](Snapshot& s) { s.ego.shape.rear_overhang_m = -0.1; }},
      {"ego.shape", [](Snapshot& s) { s.ego.shape.wheelbase_m = 4.0; }},  // axle beyond bumper
      {"ego.limits.max_accel_mps2", [](Snapshot& s) { s.ego.limits.max_accel_mps2 = 0.0; }},
      {"ego.limits.max_decel_mps2", [](Snapshot& s) { s.ego.limits.max_decel_mps2 = -4.0; }},
      {"ego.limits.max_jerk_mps3", [](Snapshot& s) { s.ego.limits.max_jerk_mps3 = 0.0; }},
      {"ego.limits.max_yaw_rate_radps", [](Snapshot& s) { s.ego.limits.max_yaw_rate_radps = 0.0; }},
      {"ego.limits.max_steer_rad", [](Snapshot& s) { s.ego.limits.max_steer_rad = 0.0; }},
      {"ego.limits.max_steer_rad", [](Snapshot& s) { s.ego.limits.max_steer_rad = 1.6; }},
      {"ego.limits.max_steer_rate_radps",
       [](Snapshot& s) { s.ego.limits.max_steer_rate_radps = 0.0; }},
      {"obstacles[0].prediction_dt_s", [](Snapshot& s) { s.obstacles[0].prediction_dt_s = 0.0; }},
      {"mode.desired_speed_mps", [](Snapshot& s) { s.mode.desired_speed_mps = -1.0; }},
      {"mode.speed_limit_mps", [](Snapshot& s) { s.mode.speed_limit_mps = -1.0; }},
      {"mode.stop_line.s_m",
       [](Snapshot& s) {
         s.mode.stop_line = StopLine{-1.0, "red"};
       }},
  };
  for (const Case& c : cases) {
    Snapshot s = valid_snapshot();
    c.spoil(s);
    SCOPED_TRACE(c.path);
    expect_invalid(s, c.path);
  }
}

TEST(WorldValidate, ReportsTheFirstProblemOnly) {
  Snapshot s = valid_snapshot();
  s.ego.speed_mps = kNan;
  s.obstacles[0].predicted.clear();
  const std::string message = validate(s);
  EXPECT_EQ(message.rfind("ego.speed_mps: ", 0), 0U) << message;
  EXPECT_EQ(message.find("obstacles"), std::string::npos) << message;
}

// ---------------------------------------------------------------------------------------------

Obstacle moving_obstacle() {
  Obstacle o;
  o.id = "car";
  o.shape = square(1.0);
  o.prediction_dt_s = 0.5;
  o.predicted = {{0.0, 0.0, 0.0}, {1.0, 2.0, 0.4}, {3.0, 2.0, 0.8}};
  return o;
}

void expect_pose_near(const Pose2& a, const Pose2& b, double tol = 1e-12) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(geometry::wrap_angle(a.yaw_rad - b.yaw_rad), 0.0, tol);
}

TEST(WorldPredictedPose, ExactAtPredictionTimes) {
  const Obstacle o = moving_obstacle();
  for (std::size_t k = 0; k < o.predicted.size(); ++k) {
    const Pose2 p = predicted_pose(o, static_cast<double>(k) * o.prediction_dt_s);
    EXPECT_EQ(p.x, o.predicted[k].x);
    EXPECT_EQ(p.y, o.predicted[k].y);
    EXPECT_EQ(p.yaw_rad, o.predicted[k].yaw_rad);
  }
}

TEST(WorldPredictedPose, ExactAtGridTimesOfAnotherStepCount) {
  // The planner asks at t = i·0.3 for i = 0..24: rounding must not blur grid poses.
  Obstacle o;
  o.id = "car";
  o.shape = square(1.0);
  o.prediction_dt_s = 0.3;
  for (int k = 0; k < 26; ++k) o.predicted.push_back({10.0 + 3.9 * k, 3.5, 0.1 * k});
  for (int i = 0; i < 26; ++i) {
    const Pose2 p = predicted_pose(o, i * 0.3);
    EXPECT_EQ(p.x, o.predicted[static_cast<std::size_t>(i)].x) << i;
    EXPECT_EQ(p.yaw_rad, o.predicted[static_cast<std::size_t>(i)].yaw_rad) << i;
  }
}

TEST(WorldPredictedPose, InterpolatesLinearlyBetweenPredictions) {
  const Obstacle o = moving_obstacle();
  expect_pose_near(predicted_pose(o, 0.25), {0.5, 1.0, 0.2});
  expect_pose_near(predicted_pose(o, 0.125), {0.25, 0.5, 0.1});
  expect_pose_near(predicted_pose(o, 0.75), {2.0, 2.0, 0.6});
  expect_pose_near(predicted_pose(o, 0.9), {2.6, 2.0, 0.72});
}

TEST(WorldPredictedPose, HoldsTheFirstBeforeAndTheLastAfter) {
  const Obstacle o = moving_obstacle();
  expect_pose_near(predicted_pose(o, -1.0), o.predicted.front(), 0.0);
  expect_pose_near(predicted_pose(o, 1.0), o.predicted.back(), 0.0);
  expect_pose_near(predicted_pose(o, 100.0), o.predicted.back(), 0.0);
  expect_pose_near(predicted_pose(o, kInf), o.predicted.back(), 0.0);
}

TEST(WorldPredictedPose, StaticAndSinglePoseObstaclesNeverMove) {
  Obstacle o = moving_obstacle();
  o.is_static = true;
  o.predicted = {{5.0, -3.0, 1.0}};
  for (const double t : {0.0, 0.1, 3.0, 1e6})
    expect_pose_near(predicted_pose(o, t), {5.0, -3.0, 1.0}, 0.0);
  o.is_static = false;
  expect_pose_near(predicted_pose(o, 2.0), {5.0, -3.0, 1.0}, 0.0);
}

TEST(WorldPredictedPose, InterpolatesYawTheShortWayRound) {
  Obstacle o = moving_obstacle();
  o.prediction_dt_s = 1.0;
  o.predicted = {{0.0, 0.0, kPi - 0.1}, {0.0, 1.0, -kPi + 0.1}};
  const Pose2 mid = predicted_pose(o, 0.5);
  EXPECT_NEAR(std::abs(mid.yaw_rad), kPi, 1e-12);
  const Pose2 quarter = predicted_pose(o, 0.25);
  EXPECT_NEAR(quarter.yaw_rad, kPi - 0.05, 1e-12);
}

TEST(WorldPredictedPose, ThrowsWithoutPredictions) {
  Obstacle o = moving_obstacle();
  o.predicted.clear();
  EXPECT_THROW(predicted_pose(o, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace swarmdrive::world
