#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "geometry_random.hpp"
#include "swarmdrive/geometry/polygon.hpp"

// Properties that need no reference implementation. The cross-checks against CGAL are in
// geometry_cgal_test.cpp.

namespace swarmdrive::geometry {
namespace {

Polygon poly(std::initializer_list<Vec2> v) {
  return Polygon{std::vector<Vec2>(v)};
}

TEST(GeometryPolygon, SegmentDistanceMatchesDenseSampling) {
  std::mt19937 rng(31);
  for (int t = 0; t < 300; ++t) {
    const Vec2 a(test::uniform(rng, -10, 10), test::uniform(rng, -10, 10));
    const Vec2 b = t % 10 == 0 ? a : Vec2(test::uniform(rng, -10, 10), test::uniform(rng, -10, 10));
    const Vec2 p(test::uniform(rng, -15, 15), test::uniform(rng, -15, 15));
    constexpr int kSamples = 20000;
    double sampled = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= kSamples; ++k) {
      sampled = std::min(sampled, (a + (b - a) * (double(k) / kSamples) - p).norm());
    }
    const double d = segment_distance(a, b, p);
    EXPECT_LE(d, sampled + 1e-12);
    EXPECT_GE(d, sampled - (b - a).norm() / kSamples);
    EXPECT_NEAR(segment_distance(b, a, p), d, 1e-12);
  }
}

TEST(GeometryPolygon, BoundsAreAttainedAndContainAllVertices) {
  std::mt19937 rng(32);
  for (int t = 0; t < 200; ++t) {
    const Polygon p = test::random_star(rng, {test::uniform(rng, -50, 50), 3.0},
                                        test::uniform_int(rng, 3, 40), 1.0, 20.0);
    const Aabb box = bounds(p);
    bool min_x = false, max_x = false, min_y = false, max_y = false;
    for (const Vec2& v : p.vertices) {
      EXPECT_TRUE((v.array() >= box.min.array()).all() && (v.array() <= box.max.array()).all());
      min_x |= v.x() == box.min.x();
      max_x |= v.x() == box.max.x();
      min_y |= v.y() == box.min.y();
      max_y |= v.y() == box.max.y();
    }
    EXPECT_TRUE(min_x && max_x && min_y && max_y);
  }
}

TEST(GeometryPolygon, RigidMotionPreservesAreaAndDistance) {
  std::mt19937 rng(33);
  for (int t = 0; t < 200; ++t) {
    const Polygon local = test::random_star(rng, {0.0, 0.0}, test::uniform_int(rng, 3, 40), 1, 20);
    const Pose2 pose = test::random_pose(rng, 1000.0);
    const Polygon world = to_world(pose, local);
    EXPECT_NEAR(signed_area(world), signed_area(local), 1e-9 * std::abs(signed_area(local)));
    for (int k = 0; k < 20; ++k) {
      const Vec2 q(test::uniform(rng, -25, 25), test::uniform(rng, -25, 25));
      const Vec2 qw = to_world(pose, q);
      EXPECT_NEAR(boundary_distance(world, qw), boundary_distance(local, q), 1e-9);
      if (boundary_distance(local, q) > 1e-6) {
        EXPECT_EQ(contains(world, qw), contains(local, q));
      }
    }
  }
}

TEST(GeometryPolygon, CounterClockwiseReversesOnlyClockwiseInput) {
  std::mt19937 rng(34);
  for (int t = 0; t < 200; ++t) {
    const Polygon p = test::random_star(rng, {1.0, 2.0}, test::uniform_int(rng, 3, 30), 0.5, 8);
    const Polygon ccw = counter_clockwise(p);
    EXPECT_GT(signed_area(ccw), 0.0);
    EXPECT_NEAR(signed_area(ccw), std::abs(signed_area(p)), 1e-9);
    std::vector<Vec2> expected = p.vertices;
    if (signed_area(p) < 0.0) std::reverse(expected.begin(), expected.end());
    EXPECT_EQ(ccw.vertices, expected);
  }
}

TEST(GeometryPolygon, OrientedBoxIsTheCounterClockwiseRectangle) {
  std::mt19937 rng(35);
  for (int t = 0; t < 300; ++t) {
    const Pose2 c = test::random_pose(rng, 100.0);
    const double l = test::uniform(rng, 0.1, 20.0);
    const double w = test::uniform(rng, 0.1, 5.0);
    const Polygon box = oriented_box(c, l, w);
    ASSERT_EQ(box.vertices.size(), 4U);
    EXPECT_NEAR(signed_area(box), l * w, 1e-9 * l * w + 1e-12);
    EXPECT_NEAR((box.vertices[1] - box.vertices[0]).norm(), l, 1e-9);
    EXPECT_NEAR((box.vertices[2] - box.vertices[1]).norm(), w, 1e-9);
    // The first edge runs along the heading.
    EXPECT_NEAR(((box.vertices[1] - box.vertices[0]) / l - c.heading()).norm(), 0.0, 1e-9);
    Vec2 mean = Vec2::Zero();
    for (const Vec2& v : box.vertices) mean += 0.25 * v;
    EXPECT_NEAR((mean - c.position()).norm(), 0.0, 1e-9);
    EXPECT_TRUE(contains(box, c.position()));
    EXPECT_FALSE(contains(box, c.position() + (0.5 * l + 0.01) * c.heading()));
  }
}

TEST(GeometryPolygon, SignedDistanceIsNegativeInside) {
  std::mt19937 rng(36);
  for (int t = 0; t < 100; ++t) {
    const Polygon p = test::random_star(rng, {0.0, 0.0}, test::uniform_int(rng, 3, 30), 2, 10);
    // The centre of a star polygon is inside it (all angular gaps are below π).
    EXPECT_TRUE(contains(p, Vec2(0.0, 0.0)));
    EXPECT_LT(signed_distance(p, Vec2(0.0, 0.0)), 0.0);
    EXPECT_GT(signed_distance(p, Vec2(11.0, 0.0)), 0.0);
    for (int k = 0; k < 50; ++k) {
      const Vec2 q(test::uniform(rng, -12, 12), test::uniform(rng, -12, 12));
      EXPECT_EQ(std::abs(signed_distance(p, q)), boundary_distance(p, q));
      EXPECT_EQ(signed_distance(p, q) < 0.0, contains(p, q));
    }
  }
}

TEST(GeometryPolygon, IsSimpleRejectsDegenerateAndSelfIntersectingInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(is_simple(poly({{0, 0}, {1, 0}, {0, 1}})));
  EXPECT_TRUE(is_simple(poly({{0, 0}, {0, 1}, {1, 0}})));  // clockwise is fine
  EXPECT_FALSE(is_simple(poly({})));
  EXPECT_FALSE(is_simple(poly({{0, 0}, {1, 0}})));
  EXPECT_FALSE(is_simple(poly({{0, 0}, {1, 0}, {2, 0}})));                  // collinear, zero area
  EXPECT_FALSE(is_simple(poly({{0, 0}, {2, 0}, {2, 2}, {0, 2}, {0, 0}})));  // repeated first
  EXPECT_FALSE(is_simple(poly({{0, 0}, {2, 0}, {2, 0}, {2, 2}, {0, 2}})));  // duplicate vertex
  EXPECT_FALSE(is_simple(poly({{0, 0}, {2, 0}, {0, 2}, {2, 2}})));          // bow-tie
  EXPECT_FALSE(is_simple(poly({{0, 0}, {4, 0}, {4, 4}, {2, 0}, {0, 4}})));  // vertex on an edge
  EXPECT_FALSE(is_simple(poly({{0, 0}, {4, 0}, {2, 0}, {2, 3}})));          // spike folds back
  EXPECT_FALSE(is_simple(poly({{0, 0}, {4, 0}, {4, 4}, {2, 2}, {4, 2}, {0, 4}})));  // crossing
  EXPECT_FALSE(is_simple(poly({{0, 0}, {1, 0}, {nan, 1}})));
  EXPECT_FALSE(is_simple(poly({{0, 0}, {1, 0}, {1, inf}})));
  // A figure eight through a shared vertex.
  EXPECT_FALSE(is_simple(poly({{0, 0}, {1, 1}, {2, 0}, {2, 2}, {1, 1}, {0, 2}})));
  // Collinear consecutive edges pointing the same way are allowed (a straight-angle vertex).
  EXPECT_TRUE(is_simple(poly({{0, 0}, {1, 0}, {2, 0}, {2, 2}, {0, 2}})));
}

TEST(GeometryPolygon, IsSimpleAcceptsStarsAndRejectsThemWithTwoVerticesSwapped) {
  std::mt19937 rng(37);
  int rejected = 0;
  for (int t = 0; t < 300; ++t) {
    const int n = test::uniform_int(rng, 5, 40);
    EXPECT_TRUE(is_simple(test::random_star(rng, {test::uniform(rng, -100, 100), 0.0}, n, 1, 10)));
    // Points on a circle are in convex position, so the only simple orders of them are the
    // cyclic ones; swapping vertex 0 with vertex n/2 (n >= 5) leaves none of those.
    Polygon p = test::random_star(rng, {test::uniform(rng, -100, 100), 5.0}, n, 10.0, 10.0);
    EXPECT_TRUE(is_simple(p));
    std::swap(p.vertices[0], p.vertices[n / 2]);
    const bool simple = is_simple(p);
    rejected += simple ? 0 : 1;
    EXPECT_FALSE(simple) << "n = " << n;
  }
  EXPECT_EQ(rejected, 300);
}

TEST(GeometryPolygon, IntersectsIsSymmetricAndDetectsContainmentAndSeparation) {
  std::mt19937 rng(38);
  int contained = 0;
  for (int t = 0; t < 300; ++t) {
    const Vec2 c(test::uniform(rng, -100, 100), test::uniform(rng, -100, 100));
    const Polygon big = test::random_star(rng, c, test::uniform_int(rng, 3, 30), 5.0, 10.0);
    // A box of half-diagonal 0.36 around a centre at least that far inside: no edge contact.
    ASSERT_TRUE(contains(big, c));
    if (boundary_distance(big, c) <= 0.36) continue;
    ++contained;
    const Polygon small = oriented_box({c.x(), c.y(), test::uniform(rng, -3, 3)}, 0.5, 0.5);
    EXPECT_TRUE(intersects(big, small));
    EXPECT_TRUE(intersects(small, big));
    const Pose2 far{c.x() + 25.0, c.y(), test::uniform(rng, -3, 3)};
    const Polygon away = oriented_box(far, 4.0, 4.0);
    EXPECT_FALSE(intersects(big, away));
    EXPECT_FALSE(intersects(away, big));
    EXPECT_TRUE(intersects(big, big));
  }
  EXPECT_GT(contained, 250);
  // Touching boundaries count (closed sets), a gap does not.
  const Polygon a = poly({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  EXPECT_TRUE(intersects(a, poly({{1, 0}, {2, 0}, {2, 1}, {1, 1}})));
  EXPECT_TRUE(intersects(a, poly({{1, 1}, {2, 1}, {2, 2}, {1, 2}})));
  EXPECT_FALSE(intersects(a, poly({{1.001, 0}, {2, 0}, {2, 1}, {1.001, 1}})));
  // Non-convex: a box inside the notch of a U does not intersect it.
  const Polygon u = poly({{0, 0}, {6, 0}, {6, 6}, {4, 6}, {4, 2}, {2, 2}, {2, 6}, {0, 6}});
  EXPECT_FALSE(intersects(u, poly({{2.5, 3}, {3.5, 3}, {3.5, 7}, {2.5, 7}})));
  EXPECT_TRUE(intersects(u, poly({{2.5, 1}, {3.5, 1}, {3.5, 7}, {2.5, 7}})));
}

}  // namespace
}  // namespace swarmdrive::geometry

namespace swarmdrive::geometry {
namespace {

TEST(PolygonDistance, ParallelAndRotatedBoxes) {
  const Polygon a = oriented_box({0.0, 0.0, 0.0}, 4.0, 2.0);
  EXPECT_NEAR(polygon_distance(a, oriented_box({0.0, 3.5, 0.0}, 4.0, 2.0)), 1.5, 1e-12);
  EXPECT_NEAR(polygon_distance(a, oriented_box({7.0, 0.0, 0.0}, 4.0, 2.0)), 3.0, 1e-12);
  EXPECT_EQ(polygon_distance(a, oriented_box({1.0, 1.0, 0.3}, 4.0, 2.0)), 0.0);
  // Corner to corner along the diagonal: boxes offset by (5, 3) → gap (1, 1).
  EXPECT_NEAR(polygon_distance(a, oriented_box({5.0, 3.0, 0.0}, 4.0, 2.0)), std::sqrt(2.0), 1e-12);
}

TEST(PolygonDistance, MatchesDenseSamplingOnRandomBoxes) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(-10.0, 10.0);
  std::uniform_real_distribution<double> ang(-3.1, 3.1);
  for (int k = 0; k < 200; ++k) {
    const Polygon a = oriented_box({pos(rng), pos(rng), ang(rng)}, 4.5, 1.8);
    const Polygon b = oriented_box({pos(rng), pos(rng), ang(rng)}, 3.0, 2.0);
    const double d = polygon_distance(a, b);
    // Independent estimate: boundary points of a sampled densely, distance to b's boundary.
    double sampled = 1e9;
    for (std::size_t i = 0; i < a.vertices.size(); ++i) {
      const Vec2& p = a.vertices[i];
      const Vec2& q = a.vertices[(i + 1) % a.vertices.size()];
      for (int s = 0; s <= 400; ++s) {
        sampled = std::min(sampled, boundary_distance(b, p + (q - p) * (s / 400.0)));
      }
    }
    if (intersects(a, b)) {
      EXPECT_EQ(d, 0.0);
    } else {
      EXPECT_LE(d, sampled + 1e-12);
      EXPECT_GE(d, sampled - 0.012) << "sampling step is 4.5/400 m";
    }
  }
}

// convex_hull: the one hull of the project (lane shapes, the safety monitor's clip regions).
TEST(GeometryConvexHull, ContainsEveryPointAndIsConvexCounterClockwise) {
  std::mt19937 rng(39);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Vec2> pts(3 + trial % 20);
    for (Vec2& p : pts) p = Vec2(u(rng), u(rng));
    const Polygon hull = convex_hull(pts);
    ASSERT_GE(hull.vertices.size(), 3u) << trial;
    EXPECT_GT(signed_area(hull), 0.0) << "counter-clockwise, trial " << trial;
    const std::size_t n = hull.vertices.size();
    for (std::size_t i = 0; i < n; ++i) {  // strictly convex: every turn to the left
      const Vec2 a = hull.vertices[i], b = hull.vertices[(i + 1) % n],
                 c = hull.vertices[(i + 2) % n];
      EXPECT_GT((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x(), 0.0) << trial;
    }
    for (const Vec2& p : pts) EXPECT_LE(signed_distance(hull, p), 1e-9) << trial;
    for (const Vec2& v : hull.vertices) {  // its vertices are input points
      EXPECT_NE(std::find(pts.begin(), pts.end(), v), pts.end()) << trial;
    }
  }
}

TEST(GeometryConvexHull, DegenerateInputKeepsFewerThanThreeVertices) {
  EXPECT_TRUE(convex_hull({}).vertices.empty());
  EXPECT_EQ(convex_hull({{1, 1}, {1, 1}, {1, 1}}).vertices.size(), 1u) << "one distinct point";
  const Polygon line = convex_hull({{0, 0}, {2, 2}, {1, 1}, {3, 3}});
  ASSERT_EQ(line.vertices.size(), 2u) << "collinear: the two ends";
  EXPECT_EQ(line.vertices[0], Vec2(0, 0));
  EXPECT_EQ(line.vertices[1], Vec2(3, 3));
  const Polygon square = convex_hull({{0, 0}, {1, 0}, {2, 0}, {2, 2}, {0, 2}, {1, 1}});
  EXPECT_EQ(square.vertices.size(), 4u) << "no collinear vertex, no inner point";
  EXPECT_NEAR(signed_area(square), 4.0, 1e-12);
}

}  // namespace
}  // namespace swarmdrive::geometry
