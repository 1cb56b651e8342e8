#include "swarmdrive/geometry/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace swarmdrive::geometry {
namespace {

/// Twice the signed area of (a, b, c): > 0 if c is left of the directed line a → b.
double orient(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

int sign(double v) {
  return (v > 0.0) - (v < 0.0);
}

/// For p collinear with [a, b]: true if p lies on the closed segment.
bool on_segment(const Vec2& a, const Vec2& b, const Vec2& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
}

/// True if the closed segments [a, b] and [c, d] share a point (touching counts).
bool segments_intersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const int o1 = sign(orient(a, b, c));
  const int o2 = sign(orient(a, b, d));
  const int o3 = sign(orient(c, d, a));
  const int o4 = sign(orient(c, d, b));
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return (o1 == 0 && on_segment(a, b, c)) || (o2 == 0 && on_segment(a, b, d)) ||
         (o3 == 0 && on_segment(c, d, a)) || (o4 == 0 && on_segment(c, d, b));
}

}  // namespace

double signed_area(const Polygon& poly) {
  const auto& v = poly.vertices;
  const std::size_t n = v.size();
  if (n < 3) return 0.0;
  // Relative to the first vertex, which keeps the sum accurate far from the origin.
  double twice = 0.0;
  for (std::size_t i = 1; i + 1 < n; ++i) twice += orient(v[0], v[i], v[i + 1]);
  return 0.5 * twice;
}

Aabb bounds(const Polygon& poly) {
  Aabb box{poly.vertices.front(), poly.vertices.front()};
  for (const Vec2& p : poly.vertices) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  return box;
}

bool contains(const Polygon& poly, const Vec2& p) {
  // Ray to +x with a half-open rule: vertices at p.y count as below, and a point exactly on a
  // non-horizontal edge counts as right of it (the same convention as DistanceGrid).
  const auto& v = poly.vertices;
  const std::size_t n = v.size();
  bool inside = false;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& a = v[j];
    const Vec2& b = v[i];
    if ((a.y() > p.y()) == (b.y() > p.y())) continue;
    const Vec2& lo = a.y() < b.y() ? a : b;
    const Vec2& hi = a.y() < b.y() ? b : a;
    if (orient(lo, hi, p) > 0.0) inside = !inside;
  }
  return inside;
}

double segment_distance(const Vec2& a, const Vec2& b, const Vec2& p) {
  const Vec2 d = b - a;
  const Vec2 w = p - a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp(w.dot(d) / len2, 0.0, 1.0) : 0.0;
  return (w - t * d).norm();
}

double boundary_distance(const Polygon& poly, const Vec2& p) {
  const auto& v = poly.vertices;
  const std::size_t n = v.size();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    best = std::min(best, segment_distance(v[j], v[i], p));
  }
  return best;
}

double signed_distance(const Polygon& poly, const Vec2& p) {
  const double d = boundary_distance(poly, p);
  return contains(poly, p) ? -d : d;
}

bool is_simple(const Polygon& poly) {
  const auto& v = poly.vertices;
  const std::size_t n = v.size();
  if (n < 3) return false;
  for (const Vec2& p : v) {
    if (!p.allFinite()) return false;
  }
  if (!(std::abs(signed_area(poly)) > 0.0)) return false;
  // Only non-adjacent edges need testing: for n >= 4 a repeated vertex or a spike that folds back
  // along its edge also makes two non-adjacent edges touch; for n = 3 it leaves zero area.
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the closing edge
      if (segments_intersect(v[i], v[i + 1], v[j], v[(j + 1) % n])) return false;
    }
  }
  return true;
}

bool intersects(const Polygon& a, const Polygon& b) {
  const auto& va = a.vertices;
  const auto& vb = b.vertices;
  if (va.empty() || vb.empty()) return false;
  const std::size_t na = va.size();
  const std::size_t nb = vb.size();
  for (std::size_t i = 0, i0 = na - 1; i < na; i0 = i++) {
    for (std::size_t j = 0, j0 = nb - 1; j < nb; j0 = j++) {
      if (segments_intersect(va[i0], va[i], vb[j0], vb[j])) return true;
    }
  }
  // No boundary contact: either one lies entirely inside the other, or they are disjoint.
  return contains(a, vb.front()) || contains(b, va.front());
}

Polygon oriented_box(const Pose2& centre, double length_m, double width_m) {
  const double hl = 0.5 * length_m;
  const double hw = 0.5 * width_m;
  return to_world(centre, Polygon{{{-hl, -hw}, {hl, -hw}, {hl, hw}, {-hl, hw}}});
}

Polygon to_world(const Pose2& pose, const Polygon& local) {
  Polygon out;
  out.vertices.reserve(local.vertices.size());
  for (const Vec2& p : local.vertices) out.vertices.push_back(to_world(pose, p));
  return out;
}

Polygon counter_clockwise(Polygon poly) {
  if (signed_area(poly) < 0.0) std::reverse(poly.vertices.begin(), poly.vertices.end());
  return poly;
}

double polygon_distance(const Polygon& a, const Polygon& b) {
  if (intersects(a, b)) return 0.0;
  // Disjoint: the closest pair involves a vertex of one polygon and an edge of the other.
  double best = std::numeric_limits<double>::infinity();
  for (const Vec2& v : a.vertices) best = std::min(best, boundary_distance(b, v));
  for (const Vec2& v : b.vertices) best = std::min(best, boundary_distance(a, v));
  return best;
}

Polygon convex_hull(std::vector<Vec2> points) {
  std::sort(points.begin(), points.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return Polygon{std::move(points)};
  std::vector<Vec2> hull(2 * points.size());
  std::size_t k = 0;
  for (const Vec2& p : points) {  // lower hull
    while (k >= 2 && orient(hull[k - 2], hull[k - 1], p) <= 0.0) --k;
    hull[k++] = p;
  }
  for (std::size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {  // upper hull
    while (k >= lower && orient(hull[k - 2], hull[k - 1], points[i]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);  // the last point equals the first
  return Polygon{std::move(hull)};
}

}  // namespace swarmdrive::geometry
