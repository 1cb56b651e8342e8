// Property tests of polar controls (eq. polar_control / transition_function): the exact-arc
// interpretation, control_between as the inverse of apply, split and control_from_curvature.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "swarmdrive/trajectory/control.hpp"

namespace swarmdrive::trajectory {
namespace {

using geometry::Vec2;
using geometry::wrap_angle;

constexpr int k_samples = 2000;
constexpr double k_pi = std::numbers::pi;

Pose2 random_pose(std::mt19937& rng) {
  std::uniform_real_distribution<double> xy(-200.0, 200.0);
  std::uniform_real_distribution<double> yaw(-k_pi, k_pi);
  return {xy(rng), xy(rng), yaw(rng)};
}

Control random_control(std::mt19937& rng) {
  std::uniform_real_distribution<double> l(-5.0, 5.0);
  std::uniform_real_distribution<double> kappa(-0.5, 0.5);
  return {l(rng), kappa(rng)};
}

/// A control whose arc has a well defined centre (|exact curvature| >= 0.01 1/m, |l| >= 0.1 m).
Control random_turning_control(std::mt19937& rng) {
  std::uniform_real_distribution<double> mag_l(0.1, 5.0);
  std::uniform_real_distribution<double> mag_kappa(0.01, 0.5);
  std::bernoulli_distribution sign(0.5);
  return {sign(rng) ? mag_l(rng) : -mag_l(rng), sign(rng) ? mag_kappa(rng) : -mag_kappa(rng)};
}

void expect_pose_near(const Pose2& a, const Pose2& b, double tol_m, double tol_rad) {
  EXPECT_NEAR(a.x, b.x, tol_m);
  EXPECT_NEAR(a.y, b.y, tol_m);
  EXPECT_NEAR(wrap_angle(a.yaw_rad - b.yaw_rad), 0.0, tol_rad);
}

/// Centre of the circle a pose moves on when its path has curvature k (left of it for k > 0).
Vec2 circle_centre(const Pose2& p, double k) {
  return p.position() + Vec2(-std::sin(p.yaw_rad), std::cos(p.yaw_rad)) / k;
}

TEST(TrajectoryControl, PolarOffsetIsTheEquation) {
  const Control c{2.0, 0.3};
  const Eigen::Vector3d d = polar_offset(c);
  EXPECT_DOUBLE_EQ(d.x(), 2.0 * std::cos(0.3));
  EXPECT_DOUBLE_EQ(d.y(), 2.0 * std::sin(0.3));
  EXPECT_DOUBLE_EQ(d.z(), 0.6);
  EXPECT_DOUBLE_EQ(turn_rad(c), 0.6);
}

TEST(TrajectoryControl, QuarterCircleIsExact) {
  // Radius 2, heading change π/2: chord 2·2·sin(π/4) = 2√2, control curvature θ/l.
  const double l = 2.0 * std::numbers::sqrt2;
  const Control c{l, 0.5 * k_pi / l};
  const Pose2 end = apply(Pose2{}, c);
  expect_pose_near(end, Pose2{2.0, 2.0, 0.5 * k_pi}, 1e-12, 1e-12);
  EXPECT_NEAR(arc_length(c), k_pi, 1e-12);  // R·θ
  EXPECT_NEAR(arc_curvature(c), 0.5, 1e-12);
  // Reversing along the same circle, from the end back to the origin.
  const Control back{-l, -0.5 * k_pi / -l};
  expect_pose_near(apply(end, back), Pose2{}, 1e-12, 1e-12);
  EXPECT_NEAR(arc_length(back), -k_pi, 1e-12);
  EXPECT_NEAR(arc_curvature(back), 0.5, 1e-12);  // same circle, same curvature sign
}

TEST(TrajectoryControl, ApplyThenControlBetweenRoundTrips) {
  std::mt19937 rng(1234);
  for (int i = 0; i < k_samples; ++i) {
    const Pose2 p = random_pose(rng);
    const Control c = random_control(rng);
    const Pose2 q = apply(p, c);
    const Control back = control_between(p, q);
    EXPECT_NEAR(back.l_m, c.l_m, 1e-9);
    EXPECT_NEAR(turn_rad(back), turn_rad(c), 1e-9);
    // κ = θ/l: the absolute error scales with 1/|l| for tiny chords.
    EXPECT_NEAR(back.kappa_1pm, c.kappa_1pm, 1e-9 * std::max(1.0, 1.0 / std::abs(c.l_m)));
    expect_pose_near(apply(p, back), q, 1e-9, 1e-9);
  }
}

TEST(TrajectoryControl, ControlBetweenDetectsReversing) {
  const Pose2 p{10.0, -3.0, 0.7};
  const Control c{-2.5, 0.2};
  const Control back = control_between(p, apply(p, c));
  EXPECT_LT(back.l_m, 0.0);
  EXPECT_NEAR(back.l_m, -2.5, 1e-12);
  EXPECT_NEAR(back.kappa_1pm, 0.2, 1e-12);
}

TEST(TrajectoryControl, ControlBetweenOfCoincidentPosesIsZero) {
  const Pose2 p{5.0, 6.0, 1.0};
  const Control c = control_between(p, Pose2{5.0, 6.0, 2.0});
  EXPECT_EQ(c.l_m, 0.0);
  EXPECT_EQ(c.kappa_1pm, 0.0);
}

TEST(TrajectoryControl, ControlBetweenKeepsPositionsForPosesOffTheArc) {
  // `to` with an arbitrary yaw: the position is still reached exactly, the yaw follows the chord.
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> yaw(-k_pi, k_pi);
  for (int i = 0; i < k_samples; ++i) {
    const Pose2 p = random_pose(rng);
    Pose2 to = apply(p, random_control(rng));
    to.yaw_rad = yaw(rng);
    const Pose2 reached = apply(p, control_between(p, to));
    EXPECT_NEAR(reached.x, to.x, 1e-9);
    EXPECT_NEAR(reached.y, to.y, 1e-9);
  }
}

TEST(TrajectoryControl, ArcLengthMatchesSumOfFineChords) {
  std::mt19937 rng(7);
  constexpr int k_pieces = 2000;
  for (int i = 0; i < 200; ++i) {
    const Control c = random_control(rng);
    const Pose2 p = random_pose(rng);
    double sum = 0.0;
    Vec2 prev = p.position();
    for (int j = 1; j <= k_pieces; ++j) {
      const Vec2 cur = apply(p, split(c, static_cast<double>(j) / k_pieces)).position();
      sum += (cur - prev).norm();
      prev = cur;
    }
    // Chord sums underestimate the arc by O(s·(θ/N)²); relative 1e-6 is far above that.
    EXPECT_NEAR(std::abs(arc_length(c)), sum, 1e-6 * std::abs(sum) + 1e-12);
    EXPECT_EQ(std::signbit(arc_length(c)), std::signbit(c.l_m));
  }
}

TEST(TrajectoryControl, SmallTurnSeriesAreContinuous) {
  // Across the series threshold the closed forms and the series agree to rounding.
  for (const double l : {-3.0, 0.5, 4.0}) {
    for (const double theta : {-2e-4, -1.0001e-4, -0.9999e-4, 0.0, 1e-12, 0.9999e-4, 1.0001e-4}) {
      const Control c{l, theta / l};
      const long double h = 0.5L * theta;
      const long double s_ref = h == 0.0L ? l : l * h / std::sin(h);
      const long double k_ref = h == 0.0L ? c.kappa_1pm : 2.0L * std::sin(h) / l;
      EXPECT_NEAR(arc_length(c), static_cast<double>(s_ref), 1e-15 * std::abs(l));
      EXPECT_NEAR(arc_curvature(c), static_cast<double>(k_ref), 1e-15);
    }
  }
  EXPECT_DOUBLE_EQ(arc_length(Control{2.0, 0.0}), 2.0);
  EXPECT_DOUBLE_EQ(arc_curvature(Control{0.0, 0.25}), 0.25);  // κ in the limit l → 0
  EXPECT_DOUBLE_EQ(arc_length(Control{0.0, 0.25}), 0.0);
}

TEST(TrajectoryControl, ArcCurvatureIsTheExactCircle) {
  std::mt19937 rng(5);
  for (int i = 0; i < k_samples; ++i) {
    const Control c = random_turning_control(rng);
    const double k = arc_curvature(c);
    EXPECT_NEAR(k, 2.0 * std::sin(0.5 * c.kappa_1pm * c.l_m) / c.l_m, 1e-14);
    EXPECT_NEAR(turn_rad(c), k * arc_length(c), 1e-12);  // θ = k·s
  }
}

TEST(TrajectoryControl, SplitPointsLieOnOneCircle) {
  std::mt19937 rng(42);
  for (int i = 0; i < 500; ++i) {
    const Pose2 p = random_pose(rng);
    const Control c = random_turning_control(rng);
    const double k = arc_curvature(c);
    const Vec2 centre = circle_centre(p, k);
    for (int j = 0; j <= 10; ++j) {
      const double f = j / 10.0;
      const Pose2 q = apply(p, split(c, f));
      // On the circle of radius 1/|k|, tangent to it, and turned by f·θ.
      EXPECT_NEAR((q.position() - centre).norm(), 1.0 / std::abs(k), 1e-9 / std::abs(k));
      EXPECT_NEAR((circle_centre(q, k) - centre).norm(), 0.0, 1e-9 / std::abs(k));
      EXPECT_NEAR(wrap_angle(q.yaw_rad - p.yaw_rad - f * turn_rad(c)), 0.0, 1e-12);
    }
  }
}

TEST(TrajectoryControl, SplitCoversTheFractionOfTheArc) {
  std::mt19937 rng(43);
  std::uniform_real_distribution<double> frac(0.0, 1.0);
  for (int i = 0; i < k_samples; ++i) {
    const Control c = random_control(rng);
    const double f = frac(rng);
    const Control part = split(c, f);
    EXPECT_NEAR(arc_length(part), f * arc_length(c), 1e-12);
    EXPECT_NEAR(arc_curvature(part), arc_curvature(c), 1e-12);
    EXPECT_NEAR(turn_rad(part), f * turn_rad(c), 1e-12);
    EXPECT_EQ(std::signbit(part.l_m), std::signbit(c.l_m));
  }
}

TEST(TrajectoryControl, SplitAndRemainderComposeToTheStep) {
  std::mt19937 rng(44);
  std::uniform_real_distribution<double> frac(0.0, 1.0);
  for (int i = 0; i < k_samples; ++i) {
    const Pose2 p = random_pose(rng);
    const Control c = random_control(rng);
    const double f = frac(rng);
    expect_pose_near(apply(apply(p, split(c, f)), split(c, 1.0 - f)), apply(p, c), 1e-9, 1e-12);
  }
}

TEST(TrajectoryControl, SplitEnds) {
  const Control c{3.0, -0.4};
  const Control whole = split(c, 1.0);
  EXPECT_NEAR(whole.l_m, c.l_m, 1e-15);
  EXPECT_NEAR(whole.kappa_1pm, c.kappa_1pm, 1e-15);
  const Control none = split(c, 0.0);
  EXPECT_EQ(none.l_m, 0.0);
  EXPECT_NEAR(none.kappa_1pm, arc_curvature(c), 1e-15);  // the l → 0 limit: κ = exact curvature
  const Pose2 p{1.0, 2.0, 0.3};
  expect_pose_near(apply(p, none), p, 0.0, 0.0);
}

TEST(TrajectoryControl, ControlFromCurvatureInvertsArcCurvature) {
  std::mt19937 rng(45);
  for (int i = 0; i < k_samples; ++i) {
    const Control c = random_control(rng);
    const Control back = control_from_curvature(c.l_m, arc_curvature(c));
    EXPECT_EQ(back.l_m, c.l_m);
    EXPECT_NEAR(back.kappa_1pm, c.kappa_1pm, 1e-12);
  }
  std::uniform_real_distribution<double> l(-5.0, 5.0);
  std::uniform_real_distribution<double> k(-0.3, 0.3);
  for (int i = 0; i < k_samples; ++i) {
    const double li = l(rng);
    const double ki = k(rng);
    EXPECT_NEAR(arc_curvature(control_from_curvature(li, ki)), ki, 1e-12);
  }
  EXPECT_DOUBLE_EQ(control_from_curvature(0.0, 0.2).kappa_1pm, 0.2);
  EXPECT_DOUBLE_EQ(control_from_curvature(1.0, 0.0).kappa_1pm, 0.0);
}

TEST(TrajectoryControl, ControlFromCurvatureClampsToTheHalfCircle) {
  // A chord of 4 m cannot lie on a circle of radius 1 m: the result is the half circle (θ = π).
  const Control c = control_from_curvature(4.0, 1.0);
  EXPECT_NEAR(turn_rad(c), k_pi, 1e-12);
  EXPECT_TRUE(std::isfinite(arc_length(c)));
}

}  // namespace
}  // namespace swarmdrive::trajectory
