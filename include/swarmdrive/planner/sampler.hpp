#pragma once
/// Heuristic sampling of initial particles (paper §Adaptations): closed-loop tracking of a target
/// speed and a lateral offset from the reference line, with every internal limit (acceleration,
/// jerk, steering angle and rate, yaw rate) respected step by step — the "inverse kinematics"
/// that makes most samples valid before any external constraint is checked.
#include <span>

#include "swarmdrive/common/random.hpp"
#include "swarmdrive/planner/scene.hpp"

namespace swarmdrive::planner {

/// What one sample tracks.
struct SampleSpec {
  double target_speed_mps = 0.0;
  double target_offset_m = 0.0;   ///< lateral offset from the reference line, + = left
  double time_constant_s = 2.0;   ///< speed error → acceleration demand a = Δv / τ
  double lookahead_gain_s = 1.5;  ///< pure-pursuit look-ahead distance = max(4 m, gain · v)
  double accel_noise_mps2 = 0.0;  ///< std-dev-like amplitude of random acceleration jitter
  double steer_noise_rad = 0.0;   ///< amplitude of random steering jitter
  double stop_margin_m = 1.0;  ///< at an enforced stop line: front bumper stops this far before it
};

class Sampler {
 public:
  explicit Sampler(const Scene& scene);

  /// The nominal sample: desired speed, lateral bias, no noise.
  SampleSpec nominal() const;
  /// A random sample spec (mixture of cruise, slow-down, stop and lateral-offset samples).
  SampleSpec draw(Rng& rng) const;
  /// Writes a full control sequence (frozen controls first) for `spec` into out
  /// (size scene.controls). Does not allocate.
  void generate(const SampleSpec& spec, Rng& rng, std::span<trajectory::Control> out) const;

  /// Lateral offsets (m) at which the ego fits into the driving area a little ahead.
  double lateral_min_m() const { return lateral_min_m_; }
  double lateral_max_m() const { return lateral_max_m_; }

 private:
  const Scene& scene_;
  double lateral_min_m_ = -1.0;
  double lateral_max_m_ = 1.0;
  // State at the end of the frozen part.
  geometry::Pose2 pose0_;
  double speed0_ = 0.0;
  double accel0_ = 0.0;
  double steer0_ = 0.0;
};

/// The chord control of an arc of length `arc_m` (m) and exact curvature `curvature_1pm`.
trajectory::Control control_from_arc(double arc_m, double curvature_1pm);

}  // namespace swarmdrive::planner
