// sim::SafetyMonitor: exact footprint overlap, clearance and driving-area checks.
#include "swarmdrive/sim/safety_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <stdexcept>

#include "swarmdrive/geometry/polygon.hpp"

namespace swarmdrive::sim {

using geometry::Vec2;
using world::Polygon;

namespace {

/// A vertex further outside the driving area than this (m) is an exit, whatever the area says.
constexpr double kBoundaryTolerance_m = 1e-6;
/// An ego area outside the driving area above this (m²) is an exit.
constexpr double kOutsideTolerance_m2 = 1e-6;

/// Twice the signed area of (a, b, c): > 0 if c is left of the directed line a → b.
double orient(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

/// Sutherland–Hodgman: `subject` clipped by the convex, counter-clockwise `clip`. Inside = left of
/// or on every clip edge.
std::vector<Vec2> clip_convex(std::vector<Vec2> subject, const std::vector<Vec2>& clip) {
  const std::size_t nc = clip.size();
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < nc && !subject.empty(); ++i) {
    const Vec2& a = clip[i];
    const Vec2& b = clip[(i + 1) % nc];
    if ((b - a).squaredNorm() == 0.0) continue;  // repeated clip vertex
    out.clear();
    const std::size_t ns = subject.size();
    for (std::size_t k = 0; k < ns; ++k) {
      const Vec2& s = subject[(k + ns - 1) % ns];
      const Vec2& e = subject[k];
      const double os = orient(a, b, s);
      const double oe = orient(a, b, e);
      const bool s_in = os >= 0.0;
      const bool e_in = oe >= 0.0;
      if (s_in != e_in) out.push_back(s + (os / (os - oe)) * (e - s));
      if (e_in) out.push_back(e);
    }
    subject.swap(out);
  }
  return subject;
}

double shoelace(const std::vector<Vec2>& v) {
  if (v.size() < 3) return 0.0;
  double twice = 0.0;
  for (std::size_t i = 1; i + 1 < v.size(); ++i) twice += orient(v[0], v[i], v[i + 1]);
  return 0.5 * twice;
}

/// The polygon as a convex counter-clockwise clip region: itself if convex, else its hull.
std::vector<Vec2> convex_clip_region(const Polygon& p) {
  if (is_convex(p)) return geometry::counter_clockwise(p).vertices;
  return geometry::convex_hull(p.vertices).vertices;
}

}  // namespace

bool is_convex(const Polygon& poly) {
  const auto& v = poly.vertices;
  const std::size_t n = v.size();
  if (n < 3) return false;
  int sign = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double o = orient(v[i], v[(i + 1) % n], v[(i + 2) % n]);
    const int s = (o > 0.0) - (o < 0.0);
    if (s == 0) continue;
    if (sign == 0) sign = s;
    if (s != sign) return false;
  }
  // Turning consistently is not enough for a polygon that winds around twice (a pentagram has
  // one sign of turn): require a total turn of one revolution, i.e. each edge direction angle
  // increasing monotonically — checked via the sum of exterior angles.
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 d0 = v[(i + 1) % n] - v[i];
    const Vec2 d1 = v[(i + 2) % n] - v[(i + 1) % n];
    if (d0.squaredNorm() == 0.0 || d1.squaredNorm() == 0.0) continue;
    total += std::atan2(d0.x() * d1.y() - d0.y() * d1.x(), d0.dot(d1));
  }
  return sign != 0 && std::abs(std::abs(total) - 2.0 * std::numbers::pi) < 1e-6;
}

double overlap_area(const Polygon& a, const Polygon& b) {
  if (a.vertices.size() < 3 || b.vertices.size() < 3) return 0.0;
  // Clip the other polygon against a convex one; Sutherland–Hodgman is exact for that.
  const bool b_convex = is_convex(b);
  const Polygon& subject = b_convex || !is_convex(a) ? a : b;
  const Polygon& clip = b_convex || !is_convex(a) ? b : a;
  return std::abs(shoelace(clip_convex(subject.vertices, convex_clip_region(clip))));
}

bool inside_rings(const std::vector<Polygon>& rings, const Vec2& p) {
  bool inside = false;
  for (const Polygon& r : rings) {
    if (geometry::contains(r, p)) inside = !inside;
  }
  return inside;
}

double area_outside(const Polygon& ego, const std::vector<Polygon>& rings) {
  const double ego_area = std::abs(geometry::signed_area(ego));
  const std::vector<Vec2> clip = convex_clip_region(ego);
  double inside = 0.0;
  for (std::size_t r = 0; r < rings.size(); ++r) {
    if (rings[r].vertices.size() < 3) continue;
    int depth = 0;
    for (std::size_t q = 0; q < rings.size(); ++q) {
      if (q != r && rings[q].vertices.size() >= 3 &&
          geometry::contains(rings[q], rings[r].vertices.front())) {
        ++depth;
      }
    }
    const double a = std::abs(shoelace(clip_convex(rings[r].vertices, clip)));
    inside += depth % 2 == 0 ? a : -a;
  }
  return std::clamp(ego_area - inside, 0.0, ego_area);
}

std::vector<SafetyEvent> SafetyMonitor::check(
    double time_s, const Polygon& ego, const std::vector<std::pair<std::string, Polygon>>& others,
    const std::vector<Polygon>& area_rings) {
  if (ego.vertices.size() < 3) {
    throw std::invalid_argument("SafetyMonitor::check: ego footprint needs >= 3 vertices");
  }
  std::vector<SafetyEvent> started;
  const auto update = [&](std::size_t index, double overlap) {
    SafetyEvent& e = events_[index];
    e.end_time_s = time_s;
    e.max_overlap_m2 = std::max(e.max_overlap_m2, overlap);
  };
  const auto start = [&](Outcome kind, const std::string& id, double overlap) {
    events_.push_back({time_s, kind, id, overlap, time_s, overlap});
    started.push_back(events_.back());
    return events_.size() - 1;
  };

  // --- Other road users: contact episodes per id, clearance.
  step_min_clearance_m_ = kNoClearance_m;
  std::set<std::string> in_contact;
  for (const auto& [id, poly] : others) {
    if (poly.vertices.empty()) continue;
    const bool contact = geometry::intersects(ego, poly);
    const double distance = contact ? 0.0 : geometry::polygon_distance(ego, poly);
    step_min_clearance_m_ = std::min(step_min_clearance_m_, distance);
    if (!contact || !in_contact.insert(id).second) continue;  // (an id listed twice: once)
    const double overlap = overlap_area(ego, poly);
    if (const auto it = open_contacts_.find(id); it != open_contacts_.end()) {
      update(it->second, overlap);
    } else {
      open_contacts_.emplace(id, start(Outcome::kCollision, id, overlap));
    }
  }
  // Episodes end when the contact ends or the other is gone.
  for (auto it = open_contacts_.begin(); it != open_contacts_.end();) {
    it = in_contact.count(it->first) > 0 ? std::next(it) : open_contacts_.erase(it);
  }
  min_clearance_m_ = std::min(min_clearance_m_, step_min_clearance_m_);

  // --- Driving area: every vertex inside and (nearly) no area outside.
  step_outside_m2_ = 0.0;
  if (!area_rings.empty()) {
    bool vertex_out = false;
    for (const Vec2& p : ego.vertices) {
      if (inside_rings(area_rings, p)) continue;
      double d = std::numeric_limits<double>::infinity();
      for (const Polygon& r : area_rings) {
        if (!r.vertices.empty()) d = std::min(d, geometry::boundary_distance(r, p));
      }
      if (d > kBoundaryTolerance_m) vertex_out = true;
    }
    step_outside_m2_ = area_outside(ego, area_rings);
    if (vertex_out || step_outside_m2_ > kOutsideTolerance_m2) {
      if (open_exit_) {
        update(*open_exit_, step_outside_m2_);
      } else {
        open_exit_ = start(Outcome::kLeftDrivingArea, "", step_outside_m2_);
      }
    } else {
      open_exit_.reset();
    }
  } else {
    open_exit_.reset();
  }
  return started;
}

int SafetyMonitor::collisions() const {
  return static_cast<int>(std::count_if(events_.begin(), events_.end(), [](const SafetyEvent& e) {
    return e.kind == Outcome::kCollision;
  }));
}

}  // namespace swarmdrive::sim
