// world::validate and world::predicted_pose (include/swarmdrive/world/snapshot.hpp).
#include "swarmdrive/world/snapshot.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>

namespace swarmdrive::world {
namespace {

/// Collects the first problem found; every check is a no-op once one is recorded.
class Checker {
 public:
  bool ok() const { return message_.empty(); }
  const std::string& message() const { return message_; }

  void fail(const std::string& path, const std::string& what) {
    if (ok()) message_ = path + ": " + what;
  }
  void finite(const std::string& path, double v) {
    if (!std::isfinite(v)) fail(path, "must be a finite number");
  }
  void positive(const std::string& path, double v) {
    finite(path, v);
    if (std::isfinite(v) && v <= 0.0) fail(path, "must be > 0, got " + format(v));
  }
  void non_negative(const std::string& path, double v) {
    finite(path, v);
    if (std::isfinite(v) && v < 0.0) fail(path, "must be >= 0, got " + format(v));
  }
  void pose(const std::string& path, const Pose2& p) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.yaw_rad)) {
      fail(path, "pose must have finite x, y and yaw");
    }
  }
  void point(const std::string& path, const Vec2& p) {
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) fail(path, "point must be finite");
  }
  void polygon(const std::string& path, const Polygon& poly) {
    for (std::size_t i = 0; i < poly.vertices.size(); ++i) {
      point(path + "[" + std::to_string(i) + "]", poly.vertices[i]);
    }
    if (!ok()) return;
    if (poly.vertices.size() < 3) {
      fail(path, "polygon needs >= 3 vertices, got " + std::to_string(poly.vertices.size()));
    } else if (!geometry::is_simple(poly)) {
      fail(path, "polygon self-intersects or has zero area");
    }
  }

  static std::string format(double v) {
    std::string s = std::to_string(v);
    // to_string gives 6 decimals; trim trailing zeros for readability ("0.5", not "0.500000").
    if (s.find('.') != std::string::npos) {
      s.erase(s.find_last_not_of('0') + 1);
      if (s.back() == '.') s.pop_back();
    }
    return s;
  }

 private:
  std::string message_;
};

std::string indexed(const std::string& base, std::size_t i) {
  return base + "[" + std::to_string(i) + "]";
}

void check_ego(Checker& c, const EgoState& ego) {
  c.pose("ego.pose", ego.pose);
  c.finite("ego.speed_mps", ego.speed_mps);
  c.finite("ego.accel_mps2", ego.accel_mps2);
  c.finite("ego.yaw_rate_radps", ego.yaw_rate_radps);
  for (std::size_t i = 0; i < ego.past_poses.size(); ++i) {
    c.pose(indexed("ego.past_poses", i), ego.past_poses[i]);
  }
  c.positive("ego.past_dt_s", ego.past_dt_s);

  const geometry::VehicleShape& s = ego.shape;
  c.positive("ego.shape.length_m", s.length_m);
  c.positive("ego.shape.width_m", s.width_m);
  c.positive("ego.shape.wheelbase_m", s.wheelbase_m);
  c.non_negative("ego.shape.rear_overhang_m", s.rear_overhang_m);
  if (c.ok() && s.rear_overhang_m + s.wheelbase_m > s.length_m) {
    c.fail("ego.shape",
           "rear_overhang_m + wheelbase_m must be <= length_m (front axle inside "
           "the body), got " +
               Checker::format(s.rear_overhang_m + s.wheelbase_m) + " > " +
               Checker::format(s.length_m));
  }

  const VehicleLimits& l = ego.limits;
  c.positive("ego.limits.max_accel_mps2", l.max_accel_mps2);
  c.positive("ego.limits.max_decel_mps2", l.max_decel_mps2);
  c.positive("ego.limits.max_jerk_mps3", l.max_jerk_mps3);
  c.positive("ego.limits.max_yaw_rate_radps", l.max_yaw_rate_radps);
  c.positive("ego.limits.max_steer_rad", l.max_steer_rad);
  if (c.ok() && l.max_steer_rad >= 0.5 * std::numbers::pi) {
    c.fail("ego.limits.max_steer_rad", "must be < pi/2, got " + Checker::format(l.max_steer_rad));
  }
  c.positive("ego.limits.max_steer_rate_radps", l.max_steer_rate_radps);
}

void check_obstacles(Checker& c, const std::vector<Obstacle>& obstacles) {
  std::set<std::string> ids;
  for (std::size_t i = 0; i < obstacles.size() && c.ok(); ++i) {
    const Obstacle& o = obstacles[i];
    const std::string base = indexed("obstacles", i);
    if (o.id.empty()) c.fail(base + ".id", "must not be empty");
    if (c.ok() && !ids.insert(o.id).second) c.fail(base + ".id", "duplicate id \"" + o.id + "\"");
    c.polygon(base + ".shape", o.shape);
    if (c.ok() && o.predicted.empty()) c.fail(base + ".predicted", "needs at least one pose");
    if (c.ok() && o.is_static && o.predicted.size() != 1) {
      c.fail(base + ".predicted",
             "a static obstacle needs exactly one pose, got " + std::to_string(o.predicted.size()));
    }
    for (std::size_t k = 0; k < o.predicted.size(); ++k) {
      c.pose(indexed(base + ".predicted", k), o.predicted[k]);
    }
    c.positive(base + ".prediction_dt_s", o.prediction_dt_s);
    c.finite(base + ".speed_mps", o.speed_mps);
  }
}

void check_area(Checker& c, const DrivingArea& area) {
  if (area.rings.empty()) c.fail("area.rings", "needs at least one ring");
  for (std::size_t i = 0; i < area.rings.size(); ++i) {
    c.polygon(indexed("area.rings", i), area.rings[i]);
  }
  const std::vector<Vec2>& ref = area.reference.points;
  for (std::size_t i = 0; i < ref.size(); ++i) c.point(indexed("area.reference", i), ref[i]);
  if (!c.ok()) return;
  if (ref.size() < 2) {
    c.fail("area.reference", "needs >= 2 points, got " + std::to_string(ref.size()));
    return;
  }
  for (std::size_t i = 1; i < ref.size(); ++i) {
    if ((ref[i] - ref[i - 1]).norm() <= 1e-9) {
      c.fail(indexed("area.reference", i), "repeats the previous point (zero-length segment)");
      return;
    }
  }
}

void check_mode(Checker& c, const DrivingMode& mode) {
  c.non_negative("mode.desired_speed_mps", mode.desired_speed_mps);
  c.non_negative("mode.speed_limit_mps", mode.speed_limit_mps);
  if (mode.stop_line) c.non_negative("mode.stop_line.s_m", mode.stop_line->s_m);
  c.finite("mode.lateral_bias_m", mode.lateral_bias_m);
}

}  // namespace

std::string validate(const Snapshot& snapshot) {
  Checker c;
  c.finite("time_s", snapshot.time_s);
  check_ego(c, snapshot.ego);
  check_obstacles(c, snapshot.obstacles);
  check_area(c, snapshot.area);
  check_mode(c, snapshot.mode);
  return c.message();
}

Pose2 predicted_pose(const Obstacle& obstacle, double t_s) {
  const std::vector<Pose2>& p = obstacle.predicted;
  if (p.empty()) {
    throw std::invalid_argument("predicted_pose: obstacle \"" + obstacle.id +
                                "\" has no predicted pose");
  }
  if (obstacle.is_static || p.size() == 1 || !(t_s > 0.0)) return p.front();
  const double u = t_s / obstacle.prediction_dt_s;  // position on the prediction grid
  const double last = static_cast<double>(p.size() - 1);
  if (u >= last) return p.back();
  // Snap to a grid pose when t is a multiple of Δt up to rounding (t = i·Δt of the planner).
  const double nearest = std::round(u);
  if (std::abs(u - nearest) <= 1e-9 * std::max(1.0, u)) {
    return p[static_cast<std::size_t>(nearest)];
  }
  const auto k = static_cast<std::size_t>(std::floor(u));
  const double f = u - static_cast<double>(k);
  const Pose2& a = p[k];
  const Pose2& b = p[k + 1];
  // Yaw along the shorter way round, so −179° → 179° turns by 2°, not by 358°.
  return {a.x + f * (b.x - a.x), a.y + f * (b.y - a.y),
          geometry::wrap_angle(a.yaw_rad + f * geometry::wrap_angle(b.yaw_rad - a.yaw_rad))};
}

}  // namespace swarmdrive::world
