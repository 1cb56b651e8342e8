#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "geometry_random.hpp"
#include "swarmdrive/geometry/footprint.hpp"

namespace swarmdrive::geometry {
namespace {

VehicleShape random_shape(std::mt19937& rng) {
  VehicleShape s;
  s.length_m = test::uniform(rng, 2.0, 18.0);
  s.width_m = test::uniform(rng, 1.2, 2.8);
  s.rear_overhang_m = test::uniform(rng, 0.0, 0.4 * s.length_m);
  s.wheelbase_m = test::uniform(rng, 0.4, 0.6) * s.length_m;
  return s;
}

TEST(GeometryFootprint, RadiusAndOffsetsFollowTheSliceFormula) {
  std::mt19937 rng(21);
  for (int t = 0; t < 500; ++t) {
    const VehicleShape s = random_shape(rng);
    for (int n = 1; n <= kMaxCircles; ++n) {
      const CircleCover c = make_circle_cover(s, n);
      ASSERT_EQ(c.count, n);
      const double half = s.length_m / (2.0 * n);
      EXPECT_NEAR(c.radius_m, std::sqrt(half * half + 0.25 * s.width_m * s.width_m), 1e-12);
      for (int i = 0; i < n; ++i) {
        EXPECT_NEAR(c.offsets_m[i], -s.rear_overhang_m + half * (2 * i + 1), 1e-12);
      }
      for (int i = n; i < kMaxCircles; ++i) EXPECT_EQ(c.offsets_m[i], 0.0);
    }
  }
}

TEST(GeometryFootprint, CircleCoverContainsEveryPointOfTheRectangle) {
  std::mt19937 rng(22);
  for (int t = 0; t < 200; ++t) {
    const VehicleShape s = random_shape(rng);
    const Pose2 pose = test::random_pose(rng, 200.0);
    const int n = test::uniform_int(rng, 1, kMaxCircles);
    const CircleCover c = make_circle_cover(s, n);
    const Polygon rect = footprint_polygon(s, pose);
    auto covered = [&](const Vec2& world) {
      double best = std::numeric_limits<double>::infinity();
      for (int i = 0; i < c.count; ++i) {
        best = std::min(best, (world - to_world(pose, Vec2(c.offsets_m[i], 0.0))).norm());
      }
      return best <= c.radius_m + 1e-9;
    };
    // Corners and edges (the hardest points), then the interior.
    for (const Vec2& corner : rect.vertices) EXPECT_TRUE(covered(corner));
    for (int k = 0; k < 400; ++k) {
      const double u = test::uniform(rng, 0.0, 1.0);
      const double v = test::uniform(rng, 0.0, 1.0);
      const Vec2 local(-s.rear_overhang_m + u * s.length_m, (v - 0.5) * s.width_m);
      EXPECT_TRUE(covered(to_world(pose, local))) << "u = " << u << ", v = " << v;
      const Vec2 on_side(-s.rear_overhang_m + u * s.length_m, (v < 0.5 ? -0.5 : 0.5) * s.width_m);
      EXPECT_TRUE(covered(to_world(pose, on_side)));
    }
  }
}

TEST(GeometryFootprint, CoverIsTightEachSliceCornerIsOnItsCircle) {
  std::mt19937 rng(23);
  for (int t = 0; t < 200; ++t) {
    const VehicleShape s = random_shape(rng);
    const int n = test::uniform_int(rng, 1, kMaxCircles);
    const CircleCover c = make_circle_cover(s, n);
    for (int i = 0; i < n; ++i) {
      const double x0 = -s.rear_overhang_m + s.length_m * i / n;
      const Vec2 corner(x0, 0.5 * s.width_m);
      EXPECT_NEAR((corner - Vec2(c.offsets_m[i], 0.0)).norm(), c.radius_m, 1e-9);
    }
  }
}

TEST(GeometryFootprint, InvalidCountOrShapeThrows) {
  const VehicleShape s;
  for (int n : {0, -1, kMaxCircles + 1, 100}) {
    EXPECT_THROW(make_circle_cover(s, n), std::invalid_argument) << n;
  }
  try {
    make_circle_cover(s, 9);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("count = 9"), std::string::npos) << e.what();
  }
  VehicleShape bad = s;
  bad.width_m = 0.0;
  EXPECT_THROW(make_circle_cover(bad, 3), std::invalid_argument);
  bad = s;
  bad.length_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(make_circle_cover(bad, 3), std::invalid_argument);
  EXPECT_NO_THROW(make_circle_cover(s, 1));
  EXPECT_NO_THROW(make_circle_cover(s, kMaxCircles));
}

TEST(GeometryFootprint, FootprintIsTheCounterClockwiseRectangleAroundTheRearAxle) {
  std::mt19937 rng(24);
  for (int t = 0; t < 500; ++t) {
    const VehicleShape s = random_shape(rng);
    const Pose2 pose = test::random_pose(rng, 300.0);
    const Polygon rect = footprint_polygon(s, pose);
    ASSERT_EQ(rect.vertices.size(), 4U);
    EXPECT_NEAR(signed_area(rect), s.length_m * s.width_m, 1e-6);
    // Back in the vehicle frame, the corners span [-rear_overhang, length - rear_overhang] x ±w/2.
    const Pose2 inv = inverse(pose);
    double min_x = 1e9, max_x = -1e9, min_y = 1e9, max_y = -1e9;
    for (const Vec2& w : rect.vertices) {
      const Vec2 l = to_world(inv, w);
      min_x = std::min(min_x, l.x());
      max_x = std::max(max_x, l.x());
      min_y = std::min(min_y, l.y());
      max_y = std::max(max_y, l.y());
    }
    EXPECT_NEAR(min_x, -s.rear_overhang_m, 1e-9);
    EXPECT_NEAR(max_x, s.length_m - s.rear_overhang_m, 1e-9);
    EXPECT_NEAR(min_y, -0.5 * s.width_m, 1e-9);
    EXPECT_NEAR(max_y, 0.5 * s.width_m, 1e-9);
    // The geometric centre sits centre_offset_m ahead of the reference point.
    Vec2 mean = Vec2::Zero();
    for (const Vec2& w : rect.vertices) mean += 0.25 * w;
    EXPECT_NEAR((mean - to_world(pose, Vec2(s.centre_offset_m(), 0.0))).norm(), 0.0, 1e-9);
  }
}

}  // namespace
}  // namespace swarmdrive::geometry
