// sim::Destination: SUMO's arrival rule for the ego (docs/outputs.md, "Destination").
#include "swarmdrive/sim/destination.hpp"

#include <algorithm>

namespace swarmdrive::sim {

double arrival_position_m(const std::optional<double>& arrival_pos_m, double edge_length_m) {
  if (!arrival_pos_m) return edge_length_m;
  const double pos = *arrival_pos_m < 0.0 ? edge_length_m + *arrival_pos_m : *arrival_pos_m;
  return std::clamp(pos, 0.0, edge_length_m);
}

std::optional<double> arrival_position_on(const Destination& destination, const EgoOnRoad& ego) {
  if (ego.edge_id.empty()) return std::nullopt;
  if (!destination.goal_edge.empty()) {
    if (ego.edge_id != destination.goal_edge) return std::nullopt;
    return std::min(20.0, 0.5 * ego.lane_length_m);
  }
  if (!ego.on_last_route_edge) return std::nullopt;
  return arrival_position_m(destination.arrival_pos_m, ego.lane_length_m);
}

bool has_arrived(const Destination& destination, const EgoOnRoad& ego) {
  const std::optional<double> at = arrival_position_on(destination, ego);
  if (!at) return false;
  if (!destination.goal_edge.empty()) return ego.lane_pos_m >= *at;  // the old rule, exact
  if (destination.arrival_lane && ego.lane_index != *destination.arrival_lane) return false;
  return ego.lane_pos_m >= *at - destination.tolerance_m;
}

}  // namespace swarmdrive::sim
