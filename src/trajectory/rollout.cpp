/// Rollout (eq. transition_function applied step by step), finite-difference kinematics with the
/// paper's prefix, and resampling in time. Nothing here allocates except make_trajectory.
#include "swarmdrive/trajectory/rollout.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>

#include "swarmdrive/common/fast_math.hpp"

namespace swarmdrive::trajectory {
namespace {

/// Times within this many steps of a grid point are snapped onto it, so that t = k·Δt computed
/// in floating point lands exactly on pose k (1e-9 steps ≈ 0.3 ns at Δt = 0.3 s).
constexpr double k_grid_snap_steps = 1e-9;

/// Step index and fraction f ∈ [0, 1) of a time x ≥ 0 given in steps.
struct GridTime {
  std::size_t index = 0;
  double fraction = 0.0;
};

GridTime grid_time(double x_steps) {
  const double nearest = std::nearbyint(x_steps);
  if (std::abs(x_steps - nearest) < k_grid_snap_steps) {
    return {static_cast<std::size_t>(std::max(nearest, 0.0)), 0.0};
  }
  const double whole = std::floor(x_steps);
  return {static_cast<std::size_t>(std::max(whole, 0.0)), x_steps - whole};
}

/// Walks a rollout forwards in time without storing it. Beyond the last control the last control
/// is repeated (the extension used by shift). Query times must not decrease.
class RolloutCursor {
 public:
  RolloutCursor(const Pose2& start, std::span<const Control> controls)
      : controls_(controls), pose_(start) {}

  /// The control of step i (the last one beyond the horizon). controls must not be empty.
  const Control& control(std::size_t i) const {
    return controls_[std::min(i, controls_.size() - 1)];
  }

  /// The pose x_steps·Δt after the start, exact on the step's arc.
  Pose2 at(double x_steps) {
    const GridTime g = grid_time(x_steps);
    assert(g.index >= index_);
    while (index_ < g.index) {
      pose_ = apply(pose_, control(index_));
      ++index_;
    }
    return g.fraction == 0.0 ? pose_ : apply(pose_, split(control(index_), g.fraction));
  }

 private:
  std::span<const Control> controls_;
  std::size_t index_ = 0;  ///< pose_ is the pose at index_·Δt
  Pose2 pose_;
};

/// Two doubles in one SSE2 register (GCC/Clang vector extension): element-wise + and *.
using Pair = double __attribute__((vector_size(16)));

/// sincos_small(x) bit for bit, with its sin and cos polynomials evaluated side by side in the two
/// lanes of one vector: each lane does exactly sincos_small's operations in its order (a − b is
/// a + (−b) in IEEE arithmetic), so the values are identical (tested) in about half the
/// instructions. cos has one term more: its first Horner step runs alone.
inline SinCos sincos_small_paired(double x) {
  if (!(x <= kSinCosSmallRange && x >= -kSinCosSmallRange)) {
    return sincos_small(x);  // libm beyond the polynomial range (and NaN)
  }
  const double x2 = x * x;
  const double c1 = 1.0 / 20922789888000.0 * x2 - 1.0 / 87178291200.0;  // 1/16!·x² − 1/14!
  const Pair xx = {x2, x2};
  Pair v = {-1.0 / 1307674368000.0, c1};                     // {−1/15!, …}
  v = v * xx + Pair{1.0 / 6227020800.0, 1.0 / 479001600.0};  // {1/13!, 1/12!}
  v = v * xx + Pair{-1.0 / 39916800.0, -1.0 / 3628800.0};    // {−1/11!, −1/10!}
  v = v * xx + Pair{1.0 / 362880.0, 1.0 / 40320.0};          // {1/9!, 1/8!}
  v = v * xx + Pair{-1.0 / 5040.0, -1.0 / 720.0};            // {−1/7!, −1/6!}
  v = v * xx + Pair{1.0 / 120.0, 1.0 / 24.0};                // {1/5!, 1/4!}
  v = v * xx + Pair{-1.0 / 6.0, -0.5};                       // {−1/3!, −1/2!}
  const double tail = x2 * v[0];                             // sinc − 1
  return {x + x * tail, 1.0 + x2 * v[1], 1.0 + tail};
}

/// The prefix control of a step with arc length s (m) on exact curvature κ (1/m): chord
/// l = 2·sin(κs/2)/κ = s·sinc(κs/2), control curvature θ/l = κ/sinc(κs/2).
Control control_from_arc(double arc_m, double curvature_1pm) {
  const double half_theta = 0.5 * curvature_1pm * arc_m;
  const double sinc = std::abs(half_theta) < 1e-4
                          ? 1.0 - half_theta * half_theta / 6.0 + std::pow(half_theta, 4) / 120.0
                          : std::sin(half_theta) / half_theta;
  return {arc_m * sinc, curvature_1pm / sinc};
}

}  // namespace

void rollout(const Pose2& start, std::span<const Control> controls, std::span<Pose2> poses) {
  assert(poses.size() == controls.size() + 1);
  if (poses.empty()) {
    return;
  }
  poses[0] = start;
  const std::size_t n = std::min(controls.size(), poses.size() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    poses[i + 1] = apply(poses[i], controls[i]);
  }
}

void rollout(const Pose2& start, std::span<const Control> controls, std::span<Pose2> poses,
             std::span<geometry::Vec2> headings, std::span<double> half_turn_sinc) {
  assert(poses.size() == controls.size() + 1);
  assert(headings.size() == poses.size() && half_turn_sinc.size() == controls.size());
  if (poses.empty()) {
    return;
  }
  // apply() = compose(p, polar_offset(c)) with the heading carried as a unit vector h_i: the
  // chord points along h_i·q and h_{i+1} = h_i·q² (complex products), q = (cos θ/2, sin θ/2).
  poses[0] = start;
  headings[0] = start.heading();
  const std::size_t n = std::min(controls.size(), poses.size() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    const Pose2& p = poses[i];
    const double c = headings[i].x();
    const double s = headings[i].y();
    const double theta = turn_rad(controls[i]);
    const double half = 0.5 * theta;
    const SinCos q = sincos_small_paired(half);
    const double dx = controls[i].l_m * q.cos;
    const double dy = controls[i].l_m * q.sin;
    poses[i + 1] = {p.x + c * dx - s * dy, p.y + s * dx + c * dy,
                    geometry::wrap_angle(p.yaw_rad + theta)};
    // cos θ = 1 − 2·sin²(θ/2) and sin θ = 2·sin(θ/2)·cos(θ/2), accurate for small θ.
    const double cos_t = 1.0 - 2.0 * q.sin * q.sin;
    const double sin_t = 2.0 * q.sin * q.cos;
    // (c·cos − s·sin, s·cos + c·sin) as one vector expression: the same roundings per lane (−s is
    // exact). Written in scalars, GCC 12's SLP vectoriser turns it into a fused vfmaddsub under
    // -march with FMA even with -ffp-contract=off, which changes the last bit.
    const Pair h = Pair{c, s} * Pair{cos_t, cos_t} + Pair{-s, c} * Pair{sin_t, sin_t};
    headings[i + 1] = geometry::Vec2(h[0], h[1]);
    half_turn_sinc[i] = q.sinc;
  }
}

Prefix prefix_from_poses(const Pose2& at_minus_2dt, const Pose2& at_minus_dt, const Pose2& start) {
  return {control_between(at_minus_2dt, at_minus_dt), control_between(at_minus_dt, start)};
}

/// Step i's speed is its mean speed, i.e. the speed at its midpoint (i + ½)·Δt. At constant
/// acceleration a the two steps before the start therefore have the mean speeds v − a·Δt/2 and
/// v − 3a·Δt/2 (arc lengths ·Δt) on the exact curvature κ; a continuation whose step i has mean
/// speed v + a·(i + ½)·Δt then gets a_i = a and j_i = 0 from derive_kinematics, including i = 0.
/// The extrapolation is literal: near standstill with a ≠ 0 the prefix speeds may change sign.
Prefix prefix_from_state(double speed_mps, double accel_mps2, double curvature_1pm, double dt_s) {
  const double v_last = speed_mps - 0.5 * accel_mps2 * dt_s;
  const double v_before_last = speed_mps - 1.5 * accel_mps2 * dt_s;
  return {control_from_arc(v_before_last * dt_s, curvature_1pm),
          control_from_arc(v_last * dt_s, curvature_1pm)};
}

void derive_kinematics(const Prefix& prefix, std::span<const Control> controls, double dt_s,
                       double wheelbase_m, std::span<StepKinematics> kin) {
  assert(kin.size() == controls.size());
  assert(dt_s > 0.0 && wheelbase_m > 0.0);
  const double inv_dt = 1.0 / dt_s;
  // State of step i − 1, seeded from the prefix (c_{−1}, and c_{−2} for a_{−1}).
  double v_prev = arc_length(prefix.last) * inv_dt;
  double a_prev = (v_prev - arc_length(prefix.before_last) * inv_dt) * inv_dt;
  double steer_prev = std::atan(wheelbase_m * arc_curvature(prefix.last));
  const std::size_t n = std::min(controls.size(), kin.size());
  for (std::size_t i = 0; i < n; ++i) {
    const Control& c = controls[i];
    StepKinematics& k = kin[i];
    k.speed_mps = arc_length(c) * inv_dt;
    k.accel_mps2 = (k.speed_mps - v_prev) * inv_dt;
    k.jerk_mps3 = (k.accel_mps2 - a_prev) * inv_dt;
    k.yaw_rate_radps = turn_rad(c) * inv_dt;
    k.curvature_1pm = arc_curvature(c);
    k.steer_tan = wheelbase_m * k.curvature_1pm;
    k.steer_rad = std::atan(k.steer_tan);
    k.steer_rate_radps = (k.steer_rad - steer_prev) * inv_dt;
    v_prev = k.speed_mps;
    a_prev = k.accel_mps2;
    steer_prev = k.steer_rad;
  }
}

double prefix_steer_tan(const Prefix& prefix, double wheelbase_m) {
  return wheelbase_m * arc_curvature(prefix.last);
}

void derive_limit_kinematics(const Prefix& prefix, std::span<const Control> controls,
                             std::span<const double> half_turn_sinc, double dt_s,
                             double wheelbase_m, std::span<StepKinematics> kin) {
  assert(kin.size() == controls.size() && half_turn_sinc.size() == controls.size());
  assert(dt_s > 0.0 && wheelbase_m > 0.0);
  // The expressions of derive_kinematics, with arc_length(c) = l / sinc and
  // arc_curvature(c) = κ · sinc.
  const double inv_dt = 1.0 / dt_s;
  double v_prev = arc_length(prefix.last) * inv_dt;
  double a_prev = (v_prev - arc_length(prefix.before_last) * inv_dt) * inv_dt;
  const std::size_t n = std::min(controls.size(), kin.size());
  for (std::size_t i = 0; i < n; ++i) {
    const Control& c = controls[i];
    StepKinematics& k = kin[i];
    k.speed_mps = c.l_m / half_turn_sinc[i] * inv_dt;
    k.accel_mps2 = (k.speed_mps - v_prev) * inv_dt;
    k.jerk_mps3 = (k.accel_mps2 - a_prev) * inv_dt;
    k.yaw_rate_radps = turn_rad(c) * inv_dt;
    k.curvature_1pm = c.kappa_1pm * half_turn_sinc[i];
    k.steer_tan = wheelbase_m * k.curvature_1pm;
    k.steer_rad = 0.0;
    k.steer_rate_radps = 0.0;
    v_prev = k.speed_mps;
    a_prev = k.accel_mps2;
  }
}

Pose2 pose_at(const Pose2& start, std::span<const Control> controls, double dt_s, double t_s) {
  if (controls.empty() || !(dt_s > 0.0)) {
    return start;
  }
  const double n = static_cast<double>(controls.size());
  RolloutCursor cursor(start, controls);
  return cursor.at(std::clamp(t_s / dt_s, 0.0, n));
}

MotionSample sample_motion(const Pose2& start, std::span<const Control> controls, double dt_s,
                           const Prefix& prefix, double t_s) {
  MotionSample out;
  out.pose = start;
  if (controls.empty() || !(dt_s > 0.0)) {
    return out;
  }
  const auto n = controls.size();
  const double x_all = std::clamp(t_s / dt_s, 0.0, static_cast<double>(n));
  auto i = static_cast<std::size_t>(std::floor(x_all));
  i = std::min(i, n - 1);
  const double x = x_all - static_cast<double>(i);
  auto speed = [&](std::ptrdiff_t k) {  // v_k, prefix before 0, held after the last step
    if (k < 0) {
      return arc_length(prefix.last) / dt_s;
    }
    return arc_length(controls[std::min(static_cast<std::size_t>(k), n - 1)]) / dt_s;
  };
  // Step i on x ∈ [0, 1]: V(x) = u0 + g0·x + c2·x² + c3·x³ + c4·x⁴ with V(0) = u0, V(1) = u1,
  // V'(0) = g0, V'(1) = g1 (speed and acceleration continuous across steps) and mean v (the
  // step's distance). u_i = (v_{i−1} + v_i)/2 and g_i = v_i − v_{i−1} (the plan's a_i · Δt) at
  // the boundaries; held after the last step.
  const auto k = static_cast<std::ptrdiff_t>(i);
  const double v = speed(k);
  const double u0 = 0.5 * (speed(k - 1) + v);
  const double g0 = v - speed(k - 1);
  const bool last = i + 1 >= n;
  const double u1 = last ? v : 0.5 * (v + speed(k + 1));
  const double g1 = last ? 0.0 : speed(k + 1) - v;
  const double ca = u1 - u0 - g0;
  const double cb = g1 - g0;
  const double cc = v - u0 - 0.5 * g0;
  const double c2 = -12.0 * ca + 1.5 * cb + 30.0 * cc;
  const double c3 = 28.0 * ca - 4.0 * cb - 60.0 * cc;
  const double c4 = -15.0 * ca + 2.5 * cb + 30.0 * cc;
  const double x2 = x * x;
  const double x3 = x2 * x;
  // Distance along the step at fraction x, relative to the whole step (v·Δt).
  const double covered =
      u0 * x + 0.5 * g0 * x2 + c2 * x3 / 3.0 + 0.25 * c3 * x2 * x2 + 0.2 * c4 * x3 * x2;
  const double fraction = std::abs(v) > 1e-12 ? covered / v : x;
  Pose2 p = start;
  for (std::size_t j = 0; j < i; ++j) {
    p = apply(p, controls[j]);
  }
  out.pose = apply(p, split(controls[i], std::clamp(fraction, 0.0, 1.0)));
  out.speed_mps = u0 + g0 * x + c2 * x2 + c3 * x3 + c4 * x2 * x2;
  out.accel_mps2 = (g0 + 2.0 * c2 * x + 3.0 * c3 * x2 + 4.0 * c4 * x3) / dt_s;
  return out;
}

/// The resampled poses p_k are the old poses at t0 + k·Δt (on the old arcs, extended with the
/// last control). out[k] is the arc from the new trajectory's own pose q_k (q_0 = p_0,
/// q_{k+1} = apply(q_k, out[k])) to p_{k+1}, so rollout(shift(...), out) hits every p_k's
/// position exactly. Its yaws equal p_k's where the old trajectory is one arc across the
/// interval (t0 on the grid, constant-curvature stretches); elsewhere they follow the chords. Steps
/// that lie wholly beyond the old horizon are the last control itself.
Pose2 shift(const Pose2& start, std::span<const Control> controls, double dt_s, double t0_s,
            std::span<Control> out) {
  if (controls.empty() || !(dt_s > 0.0)) {
    std::fill(out.begin(), out.end(), Control{});
    return start;
  }
  const double n = static_cast<double>(controls.size());
  const double x0 = std::max(t0_s, 0.0) / dt_s;
  RolloutCursor cursor(start, controls);
  const Pose2 new_start = cursor.at(x0);
  Pose2 q = new_start;
  for (std::size_t k = 0; k < out.size(); ++k) {
    const double x_k = x0 + static_cast<double>(k);
    if (x_k >= n - k_grid_snap_steps) {
      out[k] = controls.back();
    } else {
      out[k] = control_between(q, cursor.at(x_k + 1.0));
    }
    q = apply(q, out[k]);
  }
  return new_start;
}

Trajectory make_trajectory(const Pose2& start, std::span<const Control> controls, double dt_s,
                           const Prefix& prefix, double wheelbase_m) {
  Trajectory t;
  t.dt_s = dt_s;
  t.start = start;
  t.prefix = prefix;
  t.controls.assign(controls.begin(), controls.end());
  t.poses.resize(controls.size() + 1);
  t.kinematics.resize(controls.size());
  rollout(start, t.controls, t.poses);
  derive_kinematics(prefix, t.controls, dt_s, wheelbase_m, t.kinematics);
  return t;
}

}  // namespace swarmdrive::trajectory
