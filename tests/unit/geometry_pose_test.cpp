#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "geometry_random.hpp"
#include "swarmdrive/geometry/pose.hpp"

namespace swarmdrive::geometry {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kTrials = 2000;

void expect_pose_near(const Pose2& actual, const Pose2& expected, double tol) {
  EXPECT_NEAR(actual.x, expected.x, tol);
  EXPECT_NEAR(actual.y, expected.y, tol);
  EXPECT_NEAR(wrap_angle(actual.yaw_rad - expected.yaw_rad), 0.0, tol);
}

TEST(GeometryPose, WrapAngleLandsInHalfOpenRangeAndKeepsTheAngle) {
  std::mt19937 rng(11);
  for (int t = 0; t < kTrials; ++t) {
    const double a = test::uniform(rng, -1000.0, 1000.0);
    const double w = wrap_angle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    // a - w is a whole number of turns.
    const double turns = (a - w) / (2.0 * kPi);
    EXPECT_NEAR(turns, std::round(turns), 1e-9) << "a = " << a;
  }
  EXPECT_EQ(wrap_angle(kPi), kPi);
  EXPECT_EQ(wrap_angle(-kPi), kPi);
  EXPECT_EQ(wrap_angle(0.0), 0.0);
  EXPECT_NEAR(wrap_angle(2.5 * kPi), 0.5 * kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-2.5 * kPi), -0.5 * kPi, 1e-12);
}

TEST(GeometryPose, ComposeWithInverseIsIdentity) {
  std::mt19937 rng(12);
  const Pose2 identity{};
  for (int t = 0; t < kTrials; ++t) {
    const Pose2 a = test::random_pose(rng, 500.0);
    expect_pose_near(compose(a, inverse(a)), identity, 1e-9);
    expect_pose_near(compose(inverse(a), a), identity, 1e-9);
    expect_pose_near(inverse(inverse(a)), a, 1e-9);
  }
}

TEST(GeometryPose, BetweenRecoversTheRelativePose) {
  std::mt19937 rng(13);
  for (int t = 0; t < kTrials; ++t) {
    const Pose2 a = test::random_pose(rng, 500.0);
    const Pose2 b = test::random_pose(rng, 50.0);
    expect_pose_near(between(a, compose(a, b)), b, 1e-9);
    const Pose2 c = test::random_pose(rng, 500.0);
    expect_pose_near(compose(a, between(a, c)), c, 1e-9);
  }
}

TEST(GeometryPose, ComposeIsAssociativeAndMatchesPointMapping) {
  std::mt19937 rng(14);
  for (int t = 0; t < kTrials; ++t) {
    const Pose2 a = test::random_pose(rng, 100.0);
    const Pose2 b = test::random_pose(rng, 100.0);
    const Pose2 c = test::random_pose(rng, 100.0);
    expect_pose_near(compose(compose(a, b), c), compose(a, compose(b, c)), 1e-9);
    const Vec2 v(test::uniform(rng, -20.0, 20.0), test::uniform(rng, -20.0, 20.0));
    const Vec2 direct = to_world(compose(a, b), v);
    const Vec2 chained = to_world(a, to_world(b, v));
    EXPECT_NEAR((direct - chained).norm(), 0.0, 1e-9);
    // Rigid motion: distances are preserved.
    const Vec2 u(test::uniform(rng, -20.0, 20.0), test::uniform(rng, -20.0, 20.0));
    EXPECT_NEAR((to_world(a, u) - to_world(a, v)).norm(), (u - v).norm(), 1e-9);
    EXPECT_NEAR((compose(a, b).position() - to_world(a, b.position())).norm(), 0.0, 1e-9);
  }
}

TEST(GeometryPose, HeadingIsTheUnitVectorOfYawAndForwardOfToWorld) {
  std::mt19937 rng(15);
  for (int t = 0; t < kTrials; ++t) {
    const Pose2 p = test::random_pose(rng, 100.0);
    EXPECT_NEAR(p.heading().norm(), 1.0, 1e-12);
    EXPECT_NEAR(wrap_angle(std::atan2(p.heading().y(), p.heading().x()) - p.yaw_rad), 0.0, 1e-12);
    const Vec2 ahead = to_world(p, Vec2(1.0, 0.0)) - p.position();
    EXPECT_NEAR((ahead - p.heading()).norm(), 0.0, 1e-12);
    const Vec2 left = to_world(p, Vec2(0.0, 1.0)) - p.position();
    EXPECT_NEAR(cross(p.heading(), left), 1.0, 1e-12);  // +y local is to the left
  }
}

}  // namespace
}  // namespace swarmdrive::geometry
