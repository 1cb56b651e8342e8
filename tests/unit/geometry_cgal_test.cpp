// Cross-checks of polygon.hpp against CGAL's exact kernel. CGAL stays in this one translation unit
// (it is slow to compile).
#include <gtest/gtest.h>

#if __has_include(<CGAL/Exact_predicates_exact_constructions_kernel.h>)

// Our points are already in random order; this keeps CGAL's global random state out of the tests.
#define CGAL_DONT_SHUFFLE_IN_RANDOM_POLYGON_2
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/random_polygon_2.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <random>
#include <vector>

#include "geometry_random.hpp"
#include "swarmdrive/geometry/polygon.hpp"

namespace swarmdrive::geometry {
namespace {

using Exact = CGAL::Exact_predicates_exact_constructions_kernel;
using ExactPolygon = CGAL::Polygon_2<Exact>;
using Inexact = CGAL::Exact_predicates_inexact_constructions_kernel;

ExactPolygon to_cgal(const Polygon& p) {
  ExactPolygon out;
  for (const Vec2& v : p.vertices) out.push_back(Exact::Point_2(v.x(), v.y()));
  return out;
}

/// A random simple polygon that is in general not star-shaped: CGAL's 2-opt untangling of n
/// random points in a square of half-size `half` (m) around `centre`; random orientation.
Polygon random_two_opt_polygon(std::mt19937& rng, const Vec2& centre, int n, double half) {
  std::vector<Inexact::Point_2> points;
  for (int k = 0; k < n; ++k) {
    points.emplace_back(centre.x() + test::uniform(rng, -half, half),
                        centre.y() + test::uniform(rng, -half, half));
  }
  std::vector<Inexact::Point_2> simple;
  CGAL::random_polygon_2(points.size(), std::back_inserter(simple), points.begin());
  Polygon out;
  for (const auto& p : simple) out.vertices.emplace_back(p.x(), p.y());
  if (test::uniform_int(rng, 0, 1) == 1) std::reverse(out.vertices.begin(), out.vertices.end());
  return out;
}

/// Alternates star-shaped and 2-opt polygons with 5..40 vertices.
Polygon random_simple_polygon(std::mt19937& rng, int trial) {
  const Vec2 c(test::uniform(rng, -300, 300), test::uniform(rng, -300, 300));
  const int n = test::uniform_int(rng, 5, 40);
  return trial % 2 == 0 ? test::random_star(rng, c, n, test::uniform(rng, 0.5, 5), 30)
                        : random_two_opt_polygon(rng, c, n, 30.0);
}

/// Exact distance from p to the polygon's boundary, rounded once to double.
double exact_boundary_distance(const ExactPolygon& poly, const Exact::Point_2& p) {
  Exact::FT best = -1;
  for (auto e = poly.edges_begin(); e != poly.edges_end(); ++e) {
    const Exact::FT d2 = CGAL::squared_distance(p, *e);
    if (best < 0 || d2 < best) best = d2;
  }
  return std::sqrt(CGAL::to_double(best));
}

/// Random query points: uniform over the bounds + 5 m, plus points on and near the boundary.
std::vector<Vec2> query_points(std::mt19937& rng, const Polygon& poly) {
  const Aabb box = bounds(poly);
  std::vector<Vec2> points;
  for (int k = 0; k < 300; ++k) {
    points.emplace_back(test::uniform(rng, box.min.x() - 5, box.max.x() + 5),
                        test::uniform(rng, box.min.y() - 5, box.max.y() + 5));
  }
  const auto& v = poly.vertices;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Vec2& a = v[i];
    const Vec2& b = v[(i + 1) % v.size()];
    const double off = std::pow(10.0, test::uniform(rng, -9.0, 0.0));
    const double angle = test::uniform(rng, 0.0, 2.0 * std::numbers::pi);
    points.push_back(a);
    points.push_back(a + off * Vec2(std::cos(angle), std::sin(angle)));
    points.push_back(a + test::uniform(rng, 0, 1) * (b - a) +
                     off * Vec2(a.y() - b.y(), b.x() - a.x()).normalized() *
                         (test::uniform_int(rng, 0, 1) ? 1.0 : -1.0));
  }
  return points;
}

TEST(GeometryCgal, SignedAreaMatchesExactArea) {
  std::mt19937 rng(51);
  for (int trial = 0; trial < 400; ++trial) {
    const Polygon p = random_simple_polygon(rng, trial);
    const double exact = CGAL::to_double(to_cgal(p).area());
    EXPECT_NEAR(signed_area(p), exact, 1e-10 * std::abs(exact)) << "trial " << trial;
    EXPECT_NE(signed_area(p), 0.0);
  }
}

TEST(GeometryCgal, ContainsAndDistancesMatchExactComputation) {
  std::mt19937 rng(52);
  int inside = 0, outside = 0, on_boundary = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Polygon p = random_simple_polygon(rng, trial);
    const ExactPolygon exact = to_cgal(p);
    ASSERT_TRUE(exact.is_simple());
    for (const Vec2& q : query_points(rng, p)) {
      const Exact::Point_2 eq(q.x(), q.y());
      const double d = exact_boundary_distance(exact, eq);
      EXPECT_NEAR(boundary_distance(p, q), d, 1e-9) << "trial " << trial;
      const CGAL::Bounded_side side = exact.bounded_side(eq);
      if (side == CGAL::ON_BOUNDARY) {
        ++on_boundary;
        EXPECT_LT(boundary_distance(p, q), 1e-12);
        continue;  // either answer is allowed
      }
      const bool in = side == CGAL::ON_BOUNDED_SIDE;
      (in ? inside : outside)++;
      // Floating point may only misjudge points within rounding distance of the boundary.
      if (d > 1e-11) {
        EXPECT_EQ(contains(p, q), in) << "trial " << trial << " q " << q.transpose();
        EXPECT_EQ(signed_distance(p, q) < 0.0, in);
      }
      EXPECT_NEAR(signed_distance(p, q), in ? -d : d, 1e-9);
    }
  }
  EXPECT_GT(inside, 10000);
  EXPECT_GT(outside, 10000);
  EXPECT_GT(on_boundary, 1000);  // the vertices themselves
}

TEST(GeometryCgal, RandomSimplePolygonsAreSimple) {
  std::mt19937 rng(53);
  for (int trial = 0; trial < 400; ++trial) {
    const Polygon p = random_simple_polygon(rng, trial);
    ASSERT_TRUE(to_cgal(p).is_simple());
    EXPECT_TRUE(is_simple(p)) << "trial " << trial;
  }
}

// Vertices on a 4 x 4 lattice: many exactly collinear, touching, overlapping and repeated
// vertices, all decided exactly in double. Our is_simple must agree with CGAL's on every one.
TEST(GeometryCgal, IsSimpleMatchesCgalOnDegenerateLatticePolygons) {
  std::mt19937 rng(54);
  int simple = 0, not_simple = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    Polygon p;
    const int n = test::uniform_int(rng, 3, 7);
    for (int k = 0; k < n; ++k) {
      p.vertices.emplace_back(test::uniform_int(rng, 0, 3), test::uniform_int(rng, 0, 3));
    }
    const ExactPolygon exact = to_cgal(p);
    // CGAL's is_simple does not require a non-zero area; a simple polygon has one anyway.
    const bool expected = exact.is_simple() && exact.area() != 0;
    (expected ? simple : not_simple)++;
    ASSERT_EQ(is_simple(p), expected) << "trial " << trial;
  }
  EXPECT_GT(simple, 1000);
  EXPECT_GT(not_simple, 1000);
}

/// Exact reference for intersects(), which treats polygons as closed sets: two simple polygons
/// share a point iff two boundary edges meet (touching counts) or a vertex of one lies in the
/// interior of the other. Kernel predicates only: CGAL's polygon do_intersect (Boolean set
/// operations) is regularised (touching does not count) and trips UBSan inside the arrangement
/// code, which the asan preset treats as fatal.
struct ReferenceIntersect {
  int degenerate_contact = 0;  ///< pairs whose boundaries meet, but never in a proper crossing

  bool operator()(const Polygon& a, const Polygon& b) {
    const ExactPolygon ea = to_cgal(a);
    const ExactPolygon eb = to_cgal(b);
    bool meet = false, proper = false;
    for (auto sa = ea.edges_begin(); sa != ea.edges_end(); ++sa) {
      for (auto sb = eb.edges_begin(); sb != eb.edges_end(); ++sb) {
        if (!CGAL::do_intersect(*sa, *sb)) continue;
        meet = true;
        const auto o1 = CGAL::orientation(sa->source(), sa->target(), sb->source());
        const auto o2 = CGAL::orientation(sa->source(), sa->target(), sb->target());
        const auto o3 = CGAL::orientation(sb->source(), sb->target(), sa->source());
        const auto o4 = CGAL::orientation(sb->source(), sb->target(), sa->target());
        proper |= o1 * o2 < 0 && o3 * o4 < 0;
      }
    }
    const bool nested = eb.bounded_side(ea.vertex(0)) == CGAL::ON_BOUNDED_SIDE ||
                        ea.bounded_side(eb.vertex(0)) == CGAL::ON_BOUNDED_SIDE;
    if (meet && !proper && !nested) ++degenerate_contact;
    return meet || nested;
  }
};

TEST(GeometryCgal, IntersectsMatchesExactReferenceOnRandomBoxes) {
  std::mt19937 rng(55);
  ReferenceIntersect reference;
  int hits = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Pose2 pa = test::random_pose(rng, 10.0);
    const Pose2 pb = test::random_pose(rng, 10.0);
    const Polygon a = oriented_box(pa, test::uniform(rng, 0.5, 10), test::uniform(rng, 0.5, 4));
    const Polygon b = oriented_box(pb, test::uniform(rng, 0.5, 10), test::uniform(rng, 0.5, 4));
    const bool expected = reference(a, b);
    hits += expected ? 1 : 0;
    ASSERT_EQ(intersects(a, b), expected) << "trial " << trial;
    ASSERT_EQ(intersects(b, a), expected) << "trial " << trial;
  }
  EXPECT_GT(hits, 300);
  EXPECT_LT(hits, 2700);
}

// Axis-aligned integer boxes touch along edges and corners and nest exactly.
TEST(GeometryCgal, IntersectsMatchesExactReferenceOnTouchingLatticeBoxes) {
  std::mt19937 rng(56);
  ReferenceIntersect reference;
  int hits = 0;
  auto box = [&] {
    const int x = test::uniform_int(rng, 0, 6), y = test::uniform_int(rng, 0, 6);
    const int w = test::uniform_int(rng, 1, 4), h = test::uniform_int(rng, 1, 4);
    return Polygon{{{double(x), double(y)},
                    {double(x + w), double(y)},
                    {double(x + w), double(y + h)},
                    {double(x), double(y + h)}}};
  };
  for (int trial = 0; trial < 3000; ++trial) {
    const Polygon a = box();
    const Polygon b = box();
    const bool expected = reference(a, b);
    hits += expected ? 1 : 0;
    ASSERT_EQ(intersects(a, b), expected) << "trial " << trial;
    ASSERT_EQ(intersects(b, a), expected) << "trial " << trial;
  }
  EXPECT_GT(hits, 300);
  EXPECT_LT(hits, 2700);
  EXPECT_GT(reference.degenerate_contact, 100);  // shared edges or corners, collinear overlaps
}

TEST(GeometryCgal, IntersectsMatchesExactReferenceForNonConvexPolygons) {
  std::mt19937 rng(57);
  ReferenceIntersect reference;
  int hits = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const Polygon a = random_simple_polygon(rng, trial);
    const Vec2 c = bounds(a).min + test::uniform(rng, 0, 1) * (bounds(a).max - bounds(a).min);
    const Polygon b = trial % 3 == 0
                          ? oriented_box({c.x(), c.y(), test::uniform(rng, -3, 3)},
                                         test::uniform(rng, 0.5, 8), test::uniform(rng, 0.5, 3))
                          : test::random_star(rng, c, test::uniform_int(rng, 3, 12), 0.3, 4);
    const bool expected = reference(a, b);
    hits += expected ? 1 : 0;
    ASSERT_EQ(intersects(a, b), expected) << "trial " << trial;
  }
  EXPECT_GT(hits, 100);
  EXPECT_LT(hits, 500);
}

}  // namespace
}  // namespace swarmdrive::geometry

#else
TEST(GeometryCgal, CgalNotInstalled) {
  GTEST_SKIP() << "CGAL headers not found";
}
#endif
