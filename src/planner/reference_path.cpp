#include <algorithm>
#include <cmath>
#include <limits>

#include "swarmdrive/planner/scene.hpp"

namespace swarmdrive::planner {

namespace {

/// Foot point parameter t and squared distance (m²) of p on segment i (the first and last
/// segments extend beyond the line's ends, so projections stay defined).
struct Foot {
  double t = 0.0;
  double d2 = 0.0;
};

/// Written out in scalars from the segment's precomputed operands; the operations are those of
/// the former Eigen form (p − a)·ab / |ab|² and |p − (a + t·ab)|², in the same order. Inlined at
/// each call (the walk below calls it a few times per projection).
[[gnu::always_inline]] inline Foot foot_on(const ReferencePath::Segment* seg, int i, int segments,
                                           double px, double py) {
  const ReferencePath::Segment& g = seg[i];
  const double wx = px - g.a.x();
  const double wy = py - g.a.y();
  double t = g.length2 > 0.0 ? (wx * g.delta.x() + wy * g.delta.y()) / g.length2 : 0.0;
  if (i > 0) {
    t = std::max(t, 0.0);
  }
  if (i < segments - 1) {
    t = std::min(t, 1.0);
  }
  const double dx = px - (g.a.x() + t * g.delta.x());
  const double dy = py - (g.a.y() + t * g.delta.y());
  return {t, dx * dx + dy * dy};
}

}  // namespace

ReferencePath::Projection ReferencePath::project(const Vec2& p, int hint, int window) const {
  Projection best;
  const int count = static_cast<int>(segments.size());
  if (count < 1) {
    return best;
  }
  const Segment* const seg = segments.data();
  const double px = p.x();
  const double py = p.y();
  int best_i = 0;
  Foot best_foot;
  if (hint >= 0) {
    // Local search: start at the hint and walk while a neighbour segment is closer (successive
    // poses move a few segments at most); bounded by the window of ±window segments.
    const int lo = std::max(0, hint - window);
    const int hi = std::min(count - 1, hint + window);
    best_i = std::clamp(hint, lo, hi);
    best_foot = foot_on(seg, best_i, count, px, py);
    bool moved = false;
    for (int i = best_i + 1; i <= hi; ++i) {
      const Foot f = foot_on(seg, i, count, px, py);
      if (f.d2 >= best_foot.d2) {
        break;
      }
      best_i = i;
      best_foot = f;
      moved = true;
    }
    // After a move forward the segment behind the best is the previous best, which is strictly
    // farther: the backward walk would stop there at once, so it only runs without a move.
    for (int i = best_i - 1; !moved && i >= lo; --i) {
      const Foot f = foot_on(seg, i, count, px, py);
      if (f.d2 >= best_foot.d2) {
        break;
      }
      best_i = i;
      best_foot = f;
    }
  } else {
    best_foot = foot_on(seg, 0, count, px, py);
    for (int i = 1; i < count; ++i) {
      const Foot f = foot_on(seg, i, count, px, py);
      if (f.d2 < best_foot.d2) {
        best_i = i;
        best_foot = f;
      }
    }
  }
  const auto k = static_cast<std::size_t>(best_i);
  const Segment& g = segments[k];
  best.segment = best_i;
  best.s_m = s[k] + best_foot.t * g.length;
  best.yaw_rad = yaw[k];
  const double d = std::sqrt(best_foot.d2);
  best.d_m = geometry::cross(g.delta, p - g.a) >= 0.0 ? d : -d;
  return best;
}

}  // namespace swarmdrive::planner
