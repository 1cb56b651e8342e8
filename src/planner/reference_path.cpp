#include <algorithm>
#include <cmath>
#include <limits>

#include "swarmdrive/planner/scene.hpp"

namespace swarmdrive::planner {

namespace {

/// Foot point parameter t and squared distance of p on segment i (the first and last segments
/// extend beyond the line's ends, so projections stay defined).
struct Foot {
  double t = 0.0;
  double d2 = 0.0;
};

Foot foot_on(const ReferencePath& ref, int i, const Vec2& p) {
  const auto k = static_cast<std::size_t>(i);
  const int segments = static_cast<int>(ref.points.size()) - 1;
  const Vec2& a = ref.points[k];
  const Vec2 ab = ref.points[k + 1] - a;
  const double len2 = ab.squaredNorm();
  double t = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
  if (i > 0) {
    t = std::max(t, 0.0);
  }
  if (i < segments - 1) {
    t = std::min(t, 1.0);
  }
  return {t, (p - (a + t * ab)).squaredNorm()};
}

}  // namespace

ReferencePath::Projection ReferencePath::project(const Vec2& p, int hint, int window) const {
  Projection best;
  const int segments = static_cast<int>(points.size()) - 1;
  if (segments < 1) {
    return best;
  }
  int lo = 0;
  int hi = segments - 1;
  if (hint >= 0) {
    lo = std::max(0, hint - window);
    hi = std::min(segments - 1, hint + window);
  }
  int best_i = lo;
  Foot best_foot = foot_on(*this, lo, p);
  if (hint >= 0) {
    // Local search: start at the hint and walk while a neighbour segment is closer (successive
    // poses move a few segments at most); bounded by the window.
    best_i = std::clamp(hint, lo, hi);
    best_foot = foot_on(*this, best_i, p);
    for (int dir : {1, -1}) {
      for (int i = best_i + dir; i >= lo && i <= hi; i += dir) {
        const Foot f = foot_on(*this, i, p);
        if (f.d2 >= best_foot.d2) {
          break;
        }
        best_i = i;
        best_foot = f;
      }
    }
  } else {
    for (int i = lo + 1; i <= hi; ++i) {
      const Foot f = foot_on(*this, i, p);
      if (f.d2 < best_foot.d2) {
        best_i = i;
        best_foot = f;
      }
    }
  }
  const auto k = static_cast<std::size_t>(best_i);
  const Vec2& a = points[k];
  const Vec2 ab = points[k + 1] - a;
  const double len = std::sqrt(ab.squaredNorm());
  best.segment = best_i;
  best.s_m = s[k] + best_foot.t * len;
  best.yaw_rad = yaw[k];
  const double d = std::sqrt(best_foot.d2);
  best.d_m = geometry::cross(ab, p - a) >= 0.0 ? d : -d;
  return best;
}

}  // namespace swarmdrive::planner
