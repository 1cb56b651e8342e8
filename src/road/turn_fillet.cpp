#include "swarmdrive/road/turn_fillet.hpp"

#include <cmath>
#include <limits>

namespace swarmdrive::road {
namespace {

constexpr double kMinTurn_rad = 1e-3;   ///< vertices turning less are straight
constexpr double kMaxTurn_rad = 2.97;   ///< (170°) sharper end-to-end turns get no fillet
constexpr double kMinSegment_m = 1e-6;  ///< shorter segments have no direction

double cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

}  // namespace

double tightest_radius(const std::vector<Vec2>& line) {
  double r = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i + 1 < line.size(); ++i) {
    const Vec2 a = line[i] - line[i - 1];
    const Vec2 b = line[i + 1] - line[i];
    if (a.norm() < kMinSegment_m || b.norm() < kMinSegment_m) continue;
    const double turn = std::abs(std::atan2(cross(a, b), a.dot(b)));
    if (turn < kMinTurn_rad) continue;
    r = std::min(r, 0.5 * (a.norm() + b.norm()) / turn);
  }
  return r;
}

std::vector<Vec2> widest_fillet(const std::vector<Vec2>& line, double min_radius_m,
                                double spacing_m) {
  if (line.size() < 3) return {};
  const double own = tightest_radius(line);
  if (!(own < min_radius_m)) return {};
  const Vec2 p0 = line.front();
  const Vec2 pn = line.back();
  const Vec2 first = line[1] - p0;
  const Vec2 last = pn - line[line.size() - 2];
  if (first.norm() < kMinSegment_m || last.norm() < kMinSegment_m) return {};
  const Vec2 d0 = first.normalized();
  const Vec2 d1 = last.normalized();
  const double det = cross(d0, d1);
  const double turn = std::atan2(det, d0.dot(d1));  // + = left
  if (std::abs(turn) < kMinTurn_rad || std::abs(turn) > kMaxTurn_rad) return {};
  // p0 + t·d0 = pn − u·d1: where the end directions meet (t, u > 0: ahead of p0, behind pn).
  const Vec2 gap = pn - p0;
  const double t = cross(gap, d1) / det;
  const double u = cross(d0, gap) / det;
  if (!(t > 0.0) || !(u > 0.0)) return {};
  const double tangent = std::min(t, u);
  const double radius = tangent / std::tan(0.5 * std::abs(turn));
  if (!(radius > own)) return {};
  const Vec2 corner = p0 + t * d0;
  const Vec2 a = corner - tangent * d0;  // the arc's tangent points
  const Vec2 b = corner + tangent * d1;
  const double side = turn > 0.0 ? 1.0 : -1.0;
  const Vec2 normal(-d0.y() * side, d0.x() * side);  // from a towards the arc's centre
  const Vec2 centre = a + radius * normal;
  const double start = std::atan2(a.y() - centre.y(), a.x() - centre.x());
  const int n = std::max(2, static_cast<int>(std::ceil(radius * std::abs(turn) / spacing_m)));
  std::vector<Vec2> out{p0};
  auto add = [&out](const Vec2& p) {
    if ((p - out.back()).norm() > kMinSegment_m) out.push_back(p);
  };
  add(a);
  for (int k = 1; k < n; ++k) {
    const double ang = start + turn * static_cast<double>(k) / n;
    add(centre + radius * Vec2(std::cos(ang), std::sin(ang)));
  }
  add(b);
  add(pn);
  return out;
}

}  // namespace swarmdrive::road
