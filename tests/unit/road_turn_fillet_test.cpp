// Drivable centre lines for tight junction turns (turn_fillet.hpp), SUMO-free: the shapes are
// netconvert's internal lanes from the corpus (rand_1l_s11 junction 4, rand_1l_s14 junction 1136).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "swarmdrive/road/turn_fillet.hpp"

namespace swarmdrive::road {
namespace {

/// rand_1l_s11 :4_2_0: a 110° right turn on 9.11 m (SUMO's speed 5.89 m/s).
const std::vector<Vec2> kSharpRight{
    {-185.70, 45.34}, {-188.16, 46.30}, {-189.42, 47.73}, {-189.50, 49.65}, {-188.38, 52.04}};
/// rand_1l_s14 :1136_5_0: a left turn of 118° between its end segments on 18.57 m.
const std::vector<Vec2> kSharpLeft{
    {726.17, -38.12}, {729.04, -43.21}, {732.00, -44.96}, {735.06, -43.38}, {738.21, -38.46}};

double heading(const Vec2& a, const Vec2& b) {
  return std::atan2(b.y() - a.y(), b.x() - a.x());
}
double wrap(double a) {
  return std::atan2(std::sin(a), std::cos(a));
}

TEST(TurnFillet, TightestRadiusOfTheLanes) {
  EXPECT_NEAR(tightest_radius(kSharpRight), 2.8, 0.2);
  EXPECT_LT(tightest_radius(kSharpLeft), 5.0);
  EXPECT_EQ(tightest_radius({{0, 0}, {5, 0}, {10, 0}}), std::numeric_limits<double>::infinity());
}

TEST(TurnFillet, TheSharpRightTurnGetsTheWidestArcBetweenItsEnds) {
  const std::vector<Vec2> f = widest_fillet(kSharpRight, 5.0, 0.5);
  ASSERT_GE(f.size(), 5u);
  // Same ends, same end directions, and no tighter than 4.9 m anywhere (the arc that fits).
  EXPECT_NEAR((f.front() - kSharpRight.front()).norm(), 0.0, 1e-9);
  EXPECT_NEAR((f.back() - kSharpRight.back()).norm(), 0.0, 1e-9);
  EXPECT_NEAR(wrap(heading(f[0], f[1]) - heading(kSharpRight[0], kSharpRight[1])), 0.0, 0.05);
  const std::size_t n = f.size();
  const std::size_t m = kSharpRight.size();
  EXPECT_NEAR(wrap(heading(f[n - 2], f[n - 1]) - heading(kSharpRight[m - 2], kSharpRight[m - 1])),
              0.0, 0.05);
  EXPECT_GT(tightest_radius(f), 4.8);
  EXPECT_NEAR(tightest_radius(f), 4.94, 0.15);
  for (std::size_t i = 1; i < n; ++i) EXPECT_LE((f[i] - f[i - 1]).norm(), 0.5 + 1e-9);
}

TEST(TurnFillet, TheSharpLeftTurnToo) {
  const std::vector<Vec2> f = widest_fillet(kSharpLeft, 5.0, 0.5);
  ASSERT_GE(f.size(), 5u);
  EXPECT_GT(tightest_radius(f), 6.5);  // about 7 m between the end directions
  EXPECT_NEAR((f.back() - kSharpLeft.back()).norm(), 0.0, 1e-9);
}

TEST(TurnFillet, GentleOrImpossibleTurnsKeepTheirShape) {
  // Wider than the threshold already: no fillet.
  std::vector<Vec2> gentle;
  for (int k = 0; k <= 10; ++k) {
    const double a = -M_PI / 2 + 0.157 * k;
    gentle.emplace_back(20.0 * std::cos(a), 20.0 + 20.0 * std::sin(a));
  }
  EXPECT_TRUE(widest_fillet(gentle, 5.0).empty());
  // A straight lane, two points, a U-turn (end directions antiparallel) and an S-curve.
  EXPECT_TRUE(widest_fillet({{0, 0}, {5, 0}, {10, 0}}, 5.0).empty());
  EXPECT_TRUE(widest_fillet({{0, 0}, {5, 0}}, 5.0).empty());
  EXPECT_TRUE(widest_fillet({{0, 0}, {2, 0}, {3, 1}, {2, 2}, {0, 2}}, 5.0).empty());
  EXPECT_TRUE(widest_fillet({{0, 0}, {2, 0}, {3, 1}, {4, 2}, {6, 2}}, 5.0).empty());
  // Threshold 0: never.
  EXPECT_TRUE(widest_fillet(kSharpRight, 0.0).empty());
}

}  // namespace
}  // namespace swarmdrive::road
