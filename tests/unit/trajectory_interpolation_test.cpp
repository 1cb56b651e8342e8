// The paper's interpolation result (Fig. interpolate_in_control_space): interpolating two
// constant-curvature trajectories (κ = 1 and κ = −0.3) in control space gives the constant
// curvature κ = 0.35, whereas interpolating their poses in Cartesian space does not.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "swarmdrive/trajectory/rollout.hpp"

namespace swarmdrive::trajectory {
namespace {

using geometry::Vec2;

constexpr std::size_t k_steps = 25;
constexpr double k_step_l_m = 0.2;  // same chord on every step of both trajectories

/// Curvature (1/m, signed, + = left) of the circle through three points.
double menger_curvature(const Vec2& a, const Vec2& b, const Vec2& c) {
  return 2.0 * geometry::cross(b - a, c - a) / ((b - a).norm() * (c - b).norm() * (c - a).norm());
}

std::array<Control, k_steps> constant(double kappa) {
  std::array<Control, k_steps> cs;
  cs.fill(Control{k_step_l_m, kappa});
  return cs;
}

/// Control-space interpolation c = (1 − w)·a + w·b, component-wise in (l, κ).
std::array<Control, k_steps> interpolate(const std::array<Control, k_steps>& a,
                                         const std::array<Control, k_steps>& b, double w) {
  std::array<Control, k_steps> out;
  for (std::size_t i = 0; i < k_steps; ++i) {
    out[i] = {(1.0 - w) * a[i].l_m + w * b[i].l_m, (1.0 - w) * a[i].kappa_1pm + w * b[i].kappa_1pm};
  }
  return out;
}

/// Min and max Menger curvature over consecutive position triplets.
std::pair<double, double> curvature_range(const std::array<Vec2, k_steps + 1>& pts) {
  double lo = INFINITY;
  double hi = -INFINITY;
  for (std::size_t i = 0; i + 2 < pts.size(); ++i) {
    const double k = menger_curvature(pts[i], pts[i + 1], pts[i + 2]);
    lo = std::min(lo, k);
    hi = std::max(hi, k);
  }
  return {lo, hi};
}

TEST(TrajectoryInterpolation, ControlSpaceKeepsConstantCurvature) {
  const Pose2 start{3.0, -1.0, 0.4};
  const auto left = constant(1.0);
  const auto right = constant(-0.3);
  const auto mid = interpolate(left, right, 0.5);
  for (const Control& c : mid) {
    EXPECT_DOUBLE_EQ(c.kappa_1pm, 0.35);
    EXPECT_DOUBLE_EQ(c.l_m, k_step_l_m);
  }

  std::array<Pose2, k_steps + 1> poses;
  rollout(start, mid, poses);
  std::array<Vec2, k_steps + 1> pts;
  std::transform(poses.begin(), poses.end(), pts.begin(),
                 [](const Pose2& p) { return p.position(); });

  // Every pose lies on the one circle through the start whose curvature is the arc's exact
  // curvature 2·sin(0.35·l/2)/l (= 0.35 up to O((κl)²)), and is tangent to it.
  const double k = arc_curvature(mid[0]);
  EXPECT_NEAR(k, 0.35, 1e-3);
  const Vec2 centre =
      start.position() + Vec2(-std::sin(start.yaw_rad), std::cos(start.yaw_rad)) / k;
  for (const Pose2& p : poses) {
    EXPECT_NEAR((p.position() - centre).norm(), 1.0 / k, 1e-9);
    const Vec2 radial = p.position() - centre;
    EXPECT_NEAR(radial.dot(p.heading()), 0.0, 1e-9);
  }
  const auto [lo, hi] = curvature_range(pts);
  EXPECT_NEAR(lo, k, 1e-6);
  EXPECT_NEAR(hi, k, 1e-6);
}

TEST(TrajectoryInterpolation, CartesianInterpolationBreaksConstantCurvature) {
  const Pose2 start{3.0, -1.0, 0.4};
  std::array<Pose2, k_steps + 1> a;
  std::array<Pose2, k_steps + 1> b;
  rollout(start, constant(1.0), a);
  rollout(start, constant(-0.3), b);

  // Each input trajectory is a circle on its own.
  std::array<Vec2, k_steps + 1> pa;
  std::array<Vec2, k_steps + 1> pb;
  std::array<Vec2, k_steps + 1> mid;
  for (std::size_t i = 0; i <= k_steps; ++i) {
    pa[i] = a[i].position();
    pb[i] = b[i].position();
    mid[i] = 0.5 * (pa[i] + pb[i]);
  }
  const auto [alo, ahi] = curvature_range(pa);
  const auto [blo, bhi] = curvature_range(pb);
  EXPECT_NEAR(ahi - alo, 0.0, 1e-6);
  EXPECT_NEAR(bhi - blo, 0.0, 1e-6);

  // The Cartesian halfway path's curvature varies along it and strays far from 0.35.
  const auto [lo, hi] = curvature_range(mid);
  EXPECT_GT(hi - lo, 0.2);
  EXPECT_GT(std::max(std::abs(hi - 0.35), std::abs(lo - 0.35)), 0.1);
}

TEST(TrajectoryInterpolation, ControlSpaceInterpolationOfRandomConstantArcs) {
  // For any weight and any pair of constant-κ particles with the same l, the interpolated
  // particle is again a single circle with control curvature (1 − w)·κa + w·κb.
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> kappa(-0.8, 0.8);
  std::uniform_real_distribution<double> weight(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double ka = kappa(rng);
    const double kb = kappa(rng);
    const double w = weight(rng);
    const auto mid = interpolate(constant(ka), constant(kb), w);
    const double expected = (1.0 - w) * ka + w * kb;
    std::array<Pose2, k_steps + 1> poses;
    rollout(Pose2{}, mid, poses);
    std::array<Vec2, k_steps + 1> pts;
    for (std::size_t i = 0; i <= k_steps; ++i) {
      EXPECT_NEAR(mid[std::min(i, k_steps - 1)].kappa_1pm, expected, 1e-15);
      pts[i] = poses[i].position();
    }
    if (std::abs(expected) < 0.02) {
      continue;  // nearly straight: Menger curvature is ill-conditioned
    }
    const auto [lo, hi] = curvature_range(pts);
    EXPECT_NEAR(lo, arc_curvature(mid[0]), 1e-6);
    EXPECT_NEAR(hi, arc_curvature(mid[0]), 1e-6);
  }
}

}  // namespace
}  // namespace swarmdrive::trajectory
