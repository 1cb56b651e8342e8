// The evaluator's rollout (heading vectors, polynomial half-turn sin/cos) and limit kinematics
// against the exact rollout and derive_kinematics, on many random control sequences.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "swarmdrive/trajectory/rollout.hpp"

namespace swarmdrive::trajectory {
namespace {

constexpr double k_dt = 0.3;
constexpr double k_wheelbase = 2.7;

/// Random controls: jagged (independent per step) with curvatures up to ±0.4 1/m, including
/// straight steps (κ = 0) and a few sharp ones whose half turn leaves the polynomial range.
std::vector<Control> random_controls(std::mt19937& rng, std::size_t n) {
  std::uniform_real_distribution<double> l(0.0, 4.5);
  std::uniform_real_distribution<double> kappa(-0.4, 0.4);
  std::uniform_int_distribution<int> kind(0, 9);
  std::vector<Control> cs(n);
  for (Control& c : cs) {
    const int k = kind(rng);
    c = {l(rng), k == 0 ? 0.0 : (k == 1 ? std::copysign(0.5, kappa(rng)) : kappa(rng))};
  }
  return cs;
}

TEST(TrajectoryFastRollout, MatchesTheExactRollout) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(-500.0, 500.0);
  std::uniform_real_distribution<double> yaw(-std::numbers::pi, std::numbers::pi);
  double worst_m = 0.0;
  double worst_heading = 0.0;
  double worst_sinc = 0.0;
  for (int trial = 0; trial < 2000; ++trial) {
    const auto cs = random_controls(rng, 24);
    const Pose2 start{pos(rng), pos(rng), yaw(rng)};
    std::vector<Pose2> exact(cs.size() + 1);
    std::vector<Pose2> fast(cs.size() + 1);
    std::vector<geometry::Vec2> headings(cs.size() + 1);
    std::vector<double> sincs(cs.size());
    rollout(start, cs, exact);
    rollout(start, cs, fast, headings, sincs);
    for (std::size_t i = 0; i < exact.size(); ++i) {
      EXPECT_EQ(fast[i].yaw_rad, exact[i].yaw_rad) << "yaws are the same sums";
      worst_m = std::max(worst_m, std::hypot(fast[i].x - exact[i].x, fast[i].y - exact[i].y));
      worst_heading = std::max(worst_heading, (headings[i] - exact[i].heading()).norm());
    }
    for (std::size_t i = 0; i < cs.size(); ++i) {
      worst_sinc = std::max(worst_sinc, std::abs(sincs[i] - sinc(0.5 * turn_rad(cs[i]))));
    }
  }
  // Documented in rollout.hpp: positions within 1e-12 m over 25 steps (here up to 500 m from
  // the origin, where one ulp is 1.1e-13 m), headings and sinc to a few 1e-16 per step.
  EXPECT_LE(worst_m, 1e-12);
  EXPECT_LE(worst_heading, 25 * 4e-16);
  EXPECT_LE(worst_sinc, 4e-16);
}

TEST(TrajectoryFastRollout, LimitKinematicsEqualDerivedKinematics) {
  std::mt19937 rng(12);
  for (int trial = 0; trial < 500; ++trial) {
    const auto cs = random_controls(rng, 24);
    const Prefix prefix = prefix_from_state(8.0, 0.5, 0.02, k_dt);
    std::vector<Pose2> poses(cs.size() + 1);
    std::vector<geometry::Vec2> headings(cs.size() + 1);
    std::vector<double> sincs(cs.size());
    rollout(Pose2{}, cs, poses, headings, sincs);
    std::vector<StepKinematics> exact(cs.size());
    std::vector<StepKinematics> limit(cs.size());
    derive_kinematics(prefix, cs, k_dt, k_wheelbase, exact);
    derive_limit_kinematics(prefix, cs, sincs, k_dt, k_wheelbase, limit);
    for (std::size_t i = 0; i < cs.size(); ++i) {
      const double tol = 1e-13;
      EXPECT_NEAR(limit[i].speed_mps, exact[i].speed_mps, tol);
      EXPECT_NEAR(limit[i].accel_mps2, exact[i].accel_mps2, tol / k_dt);
      EXPECT_NEAR(limit[i].jerk_mps3, exact[i].jerk_mps3, tol / (k_dt * k_dt));
      EXPECT_EQ(limit[i].yaw_rate_radps, exact[i].yaw_rate_radps);
      EXPECT_NEAR(limit[i].curvature_1pm, exact[i].curvature_1pm, tol);
      EXPECT_NEAR(limit[i].steer_tan, exact[i].steer_tan, tol);
      EXPECT_DOUBLE_EQ(std::atan(exact[i].steer_tan), exact[i].steer_rad);
    }
  }
}

TEST(TrajectoryFastRollout, SteerChangeTestEqualsTheAtanComparison) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> t(-3.0, 3.0);
  std::uniform_real_distribution<double> lim(0.0, 1.5);
  int exceeded = 0;
  for (int k = 0; k < 200000; ++k) {
    const double a = t(rng);
    const double b = k % 3 == 0 ? a + 1e-3 * t(rng) : t(rng);
    const double limit = lim(rng);
    const double diff = std::abs(std::atan(b) - std::atan(a));
    if (std::abs(diff - limit) < 1e-12) {
      continue;  // rounding may decide either way this close to the limit
    }
    const bool expected = diff > limit;
    exceeded += expected ? 1 : 0;
    ASSERT_EQ(steer_change_exceeds(a, b, std::tan(limit)), expected)
        << "tan " << a << " -> " << b << " limit " << limit;
  }
  EXPECT_GT(exceeded, 1000);  // both outcomes are exercised
  EXPECT_LT(exceeded, 190000);
}

}  // namespace
}  // namespace swarmdrive::trajectory
