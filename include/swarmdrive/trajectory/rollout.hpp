#pragma once
/// Rollout of control sequences into poses, derived kinematics, and time resampling.
/// Time grid: pose i is at t_i = i·Δt (pose 0 = the start); control i moves pose i to pose i+1,
/// at constant speed along its arc.
#include <span>
#include <vector>

#include "swarmdrive/trajectory/control.hpp"

namespace swarmdrive::trajectory {

/// poses[0] = start, poses[i + 1] = apply(poses[i], controls[i]);
/// poses.size() == controls.size() + 1.
void rollout(const Pose2& start, std::span<const Control> controls, std::span<Pose2> poses);

/// The rollout of the PSO hot loop: the same poses without a libm call per step, also returning
/// what the evaluator needs next: headings[i] ≈ (cos θ_i, sin θ_i) of pose i (size controls + 1)
/// and half_turn_sinc[i] = sinc(κ_i·l_i/2) of control i (size controls), the factor of
/// arc_length and arc_curvature. The heading is carried as a unit vector (rotated by the step's
/// turn each step) and the half turn's sin/cos come from sincos_small. Yaws are those of
/// rollout() bit for bit; headings, positions and sinc values agree with it to a few 1e-16
/// relative per step (tested: positions within 1e-12 m of rollout over 25 steps), far below
/// every tolerance of the constraints (kLimitSlack 1e-6 relative; metres of margins).
void rollout(const Pose2& start, std::span<const Control> controls, std::span<Pose2> poses,
             std::span<geometry::Vec2> headings, std::span<double> half_turn_sinc);

/// Per-step kinematics of control i (over [t_i, t_{i+1}]), derived by finite differences.
struct StepKinematics {
  double speed_mps = 0.0;         ///< v_i = arc_length(c_i) / Δt (negative when reversing)
  double accel_mps2 = 0.0;        ///< a_i = (v_i − v_{i−1}) / Δt
  double jerk_mps3 = 0.0;         ///< j_i = (a_i − a_{i−1}) / Δt ("jolt")
  double yaw_rate_radps = 0.0;    ///< θ_i / Δt
  double curvature_1pm = 0.0;     ///< arc_curvature(c_i)
  double steer_rad = 0.0;         ///< δ_i = atan(wheelbase · curvature)
  double steer_rate_radps = 0.0;  ///< (δ_i − δ_{i−1}) / Δt
  double steer_tan = 0.0;         ///< tan δ_i = wheelbase · curvature (no libm call)
};

/// The two controls before the start (c_{−2}, c_{−1}), from the ego's past poses (the paper's
/// prefix), so that a_0, j_0 and the first steering rate are well defined.
struct Prefix {
  Control before_last;  ///< c_{−2}: pose(−2Δt) → pose(−Δt)
  Control last;         ///< c_{−1}: pose(−Δt) → start
};

/// Prefix from the three poses at −2Δt, −Δt and 0 (via control_between).
Prefix prefix_from_poses(const Pose2& at_minus_2dt, const Pose2& at_minus_dt, const Pose2& start);

/// Prefix of a vehicle that had speed v (m/s), acceleration a (m/s²) and curvature κ (1/m) at the
/// start, extrapolated backwards at constant a and κ (used when no past poses are known).
/// A step's speed is its mean speed, i.e. the speed at its midpoint: c_{−1} and c_{−2} are the
/// arcs of length (v − a·Δt/2)·Δt and (v − 3a·Δt/2)·Δt on exact curvature κ, so a continuation
/// with step speeds v + a·(i + ½)·Δt gets a_i = a and j_i = 0 from i = 0 on. Near standstill with
/// a ≠ 0 the extrapolated speeds may change sign (reversing prefix).
Prefix prefix_from_state(double speed_mps, double accel_mps2, double curvature_1pm, double dt_s);

/// Fills kin[i] for every control; kin.size() == controls.size(). wheelbase_m > 0.
void derive_kinematics(const Prefix& prefix, std::span<const Control> controls, double dt_s,
                       double wheelbase_m, std::span<StepKinematics> kin);

/// derive_kinematics for the constraint checks of the evaluator, from the half_turn_sinc values
/// of the rollout above: every field the expression of derive_kinematics (bit for bit given
/// sinc values equal to sinc(κl/2)), except steer_rad and steer_rate_radps,
/// which are left 0 (the atan per step is the costliest part; the steering rate is checked
/// through steer_tan with steer_change_exceeds instead).
void derive_limit_kinematics(const Prefix& prefix, std::span<const Control> controls,
                             std::span<const double> half_turn_sinc, double dt_s,
                             double wheelbase_m, std::span<StepKinematics> kin);

/// tan δ_{−1} = wheelbase · arc_curvature(c_{−1}) of the prefix's last step.
double prefix_steer_tan(const Prefix& prefix, double wheelbase_m);

/// |atan(tan_cur) − atan(tan_prev)| > max_change_rad, without atan: for w = 1 + t₁·t₀ > 0 the
/// difference is atan((t₁ − t₀)/w), so it exceeds the limit iff |t₁ − t₀| > tan(limit)·w; for
/// w <= 0 the difference is at least π/2. tan_limit = tan(max_change_rad), max_change_rad in
/// [0, π/2). Mathematically identical to the atan comparison; only a pair within ~1e-15 rad of
/// the limit can be decided differently by rounding.
inline bool steer_change_exceeds(double tan_prev, double tan_cur, double tan_limit) {
  const double w = 1.0 + tan_cur * tan_prev;
  const double u = tan_cur - tan_prev;
  return !(w > 0.0) || (u < 0.0 ? -u : u) > tan_limit * w;
}

/// The pose at time t (s) along the rollout from `start` (t clamped to [0, n·Δt]); exact on the
/// step's arc.
Pose2 pose_at(const Pose2& start, std::span<const Control> controls, double dt_s, double t_s);

/// Resamples a trajectory (start, controls on grid Δt) onto a new grid that begins at time
/// t0_s (0 <= t0_s) with out.size() controls of the same Δt. Beyond the old horizon the last
/// control is repeated. Returns the new start pose (the old pose at t0_s); `out` receives the
/// controls between consecutive resampled poses. Used for the warm start and the frozen horizon.
/// Positions are exact: out[k] is control_between(q_k, p_{k+1}) with q_k the new rollout's own
/// pose, so rollout(new start, out) passes through every resampled position. Yaws are exact where
/// the old trajectory is a single arc across a resampled step (t0 on the grid, constant
/// curvature); where the old curvature jumps inside it the yaw follows the chord instead.
Pose2 shift(const Pose2& start, std::span<const Control> controls, double dt_s, double t0_s,
            std::span<Control> out);

/// The motion between the poses as a vehicle drives it: positions on the step arcs, but with a
/// continuous speed and acceleration. Within step i the speed is the quartic with u_i, u_{i+1}
/// at its ends (u_i = (v_{i−1} + v_i)/2), the plan's accelerations a_i = (v_i − v_{i−1})/Δt at
/// its ends, and mean v_i, so the poses at the grid times are exactly the rollout's. (Stepping the
/// piecewise-constant speeds instead would make a follower, e.g. SUMO, see accelerations Δv / SUMO
/// step at every step boundary.)
struct MotionSample {
  Pose2 pose;
  double speed_mps = 0.0;
  double accel_mps2 = 0.0;
};
/// The sample at time t (s) after `start`, t clamped to [0, n·Δt]. v_{−1} comes from the prefix;
/// after the last step the speed is held.
MotionSample sample_motion(const Pose2& start, std::span<const Control> controls, double dt_s,
                           const Prefix& prefix, double t_s);

/// A trajectory as the planner outputs it: start pose, controls, poses and kinematics.
struct Trajectory {
  double dt_s = 0.3;
  Pose2 start;
  std::vector<Control> controls;
  std::vector<Pose2> poses;                ///< controls.size() + 1
  std::vector<StepKinematics> kinematics;  ///< controls.size()
  Prefix prefix;                           ///< the two steps before the start
};

/// Builds a full Trajectory (rollout + kinematics). Allocates: not for hot loops.
Trajectory make_trajectory(const Pose2& start, std::span<const Control> controls, double dt_s,
                           const Prefix& prefix, double wheelbase_m);

}  // namespace swarmdrive::trajectory
