#include <algorithm>
#include <cmath>
#include <limits>

#include "swarmdrive/planner/scene.hpp"

namespace swarmdrive::planner {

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
  double best_d2 = std::numeric_limits<double>::infinity();
  for (int i = lo; i <= hi; ++i) {
    const Vec2& a = points[static_cast<std::size_t>(i)];
    const Vec2 ab = points[static_cast<std::size_t>(i) + 1] - a;
    const double len2 = ab.squaredNorm();
    double t = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
    // The first and last segments extend the line beyond its ends, so projections stay defined.
    if (i > 0) {
      t = std::max(t, 0.0);
    }
    if (i < segments - 1) {
      t = std::min(t, 1.0);
    }
    const Vec2 foot = a + t * ab;
    const double d2 = (p - foot).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      const double len = std::sqrt(len2);
      best.segment = i;
      best.s_m = s[static_cast<std::size_t>(i)] + t * len;
      best.yaw_rad = yaw[static_cast<std::size_t>(i)];
      const double side = geometry::cross(ab, p - a);
      best.d_m = side >= 0.0 ? std::sqrt(d2) : -std::sqrt(d2);
    }
  }
  return best;
}

}  // namespace swarmdrive::planner
