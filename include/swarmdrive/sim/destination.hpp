#pragma once
/// sim::Destination: where the ego's trip ends and when it has arrived (docs/outputs.md,
/// "Destination"). Without ego.goal_edge it is the end of the ego's route as SUMO defines it: the
/// last route edge at arrivalPos (default the edge's end; negative: from the end), on
/// arrivalLane when given. SUMO-free: the co-simulation feeds it SUMO's view of the ego.
#include <optional>
#include <string>

namespace swarmdrive::sim {

/// Default tolerance of the arrival test (m): the ego's front bumper may stop this far before the
/// arrival position and still count as arrived. The planner's driving area ends at the route's
/// end, so the ego brakes to a stop just before it instead of driving through as SUMO's vehicles
/// do (measured: its front stops 0.5-2 m short of the edge's end).
inline constexpr double kArrivalTolerance_m = 3.0;

struct Destination {
  /// ego.goal_edge: the old rule, the front bumper at least 20 m into that edge (or past its
  /// middle on a short edge). Empty: the end of the ego's route (its last edge, read every step,
  /// so re-routing moves the destination).
  std::string goal_edge;
  std::optional<double> arrival_pos_m;  ///< SUMO's arrivalPos (m; < 0: from the edge's end)
  std::optional<int> arrival_lane;      ///< arrivalLane (index, 0 = rightmost)
  /// arrivalSpeed: the planner's speed ramps down to it (sumo::WorldOptions::arrival_speed_mps);
  /// not a condition of the arrival (SUMO's vehicles arrive whatever their speed).
  std::optional<double> arrival_speed_mps;
  double tolerance_m = kArrivalTolerance_m;
};

/// Where the ego arrives on an edge of `edge_length_m` (m from the edge's start, front bumper):
/// SUMO's rule — arrivalPos, counted from the end when negative, clamped to [0, length]; none
/// given: the edge's end.
double arrival_position_m(const std::optional<double>& arrival_pos_m, double edge_length_m);

/// SUMO's view of the ego that the arrival test needs.
struct EgoOnRoad {
  std::string edge_id;      ///< "" when off the network
  int lane_index = 0;       ///< 0 = rightmost
  double lane_pos_m = 0.0;  ///< front bumper along the lane (m)
  double lane_length_m = 0.0;
  /// On the last edge of its current route (SUMO's route index, so a route that passes its last
  /// edge twice counts only the last time).
  bool on_last_route_edge = false;
};

/// The arrival position (m along the lane, front bumper) when the ego is on the destination edge
/// (on arrivalLane or not); none elsewhere. With ego.goal_edge: 20 m into it, or its middle.
std::optional<double> arrival_position_on(const Destination& destination, const EgoOnRoad& ego);

/// True once the ego has reached the destination: on its edge (and arrivalLane, if given) with
/// the front bumper no more than tolerance_m before the arrival position.
bool has_arrived(const Destination& destination, const EgoOnRoad& ego);

}  // namespace swarmdrive::sim
