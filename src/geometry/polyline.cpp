#include "swarmdrive/geometry/polyline.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace swarmdrive::geometry {
namespace {

/// Foot point parameter t and squared distance (m²) of p on segment i of `count`; the first and
/// last segments extend beyond the line's ends, so projections stay defined. Written out in
/// scalars; the operations are (p − a)·δ / |δ|² and |p − (a + t·δ)|², in that order. Inlined at
/// each call (the planner's walk calls it a few times per pose).
struct Foot {
  double t = 0.0;
  double d2 = 0.0;
};

[[gnu::always_inline]] inline Foot foot_on(const Polyline::Segment& g, int i, int count, double px,
                                           double py) {
  const double wx = px - g.a.x();
  const double wy = py - g.a.y();
  double t = g.length2 > 0.0 ? (wx * g.delta.x() + wy * g.delta.y()) / g.length2 : 0.0;
  if (i > 0) {
    t = std::max(t, 0.0);
  }
  if (i < count - 1) {
    t = std::min(t, 1.0);
  }
  const double dx = px - (g.a.x() + t * g.delta.x());
  const double dy = py - (g.a.y() + t * g.delta.y());
  return {t, dx * dx + dy * dy};
}

}  // namespace

Polyline::Polyline(const std::vector<Vec2>& points) {
  append(points);
}

void Polyline::append(const std::vector<Vec2>& points) {
  for (const Vec2& p : points) append(p);
}

void Polyline::append(const Vec2& point) {
  if (points_.empty()) {
    points_.push_back(point);
    s_.push_back(0.0);
    return;
  }
  const Vec2 d = point - points_.back();
  const double step = d.norm();
  if (!(step >= kMinSpacing_m)) return;
  const double length2 = d.squaredNorm();
  segments_.push_back(
      {points_.back(), d, length2, std::sqrt(length2), std::atan2(d.y(), d.x()), d / step});
  points_.push_back(point);
  s_.push_back(s_.back() + step);
}

int Polyline::segment_at(double s_m) const {
  const int last = segments() - 1;
  if (last <= 0) return 0;
  const auto it = std::upper_bound(s_.begin(), s_.end(), s_m);
  const int i = static_cast<int>(it - s_.begin()) - 1;
  return std::clamp(i, 0, last);
}

Pose2 Polyline::pose_at(double s_m, double lateral_m) const {
  const int i = segment_at(s_m);
  const auto k = static_cast<std::size_t>(i);
  const Vec2& a = points_[k];
  const Vec2& b = points_[k + 1];
  const double len = s_[k + 1] - s_[k];
  const Vec2 d = (b - a) / len;
  const Vec2 p = a + (s_m - s_[k]) * d + lateral_m * Vec2(-d.y(), d.x());
  return {p.x(), p.y(), std::atan2(d.y(), d.x())};
}

Polyline::Projection Polyline::projection(int i, double t, double d2, const Vec2& p) const {
  const auto k = static_cast<std::size_t>(i);
  const Segment& g = segments_[k];
  Projection out;
  out.segment = i;
  out.s_m = s_[k] + t * g.length;
  out.yaw_rad = g.yaw;
  out.distance_m = std::sqrt(d2);
  out.d_m = cross(g.delta, p - g.a) >= 0.0 ? out.distance_m : -out.distance_m;
  return out;
}

Polyline::Projection Polyline::project(const Vec2& p, double s_min, double s_max) const {
  const int n = segments();
  if (n < 1) return {};
  const int lo = s_min > 0.0 ? segment_at(s_min) : 0;
  const int hi = s_max < length() ? segment_at(s_max) : n - 1;
  int best_i = lo;
  Foot best = foot_on(segments_[static_cast<std::size_t>(lo)], lo, n, p.x(), p.y());
  for (int i = lo + 1; i <= hi; ++i) {
    const Foot f = foot_on(segments_[static_cast<std::size_t>(i)], i, n, p.x(), p.y());
    if (f.d2 < best.d2) {
      best_i = i;
      best = f;
    }
  }
  return projection(best_i, best.t, best.d2, p);
}

Polyline::Projection Polyline::project_near(const Vec2& p, int hint, int window) const {
  const int count = segments();
  if (count < 1) return {};
  if (hint < 0) return project(p);
  const Segment* const seg = segments_.data();
  const double px = p.x();
  const double py = p.y();
  // Walk from the hint while a neighbour segment is closer, within ±window segments.
  const int lo = std::max(0, hint - window);
  const int hi = std::min(count - 1, hint + window);
  int best_i = std::clamp(hint, lo, hi);
  Foot best = foot_on(seg[best_i], best_i, count, px, py);
  bool moved = false;
  for (int i = best_i + 1; i <= hi; ++i) {
    const Foot f = foot_on(seg[i], i, count, px, py);
    if (f.d2 >= best.d2) {
      break;
    }
    best_i = i;
    best = f;
    moved = true;
  }
  // After a move forward the segment behind the best is the previous best, which is strictly
  // farther: the backward walk would stop there at once, so it only runs without a move.
  for (int i = best_i - 1; !moved && i >= lo; --i) {
    const Foot f = foot_on(seg[i], i, count, px, py);
    if (f.d2 >= best.d2) {
      break;
    }
    best_i = i;
    best = f;
  }
  return projection(best_i, best.t, best.d2, p);
}

std::vector<Vec2> Polyline::clip(double s0, double s1) const {
  if (!valid()) return {};
  s0 = std::clamp(s0, 0.0, length());
  s1 = std::clamp(s1, 0.0, length());
  if (!(s1 - s0 >= kMinSpacing_m)) return {};
  std::vector<Vec2> out;
  out.push_back(point_at(s0));
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (s_[i] > s0 + kMinSpacing_m && s_[i] < s1 - kMinSpacing_m) out.push_back(points_[i]);
  }
  out.push_back(point_at(s1));
  return out;
}

}  // namespace swarmdrive::geometry
