#pragma once
/// SE2 poses (paper §Representation of trajectories: p = {x, y, θ}). Fixed-size and inline.
/// Angles in rad, counter-clockwise from the world x axis (east). SUMO's degrees-from-north exist
/// only inside sumo::Bridge.
#include <Eigen/Core>
#include <cmath>
#include <numbers>

namespace swarmdrive::geometry {

using Vec2 = Eigen::Vector2d;

/// Wraps an angle to (-π, π].
inline double wrap_angle(double a) {
  // Fast path for the common case (sums of two wrapped angles): one subtraction, no libm call.
  if (a > std::numbers::pi && a <= 3.0 * std::numbers::pi) {
    a -= 2.0 * std::numbers::pi;
  } else if (a <= -std::numbers::pi && a > -3.0 * std::numbers::pi) {
    a += 2.0 * std::numbers::pi;
  }
  if (a > -std::numbers::pi && a <= std::numbers::pi) {
    return a;
  }
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

/// A pose in SE2: position (m) and yaw (rad).
struct Pose2 {
  double x = 0.0;        ///< m
  double y = 0.0;        ///< m
  double yaw_rad = 0.0;  ///< rad, CCW from +x

  Vec2 position() const { return {x, y}; }
  /// Unit vector of the heading.
  Vec2 heading() const { return {std::cos(yaw_rad), std::sin(yaw_rad)}; }
};

/// Group composition a ⊕ b: b expressed in a's frame, mapped to the world.
inline Pose2 compose(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.yaw_rad);
  const double s = std::sin(a.yaw_rad);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, wrap_angle(a.yaw_rad + b.yaw_rad)};
}

/// Group inverse: compose(p, inverse(p)) is the identity.
inline Pose2 inverse(const Pose2& p) {
  const double c = std::cos(p.yaw_rad);
  const double s = std::sin(p.yaw_rad);
  return {-c * p.x - s * p.y, s * p.x - c * p.y, wrap_angle(-p.yaw_rad)};
}

/// The relative pose of b seen from a: inverse(a) ⊕ b.
inline Pose2 between(const Pose2& a, const Pose2& b) {
  return compose(inverse(a), b);
}

/// Maps a point given in the pose's local frame (x forward, y left) to the world.
inline Vec2 to_world(const Pose2& p, const Vec2& local) {
  const double c = std::cos(p.yaw_rad);
  const double s = std::sin(p.yaw_rad);
  return {p.x + c * local.x() - s * local.y(), p.y + s * local.x() + c * local.y()};
}

/// 2D cross product (z component).
inline double cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

}  // namespace swarmdrive::geometry
