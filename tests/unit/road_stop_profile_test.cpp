// road::stop_decel / braking_s (SUMO-free): a vehicle braking to a stop point stands there or
// before it, never moves backwards, is never ahead of its constant-speed motion, and brakes at its
// own (harder) deceleration when it already brakes harder. Property checks on random inputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "swarmdrive/road/stop_profile.hpp"

namespace swarmdrive::road {
namespace {

TEST(RoadStopProfile, BrakingToTheStopPointStandsThereAndNeverOvershoots) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> speed(0.0, 30.0);
  std::uniform_real_distribution<double> room(0.01, 150.0);
  std::uniform_real_distribution<double> accel(-6.0, 3.0);
  for (int i = 0; i < 2000; ++i) {
    const double v = speed(rng);
    const double r = room(rng);
    const double a = accel(rng);
    const double s0 = 10.0;
    const double b = stop_decel(v, r, a);
    ASSERT_GE(b, v * v / (2.0 * r) - 1e-12);
    ASSERT_GE(b, -a - 1e-12);
    double prev = s0;
    for (int k = 0; k <= 40; ++k) {
      const double t = 0.3 * k;
      const double s = braking_s(s0, v, b, t);
      ASSERT_LE(s, s0 + r + 1e-9) << "v " << v << " room " << r << " a " << a;
      ASSERT_LE(s, s0 + v * t + 1e-9);
      ASSERT_GE(s, prev - 1e-12);
      prev = s;
    }
    // Stands at the stop point exactly when it needs no harder braking than the point asks.
    if (-a <= v * v / (2.0 * r)) {
      EXPECT_NEAR(braking_s(s0, v, b, 1e6), s0 + r, 1e-6 * (1.0 + r));
    }
  }
}

TEST(RoadStopProfile, EdgeCases) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(stop_decel(0.0, 5.0, -2.0), 0.0);  // standing: no braking needed
  EXPECT_EQ(stop_decel(5.0, 0.0, 0.0), kInf);  // moving, no room: stands at once
  EXPECT_EQ(braking_s(3.0, 5.0, kInf, 2.0), 3.0);
  EXPECT_EQ(braking_s(3.0, 0.0, 2.0, 2.0), 3.0);
  // 10 m/s braking at 2 m/s²: 5 s to stand, 25 m
  EXPECT_DOUBLE_EQ(braking_s(0.0, 10.0, 2.0, 1.0), 9.0);
  EXPECT_DOUBLE_EQ(braking_s(0.0, 10.0, 2.0, 5.0), 25.0);
  EXPECT_DOUBLE_EQ(braking_s(0.0, 10.0, 2.0, 9.0), 25.0);
  EXPECT_DOUBLE_EQ(stop_decel(10.0, 25.0, 0.0), 2.0);
  EXPECT_DOUBLE_EQ(stop_decel(10.0, 25.0, -3.0), 3.0);
}

/// stop_distance by integrating the motion it describes in 0.1 ms steps.
double integrated_stop_distance(double v, double a, double d, double j, double reaction) {
  const double dt = 1e-4;
  double s = 0.0;
  for (double t = 0.0; v > 0.0; t += dt) {
    if (t >= reaction && a > -d) a = std::max(a - j * dt, -d);
    const double v_next = v + a * dt;
    s += v_next > 0.0 ? 0.5 * (v + v_next) * dt : v * v / (-2.0 * a);
    v = v_next;
  }
  return s;
}

TEST(RoadStopProfile, StopDistanceMatchesTheIntegratedMotion) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> speed(0.0, 30.0), accel(-6.0, 2.5), decel(1.0, 9.0),
      jerk(0.5, 10.0), reaction(0.0, 1.0);
  for (int k = 0; k < 300; ++k) {
    const double v = speed(rng), a = accel(rng), d = decel(rng), j = jerk(rng), r = reaction(rng);
    EXPECT_NEAR(stop_distance(v, a, d, j, r), integrated_stop_distance(v, a, d, j, r),
                0.01 + 1e-3 * v)
        << "v " << v << " a " << a << " d " << d << " j " << j << " r " << r;
  }
  // Without a jerk limit and reaction: v² / 2d.
  EXPECT_DOUBLE_EQ(stop_distance(12.0, 0.0, 4.0, std::numeric_limits<double>::infinity(), 0.0),
                   18.0);
  EXPECT_EQ(stop_distance(0.0, 0.0, 4.0, 4.0, 0.35), 0.0);
}

}  // namespace
}  // namespace swarmdrive::road
