// sim::SafetyMonitor and its polygon helpers, with hand-made boxes.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "swarmdrive/geometry/polygon.hpp"
#include "swarmdrive/sim/safety_monitor.hpp"

namespace {

using swarmdrive::geometry::convex_hull;
using swarmdrive::geometry::oriented_box;
using swarmdrive::geometry::Pose2;
using swarmdrive::geometry::Vec2;
using swarmdrive::sim::area_outside;
using swarmdrive::sim::inside_rings;
using swarmdrive::sim::is_convex;
using swarmdrive::sim::kNoClearance_m;
using swarmdrive::sim::overlap_area;
using swarmdrive::sim::SafetyEvent;
using swarmdrive::sim::SafetyMonitor;
using swarmdrive::world::Polygon;
using Others = std::vector<std::pair<std::string, Polygon>>;

/// 4.5 × 1.8 m car centred at (x, y) with heading yaw.
Polygon car(double x, double y, double yaw = 0.0) {
  return oriented_box({x, y, yaw}, 4.5, 1.8);
}

Polygon rect(double x0, double y0, double x1, double y1) {
  return Polygon{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}};
}

/// A straight road x ∈ [-50, 50], y ∈ [-2, 2].
const std::vector<Polygon> kRoad = {rect(-50.0, -2.0, 50.0, 2.0)};

TEST(SafetyMonitor, SideOverlapIsACollision) {
  // Neighbouring lanes, 0.1 m lateral overlap: SUMO (one lane per vehicle) does not see it.
  SafetyMonitor m;
  const auto events = m.check(1.0, car(0.0, 0.0), {{"car_1", car(1.0, 1.7)}}, {});
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, swarmdrive::sim::Outcome::kCollision);
  EXPECT_EQ(events[0].other_id, "car_1");
  EXPECT_EQ(events[0].time_s, 1.0);
  EXPECT_NEAR(events[0].overlap_m2, 3.5 * 0.1, 1e-12);  // 3.5 m long strip, 0.1 m wide
  EXPECT_EQ(m.collisions(), 1);
  EXPECT_EQ(m.min_clearance_m(), 0.0);
  EXPECT_EQ(m.step_min_clearance_m(), 0.0);
}

TEST(SafetyMonitor, TouchingCountsWithZeroOverlap) {
  SafetyMonitor m;
  const auto side = m.check(0.0, car(0.0, 0.0), {{"a", car(0.0, 1.8)}}, {});  // shared edge
  ASSERT_EQ(side.size(), 1u);
  EXPECT_EQ(side[0].overlap_m2, 0.0);
  const auto corner = m.check(0.0, car(0.0, 0.0), {{"b", car(4.5, 1.8)}}, {});  // one point
  ASSERT_EQ(corner.size(), 1u);
  EXPECT_EQ(corner[0].other_id, "b");
  EXPECT_EQ(m.collisions(), 2);
  // Just apart: no contact.
  SafetyMonitor n;
  EXPECT_TRUE(n.check(0.0, car(0.0, 0.0), {{"a", car(0.0, 1.8 + 1e-9)}}, {}).empty());
  EXPECT_NEAR(n.min_clearance_m(), 1e-9, 1e-12);
}

TEST(SafetyMonitor, ClearanceIsExactForParallelBoxes) {
  for (const double yaw : {0.0, 0.3, -2.0, std::numbers::pi / 2}) {
    SCOPED_TRACE(yaw);
    SafetyMonitor m;
    EXPECT_EQ(m.min_clearance_m(), kNoClearance_m);
    const Vec2 lateral{-std::sin(yaw), std::cos(yaw)};
    const Vec2 ahead{std::cos(yaw), std::sin(yaw)};
    const Vec2 side = 2.55 * lateral;                // gap 2.55 − 1.8 = 0.75 m
    const Vec2 front = 5.7 * ahead + 0.3 * lateral;  // gap 5.7 − 4.5 = 1.2 m
    const Others others = {{"side", car(side.x(), side.y(), yaw)},
                           {"front", car(front.x(), front.y(), yaw)}};
    EXPECT_TRUE(m.check(0.0, car(0.0, 0.0, yaw), others, {}).empty());
    EXPECT_NEAR(m.step_min_clearance_m(), 0.75, 1e-12);
    EXPECT_NEAR(m.min_clearance_m(), 0.75, 1e-12);
    // The minimum is over every step; a step without others keeps it.
    m.check(0.1, car(0.0, 0.0, yaw), {{"front", car(front.x(), front.y(), yaw)}}, {});
    EXPECT_NEAR(m.step_min_clearance_m(), 1.2, 1e-12);
    EXPECT_NEAR(m.min_clearance_m(), 0.75, 1e-12);
    m.check(0.2, car(0.0, 0.0, yaw), {}, {});
    EXPECT_EQ(m.step_min_clearance_m(), kNoClearance_m);
    EXPECT_NEAR(m.min_clearance_m(), 0.75, 1e-12);
  }
}

TEST(SafetyMonitor, OneEventPerContactEpisode) {
  SafetyMonitor m;
  const Polygon ego = car(0.0, 0.0);
  const Polygon deep = car(0.5, 1.0);     // overlap 4.0 × 0.8
  const Polygon shallow = car(1.0, 1.6);  // overlap 3.5 × 0.2
  const Polygon apart = car(0.0, 3.0);
  std::vector<std::size_t> started;
  started.push_back(m.check(0.0, ego, {{"x", shallow}}, {}).size());
  started.push_back(m.check(0.1, ego, {{"x", deep}}, {}).size());                  // same episode
  started.push_back(m.check(0.2, ego, {{"x", shallow}}, {}).size());               // same episode
  started.push_back(m.check(0.3, ego, {{"x", apart}}, {}).size());                 // ends
  started.push_back(m.check(0.4, ego, {{"x", shallow}}, {}).size());               // a new one
  started.push_back(m.check(0.5, ego, {}, {}).size());                             // x gone: ends
  started.push_back(m.check(0.6, ego, {{"x", shallow}, {"y", deep}}, {}).size());  // two new
  started.push_back(m.check(0.7, ego, {{"x", shallow}, {"y", deep}}, {}).size());
  EXPECT_EQ(started, (std::vector<std::size_t>{1, 0, 0, 0, 1, 0, 2, 0}));
  ASSERT_EQ(m.events().size(), 4u);
  EXPECT_EQ(m.collisions(), 4);
  const SafetyEvent& first = m.events()[0];
  EXPECT_EQ(first.time_s, 0.0);
  EXPECT_EQ(first.end_time_s, 0.2);
  EXPECT_NEAR(first.overlap_m2, 3.5 * 0.2, 1e-12);      // at its first step
  EXPECT_NEAR(first.max_overlap_m2, 4.0 * 0.8, 1e-12);  // the worst step
  EXPECT_EQ(m.events()[1].time_s, 0.4);
  EXPECT_EQ(m.events()[1].end_time_s, 0.4);
  EXPECT_EQ(m.events()[2].other_id, "x");
  EXPECT_EQ(m.events()[3].other_id, "y");
  EXPECT_EQ(m.events()[3].end_time_s, 0.7);
}

TEST(SafetyMonitor, LeavingTheDrivingArea) {
  SafetyMonitor m;
  EXPECT_TRUE(m.check(0.0, car(0.0, 0.0), {}, kRoad).empty());
  EXPECT_NEAR(m.step_outside_m2(), 0.0, 1e-9);  // up to rounding
  // Touching the edge from inside is not an exit.
  EXPECT_TRUE(m.check(0.1, car(0.0, 1.1), {}, kRoad).empty());
  // 0.5 m over the edge: 4.5 × 0.5 m² outside.
  const auto out = m.check(0.2, car(0.0, 1.6), {}, kRoad);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].kind, swarmdrive::sim::Outcome::kLeftDrivingArea);
  EXPECT_EQ(out[0].other_id, "");
  EXPECT_NEAR(out[0].overlap_m2, 4.5 * 0.5, 1e-12);
  EXPECT_TRUE(m.check(0.3, car(0.0, 1.9), {}, kRoad).empty());  // the same exit
  EXPECT_NEAR(m.step_outside_m2(), 4.5 * 0.8, 1e-12);
  EXPECT_TRUE(m.check(0.4, car(0.0, 0.0), {}, kRoad).empty());    // back inside
  EXPECT_EQ(m.check(0.5, car(49.0, 0.0), {}, kRoad).size(), 1u);  // over the end: a new exit
  EXPECT_NEAR(m.step_outside_m2(), (49.0 + 2.25 - 50.0) * 1.8, 1e-12);
  ASSERT_EQ(m.events().size(), 2u);
  EXPECT_EQ(m.events()[0].end_time_s, 0.3);
  EXPECT_NEAR(m.events()[0].max_overlap_m2, 4.5 * 0.8, 1e-12);
  EXPECT_EQ(m.collisions(), 0);
  // Entirely off the road.
  SafetyMonitor n;
  ASSERT_EQ(n.check(0.0, car(0.0, 10.0), {}, kRoad).size(), 1u);
  EXPECT_NEAR(n.step_outside_m2(), 4.5 * 1.8, 1e-12);
  // No rings: no area check.
  EXPECT_TRUE(n.check(0.1, car(0.0, 10.0), {}, {}).empty());
}

TEST(SafetyMonitor, HolesAndNotchesBetweenVertices) {
  // A hole (e.g. a traffic island) smaller than the car, under its middle: every vertex is
  // inside, yet 1 × 0.5 m² of the footprint is not driving area.
  const std::vector<Polygon> with_hole = {rect(-50.0, -5.0, 50.0, 5.0),
                                          rect(-0.5, -0.25, 0.5, 0.25)};
  EXPECT_FALSE(inside_rings(with_hole, {0.0, 0.0}));
  EXPECT_TRUE(inside_rings(with_hole, {2.0, 0.0}));
  SafetyMonitor m;
  const auto events = m.check(0.0, car(0.0, 0.0), {}, with_hole);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_NEAR(events[0].overlap_m2, 0.5, 1e-12);
  // An island inside the hole is driving area again (even-odd): 0.5 − 0.2 × 0.2.
  std::vector<Polygon> nested = with_hole;
  nested.push_back(rect(-0.1, -0.1, 0.1, 0.1));
  EXPECT_NEAR(area_outside(car(0.0, 0.0), nested), 0.5 - 0.04, 1e-12);
  // A notch in the road edge between two vertices of the car.
  const Polygon notched{{{-50.0, -2.0},
                         {50.0, -2.0},
                         {50.0, 2.0},
                         {0.5, 2.0},
                         {0.0, 0.5},
                         {-0.5, 2.0},
                         {-50.0, 2.0}}};
  // The car (y ∈ [0.1, 1.9]) has every vertex on the road; the part of the notch triangle below
  // y = 1.9 is outside: height 1.4, half-width 1.4 / 3 at the top.
  const Polygon body = car(0.0, 1.0);
  for (const Vec2& v : body.vertices) EXPECT_TRUE(inside_rings({notched}, v));
  EXPECT_NEAR(area_outside(body, {notched}), 1.4 * 1.4 / 3.0, 1e-12);
  SafetyMonitor n;
  const auto notch = n.check(0.0, body, {}, {notched});
  ASSERT_EQ(notch.size(), 1u);
  EXPECT_NEAR(notch[0].overlap_m2, 1.4 * 1.4 / 3.0, 1e-12);
}

TEST(OverlapArea, ExactForBoxesAndNonConvexOthers) {
  // Two unit squares, one rotated by 45° about the shared centre: overlap = regular octagon.
  const Polygon a = oriented_box({0.0, 0.0, 0.0}, 1.0, 1.0);
  const Polygon b = oriented_box({0.0, 0.0, std::numbers::pi / 4}, 1.0, 1.0);
  EXPECT_NEAR(overlap_area(a, b), 2.0 * (std::sqrt(2.0) - 1.0), 1e-12);
  EXPECT_NEAR(overlap_area(a, a), 1.0, 1e-12);
  EXPECT_EQ(overlap_area(a, oriented_box({3.0, 0.0, 0.3}, 1.0, 1.0)), 0.0);
  // Clockwise input works too.
  Polygon cw = b;
  std::reverse(cw.vertices.begin(), cw.vertices.end());
  EXPECT_NEAR(overlap_area(a, cw), 2.0 * (std::sqrt(2.0) - 1.0), 1e-12);

  // An L-shaped other (non-convex) against a box: exact (clipped against the convex box).
  const Polygon ell{{{0.0, 0.0}, {2.0, 0.0}, {2.0, 1.0}, {1.0, 1.0}, {1.0, 2.0}, {0.0, 2.0}}};
  EXPECT_FALSE(is_convex(ell));
  const Polygon box = rect(0.5, 0.5, 1.5, 1.5);  // the L's notch covers its upper-right quarter
  EXPECT_NEAR(overlap_area(box, ell), 0.75, 1e-12);
  EXPECT_NEAR(overlap_area(ell, box), 0.75, 1e-12);
  // Two non-convex polygons: the hull of b gives an upper bound.
  const Polygon ell2{{{0.5, 0.5}, {2.5, 0.5}, {2.5, 1.5}, {1.5, 1.5}, {1.5, 2.5}, {0.5, 2.5}}};
  EXPECT_GE(overlap_area(ell, ell2), 1.25 - 1e-12);  // exact: 0.5 × 1.5 + 0.5 × 0.5 + 0.5 × 0.5

  // Random boxes: symmetric, within both areas, and equal to a fine grid estimate.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 20; ++i) {
    const Polygon p =
        oriented_box({u(rng), u(rng), 3.0 * u(rng)}, 2.0 + u(rng), 1.0 + 0.5 * u(rng));
    const Polygon q =
        oriented_box({u(rng), u(rng), 3.0 * u(rng)}, 2.0 + u(rng), 1.0 + 0.5 * u(rng));
    const double area = overlap_area(p, q);
    EXPECT_NEAR(area, overlap_area(q, p), 1e-12);
    int hits = 0;
    const int n = 400;
    for (int ix = 0; ix < n; ++ix) {
      for (int iy = 0; iy < n; ++iy) {
        const Vec2 pt{-3.0 + 6.0 * (ix + 0.5) / n, -3.0 + 6.0 * (iy + 0.5) / n};
        hits += swarmdrive::geometry::contains(p, pt) && swarmdrive::geometry::contains(q, pt);
      }
    }
    EXPECT_NEAR(area, hits * 36.0 / (n * n), 0.03) << i;
  }
}

TEST(ConvexHull, Basics) {
  const Polygon ell{{{0.0, 0.0}, {2.0, 0.0}, {2.0, 1.0}, {1.0, 1.0}, {1.0, 2.0}, {0.0, 2.0}}};
  const Polygon hull = convex_hull(ell.vertices);
  EXPECT_EQ(hull.vertices.size(), 5u);
  EXPECT_NEAR(swarmdrive::geometry::signed_area(hull), 3.5, 1e-12);  // counter-clockwise
  EXPECT_TRUE(is_convex(hull));
  EXPECT_TRUE(is_convex(car(1.0, 2.0, 0.7)));
  const Polygon star{
      {{0.0, 1.0}, {0.588, -0.809}, {-0.951, 0.309}, {0.951, 0.309}, {-0.588, -0.809}}};
  EXPECT_FALSE(is_convex(star));  // turns one way, but winds twice
}

}  // namespace
