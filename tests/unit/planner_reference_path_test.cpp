// ReferencePath projections: the windowed local search from a hint agrees with the full search
// for points that move along the path, as the planner's poses do.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "swarmdrive/planner/scene.hpp"

namespace swarmdrive::planner {
namespace {

ReferencePath make_path(std::mt19937& rng) {
  std::uniform_real_distribution<double> curvature(
      -0.012, 0.012);  // no loops: the nearest segment is unique
  std::vector<Vec2> points;
  geometry::Pose2 p{0.0, 0.0, 0.3};
  double k = curvature(rng);
  for (int i = 0; i < 120; ++i) {
    points.emplace_back(p.x, p.y);
    if (i % 15 == 0) k = curvature(rng);
    p = geometry::compose(p, {2.0 * std::cos(k), 2.0 * std::sin(k), 2.0 * k});
  }
  return make_reference_path(points);
}

TEST(ReferencePath, HintedSearchMatchesFullSearchAlongThePath) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> lateral(-4.0, 4.0);
  std::uniform_real_distribution<double> advance(0.0, 5.0);
  for (int trial = 0; trial < 20; ++trial) {
    const ReferencePath ref = make_path(rng);
    int hint = -1;
    double s = 1.0;
    while (s < ref.length() - 5.0) {
      // A point beside the path at arc length s.
      const auto full_at = ref.project(ref.points[static_cast<std::size_t>(s / 2.0)]);
      const Vec2 normal(-std::sin(full_at.yaw_rad), std::cos(full_at.yaw_rad));
      const Vec2 p = ref.points[static_cast<std::size_t>(s / 2.0)] + lateral(rng) * normal;
      const auto full = ref.project(p);
      const auto hinted = ref.project(p, hint);
      ASSERT_NEAR(hinted.s_m, full.s_m, 1e-9) << "trial " << trial << " s " << s;
      ASSERT_NEAR(hinted.d_m, full.d_m, 1e-9);
      hint = hinted.segment;
      s += advance(rng);
    }
  }
}

TEST(ReferencePath, SignedOffsetAndExtensionBeyondTheEnds) {
  const ReferencePath ref =
      make_reference_path({{0.0, 0.0}, {10.0, 0.0}, {10.0, 0.0}, {20.0, 0.0}});
  ASSERT_EQ(ref.points.size(), 3U) << "the repeated point is dropped";
  EXPECT_NEAR(ref.length(), 20.0, 1e-12);
  const auto left = ref.project({5.0, 2.0});
  EXPECT_NEAR(left.s_m, 5.0, 1e-12);
  EXPECT_NEAR(left.d_m, 2.0, 1e-12);
  EXPECT_NEAR(ref.project({5.0, -1.5}).d_m, -1.5, 1e-12);
  EXPECT_NEAR(ref.project({-4.0, 1.0}).s_m, -4.0, 1e-12) << "extended before the start";
  EXPECT_NEAR(ref.project({27.0, 0.0}).s_m, 27.0, 1e-12) << "extended beyond the end";
}

}  // namespace
}  // namespace swarmdrive::planner
