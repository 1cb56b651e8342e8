/// Polar controls (paper eq. polar_control) and the transition f_c (eq. transition_function).
/// A step is the circular arc with chord l and heading change θ = κl; the representable domain is
/// |θ| < π (the chord then points forwards for l > 0 and backwards for l < 0).
#include "swarmdrive/trajectory/control.hpp"

#include <algorithm>
#include <cmath>

namespace swarmdrive::trajectory {
namespace {

/// Below this |x| the series of sin(x)/x, x/sin(x) and asin(x)/x are exact to double precision
/// (the first omitted term is O(x⁶) ≈ 1e-24).
constexpr double k_series_below = 1e-4;

/// Chords (m) shorter than this carry no usable bearing: control_between returns κ = 0.
constexpr double k_min_chord_m = 1e-9;

/// asin(y)/y for |y| <= 1, stable at 0.
double asinc(double y) {
  if (std::abs(y) < k_series_below) {
    const double y2 = y * y;
    return 1.0 + y2 / 6.0 + 3.0 * y2 * y2 / 40.0;
  }
  return std::asin(y) / y;
}

}  // namespace

double sinc(double x) {
  // k_series_below is the threshold sinc_from_sin uses.
  static_assert(k_series_below == 1e-4);
  if (std::abs(x) < k_series_below) {
    return sinc_from_sin(x, 0.0);
  }
  return sinc_from_sin(x, std::sin(x));
}

Eigen::Vector3d polar_offset(const Control& c) {
  const double theta = turn_rad(c);
  return {c.l_m * std::cos(0.5 * theta), c.l_m * std::sin(0.5 * theta), theta};
}

Pose2 apply(const Pose2& p, const Control& c) {
  const Eigen::Vector3d d = polar_offset(c);
  return geometry::compose(p, Pose2{d.x(), d.y(), d.z()});
}

Control control_between(const Pose2& from, const Pose2& to) {
  const Pose2 d = geometry::between(from, to);
  const double chord = std::hypot(d.x, d.y);
  if (chord < k_min_chord_m) {
    return {0.0, 0.0};
  }
  // Reversing when the chord points backwards: the bearing is that of the negated chord.
  const bool reverse = d.x < 0.0;
  const double l = reverse ? -chord : chord;
  const double bearing = reverse ? std::atan2(-d.y, -d.x) : std::atan2(d.y, d.x);
  return {l, 2.0 * bearing / l};
}

double arc_length(const Control& c) {
  // s = l·(θ/2)/sin(θ/2) = l / sinc(θ/2); sinc(θ/2) > 0 for |θ| < 2π.
  return c.l_m / sinc(0.5 * turn_rad(c));
}

double arc_curvature(const Control& c) {
  // 2·sin(κl/2)/l = κ·sinc(κl/2), which is κ at l = 0.
  return c.kappa_1pm * sinc(0.5 * turn_rad(c));
}

Control split(const Control& c, double f) {
  // Same circle, heading change f·θ: chord l_f = 2·sin(fθ/2)/k with k = κ·sinc(θ/2), i.e.
  // l_f = f·l·sinc(fθ/2)/sinc(θ/2) and κ_f = fθ/l_f = κ·sinc(θ/2)/sinc(fθ/2) (finite at f = 0).
  const double half_theta = 0.5 * turn_rad(c);
  const double s_full = sinc(half_theta);
  const double s_part = sinc(f * half_theta);
  return {f * c.l_m * s_part / s_full, c.kappa_1pm * s_full / s_part};
}

Control control_from_curvature(double l_m, double curvature_1pm) {
  // sin(κl/2) = k·l/2  ⇒  κ = k·asin(y)/y with y = k·l/2, clamped to the half circle |y| <= 1.
  const double y = std::clamp(0.5 * curvature_1pm * l_m, -1.0, 1.0);
  if (y == 1.0 || y == -1.0) {
    return {l_m, 2.0 * std::asin(y) / l_m};
  }
  return {l_m, curvature_1pm * asinc(y)};
}

}  // namespace swarmdrive::trajectory
