#pragma once
/// sim::EgoMotion: the ego as the co-simulation moves it. It follows each plan exactly (pose at
/// the next SUMO step, interpolated along the plan's arcs), keeps the history the planner's prefix
/// needs, and converts between the planner's rear-axle pose and SUMO's front-bumper position.
#include <deque>

#include "swarmdrive/planner/plan.hpp"
#include "swarmdrive/sumo/types.hpp"
#include "swarmdrive/sumo/world_builder.hpp"

namespace swarmdrive::sim {

/// The ego's outline from its SUMO length and width: wheelbase 0.6·L and rear overhang 0.22·L
/// (a 4.5 m car: 2.7 m and 0.99 m), as SUMO has no such parameters.
geometry::VehicleShape shape_from_sumo(double length_m, double width_m);

/// Footprint polygon of a SUMO road user (its position is the front-bumper centre).
world::Polygon footprint_of(const sumo::VehicleInfo& v);

class EgoMotion {
 public:
  /// Starts from the ego as SUMO placed it; `dt_s` is the planner's pose spacing (prefix),
  /// `step_s` the SUMO step. Before takeover the ego is assumed to have driven straight at its
  /// current speed (that is what the first prefix says).
  EgoMotion(const sumo::VehicleInfo& first, double dt_s, double step_s, double time_s);

  /// The state the world builder and the planner need now.
  sumo::EgoTrack track() const;

  /// One SUMO step along `plan`, ending at simulation time `t_next_s`.
  struct Step {
    geometry::Pose2 front;  ///< SUMO position for moveToXY
    double speed_mps = 0.0;
    double accel_mps2 = 0.0;
    double jerk_mps3 = 0.0;
    double yaw_rate_radps = 0.0;
    double distance_m = 0.0;  ///< driven during the step
  };
  Step advance(const planner::Plan& plan, double t_next_s);

  const geometry::Pose2& pose() const { return pose_; }
  world::Polygon footprint() const;
  const geometry::VehicleShape& shape() const { return shape_; }
  geometry::Pose2 front() const;

 private:
  std::string id_;
  geometry::VehicleShape shape_;
  double dt_s_;
  double step_s_;
  double time_s_;
  geometry::Pose2 pose_;
  double speed_mps_ = 0.0;
  double accel_mps2_ = 0.0;
  double yaw_rate_radps_ = 0.0;
  /// Rear-axle poses at past SUMO steps (newest last), enough for two planner Δt.
  std::deque<geometry::Pose2> history_;
};

}  // namespace swarmdrive::sim
