#include "swarmdrive/road/lane_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>

namespace swarmdrive::road {
namespace {

using geometry::cross;

Vec2 left_normal(const Vec2& d) {
  return {-d.y(), d.x()};
}

/// Distance (m) from p to the infinite line through a and b (|a − b| > 0).
double line_distance(const Vec2& a, const Vec2& b, const Vec2& p) {
  const Vec2 ab = b - a;
  const double len = ab.norm();
  return len > 0.0 ? std::abs(cross(ab, p - a)) / len : (p - a).norm();
}

/// Centre line for a strip: merged near-duplicates, extended at the ends.
std::vector<Vec2> prepared_centre(const std::vector<Vec2>& centre, double extend_start_m,
                                  double extend_end_m) {
  Polyline line(centre);
  if (!line.valid()) return {};
  std::vector<Vec2> pts = line.points();
  if (extend_start_m > 0.0) {
    const Vec2 d = (pts[1] - pts[0]).normalized();
    pts.insert(pts.begin(), pts.front() - extend_start_m * d);
  }
  if (extend_end_m > 0.0) {
    const std::size_t n = pts.size();
    const Vec2 d = (pts[n - 1] - pts[n - 2]).normalized();
    pts.push_back(pts.back() + extend_end_m * d);
  }
  return pts;
}

/// Signed turn angle (rad, + = left) at interior vertex i.
double turn_angle(const std::vector<Vec2>& pts, std::size_t i) {
  const Vec2 a = pts[i] - pts[i - 1];
  const Vec2 b = pts[i + 1] - pts[i];
  return std::atan2(cross(a, b), a.dot(b));
}

constexpr double kBevelAngle = 0.5 * std::numbers::pi;  ///< outside joints sharper get a bevel

/// How much a joint shortens (> 0) or lengthens (< 0) the offset segments next to it on one side
/// (side = +1 left, −1 right), m.
double joint_consumption(double theta, double half_width, int side) {
  const double a = std::abs(theta);
  if (a < 1e-12) return 0.0;
  const double inset = half_width * std::tan(0.5 * std::min(a, std::numbers::pi - 1e-6));
  const bool inner = (theta > 0.0) == (side > 0);
  if (inner) return inset;
  return a <= kBevelAngle ? -inset : 0.0;
}

/// Drops vertices until no offset segment on either side is folded back by its joints.
void drop_folding_vertices(std::vector<Vec2>& pts, double half_width) {
  while (pts.size() > 2) {
    const std::size_t n = pts.size();
    std::vector<double> theta(n, 0.0);
    for (std::size_t i = 1; i + 1 < n; ++i) theta[i] = turn_angle(pts, i);
    std::size_t bad = n;
    for (std::size_t j = 0; j + 1 < n && bad == n; ++j) {
      const double len = (pts[j + 1] - pts[j]).norm();
      for (int side : {1, -1}) {
        const double rest = len - joint_consumption(theta[j], half_width, side) -
                            joint_consumption(theta[j + 1], half_width, side);
        if (rest <= 1e-9 * (1.0 + len)) {
          bad = j;
          break;
        }
      }
    }
    if (bad == n) return;
    // Remove whichever interior end vertex of the bad segment changes the line least.
    auto deviation = [&](std::size_t i) {
      if (i == 0 || i + 1 >= n) return std::numeric_limits<double>::infinity();
      return line_distance(pts[i - 1], pts[i + 1], pts[i]);
    };
    const std::size_t victim = deviation(bad) <= deviation(bad + 1) ? bad : bad + 1;
    if (victim == 0 || victim + 1 >= n) return;  // a 2-point line never folds
    pts.erase(pts.begin() + static_cast<std::ptrdiff_t>(victim));
  }
}

}  // namespace

// --- Free functions

std::vector<Vec2> densify(const std::vector<Vec2>& line, double max_spacing_m) {
  std::vector<Vec2> out;
  if (line.empty()) return out;
  out.reserve(line.size());
  out.push_back(line.front());
  for (std::size_t i = 1; i < line.size(); ++i) {
    const Vec2 a = line[i - 1];
    const Vec2 b = line[i];
    const int parts = std::max(1, static_cast<int>(std::ceil((b - a).norm() / max_spacing_m)));
    for (int k = 1; k < parts; ++k) out.push_back(a + (b - a) * (static_cast<double>(k) / parts));
    out.push_back(b);
  }
  return out;
}

std::vector<Pose2> move_along(const Polyline& path, double s0_m, double lateral_m, double speed_mps,
                              int steps, double dt_s) {
  std::vector<Pose2> out;
  out.reserve(static_cast<std::size_t>(std::max(0, steps) + 1));
  for (int k = 0; k <= steps; ++k)
    out.push_back(path.pose_at(s0_m + speed_mps * k * dt_s, lateral_m));
  return out;
}

Polygon lane_strip(const std::vector<Vec2>& centre, double width_m, double extend_start_m,
                   double extend_end_m) {
  std::vector<Vec2> pts = prepared_centre(centre, extend_start_m, extend_end_m);
  if (pts.size() < 2) return {};
  const double h = 0.5 * width_m;
  drop_folding_vertices(pts, h);
  const std::size_t n = pts.size();
  std::vector<Vec2> right;
  std::vector<Vec2> left;
  right.reserve(n + 4);
  left.reserve(n + 4);
  for (std::size_t i = 0; i < n; ++i) {
    if (i == 0 || i + 1 == n) {
      const Vec2 d =
          i == 0 ? (pts[1] - pts[0]).normalized() : (pts[n - 1] - pts[n - 2]).normalized();
      right.push_back(pts[i] - h * left_normal(d));
      left.push_back(pts[i] + h * left_normal(d));
      continue;
    }
    const Vec2 n1 = left_normal((pts[i] - pts[i - 1]).normalized());
    const Vec2 n2 = left_normal((pts[i + 1] - pts[i]).normalized());
    const double theta = turn_angle(pts, i);
    if (std::abs(theta) < 1e-12) {
      right.push_back(pts[i] - h * n1);
      left.push_back(pts[i] + h * n1);
      continue;
    }
    const Vec2 m = (n1 + n2).normalized();
    const Vec2 miter = (h / m.dot(n1)) * m;
    const bool bevel = std::abs(theta) > kBevelAngle;
    if (theta > 0.0) {  // left turn: inner side left
      left.push_back(pts[i] + miter);
      if (bevel) {
        right.push_back(pts[i] - h * n1);
        right.push_back(pts[i] - h * n2);
      } else {
        right.push_back(pts[i] - miter);
      }
    } else {
      right.push_back(pts[i] - miter);
      if (bevel) {
        left.push_back(pts[i] + h * n1);
        left.push_back(pts[i] + h * n2);
      } else {
        left.push_back(pts[i] + miter);
      }
    }
  }
  Polygon strip;
  strip.vertices = std::move(right);
  strip.vertices.insert(strip.vertices.end(), left.rbegin(), left.rend());
  return strip;
}

std::vector<Polygon> lane_strip_pieces(const std::vector<Vec2>& centre, double width_m,
                                       double extend_start_m, double extend_end_m) {
  const std::vector<Vec2> pts = prepared_centre(centre, extend_start_m, extend_end_m);
  std::vector<Polygon> out;
  if (pts.size() < 2) return out;
  const double h = 0.5 * width_m;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const Vec2 nrm = h * left_normal((pts[i + 1] - pts[i]).normalized());
    out.push_back(Polygon{{pts[i] - nrm, pts[i + 1] - nrm, pts[i + 1] + nrm, pts[i] + nrm}});
  }
  for (std::size_t i = 1; i + 1 < pts.size(); ++i) {
    const double theta = turn_angle(pts, i);
    if (std::abs(theta) < 1e-9) continue;
    const double side = theta > 0.0 ? -1.0 : 1.0;  // the outside of the turn
    const Vec2 n1 = left_normal((pts[i] - pts[i - 1]).normalized());
    const Vec2 n2 = left_normal((pts[i + 1] - pts[i]).normalized());
    out.push_back(geometry::counter_clockwise(
        Polygon{{pts[i], pts[i] + side * h * n1, pts[i] + side * h * n2}}));
  }
  return out;
}

Polygon clean_ring(const Polygon& ring, double tol_m) {
  // Near-duplicates first (including the closing vertex), then collinear vertices until stable.
  std::vector<Vec2> v;
  v.reserve(ring.vertices.size());
  for (const Vec2& p : ring.vertices) {
    if (v.empty() || (p - v.back()).norm() >= tol_m) v.push_back(p);
  }
  while (v.size() > 1 && (v.back() - v.front()).norm() < tol_m) v.pop_back();
  bool changed = true;
  while (changed && v.size() >= 3) {
    changed = false;
    std::vector<Vec2> out;
    out.reserve(v.size());
    const std::size_t n = v.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2& prev = out.empty() ? v[n - 1] : out.back();
      const Vec2& next = i + 1 < n ? v[i + 1] : (out.empty() ? v[0] : out.front());
      if ((v[i] - prev).norm() < tol_m || line_distance(prev, next, v[i]) < tol_m) {
        changed = true;
        continue;
      }
      out.push_back(v[i]);
    }
    v = std::move(out);
  }
  return Polygon{std::move(v)};
}

}  // namespace swarmdrive::road
