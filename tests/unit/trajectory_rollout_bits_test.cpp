// The evaluator's rollout is bit for bit the step-by-step formula with sincos_small (its half-turn
// sin/cos/sinc are evaluated with the two polynomials side by side in one vector, which must not
// change a single bit: the planner's outputs are compared bit for bit across versions).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "swarmdrive/common/fast_math.hpp"
#include "swarmdrive/trajectory/rollout.hpp"

namespace swarmdrive::trajectory {
namespace {

/// The rollout of rollout.hpp written out with sincos_small, one step after the other. Not
/// SLP-vectorised: GCC 12 with -march=x86-64-v3 fuses the heading update into vfmaddsub even
/// under -ffp-contract=off, which would make the reference itself round differently (the
/// library is checked for fused instructions by scripts_no_fused_multiply_add).
#if defined(__GNUC__) && !defined(__clang__)
[[gnu::optimize("no-tree-slp-vectorize")]]
#endif
void reference_rollout(const Pose2& start, const std::vector<Control>& cs,
                       std::vector<Pose2>& poses, std::vector<geometry::Vec2>& headings,
                       std::vector<double>& sincs) {
  poses[0] = start;
  headings[0] = start.heading();
  for (std::size_t i = 0; i < cs.size(); ++i) {
    const double c = headings[i].x();
    const double s = headings[i].y();
    const double theta = turn_rad(cs[i]);
    const SinCos q = sincos_small(0.5 * theta);
    const double dx = cs[i].l_m * q.cos;
    const double dy = cs[i].l_m * q.sin;
    poses[i + 1] = {poses[i].x + c * dx - s * dy, poses[i].y + s * dx + c * dy,
                    geometry::wrap_angle(poses[i].yaw_rad + theta)};
    const double cos_t = 1.0 - 2.0 * q.sin * q.sin;
    const double sin_t = 2.0 * q.sin * q.cos;
    headings[i + 1] = geometry::Vec2(c * cos_t - s * sin_t, s * cos_t + c * sin_t);
    sincs[i] = q.sinc;
  }
}

TEST(TrajectoryRolloutBits, EqualsTheScalarFormulaBitForBit) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> l(-1.0, 5.0);
  std::uniform_real_distribution<double> kappa(-0.35, 0.35);  // half turns up to ±0.875 rad
  std::uniform_real_distribution<double> tiny(-1e-6, 1e-6);
  std::uniform_real_distribution<double> yaw(-std::numbers::pi, std::numbers::pi);
  int beyond_range = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<Control> cs(24);
    for (std::size_t i = 0; i < cs.size(); ++i) {
      const int kind = static_cast<int>(rng() % 8);
      cs[i] = {kind == 0 ? 0.0 : l(rng), kind == 1 ? 0.0 : (kind == 2 ? tiny(rng) : kappa(rng))};
      beyond_range += std::abs(0.5 * turn_rad(cs[i])) > kSinCosSmallRange ? 1 : 0;
    }
    const Pose2 start{100.0 * yaw(rng), 100.0 * yaw(rng), yaw(rng)};
    std::vector<Pose2> poses(25), ref_poses(25);
    std::vector<geometry::Vec2> headings(25), ref_headings(25);
    std::vector<double> sincs(24), ref_sincs(24);
    rollout(start, cs, poses, headings, sincs);
    reference_rollout(start, cs, ref_poses, ref_headings, ref_sincs);
    for (std::size_t i = 0; i < poses.size(); ++i) {
      ASSERT_EQ(poses[i].x, ref_poses[i].x) << trial << " " << i;
      ASSERT_EQ(poses[i].y, ref_poses[i].y) << trial << " " << i;
      ASSERT_EQ(poses[i].yaw_rad, ref_poses[i].yaw_rad) << trial << " " << i;
      ASSERT_EQ(headings[i].x(), ref_headings[i].x()) << trial << " " << i;
      ASSERT_EQ(headings[i].y(), ref_headings[i].y()) << trial << " " << i;
    }
    for (std::size_t i = 0; i < sincs.size(); ++i) {
      ASSERT_EQ(sincs[i], ref_sincs[i]) << trial << " " << i;
    }
  }
  EXPECT_GT(beyond_range, 100);  // the libm path is exercised too
}

}  // namespace
}  // namespace swarmdrive::trajectory
