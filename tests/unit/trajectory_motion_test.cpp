// sample_motion: the motion between the poses with a continuous speed profile.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "swarmdrive/trajectory/rollout.hpp"

namespace swarmdrive::trajectory {
namespace {

struct Case {
  Pose2 start;
  std::vector<Control> controls;
  Prefix prefix;
};

Case random_case(std::mt19937& rng) {
  std::uniform_real_distribution<double> speed(0.0, 20.0);
  std::uniform_real_distribution<double> kappa(-0.05, 0.05);
  std::uniform_real_distribution<double> dv(-1.0, 1.0);
  Case c;
  c.start = {speed(rng), speed(rng), kappa(rng) * 20.0};
  double v = speed(rng);
  c.prefix = prefix_from_state(v, 0.0, 0.0, 0.3);
  for (int i = 0; i < 24; ++i) {
    v = std::max(0.5, v + dv(rng));
    c.controls.push_back({v * 0.3, kappa(rng)});
  }
  return c;
}

TEST(SampleMotion, GridPosesAreTheRolloutPoses) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 50; ++trial) {
    const Case c = random_case(rng);
    std::vector<Pose2> poses(c.controls.size() + 1);
    rollout(c.start, c.controls, poses);
    for (std::size_t i = 0; i <= c.controls.size(); ++i) {
      const MotionSample m = sample_motion(c.start, c.controls, 0.3, c.prefix, 0.3 * i);
      EXPECT_NEAR(m.pose.x, poses[i].x, 1e-9);
      EXPECT_NEAR(m.pose.y, poses[i].y, 1e-9);
      EXPECT_NEAR(geometry::wrap_angle(m.pose.yaw_rad - poses[i].yaw_rad), 0.0, 1e-9);
    }
  }
}

TEST(SampleMotion, SpeedIsContinuousAndMatchesTheDistanceTravelled) {
  std::mt19937 rng(2);
  for (int trial = 0; trial < 50; ++trial) {
    const Case c = random_case(rng);
    const double h = 1e-4;
    double prev_speed = sample_motion(c.start, c.controls, 0.3, c.prefix, 0.0).speed_mps;
    Pose2 prev = c.start;
    for (double t = 0.01; t < 0.3 * 24 - 0.01; t += 0.01) {
      const MotionSample m = sample_motion(c.start, c.controls, 0.3, c.prefix, t);
      // Continuous speed: no jumps between 10 ms samples beyond |a|·dt.
      EXPECT_LT(std::abs(m.speed_mps - prev_speed), 0.01 * 30.0) << "t " << t;
      prev_speed = m.speed_mps;
      // The speed is the derivative of the distance along the path.
      const MotionSample a = sample_motion(c.start, c.controls, 0.3, c.prefix, t - h);
      const MotionSample b = sample_motion(c.start, c.controls, 0.3, c.prefix, t + h);
      const double ds = (b.pose.position() - a.pose.position()).norm() / (2.0 * h);
      EXPECT_NEAR(ds, m.speed_mps, 1e-3) << "t " << t;
      // The acceleration is the derivative of the speed, and continuous too (no jumps at the
      // step boundaries: the executed jerk stays bounded).
      // (1e-2: the central difference straddles the jerk's jumps at the step boundaries)
      EXPECT_NEAR((b.speed_mps - a.speed_mps) / (2.0 * h), m.accel_mps2, 1e-2) << "t " << t;
      EXPECT_LT(std::abs(b.accel_mps2 - a.accel_mps2), 2.0 * h * 200.0) << "t " << t;
      prev = m.pose;
    }
  }
}

TEST(SampleMotion, ConstantSpeedIsUniformMotion) {
  const std::vector<Control> c(24, Control{3.0, 0.02});
  const Prefix prefix{{3.0, 0.02}, {3.0, 0.02}};
  for (double t = 0.0; t <= 7.2; t += 0.05) {
    const MotionSample m = sample_motion({}, c, 0.3, prefix, t);
    EXPECT_NEAR(m.speed_mps, arc_length(c[0]) / 0.3, 1e-12);
    EXPECT_NEAR(m.accel_mps2, 0.0, 1e-9);
    const Pose2 p = pose_at({}, c, 0.3, t);
    EXPECT_NEAR(m.pose.x, p.x, 1e-9);
    EXPECT_NEAR(m.pose.y, p.y, 1e-9);
  }
}

}  // namespace
}  // namespace swarmdrive::trajectory
