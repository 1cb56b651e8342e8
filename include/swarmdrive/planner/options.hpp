#pragma once
/// planner::Options: every parameter of the planner with its default (= the paper's setting where
/// the paper gives one), unit and meaning. Validated in one place: Options::validate().
#include <string>

#include "swarmdrive/planner/cost_terms.hpp"
#include "swarmdrive/planner/swarm_engine.hpp"

namespace swarmdrive::planner {

/// Shapes of the cost terms (docs/cost_terms.md gives each formula).
struct CostShape {
  double speed_scale_mps = 5.0;       ///< velocity term: ((v − v_des) / this)²
  double area_comfort_m = 0.8;        ///< driving-area term grows inside this distance to the edge
  double clearance_base_m = 1.0;      ///< obstacle term: safe distance d_safe = base + gap·v
  double clearance_time_gap_s = 0.4;  ///< (the paper: safe distance grows with speed)
  /// Following: a road user ahead in the ego's path must stay this far from the front bumper
  /// plus following_time_gap_s · v (m, s), the usual time headway of car following.
  double following_base_m = 2.0;
  double following_time_gap_s = 1.2;
  double lateral_scale_m = 1.0;          ///< lateral-bias term: ((d − bias) / this)²
  double halting_decel_mps2 = 2.0;       ///< comfortable deceleration of the halting profile
  double halting_speed_scale_mps = 2.0;  ///< halting term: (max(0, v − v_stop(s)) / this)²
  /// Comfort scales of the kinematic terms, separate from the hard limits (the ego's
  /// world::VehicleLimits, checked as constraints): acceleration (a / accel_scale)² for a >= 0,
  /// (a / decel_scale)² for a < 0, jolt (j / jerk_scale)², yaw rate (ω / yaw_rate_scale)². The
  /// defaults equal VehicleLimits' defaults, i.e. the cost of a snapshot with default limits is
  /// what it was when the limits were the scales.
  double accel_scale_mps2 = 2.0;      ///< m/s²
  double decel_scale_mps2 = 4.0;      ///< m/s² (positive)
  double jerk_scale_mps3 = 4.0;       ///< m/s³
  double yaw_rate_scale_radps = 0.8;  ///< rad/s
};

struct Options {
  // --- Trajectory (paper §Evaluation: 25 poses at Δt = 0.3 s, 7.2 s horizon) ---
  int poses = 25;     ///< poses per trajectory, the start included (controls = poses − 1)
  double dt_s = 0.3;  ///< time between poses
  /// Frozen horizon (s): the part of the new trajectory that equals the previous one
  /// (turnaround time + pipeline latency, paper §Adaptations). Rounded up to whole steps.
  double frozen_horizon_s = 0.3;

  // --- Swarm (paper: 60 particles, at most 50 iterations) ---
  int particles = 60;
  /// Weights, termination, seed (pso.max_iterations = 50). The planner draws u₁, u₂ once per
  /// particle (measured on tests/data: 2–10× more valid particles after optimisation and equal or
  /// lower cost than per-dimension draws, which break the smoothness of control sequences).
  /// Issue 13's dynamics (velocity scaling, personal-bests memory, a warm swarm at rest, the
  /// stagnation rule after recovery) are opt-in: issue13_dynamics() below.
  PsoOptions pso = [] {
    PsoOptions p;
    p.per_particle_draws = true;
    return p;
  }();
  /// Initial velocity noise (± this fraction of the bound range, per coordinate) of a warm-started
  /// swarm; a cold start uses pso.initial_velocity_fraction. 0 = a warm swarm starts at rest: its
  /// particles are the previous cycle's (mostly valid) particles, and noise makes nearly all of
  /// them infeasible at iteration 1, while a cold swarm of heuristic samples needs the
  /// exploration (bench_junction loses up to 19 % without it). Default: as the cold start.
  double warm_initial_velocity_fraction = 0.05;
  int threads = 1;  ///< evaluation threads; results do not depend on it

  // --- Warm start and sampling (paper §Adaptations) ---
  double drop_fraction = 0.3;   ///< share of still-valid previous particles dropped at random
  int min_valid_initial = 6;    ///< resample until at least this many initial particles are valid
  int max_sampling_rounds = 8;  ///< resampling rounds before giving up (→ fallback if none valid)
  /// The next cycle starts from each particle's valid personal best (true: the swarm's knowledge,
  /// paper §Adaptations) or its final position (false, the default: see issue13_dynamics()).
  bool remember_personal_bests = false;

  // --- Collision model (paper §Constraints) ---
  int ego_circles = 3;            ///< circles covering the ego footprint
  double safety_margin_m = 0.15;  ///< hard constraint: circle-to-obstacle distance >= this
  double area_margin_m = 0.0;     ///< hard constraint: circles stay this far inside the area
  double speed_tolerance = 0.02;  ///< speed limit may be exceeded by this fraction (numerics)
  /// Steering-acceleration limit (rad/s², road-wheel angle): |δ_i − 2δ_{i−1} + δ_{i−2}| / Δt² <=
  /// this on every free step, δ = atan(wheelbase · κ) (paper §Constraints: actuator limits,
  /// "steering speed and acceleration"). 0, the default, is no limit: the steering-rate limit
  /// already bounds it by 2 · max_steer_rate / Δt (4 rad/s² at 0.6 rad/s and Δt = 0.3 s).
  double max_steer_accel_radps2 = 0.0;
  /// Road users behind the ego in its own path, heading the same way, do not constrain it: they
  /// keep their distance themselves, and predicting them at constant speed would drive them
  /// through an ego that brakes (every stop would look like a rear-end collision).
  bool ignore_followers = true;

  // --- Costs (paper §Costs: weighted sum of nine terms) ---
  CostVector weights = {1.0, 0.3, 0.2, 1.0, 0.5, 0.2, 2.0, 2.0, 0.3};
  CostShape shape;

  // --- Fallback ---
  double fallback_decel_mps2 = 3.0;  ///< braking of the fallback trajectory (<= max_decel)

  /// Throws swarmdrive::InputError for the first invalid field: key() is its config key
  /// ("planner.particles", "planner.iterations" for pso.max_iterations), message() says what is
  /// wrong with the value ("must be in [2, 100000], got 0"), source() is empty.
  void validate() const;
  /// Number of controls per trajectory (poses − 1).
  int controls() const { return poses - 1; }
  /// Number of leading controls fixed by the frozen horizon.
  int frozen_controls() const;
};

/// Issue 13's swarm dynamics (opt-in; docs/benchmarks.md "Issue 13: the dynamics measured as
/// defaults"): velocity scaled per particle (no per-dimension clamp, no absorbing wall), the next
/// cycle from the personal bests, a warm swarm at rest (a cold one keeps its ±5 % noise), and the
/// stagnation rule 10 × 1e-4 once the swarm has recovered. Bench costs within 0.1 % of the
/// defaults or better and more valid particles everywhere, but not the default: with a small swarm
/// (20 × 10) the ego enters an 8 m/s zone at 9.4 m/s, not 8.6 (CliRunSpeedRestriction: the smooth
/// plan lags a per-cycle limit; today at 60 × 50 too, docs/benchmarks.md); SimGuiRun draws less.
inline Options issue13_dynamics(Options o = {}) {
  o.pso.scale_velocity = true;
  o.warm_initial_velocity_fraction = 0.0;
  o.remember_personal_bests = true;
  o.pso.stagnation_iterations = 10;
  o.pso.stagnation_tolerance = 1e-4;
  o.pso.stagnation_after_recovery = true;
  return o;
}

}  // namespace swarmdrive::planner
