#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "geometry_random.hpp"
#include "swarmdrive/geometry/distance_grid.hpp"

namespace swarmdrive::geometry {
namespace {

using Rings = std::vector<Polygon>;

/// Reference: even-odd over all rings with contains(), distance = min boundary_distance, clamped.
DistanceGrid::Query brute_force(const Rings& rings, const Vec2& p, double max_distance) {
  DistanceGrid::Query q{false, std::numeric_limits<double>::infinity()};
  for (const Polygon& r : rings) {
    q.inside ^= contains(r, p);
    q.distance_m = std::min(q.distance_m, boundary_distance(r, p));
  }
  q.distance_m = std::min(q.distance_m, max_distance);
  return q;
}

Aabb rings_bounds(const Rings& rings) {
  Aabb box = bounds(rings.front());
  for (const Polygon& r : rings) {
    const Aabb b = bounds(r);
    box.min = box.min.cwiseMin(b.min);
    box.max = box.max.cwiseMax(b.max);
  }
  return box;
}

/// Checks one query. Within the rings' bounds + margin the grid must match the brute force (the
/// inside flag may differ only for points within `boundary_tol` of an edge); beyond bounds +
/// margin + one cell it must report outside at max_distance; in between it may do either.
struct Checker {
  const Rings& rings;
  const DistanceGrid& grid;
  DistanceGrid::Options options;
  Aabb core;
  double boundary_tol = 0.0;   ///< m, inside may differ from the brute force this close to an edge
  double distance_tol = 1e-9;  ///< m
  int compared = 0, inside = 0, on_boundary = 0, outside_grid = 0;

  Checker(const Rings& r, const DistanceGrid& g, const DistanceGrid::Options& o, double tol)
      : rings(r),
        grid(g),
        options(o),
        core(rings_bounds(r)),
        boundary_tol(tol),
        distance_tol(std::max(1e-9, tol)) {
    core.min -= Vec2::Constant(o.margin_m);
    core.max += Vec2::Constant(o.margin_m);
  }

  void check(const Vec2& p) {
    const DistanceGrid::Query g = grid.query(p);
    const DistanceGrid::Query b = brute_force(rings, p, options.max_distance_m);
    const bool in_core =
        (p.array() >= core.min.array()).all() && (p.array() <= core.max.array()).all();
    const double beyond = std::max((core.min - p).maxCoeff(), (p - core.max).maxCoeff());
    const bool grid_outside_answer = !g.inside && g.distance_m == options.max_distance_m;
    if (!in_core) {
      ASSERT_FALSE(b.inside) << "test bug: beyond the bounds";
      if (beyond > options.cell_size_m) {
        ++outside_grid;
        ASSERT_TRUE(grid_outside_answer) << "p = " << p.transpose();
        return;
      }
      if (grid_outside_answer) return;
    }
    ++compared;
    inside += b.inside ? 1 : 0;
    on_boundary += b.distance_m == 0.0 ? 1 : 0;
    ASSERT_NEAR(g.distance_m, b.distance_m, distance_tol) << "p = " << p.transpose();
    if (b.distance_m > boundary_tol) {
      ASSERT_EQ(g.inside, b.inside) << "p = " << p.transpose() << ", distance " << b.distance_m;
    }
    ASSERT_EQ(grid.signed_inside_distance(p), g.inside ? g.distance_m : -g.distance_m);
  }
};

// Rings on the integer lattice (random, so often self-intersecting, with repeated vertices,
// collinear overlapping edges and horizontal edges) and queries on the 1/4 lattice: every
// computation is exact in double, so the grid must agree with contains() exactly, including for
// points on edges and vertices and for cell centres lying on edges (contains() and the grid
// share the half-open convention for boundary points).
TEST(GeometryDistanceGrid, MatchesBruteForceExactlyOnLatticeInputIncludingBoundaryPoints) {
  std::mt19937 rng(41);
  constexpr std::array kCells = {0.5, 1.0, 2.0, 4.0};
  constexpr std::array kMargins = {0.5, 1.0, 1.5, 2.0, 3.0};
  constexpr std::array kMaxDistances = {0.5, 1.25, 3.0, 6.0};
  int on_boundary = 0, centres_on_boundary = 0, inside = 0, outside_grid = 0;
  for (int trial = 0; trial < 60; ++trial) {
    Rings rings(test::uniform_int(rng, 1, 3));
    for (Polygon& r : rings) {
      const int n = test::uniform_int(rng, 3, 12);
      for (int k = 0; k < n; ++k) {
        r.vertices.emplace_back(test::uniform_int(rng, 0, 16), test::uniform_int(rng, 0, 16));
      }
    }
    DistanceGrid::Options o;
    o.cell_size_m = kCells[trial % kCells.size()];
    o.margin_m = kMargins[test::uniform_int(rng, 0, kMargins.size() - 1)];
    o.max_distance_m = kMaxDistances[test::uniform_int(rng, 0, kMaxDistances.size() - 1)];
    const DistanceGrid grid(rings, o);
    Checker checker(rings, grid, o, 0.0);  // exact: no tolerance for boundary points
    const Aabb box = rings_bounds(rings);
    const Vec2 origin = box.min - Vec2::Constant(o.margin_m);  // where the cells start
    for (double x = box.min.x() - o.margin_m - 6.0; x <= box.max.x() + o.margin_m + 6.0;
         x += 0.25) {
      for (double y = box.min.y() - o.margin_m - 6.0; y <= box.max.y() + o.margin_m + 6.0;
           y += 0.25) {
        ASSERT_NO_FATAL_FAILURE(checker.check({x, y}));
        const double ix = (x - origin.x()) / o.cell_size_m - 0.5;
        const double iy = (y - origin.y()) / o.cell_size_m - 0.5;
        if (ix == std::floor(ix) && iy == std::floor(iy) &&
            brute_force(rings, {x, y}, o.max_distance_m).distance_m == 0.0) {
          ++centres_on_boundary;
        }
      }
    }
    on_boundary += checker.on_boundary;
    inside += checker.inside;
    outside_grid += checker.outside_grid;
  }
  // The degenerate cases this test is about did occur.
  EXPECT_GT(on_boundary, 1000);
  EXPECT_GT(centres_on_boundary, 50);
  EXPECT_GT(inside, 10000);
  EXPECT_GT(outside_grid, 10000);
}

void add_near_points(std::mt19937& rng, const Rings& rings, std::vector<Vec2>& points) {
  for (const Polygon& r : rings) {
    const auto& v = r.vertices;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const Vec2& a = v[i];
      const Vec2& b = v[(i + 1) % v.size()];
      const double angle = test::uniform(rng, 0.0, 2.0 * std::numbers::pi);
      const double off = std::pow(10.0, test::uniform(rng, -11.0, 0.0));
      points.push_back(a);
      points.push_back(a + off * Vec2(std::cos(angle), std::sin(angle)));
      const Vec2 on_edge = a + test::uniform(rng, 0.0, 1.0) * (b - a);
      const Vec2 normal = Vec2(a.y() - b.y(), b.x() - a.x()).normalized();
      points.push_back(on_edge);
      points.push_back(on_edge + (test::uniform_int(rng, 0, 1) ? off : -off) * normal);
    }
  }
}

TEST(GeometryDistanceGrid, MatchesBruteForceOnRandomPolygonsWithHolesAndObstacles) {
  std::mt19937 rng(42);
  int inside = 0, compared = 0;
  for (int trial = 0; trial < 40; ++trial) {
    // Every fourth map sits at UTM-like coordinates, where the rounding error is ~1e-9 m.
    const Vec2 utm = trial % 4 == 3 ? Vec2(4.5e5, 5.8e6) : Vec2::Zero();
    const Vec2 c = utm + Vec2(test::uniform(rng, -500.0, 500.0), test::uniform(rng, -500.0, 500.0));
    Rings rings;
    rings.push_back(test::random_star(rng, c, test::uniform_int(rng, 5, 200), 30.0, 60.0));
    rings.push_back(test::random_star(rng, c, test::uniform_int(rng, 3, 40), 5.0, 15.0));  // hole
    for (int k = test::uniform_int(rng, 0, 4); k > 0; --k) {  // obstacles, may poke out
      const Vec2 at = c + Vec2(test::uniform(rng, -60, 60), test::uniform(rng, -60, 60));
      rings.push_back(k % 2 ? oriented_box({at.x(), at.y(), test::uniform(rng, -3.0, 3.0)},
                                           test::uniform(rng, 1, 10), test::uniform(rng, 1, 4))
                            : test::random_star(rng, at, test::uniform_int(rng, 3, 12), 1, 6));
    }
    DistanceGrid::Options o;
    o.cell_size_m = test::uniform(rng, 0.5, 4.0);
    o.max_distance_m = test::uniform(rng, 0.5, 8.0);
    o.margin_m = test::uniform(rng, 0.5, 6.0);
    const DistanceGrid grid(rings, o);
    Checker checker(rings, grid, o, 1e-10 + 1e-14 * c.cwiseAbs().maxCoeff());

    std::vector<Vec2> points;
    const Aabb box = rings_bounds(rings);
    const Vec2 lo = box.min - Vec2::Constant(o.margin_m + 3.0 * o.cell_size_m);
    const Vec2 hi = box.max + Vec2::Constant(o.margin_m + 3.0 * o.cell_size_m);
    for (int k = 0; k < 4000; ++k) {
      points.emplace_back(test::uniform(rng, lo.x(), hi.x()), test::uniform(rng, lo.y(), hi.y()));
    }
    add_near_points(rng, rings, points);
    // Cell centres and cell corners (cells start at bounds - margin).
    const Vec2 origin = box.min - Vec2::Constant(o.margin_m);
    for (int k = 0; k < 500; ++k) {
      const Vec2 idx(test::uniform_int(rng, 0, int((box.max - box.min).x() / o.cell_size_m)),
                     test::uniform_int(rng, 0, int((box.max - box.min).y() / o.cell_size_m)));
      points.push_back(origin + (idx + Vec2::Constant(0.5)) * o.cell_size_m);
      points.push_back(origin + idx * o.cell_size_m);
    }
    for (const Vec2& p : points) ASSERT_NO_FATAL_FAILURE(checker.check(p));
    inside += checker.inside;
    compared += checker.compared;
  }
  EXPECT_GT(inside, 20000);
  EXPECT_GT(compared, 100000);
}

TEST(GeometryDistanceGrid, MinOverPointsEqualsTheMinOfSingleQueriesBitForBit) {
  // The evaluator's one call per pose for the ego's circles: three points 1.5 m apart along a
  // random heading, near edges, in the hole, outside the grid.
  std::mt19937 rng(7);
  const Vec2 c(test::uniform(rng, -100.0, 100.0), test::uniform(rng, -100.0, 100.0));
  Rings rings;
  rings.push_back(test::random_star(rng, c, 60, 20.0, 40.0));
  rings.push_back(test::random_star(rng, c, 12, 4.0, 8.0));  // hole
  DistanceGrid::Options o;
  o.cell_size_m = 2.0;
  o.max_distance_m = 3.0;
  o.margin_m = 4.0;
  const DistanceGrid grid(rings, o);
  int inside = 0;
  int outside = 0;
  for (int k = 0; k < 20000; ++k) {
    const Vec2 at = c + Vec2(test::uniform(rng, -50.0, 50.0), test::uniform(rng, -50.0, 50.0));
    const double yaw = test::uniform(rng, -3.2, 3.2);
    const Vec2 h(std::cos(yaw), std::sin(yaw));
    const std::array<Vec2, 3> q{at - 1.5 * h, at, at + 1.5 * h};
    const int count = 1 + k % 3;
    double want = std::numeric_limits<double>::infinity();
    for (int j = 0; j < count; ++j) {
      want = std::min(want, grid.signed_inside_distance(q[static_cast<std::size_t>(j)]));
    }
    const double got = grid.min_signed_inside_distance(q.data(), count);
    ASSERT_EQ(std::signbit(got), std::signbit(want)) << "k " << k;
    ASSERT_EQ(got, want) << "k " << k;
    inside += want > 0.0 ? 1 : 0;
    outside += want < 0.0 ? 1 : 0;
  }
  EXPECT_GT(inside, 2000);
  EXPECT_GT(outside, 2000);
  EXPECT_EQ(grid.min_signed_inside_distance(nullptr, 0), std::numeric_limits<double>::infinity());
}

TEST(GeometryDistanceGrid, HoleIsOutsideAndDistancesAreClamped) {
  const Polygon outer{{{0, 0}, {20, 0}, {20, 20}, {0, 20}}};
  const Polygon hole{{{8, 8}, {12, 8}, {12, 12}, {8, 12}}};
  DistanceGrid::Options o;
  o.cell_size_m = 1.5;
  o.max_distance_m = 3.0;
  o.margin_m = 2.0;
  const DistanceGrid grid({outer, hole}, o);
  EXPECT_FALSE(grid.query({10, 10}).inside);  // in the hole
  EXPECT_DOUBLE_EQ(grid.query({10, 10}).distance_m, 2.0);
  EXPECT_TRUE(grid.query({4, 10}).inside);
  EXPECT_DOUBLE_EQ(grid.query({4, 10}).distance_m, 3.0);  // 4 m from both rings, clamped
  EXPECT_DOUBLE_EQ(grid.query({5.5, 10}).distance_m, 2.5);
  EXPECT_DOUBLE_EQ(grid.signed_inside_distance({1, 10}), 1.0);
  EXPECT_DOUBLE_EQ(grid.signed_inside_distance({-1, 10}), -1.0);
  EXPECT_DOUBLE_EQ(grid.signed_inside_distance({-1.5, -1.5}), -std::sqrt(4.5));
  // Outside the grid: outside at max_distance (the grid ends 2 m beyond the bounds).
  for (const Vec2& p : {Vec2(-30, 10), Vec2(10, 50), Vec2(1e300, 0), Vec2(-1e300, -1e300)}) {
    EXPECT_FALSE(grid.query(p).inside);
    EXPECT_EQ(grid.query(p).distance_m, 3.0);
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(grid.query({nan, 10}).inside);
  EXPECT_EQ(grid.query({10, nan}).distance_m, 3.0);
}

TEST(GeometryDistanceGrid, DefaultConstructedIsEmpty) {
  const DistanceGrid grid;
  EXPECT_TRUE(grid.empty());
  EXPECT_FALSE(grid.query({0, 0}).inside);
  EXPECT_EQ(grid.query({0, 0}).distance_m, DistanceGrid::Options{}.max_distance_m);
  const DistanceGrid built({Polygon{{{0, 0}, {1, 0}, {0, 1}}}}, DistanceGrid::Options{});
  EXPECT_FALSE(built.empty());
}

void expect_invalid(const Rings& rings, const DistanceGrid::Options& o, const std::string& what) {
  try {
    const DistanceGrid grid(rings, o);
    ADD_FAILURE() << "no exception, expected one naming " << what;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST(GeometryDistanceGrid, InvalidInputThrowsNamingTheValue) {
  const Rings tri{Polygon{{{0, 0}, {1, 0}, {0, 1}}}};
  const DistanceGrid::Options ok;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expect_invalid({}, ok, "rings");
  expect_invalid({tri[0], Polygon{{{0, 0}, {1, 1}}}}, ok, "ring 1 has 2 vertices");
  expect_invalid({Polygon{{{0, 0}, {1, 0}, {nan, 1}}}}, ok, "ring 0 vertex 2");
  for (double bad : {0.0, -1.0, nan, std::numeric_limits<double>::infinity()}) {
    DistanceGrid::Options o = ok;
    o.cell_size_m = bad;
    expect_invalid(tri, o, "cell_size_m");
    o = ok;
    o.max_distance_m = bad;
    expect_invalid(tri, o, "max_distance_m");
    o = ok;
    o.margin_m = bad;
    expect_invalid(tri, o, "margin_m");
  }
  DistanceGrid::Options tiny = ok;
  tiny.cell_size_m = 1e-4;  // 1e8+ cells over a 1 m triangle with 5 m margins
  expect_invalid(tri, tiny, "cells");
}

}  // namespace
}  // namespace swarmdrive::geometry
