#pragma once
/// world::Snapshot: everything the planner knows in one cycle, as plain data (no SUMO types).
/// Written to / read from JSON (world/snapshot_json.hpp, schema in docs/snapshot.md) so a cycle
/// can be planned again offline.
#include <optional>
#include <string>
#include <vector>

#include "swarmdrive/geometry/footprint.hpp"
#include "swarmdrive/geometry/polygon.hpp"
#include "swarmdrive/trajectory/rollout.hpp"

namespace swarmdrive::world {

using geometry::Polygon;
using geometry::Pose2;
using geometry::Vec2;

/// Internal (dynamic) limits of the ego: the planner's hard constraints (paper §Constraints).
struct VehicleLimits {
  double max_accel_mps2 = 2.0;        ///< a_i <= this
  double max_decel_mps2 = 4.0;        ///< a_i >= −this (positive number)
  double max_jerk_mps3 = 4.0;         ///< |j_i| <= this (comfort)
  double max_yaw_rate_radps = 0.8;    ///< |ω_i| <= this
  double max_steer_rad = 0.6;         ///< |δ| <= this; max curvature = tan(δ_max) / wheelbase
  double max_steer_rate_radps = 0.6;  ///< |δ̇| <= this (actuator limit)
  bool allow_reverse = false;         ///< v_i < 0 allowed
};

/// The ego as the planner sees it at the snapshot time (t = 0 of the plan).
struct EgoState {
  Pose2 pose;              ///< rear-axle pose
  double speed_mps = 0.0;  ///< along the heading
  double accel_mps2 = 0.0;
  double yaw_rate_radps = 0.0;
  /// Past rear-axle poses at −k·past_dt_s (oldest first, the last at −past_dt_s); the prefix
  /// (paper §Adaptations). Empty: the prefix is extrapolated from speed, accel and yaw rate.
  std::vector<Pose2> past_poses;
  double past_dt_s = 0.3;
  geometry::VehicleShape shape;
  VehicleLimits limits;
};

/// A road user or a static object, as a polygon in its own frame plus its predicted poses.
struct Obstacle {
  std::string id;
  Polygon shape;           ///< in the obstacle's local frame (x forward), m
  bool is_static = false;  ///< static: `predicted` holds one pose used for all times
  /// Pose at t = k·prediction_dt_s for k = 0, 1, ... (linearly interpolated in between, held
  /// after the last one). At least one pose.
  std::vector<Pose2> predicted;
  double prediction_dt_s = 0.3;
  double speed_mps = 0.0;  ///< informational (clearance scaling uses the ego speed)
  /// Whether it reacts to the ego as a follower would (keeps its distance behind it). False for
  /// road users that cannot see the ego, e.g. a SUMO car on a lane SUMO does not have the ego on,
  /// or one overtaking through the opposite lane: they are never left out as followers.
  bool reacts_to_ego = true;
};

/// The lane-level guide: a polyline (m) with the lane direction along it. Orientation cost,
/// lateral offsets and stop-line positions are measured against it.
struct ReferenceLine {
  std::vector<Vec2> points;  ///< at least 2 distinct points, in driving direction
};

/// Where the ego may drive: the even-odd union of `rings` (outer boundaries and holes), e.g. the
/// lane polygons of the route ahead merged into one outline.
struct DrivingArea {
  std::vector<Polygon> rings;
  ReferenceLine reference;
};

/// A stop line across the reference line at arc length s_m (m from the reference line's start).
struct StopLine {
  double s_m = 0.0;
  std::string reason;  ///< "red", "stop_sign", "yield", ... (informational)
};

/// Maneuver decisions for this cycle (the paper's driving mode).
struct DrivingMode {
  double desired_speed_mps = 13.9;
  double speed_limit_mps = 13.9;
  std::optional<StopLine> stop_line;  ///< active stop line (halting term + hard constraint)
  double lateral_bias_m = 0.0;        ///< wanted offset from the reference line, + = left
};

struct Snapshot {
  double time_s = 0.0;  ///< simulation time of t = 0 of the plan
  EgoState ego;
  std::vector<Obstacle> obstacles;
  DrivingArea area;
  DrivingMode mode;
};

/// Checks a snapshot for what the planner cannot work with (non-finite numbers, polygons with
/// < 3 vertices or self-intersections, empty predictions, a reference line with < 2 points,
/// non-positive vehicle dimensions or limits). Returns an empty string if fine, else a one-line
/// message naming the field (e.g. "obstacles[3].shape: polygon self-intersects").
std::string validate(const Snapshot& snapshot);

/// The obstacle's pose at time t (s): interpolated between predictions, held after the last.
Pose2 predicted_pose(const Obstacle& obstacle, double t_s);

}  // namespace swarmdrive::world
