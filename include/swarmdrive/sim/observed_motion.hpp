#pragma once
/// sim::ObservedMotion: the ego as SUMO drives it (`swarmdrive run --driver sumo`, the baseline).
/// It reads SUMO's pose and speed after every step and derives what cycles.csv records for the
/// planner-driven ego: rear-axle pose, acceleration, jerk and yaw rate as finite differences over
/// the planner's Δt (the quantities the planner limits), and the history the world builder needs.
#include <deque>

#include "swarmdrive/sumo/types.hpp"
#include "swarmdrive/sumo/world_builder.hpp"

namespace swarmdrive::sim {

class ObservedMotion {
 public:
  /// Starts from the ego as SUMO placed it at `time_s`; `dt_s` is the planner's pose spacing (the
  /// finite-difference span, s), `step_s` the SUMO step (s). Before the first observation the ego
  /// is assumed to have driven straight at its current speed (acceleration, jerk, yaw rate 0), as
  /// EgoMotion assumes for the planner.
  ObservedMotion(const sumo::VehicleInfo& first, double dt_s, double step_s, double time_s);

  /// What one SUMO step did to the ego.
  struct Step {
    double speed_mps = 0.0;       ///< SUMO's speed at the new step
    double accel_mps2 = 0.0;      ///< (v(t) − v(t − Δt)) / Δt
    double jerk_mps3 = 0.0;       ///< (a(t) − a(t − Δt)) / Δt
    double yaw_rate_radps = 0.0;  ///< wrap(ψ(t) − ψ(t − Δt)) / Δt
    double distance_m = 0.0;      ///< driven during the step: SUMO's speed × step (its odometer)
  };
  /// Takes in the ego as SUMO reports it after a step, at simulation time `time_s`.
  Step observe(const sumo::VehicleInfo& ego, double time_s);

  /// The state the world builder needs now (as EgoMotion::track()).
  sumo::EgoTrack track() const;

  const geometry::Pose2& pose() const { return pose_; }  ///< rear axle
  world::Polygon footprint() const;
  const geometry::VehicleShape& shape() const { return shape_; }

 private:
  struct Sample {
    geometry::Pose2 pose;  ///< rear axle
    double speed_mps = 0.0;
    double accel_mps2 = 0.0;
  };
  std::string id_;
  geometry::VehicleShape shape_;
  double step_s_;
  std::size_t span_;  ///< SUMO steps per Δt (≥ 1)
  double time_s_;
  Sample now_;
  double yaw_rate_radps_ = 0.0;
  geometry::Pose2 pose_;
  /// Samples at past SUMO steps (newest last), span_ of them: history_.front() is Δt back.
  std::deque<Sample> history_;
};

}  // namespace swarmdrive::sim
