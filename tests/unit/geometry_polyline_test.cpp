// Polyline projections (the planner's reference path and the world builder's lanes): the walk from
// a hint agrees with the full search for points that move along the path, as the planner's poses
// do, and equals the former planner algorithm bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>

#include "swarmdrive/geometry/polyline.hpp"

namespace swarmdrive::geometry {
namespace {

Polyline make_path(std::mt19937& rng) {
  std::uniform_real_distribution<double> curvature(
      -0.012, 0.012);  // no loops: the nearest segment is unique
  std::vector<Vec2> points;
  Pose2 p{0.0, 0.0, 0.3};
  double k = curvature(rng);
  for (int i = 0; i < 120; ++i) {
    points.emplace_back(p.x, p.y);
    if (i % 15 == 0) k = curvature(rng);
    p = compose(p, {2.0 * std::cos(k), 2.0 * std::sin(k), 2.0 * k});
  }
  return Polyline(points);
}

TEST(Polyline, HintedSearchMatchesFullSearchAlongThePath) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> lateral(-4.0, 4.0);
  std::uniform_real_distribution<double> advance(0.0, 5.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Polyline ref = make_path(rng);
    int hint = -1;
    double s = 1.0;
    while (s < ref.length() - 5.0) {
      // A point beside the path at arc length s.
      const auto full_at = ref.project(ref.points()[static_cast<std::size_t>(s / 2.0)]);
      const Vec2 normal(-std::sin(full_at.yaw_rad), std::cos(full_at.yaw_rad));
      const Vec2 p = ref.points()[static_cast<std::size_t>(s / 2.0)] + lateral(rng) * normal;
      const auto full = ref.project(p);
      const auto hinted = ref.project_near(p, hint);
      ASSERT_NEAR(hinted.s_m, full.s_m, 1e-9) << "trial " << trial << " s " << s;
      ASSERT_NEAR(hinted.d_m, full.d_m, 1e-9);
      hint = hinted.segment;
      s += advance(rng);
    }
  }
}

/// The projection as it was before the per-segment operands were precomputed and the redundant
/// backward walk dropped: Eigen expressions on the points, walk forward then backward.
Polyline::Projection project_reference(const Polyline& ref, const Vec2& p, int hint,
                                       int window = 4) {
  const int segments = static_cast<int>(ref.points().size()) - 1;
  auto foot = [&](int i) {
    const Vec2& a = ref.points()[static_cast<std::size_t>(i)];
    const Vec2 ab = ref.points()[static_cast<std::size_t>(i) + 1] - a;
    const double len2 = ab.squaredNorm();
    double t = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
    if (i > 0) t = std::max(t, 0.0);
    if (i < segments - 1) t = std::min(t, 1.0);
    return std::pair<double, double>{t, (p - (a + t * ab)).squaredNorm()};
  };
  const int lo = hint >= 0 ? std::max(0, hint - window) : 0;
  const int hi = hint >= 0 ? std::min(segments - 1, hint + window) : segments - 1;
  int best_i = lo;
  auto best = foot(lo);
  if (hint >= 0) {
    best_i = std::clamp(hint, lo, hi);
    best = foot(best_i);
    for (int dir : {1, -1}) {
      for (int i = best_i + dir; i >= lo && i <= hi; i += dir) {
        const auto f = foot(i);
        if (f.second >= best.second) break;
        best_i = i;
        best = f;
      }
    }
  } else {
    for (int i = lo + 1; i <= hi; ++i) {
      const auto f = foot(i);
      if (f.second < best.second) {
        best_i = i;
        best = f;
      }
    }
  }
  const auto k = static_cast<std::size_t>(best_i);
  const Vec2& a = ref.points()[k];
  const Vec2 ab = ref.points()[k + 1] - a;
  Polyline::Projection out;
  out.segment = best_i;
  out.s_m = ref.s()[k] + best.first * std::sqrt(ab.squaredNorm());
  out.yaw_rad = ref.segment_yaw(static_cast<int>(k));
  const double d = std::sqrt(best.second);
  out.d_m = cross(ab, p - a) >= 0.0 ? d : -d;
  return out;
}

TEST(Polyline, ProjectionEqualsTheReferenceAlgorithmBitForBit) {
  // Random points near the path (with hints that are right, behind, ahead or far off, so the
  // walk moves forward, backward or not at all) and far from it (global search).
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> lateral(-6.0, 6.0);
  std::uniform_int_distribution<int> hint_shift(-6, 6);
  int moved_back = 0;
  int moved_ahead = 0;
  for (int trial = 0; trial < 10; ++trial) {
    const Polyline ref = make_path(rng);
    ASSERT_EQ(static_cast<std::size_t>(ref.segments()), ref.points().size() - 1);
    const int segments = ref.segments();
    std::uniform_int_distribution<int> segment(0, segments - 1);
    for (int k = 0; k < 400; ++k) {
      const int at = segment(rng);
      const Vec2 a = ref.points()[static_cast<std::size_t>(at)];
      const Vec2 p = a + lateral(rng) * Vec2(-ref.direction(at).y(), ref.direction(at).x()) +
                     Vec2(lateral(rng), lateral(rng));
      const int hint = k % 7 == 0 ? -1 : std::clamp(at + hint_shift(rng), 0, segments - 1);
      const auto got = ref.project_near(p, hint);
      const auto want = project_reference(ref, p, hint);
      ASSERT_EQ(got.segment, want.segment) << "trial " << trial << " k " << k;
      ASSERT_EQ(got.s_m, want.s_m);
      ASSERT_EQ(got.d_m, want.d_m);
      ASSERT_EQ(got.yaw_rad, want.yaw_rad);
      if (hint >= 0) {
        moved_back += got.segment < hint ? 1 : 0;
        moved_ahead += got.segment > hint ? 1 : 0;
      }
    }
  }
  EXPECT_GT(moved_back, 100) << "the backward walk is exercised";
  EXPECT_GT(moved_ahead, 100) << "the forward walk is exercised";
}

TEST(Polyline, SignedOffsetAndExtensionBeyondTheEnds) {
  const Polyline ref = Polyline({{0.0, 0.0}, {10.0, 0.0}, {10.0, 0.0}, {20.0, 0.0}});
  ASSERT_EQ(ref.points().size(), 3U) << "the repeated point is dropped";
  EXPECT_NEAR(ref.length(), 20.0, 1e-12);
  const auto left = ref.project({5.0, 2.0});
  EXPECT_NEAR(left.s_m, 5.0, 1e-12);
  EXPECT_NEAR(left.d_m, 2.0, 1e-12);
  EXPECT_NEAR(ref.project({5.0, -1.5}).d_m, -1.5, 1e-12);
  EXPECT_NEAR(ref.project({-4.0, 1.0}).s_m, -4.0, 1e-12) << "extended before the start";
  EXPECT_NEAR(ref.project({27.0, 0.0}).s_m, 27.0, 1e-12) << "extended beyond the end";
}

TEST(Polyline, RangeProjectionSearchesOnlyTheSegmentsOfTheRange) {
  // A U-turn: the point (5, 1) is nearest the outbound leg, but restricted to the return leg
  // (s ≥ 31) its foot lies there, on the far side.
  const Polyline u({{0.0, 0.0}, {20.0, 0.0}, {20.0, 10.0}, {0.0, 10.0}});
  const Vec2 p(5.0, 1.0);
  const auto near = u.project(p);
  EXPECT_EQ(near.segment, 0);
  EXPECT_NEAR(near.d_m, 1.0, 1e-12);
  EXPECT_NEAR(near.distance_m, 1.0, 1e-12);
  const auto back = u.project(p, 31.0);
  EXPECT_EQ(back.segment, 2);
  EXPECT_NEAR(back.s_m, 45.0, 1e-12);
  EXPECT_NEAR(back.d_m, 9.0, 1e-12) << "left of the return leg (heading −x)";
  EXPECT_NEAR(back.yaw_rad, std::acos(-1.0), 1e-12);
  // The walk with no hint is the full search.
  const auto full = u.project_near(p, -1);
  EXPECT_EQ(full.segment, near.segment);
  EXPECT_EQ(full.s_m, near.s_m);
}

}  // namespace
}  // namespace swarmdrive::geometry
