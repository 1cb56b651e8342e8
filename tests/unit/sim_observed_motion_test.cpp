// sim::ObservedMotion: the baseline ego's acceleration, jerk and yaw rate are finite differences
// of SUMO's speed and heading over the planner's Δt; its pose is the rear axle behind SUMO's
// front-bumper position.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "swarmdrive/geometry/pose.hpp"
#include "swarmdrive/sim/observed_motion.hpp"

namespace swarmdrive::sim {
namespace {

constexpr double kDt = 0.3;
constexpr double kStep = 0.05;

sumo::VehicleInfo at(double x, double y, double yaw, double speed) {
  sumo::VehicleInfo v;
  v.id = "ego";
  v.front = {x, y, yaw};
  v.speed_mps = speed;
  v.length_m = 4.5;
  v.width_m = 1.8;
  v.lane_id = "e_0";
  return v;
}

TEST(ObservedMotion, RearAxleBehindTheFrontBumper) {
  const ObservedMotion m(at(10.0, 5.0, std::numbers::pi / 2.0, 3.0), kDt, kStep, 0.0);
  // shape_from_sumo: rear overhang 0.22 · 4.5 = 0.99 m, so the rear axle is 3.51 m behind.
  EXPECT_NEAR(m.pose().x, 10.0, 1e-12);
  EXPECT_NEAR(m.pose().y, 5.0 - 3.51, 1e-12);
  const sumo::EgoTrack t = m.track();
  ASSERT_EQ(t.past_poses.size(), 2u);
  // Straight at 3 m/s before: −2Δt is 1.8 m back, −Δt 0.9 m back.
  EXPECT_NEAR(t.past_poses[0].y, 5.0 - 3.51 - 1.8, 1e-9);
  EXPECT_NEAR(t.past_poses[1].y, 5.0 - 3.51 - 0.9, 1e-9);
  EXPECT_DOUBLE_EQ(t.past_dt_s, kDt);
  EXPECT_EQ(t.speed_mps, 3.0);
}

TEST(ObservedMotion, ConstantAccelerationThenConstantSpeed) {
  // SUMO's speed ramps at 2 m/s² for 2 s, then stays.
  double v = 5.0;
  double x = 0.0;
  ObservedMotion m(at(x, 0.0, 0.0, v), kDt, kStep, 0.0);
  std::vector<ObservedMotion::Step> steps;
  for (int k = 1; k <= 80; ++k) {
    const double t = k * kStep;
    if (t <= 2.0 + 1e-9) v += 2.0 * kStep;
    x += v * kStep;
    steps.push_back(m.observe(at(x, 0.0, 0.0, v), t));
  }
  // Both windows inside the ramp (a from step 6, jerk from step 12): a = 2, jerk 0.
  EXPECT_NEAR(steps[15].accel_mps2, 2.0, 1e-9);
  EXPECT_NEAR(steps[15].jerk_mps3, 0.0, 1e-9);
  // Ramp start: the first step sees 0.1 m/s over Δt: a = 1/3, jerk = (1/3) / 0.3.
  EXPECT_NEAR(steps[0].accel_mps2, 0.1 / kDt, 1e-9);
  EXPECT_NEAR(steps[0].jerk_mps3, 0.1 / kDt / kDt, 1e-9);
  // Long after the ramp: all zero, speed 9 m/s, distance per step = speed · step.
  EXPECT_NEAR(steps.back().accel_mps2, 0.0, 1e-9);
  EXPECT_NEAR(steps.back().jerk_mps3, 0.0, 1e-9);
  EXPECT_NEAR(steps.back().speed_mps, 9.0, 1e-9);
  EXPECT_NEAR(steps.back().distance_m, 9.0 * kStep, 1e-9);
  // The end of the ramp is a jerk of −2 / 0.3 spread over one Δt.
  double min_jerk = 0.0;
  for (const auto& s : steps) min_jerk = std::min(min_jerk, s.jerk_mps3);
  EXPECT_LT(min_jerk, -2.0);
  EXPECT_GT(min_jerk, -2.0 / kDt - 1e-9);
}

TEST(ObservedMotion, YawRateOnACircle) {
  // Front bumper on a circle of radius 20 m at 10 m/s: yaw rate 0.5 rad/s, across ±π too.
  const double r = 20.0;
  const double w = 0.5;
  const auto pose_at = [&](double t) {
    const double phi = w * t;
    return at(r * std::cos(phi), r * std::sin(phi),
              geometry::wrap_angle(phi + 0.5 * std::numbers::pi), r * w);
  };
  ObservedMotion m(pose_at(0.0), kDt, kStep, 0.0);
  for (int k = 1; k <= 200; ++k) {
    const ObservedMotion::Step s = m.observe(pose_at(k * kStep), k * kStep);
    if (k >= 6) {
      EXPECT_NEAR(s.yaw_rate_radps, w, 1e-9) << "step " << k;
      EXPECT_NEAR(s.accel_mps2, 0.0, 1e-9);
    }
  }
  EXPECT_NEAR(m.track().yaw_rate_radps, w, 1e-9);
}

}  // namespace
}  // namespace swarmdrive::sim
