#pragma once
/// Exact distances between the ego's circles and one obstacle of a StepObstacles (private to
/// src/planner; inline: the evaluator's obstacle loop calls them per candidate).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "evaluator_steps.hpp"

namespace swarmdrive::planner::detail {

/// Signed distance (m, negative inside) from p to the polygon vertices[b, e) (even-odd).
inline double polygon_signed_distance(const std::vector<Vec2>& vertices, std::uint32_t b,
                                      std::uint32_t e, const Vec2& p) {
  double best = std::numeric_limits<double>::infinity();
  bool inside = false;
  for (std::uint32_t i = b, j = e - 1; i < e; j = i++) {
    const Vec2& a = vertices[j];
    const Vec2& c = vertices[i];
    const Vec2 ac = c - a;
    const Vec2 ap = p - a;
    const double len2 = ac.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp(ap.dot(ac) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (ap - t * ac).squaredNorm());
    if ((a.y() > p.y()) != (c.y() > p.y()) && p.x() < a.x() + (p.y() - a.y()) * ac.x() / ac.y()) {
      inside = !inside;
    }
  }
  const double d = std::sqrt(best);
  return inside ? -d : d;
}

/// Signed distance (m, negative inside) from p to the rectangle with centre c, unit axis a and
/// half extents h: exact, in the rectangle's own frame.
inline double box_signed_distance(const Vec2& c, const Vec2& a, const Vec2& h, const Vec2& p) {
  const Vec2 d = p - c;
  const double dx = std::abs(d.x() * a.x() + d.y() * a.y()) - h.x();
  const double dy = std::abs(d.y() * a.x() - d.x() * a.y()) - h.y();
  if (dx <= 0.0 && dy <= 0.0) {
    return std::max(dx, dy);
  }
  const double ox = std::max(dx, 0.0);
  const double oy = std::max(dy, 0.0);
  return std::sqrt(ox * ox + oy * oy);
}

/// Gap (m) from the ego's front bumper to obstacle o when it lies ahead in the ego's path (its
/// extent across the ego's heading overlaps the ego's width plus 0.3 m), else kFarClearance.
/// c, s: cos and sin of the ego's heading.
inline double leader_gap(const StepObstacles& obs, std::size_t o, const geometry::Pose2& pose,
                         double c, double s, double front_m, double half_width) {
  const Vec2 origin(pose.x, pose.y);
  double near_along = 0.0;  // the obstacle's extent in the ego frame: along [near, ...]
  double lo_across = 0.0;   // and across [lo, hi]
  double hi_across = 0.0;
  if (obs.half[o].x() >= 0.0) {  // rectangle: centre ± its exact extents
    const Vec2 rel = obs.centre[o] - origin;
    const Vec2& a = obs.axis[o];
    const double ca = std::abs(a.x() * c + a.y() * s);
    const double sa = std::abs(-a.x() * s + a.y() * c);
    const double along = rel.x() * c + rel.y() * s;
    const double across = -rel.x() * s + rel.y() * c;
    const double ext_across = sa * obs.half[o].x() + ca * obs.half[o].y();
    near_along = along - (ca * obs.half[o].x() + sa * obs.half[o].y());
    lo_across = across - ext_across;
    hi_across = across + ext_across;
  } else {  // general polygon: project its vertices
    near_along = std::numeric_limits<double>::infinity();
    lo_across = std::numeric_limits<double>::infinity();
    hi_across = -std::numeric_limits<double>::infinity();
    for (std::uint32_t k = obs.begin[o]; k < obs.begin[o + 1]; ++k) {
      const Vec2 rel = obs.vertices[k] - origin;
      near_along = std::min(near_along, rel.x() * c + rel.y() * s);
      const double across = -rel.x() * s + rel.y() * c;
      lo_across = std::min(lo_across, across);
      hi_across = std::max(hi_across, across);
    }
  }
  const double corridor = half_width + 0.3;
  if (near_along <= front_m - 0.5 || hi_across < -corridor || lo_across > corridor) {
    return kFarClearance;  // behind the front bumper, or beside the ego's path
  }
  return near_along - front_m;
}

/// min over the points q[0, count) of box_signed_distance(c, a, h, q[j]), with one square root:
/// sqrt is correctly rounded and monotonic, so min_j sqrt(x_j) == sqrt(min_j x_j) bit for bit.
inline double box_min_distance(const Vec2& c, const Vec2& a, const Vec2& h, const Vec2* q,
                               int count) {
  double inside = std::numeric_limits<double>::infinity();  // most negative inside distance
  double outside2 = std::numeric_limits<double>::infinity();
  for (int j = 0; j < count; ++j) {
    const Vec2 d = q[j] - c;
    const double dx = std::abs(d.x() * a.x() + d.y() * a.y()) - h.x();
    const double dy = std::abs(d.y() * a.x() - d.x() * a.y()) - h.y();
    if (dx <= 0.0 && dy <= 0.0) {
      inside = std::min(inside, std::max(dx, dy));
    } else {
      const double ox = std::max(dx, 0.0);
      const double oy = std::max(dy, 0.0);
      outside2 = std::min(outside2, ox * ox + oy * oy);
    }
  }
  return inside <= 0.0 ? inside : std::sqrt(outside2);
}

}  // namespace swarmdrive::planner::detail
