#pragma once
/// Polar controls c(l, κ) and the transition f_c (paper eq. transition_function, polar_control):
///   c(l, κ) = ( l·cos(κl/2), l·sin(κl/2), κl ),   p_{t+1} = f_c(p_t, c_t) = p_t ⊕ c(l, κ).
/// The displacement has length l at angle κl/2 and the heading turns by κl: the step is exactly
/// a circular arc whose chord is l and whose heading change is θ = κl (the paper's factor 1/2:
/// the chord of an arc points along half its turning angle). Its arc length is
/// s = l·(θ/2)/sin(θ/2) and its exact curvature θ/s = 2·sin(κl/2)/l, which → κ as κl → 0.
#include <Eigen/Core>

#include "swarmdrive/geometry/pose.hpp"

namespace swarmdrive::trajectory {

using geometry::Pose2;

/// One control step: chord length l (m; negative = reversing) and control curvature κ (1/m).
struct Control {
  double l_m = 0.0;
  double kappa_1pm = 0.0;
};

/// The SE2 offset (Δx, Δy, Δθ) of a polar control, eq. polar_control.
Eigen::Vector3d polar_offset(const Control& c);

/// The transition f_c (eq. transition_function).
Pose2 apply(const Pose2& p, const Control& c);

/// Inverse of apply: the control that moves `from` to the position of `to` along a circular arc
/// (exact when `to` lies on such an arc, i.e. its yaw equals from.yaw + 2·bearing; otherwise the
/// heading change is taken from the chord's bearing, which keeps positions exact).
Control control_between(const Pose2& from, const Pose2& to);

/// Heading change θ = κl (rad) of the step.
inline double turn_rad(const Control& c) {
  return c.kappa_1pm * c.l_m;
}

/// sin(x)/x from x and an already computed sin(x) (series below |x| = 1e-4, where it is exact to
/// double precision), so a caller that has sin(θ/2) from the transition gets sinc without a
/// second libm call. sinc(x) == sinc_from_sin(x, std::sin(x)) bit for bit.
inline double sinc_from_sin(double x, double sin_x) {
  if (x < 1e-4 && x > -1e-4) {
    const double x2 = x * x;
    return 1.0 - x2 / 6.0 + x2 * x2 / 120.0;
  }
  return sin_x / x;
}

/// sin(x)/x, stable at 0.
double sinc(double x);

/// Arc length (m, signed like l) of the step: l·(θ/2)/sin(θ/2).
double arc_length(const Control& c);

/// Exact curvature (1/m) of the step's arc: 2·sin(κl/2)/l (κ when l = 0).
double arc_curvature(const Control& c);

/// The control that covers the fraction f ∈ [0, 1] of c's arc (same exact curvature, f of the arc
/// length): apply(p, split(c, f)) is the pose a fraction f along the step.
Control split(const Control& c, double f);

/// The control with chord l whose exact arc curvature is `curvature_1pm` (inverse of
/// arc_curvature at fixed l); used by samplers that think in exact curvature.
Control control_from_curvature(double l_m, double curvature_1pm);

}  // namespace swarmdrive::trajectory
