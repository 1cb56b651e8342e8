// CGAL lane union: overlapping strips, T junctions, holes, random cross-checks.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "swarmdrive/road/lane_geometry.hpp"
#include "swarmdrive/road/lane_union.hpp"

namespace swarmdrive::road {
namespace {

constexpr double kPi = std::numbers::pi;

/// Even-odd inside test over all rings (how the planner reads the driving area).
bool inside_rings(const std::vector<Polygon>& rings, const Vec2& p) {
  bool inside = false;
  for (const Polygon& r : rings) inside = inside != geometry::contains(r, p);
  return inside;
}

double rings_area(const std::vector<Polygon>& rings) {
  double a = 0.0;
  for (const Polygon& r : rings) a += geometry::signed_area(r);  // holes are clockwise
  return a;
}

double min_boundary_distance(const std::vector<Polygon>& polys, const Vec2& p) {
  double d = std::numeric_limits<double>::infinity();
  for (const Polygon& poly : polys) d = std::min(d, geometry::boundary_distance(poly, p));
  return d;
}

std::vector<Vec2> samples(const std::vector<Vec2>& line, double step) {
  const Polyline pl(line);
  std::vector<Vec2> out;
  for (double s = 1e-3; s <= pl.length() - 1e-3; s += step) out.push_back(pl.point_at(s));
  return out;
}

TEST(RoadLaneUnion, TwoOverlappingStripsGiveOneRing) {
  const std::vector<Vec2> a{{0, 0}, {10, 0}};
  const std::vector<Vec2> b{{5, 1}, {15, 1}};
  const auto rings = lane_union({lane_strip(a, 2.0), lane_strip(b, 2.0)});
  ASSERT_EQ(rings.size(), 1u);
  EXPECT_TRUE(geometry::is_simple(rings[0]));
  EXPECT_NEAR(rings_area(rings), 20.0 + 20.0 - 5.0 * 1.0, 1e-9);
  for (const auto* line : {&a, &b}) {
    for (const Vec2& p : samples(*line, 0.25)) EXPECT_TRUE(inside_rings(rings, p));
  }
}

TEST(RoadLaneUnion, AdjacentLanesMergeAcrossTheSharedBorder) {
  // Two lanes of a curved edge, offset from one centre line: the shared border is not bit-equal.
  std::vector<Vec2> centre;
  for (int k = 0; k <= 30; ++k) {
    const double a = -0.5 * kPi + 0.5 * kPi * k / 30.0;
    centre.emplace_back(100.0 + 30.0 * std::cos(a), 30.0 + 30.0 * std::sin(a));
  }
  const Polyline c(centre);
  std::vector<Vec2> right;
  std::vector<Vec2> left;
  for (double s = 0.0; s <= c.length(); s += c.length() / 30.0) {
    right.push_back(c.pose_at(s, -1.75).position());
    left.push_back(c.pose_at(s, 1.75).position());
  }
  // The world builder widens strips a little (3 cm a side) so that such borders overlap.
  const auto rings = lane_union({lane_strip(right, 3.56), lane_strip(left, 3.56)});
  ASSERT_EQ(rings.size(), 1u);
  EXPECT_TRUE(geometry::is_simple(rings[0]));
  for (const auto* line : {&right, &left, &centre}) {
    for (const Vec2& p : samples(*line, 0.5)) EXPECT_TRUE(inside_rings(rings, p));
  }
}

TEST(RoadLaneUnion, TJunctionSetIsOneRingContainingAllCentreLines) {
  // Main street along x (one lane each way), a side street from the south, the right turn from
  // the side street (radius 8 m) and the left turn from the main street into the side street.
  const std::vector<Vec2> eb{{-60, -1.75}, {60, -1.75}};
  const std::vector<Vec2> wb{{60, 1.75}, {-60, 1.75}};
  const std::vector<Vec2> side_in{{1.75, -60}, {1.75, -10}};
  const std::vector<Vec2> side_out{{-1.75, -10}, {-1.75, -60}};
  std::vector<Vec2> right_turn;  // (1.75, -10) → (10, -1.75)
  for (int k = 0; k <= 15; ++k) {
    const double a = kPi - 0.5 * kPi * k / 15.0;
    right_turn.emplace_back(10.0 + 8.25 * std::cos(a), -10.0 + 8.25 * std::sin(a));
  }
  std::vector<Vec2> left_turn;  // from wb (10, 1.75) to side_out (-1.75, -10)
  for (int k = 0; k <= 15; ++k) {
    const double a = 0.5 * kPi + 0.5 * kPi * k / 15.0;
    left_turn.emplace_back(10.0 + 11.75 * std::cos(a) - 0.0, -10.0 + 11.75 * std::sin(a));
  }
  const std::vector<std::vector<Vec2>> lines{eb, wb, side_in, side_out, right_turn, left_turn};
  std::vector<Polygon> strips;
  for (const auto& l : lines) strips.push_back(lane_strip(l, 3.56, 0.1, 0.1));
  const auto rings = lane_union(strips);
  ASSERT_EQ(rings.size(), 1u);
  EXPECT_TRUE(geometry::is_simple(rings[0]));
  for (const auto& l : lines) {
    for (const Vec2& p : samples(l, 0.25)) EXPECT_TRUE(inside_rings(rings, p)) << p.transpose();
  }
  EXPECT_FALSE(inside_rings(rings, {20, -20}));
  EXPECT_FALSE(inside_rings(rings, {0, 5}));
}

TEST(RoadLaneUnion, LoopOfStripsHasAHole) {
  const std::vector<Vec2> square{{0, 0}, {50, 0}, {50, 50}, {0, 50}, {0, 0}};
  std::vector<Polygon> strips;
  for (std::size_t i = 0; i + 1 < square.size(); ++i) {
    strips.push_back(lane_strip({square[i], square[i + 1]}, 4.0, 2.0, 2.0));
  }
  const auto rings = lane_union(strips);
  ASSERT_EQ(rings.size(), 2u);
  EXPECT_GT(geometry::signed_area(rings[0]), 0.0);
  EXPECT_LT(geometry::signed_area(rings[1]), 0.0);
  EXPECT_NEAR(rings_area(rings), 54.0 * 54.0 - 46.0 * 46.0, 1e-9);
  EXPECT_FALSE(inside_rings(rings, {25, 25}));
  EXPECT_TRUE(inside_rings(rings, {25, 0}));
}

TEST(RoadLaneUnion, RandomStripsMatchTheirUnionPointwise) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coord(0.0, 60.0);
  std::uniform_real_distribution<double> turn(-0.4, 0.4);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Polygon> strips;
    for (int i = 0; i < 8; ++i) {
      std::vector<Vec2> line{{coord(rng), coord(rng)}};
      double heading = 2.0 * kPi * coord(rng) / 60.0;
      for (int k = 0; k < 6; ++k) {
        heading += turn(rng);
        line.push_back(line.back() + 4.0 * Vec2(std::cos(heading), std::sin(heading)));
      }
      strips.push_back(lane_strip(line, 3.0));
    }
    const auto rings = lane_union(strips);
    for (const Polygon& r : rings) EXPECT_TRUE(geometry::is_simple(r));
    std::uniform_real_distribution<double> probe(-10.0, 70.0);
    for (int k = 0; k < 1500; ++k) {
      const Vec2 p(probe(rng), probe(rng));
      if (min_boundary_distance(strips, p) < 1e-6) continue;
      bool in_any = false;
      for (const Polygon& s : strips) in_any = in_any || geometry::contains(s, p);
      ASSERT_EQ(inside_rings(rings, p), in_any) << "trial " << trial << " p " << p.transpose();
    }
  }
}

TEST(RoadLaneUnion, StripPiecesUnionEqualsTheStrip) {
  std::vector<Vec2> centre;
  for (int k = 0; k <= 20; ++k) {
    const double a = 0.5 * kPi * k / 20.0;
    centre.emplace_back(20.0 * std::sin(a), 20.0 - 20.0 * std::cos(a));
  }
  const auto rings = lane_union(lane_strip_pieces(centre, 3.0));
  ASSERT_EQ(rings.size(), 1u);
  // Bevelled joints cover slightly less than mitred ones.
  const double strip_area = geometry::signed_area(lane_strip(centre, 3.0));
  EXPECT_NEAR(rings_area(rings), strip_area, 0.01 * strip_area);
  EXPECT_LE(rings_area(rings), strip_area);
}

TEST(RoadLaneUnion, RejectsNonSimpleInput) {
  const Polygon bow_tie{{{0, 0}, {1, 1}, {1, 0}, {0, 1}}};
  EXPECT_THROW(lane_union({lane_strip({{0, 0}, {5, 0}}, 2.0), bow_tie}), std::invalid_argument);
  EXPECT_TRUE(lane_union({}).empty());
}

TEST(RoadLaneUnion, TouchingCornersGiveSimpleRings) {
  // Two squares sharing one corner, and a frame whose hole touches the outer boundary.
  const Polygon a{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
  const Polygon b{{{1, 1}, {2, 1}, {2, 2}, {1, 2}}};
  const auto rings = lane_union({a, b});
  for (const Polygon& r : rings) EXPECT_TRUE(geometry::is_simple(r)) << r.vertices.size();
  EXPECT_NEAR(rings_area(rings), 2.0, 1e-12);
  EXPECT_TRUE(inside_rings(rings, {0.5, 0.5}));
  EXPECT_TRUE(inside_rings(rings, {1.5, 1.5}));
  EXPECT_FALSE(inside_rings(rings, {1.5, 0.5}));
  // A U-shape closed by a bar that touches it in one point: the hole touches the boundary.
  const Polygon u{{{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}}};
  const Polygon bar{{{0, 3}, {1.5, 3}, {1.5, 4}, {0, 4}}};
  const Polygon bar2{{{1.5, 3}, {3, 3}, {3, 4}, {1.5, 4}}};
  const Polygon tip{{{1.5, 2}, {1.6, 3}, {1.4, 3}}};  // touches the bar only
  const auto frame = lane_union({u, bar, bar2, tip});
  for (const Polygon& r : frame) EXPECT_TRUE(geometry::is_simple(r)) << r.vertices.size();
  EXPECT_TRUE(inside_rings(frame, {0.5, 2.0}));
  EXPECT_FALSE(inside_rings(frame, {1.2, 2.0}));
  EXPECT_TRUE(inside_rings(frame, {1.5, 2.9}));
  EXPECT_TRUE(inside_rings(frame, {1.5, 3.5}));
}

}  // namespace
}  // namespace swarmdrive::road
