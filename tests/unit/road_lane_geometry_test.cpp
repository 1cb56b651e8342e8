// Lane geometry (SUMO-free): polylines, strips, moving along a lane shape read from a .net.xml.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "swarmdrive/road/lane_geometry.hpp"

namespace swarmdrive::road {
namespace {

using geometry::Pose2;

constexpr double kPi = std::numbers::pi;

/// The `shape` attribute of lane `lane_id` in a SUMO .net.xml (plain regex, enough for our nets).
std::vector<Vec2> net_lane_shape(const std::string& net, const std::string& lane_id) {
  std::ifstream in(std::string(SWARMDRIVE_SOURCE_DIR) + "/" + net);
  std::stringstream text;
  text << in.rdbuf();
  const std::string xml = text.str();
  const std::regex lane_re("<lane id=\"" + lane_id + "\"[^>]*shape=\"([^\"]*)\"");
  std::smatch m;
  std::vector<Vec2> out;
  if (!std::regex_search(xml, m, lane_re)) return out;
  std::stringstream pts(m[1].str());
  std::string xy;
  while (pts >> xy) {
    const auto comma = xy.find(',');
    out.emplace_back(std::stod(xy.substr(0, comma)), std::stod(xy.substr(comma + 1)));
  }
  return out;
}

std::vector<Vec2> arc(const Vec2& centre, double radius, double from_rad, double to_rad, int n) {
  std::vector<Vec2> out;
  for (int k = 0; k <= n; ++k) {
    const double a = from_rad + (to_rad - from_rad) * k / n;
    out.emplace_back(centre.x() + radius * std::cos(a), centre.y() + radius * std::sin(a));
  }
  return out;
}

/// Random smooth centre line: segment lengths 0.5..6 m, turns up to ±25° per vertex, total
/// heading kept within ±100° so the line cannot overlap itself globally.
std::vector<Vec2> random_centre(std::mt19937& rng) {
  std::uniform_real_distribution<double> len(0.5, 6.0);
  std::uniform_real_distribution<double> turn(-25.0 * kPi / 180.0, 25.0 * kPi / 180.0);
  std::uniform_int_distribution<int> count(2, 40);
  std::vector<Vec2> out{{0.0, 0.0}};
  double heading = 0.0;
  const int n = count(rng);
  for (int i = 0; i < n; ++i) {
    heading = std::clamp(heading + turn(rng), -100.0 * kPi / 180.0, 100.0 * kPi / 180.0);
    out.push_back(out.back() + len(rng) * Vec2(std::cos(heading), std::sin(heading)));
  }
  return out;
}

/// Points along the centre line, every `step` m, kept `margin` m away from both ends.
std::vector<Vec2> centre_samples(const std::vector<Vec2>& centre, double step, double margin) {
  const Polyline line(centre);
  std::vector<Vec2> out;
  for (double s = margin; s <= line.length() - margin; s += step) out.push_back(line.point_at(s));
  return out;
}

TEST(RoadLanePolyline, ArcLengthClipAndProject) {
  const Polyline line(std::vector<Vec2>{{0, 0}, {10, 0}, {10, 0}, {10, 5}});
  ASSERT_EQ(line.points().size(), 3u);  // the duplicate is merged
  EXPECT_DOUBLE_EQ(line.length(), 15.0);
  const Pose2 p = line.pose_at(12.0, 1.0);
  EXPECT_NEAR(p.x, 9.0, 1e-12);
  EXPECT_NEAR(p.y, 2.0, 1e-12);
  EXPECT_NEAR(p.yaw_rad, 0.5 * kPi, 1e-12);
  // Extrapolation past both ends.
  EXPECT_NEAR(line.pose_at(-3.0).x, -3.0, 1e-12);
  EXPECT_NEAR(line.pose_at(17.0).y, 7.0, 1e-12);
  const auto clipped = line.clip(5.0, 12.0);
  ASSERT_EQ(clipped.size(), 3u);
  EXPECT_NEAR(Polyline(clipped).length(), 7.0, 1e-12);
  EXPECT_TRUE(line.clip(16.0, 20.0).empty());
  const auto proj = line.project({4.0, -2.0});
  EXPECT_NEAR(proj.s_m, 4.0, 1e-12);
  EXPECT_NEAR(proj.d_m, -2.0, 1e-12);
  const auto beyond = line.project({10.5, 9.0});
  EXPECT_NEAR(beyond.s_m, 19.0, 1e-12);  // on the extended last segment
  // A window restricts the search.
  EXPECT_EQ(line.project({9.0, 1.0}, 11.0, 15.0).segment, 1);
}

TEST(RoadLanePolyline, DensifyBoundsSpacing) {
  const std::vector<Vec2> line{{0, 0}, {10, 0}, {10, 0.5}, {13, 4.5}};
  const auto dense = densify(line, 2.0);
  for (std::size_t i = 1; i < dense.size(); ++i)
    EXPECT_LE((dense[i] - dense[i - 1]).norm(), 2.0 + 1e-12);
  EXPECT_NEAR(Polyline(dense).length(), Polyline(line).length(), 1e-9);
}

TEST(RoadLaneStrip, StraightStripIsLengthTimesWidth) {
  const std::vector<Vec2> centre{{0, -1.75}, {400, -1.75}};
  const Polygon strip = lane_strip(centre, 3.5);
  ASSERT_TRUE(geometry::is_simple(strip));
  EXPECT_GT(geometry::signed_area(strip), 0.0);
  EXPECT_NEAR(geometry::signed_area(strip), 400.0 * 3.5, 1e-9);
  for (const Vec2& p : centre_samples(centre, 1.0, 1e-3)) EXPECT_TRUE(geometry::contains(strip, p));
  const Polygon longer = lane_strip(centre, 3.5, 1.0, 2.0);
  EXPECT_NEAR(geometry::signed_area(longer), 403.0 * 3.5, 1e-9);
}

TEST(RoadLaneStrip, CurvedStripAreaAndContainment) {
  // The 90° arc of curve_test (radius 30 m), plus its straight parts, from the real net.
  const auto centre = net_lane_shape("sumo_nets/curve_test/curve_test.net.xml", "curve_0");
  ASSERT_GE(centre.size(), 30u);
  const Polygon strip = lane_strip(centre, 3.5);
  ASSERT_TRUE(geometry::is_simple(strip));
  const double length = Polyline(centre).length();
  EXPECT_NEAR(length, 247.12, 0.05);
  // Mitred joints add on the outside what they cut on the inside: area = length · width.
  EXPECT_NEAR(geometry::signed_area(strip), length * 3.5, 1e-6 * length * 3.5);
  for (const Vec2& p : centre_samples(centre, 0.5, 1e-3)) EXPECT_TRUE(geometry::contains(strip, p));
  // Points 1.7 m either side of the centre are inside, 1.8 m outside.
  const Polyline line(centre);
  for (double s = 1.0; s < length - 1.0; s += 2.0) {
    for (double side : {-1.0, 1.0}) {
      EXPECT_TRUE(geometry::contains(strip, line.pose_at(s, side * 1.7).position())) << s;
      EXPECT_FALSE(geometry::contains(strip, line.pose_at(s, side * 1.8).position())) << s;
    }
  }
}

TEST(RoadLaneStrip, TightTurnDropsFoldingVerticesAndStaysSimple) {
  // A right-turn-like junction lane: radius 1.2 m < half width 1.75 m, 10 points over 90°.
  std::vector<Vec2> centre{{-10, 0}};
  for (const Vec2& p : arc({0, -1.2}, 1.2, 0.5 * kPi, 0.0, 9)) centre.push_back(p);
  centre.emplace_back(1.2, -10);
  const Polygon strip = lane_strip(centre, 3.5);
  ASSERT_TRUE(geometry::is_simple(strip));
  for (const Vec2& p : centre_samples(centre, 0.25, 1e-3))
    EXPECT_TRUE(geometry::contains(strip, p));
}

TEST(RoadLaneStrip, SharpJointIsBevelled) {
  // 120° turn: a miter would reach 2 · half width out; the bevel keeps it within half width.
  const std::vector<Vec2> centre{{0, 0}, {20, 0}, {10, 17.32}};
  const Polygon strip = lane_strip(centre, 3.0);
  ASSERT_TRUE(geometry::is_simple(strip));
  for (const Vec2& v : strip.vertices) {
    EXPECT_LE(std::min(geometry::segment_distance(centre[0], centre[1], v),
                       geometry::segment_distance(centre[1], centre[2], v)),
              1.5 + 1e-9);
  }
  for (const Vec2& p : centre_samples(centre, 0.5, 1e-3)) EXPECT_TRUE(geometry::contains(strip, p));
}

TEST(RoadLaneStrip, RandomSmoothLinesGiveSimpleStrips) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> width(2.0, 4.0);
  for (int trial = 0; trial < 300; ++trial) {
    const auto centre = random_centre(rng);
    const double w = width(rng);
    const Polygon strip = lane_strip(centre, w);
    ASSERT_TRUE(geometry::is_simple(strip)) << "trial " << trial;
    EXPECT_GT(geometry::signed_area(strip), 0.0);
    const double len = Polyline(centre).length();
    // Dropped vertices cut corners: the area stays close to length · width.
    EXPECT_NEAR(geometry::signed_area(strip), len * w, 0.1 * len * w) << "trial " << trial;
    for (const Vec2& p : centre_samples(centre, 0.3, 1e-3)) {
      ASSERT_TRUE(geometry::contains(strip, p)) << "trial " << trial;
    }
  }
}

TEST(RoadLaneStrip, PiecesAreSimpleAndCoverTheCentre) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const auto centre = random_centre(rng);
    const auto pieces = lane_strip_pieces(centre, 3.0);
    ASSERT_FALSE(pieces.empty());
    for (const Polygon& p : pieces) EXPECT_TRUE(geometry::is_simple(p));
    for (const Vec2& p : centre_samples(centre, 0.5, 1e-3)) {
      bool inside = false;
      for (const Polygon& piece : pieces) inside = inside || geometry::contains(piece, p);
      EXPECT_TRUE(inside);
    }
  }
}

TEST(RoadLaneMove, ConstantSpeedAlongTheCurveOfCurveTest) {
  // curve_test: straight to (100, 0), arc around (100, 30) with radius 30 m, then north.
  const auto shape = net_lane_shape("sumo_nets/curve_test/curve_test.net.xml", "curve_0");
  const Polyline lane(shape);
  const double speed = 10.0;
  const auto poses = move_along(lane, 95.0, 0.0, speed, 25, 0.3);  // 75 m: through the arc
  ASSERT_EQ(poses.size(), 26u);
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const Pose2& p = poses[k];
    const auto proj = lane.project(p.position());
    EXPECT_LT(proj.distance_m, 1e-9) << k;  // on the centre line
    EXPECT_NEAR(proj.s_m, 95.0 + speed * 0.3 * static_cast<double>(k), 1e-9);
    const double tangent = lane.segment_yaw(proj.segment);
    EXPECT_NEAR(geometry::wrap_angle(p.yaw_rad - tangent), 0.0, 1e-9);
    const double s = 95.0 + speed * 0.3 * static_cast<double>(k);
    if (s > 101.0 && s < 146.0) {
      EXPECT_NEAR((p.position() - Vec2(100, 30)).norm(), 30.0, 0.05) << k;
    }
  }
  EXPECT_GT(poses.back().yaw_rad, 0.45 * kPi);  // heading north after the arc
  // A lateral offset is kept along the curve.
  const auto offset = move_along(lane, 110.0, 0.5, speed, 3, 0.3);
  for (const Pose2& p : offset) EXPECT_NEAR(lane.project(p.position()).d_m, 0.5, 1e-9);
}

TEST(RoadLaneHull, ConvexHullAndCleanRing) {
  const Polygon hull = geometry::convex_hull({{0, 0}, {2, 0}, {1, 1}, {2, 2}, {0, 2}, {1, 0}});
  EXPECT_EQ(hull.vertices.size(), 4u);
  EXPECT_NEAR(geometry::signed_area(hull), 4.0, 1e-12);
  const Polygon cleaned =
      clean_ring(Polygon{{{0, 0}, {1, 0}, {2, 0}, {2, 2}, {2, 2 + 1e-9}, {0, 2}, {0, 0}}});
  EXPECT_EQ(cleaned.vertices.size(), 4u);
  EXPECT_NEAR(geometry::signed_area(cleaned), 4.0, 1e-12);
}

}  // namespace
}  // namespace swarmdrive::road
