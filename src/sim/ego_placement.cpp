#include "swarmdrive/sim/ego_placement.hpp"

#include <algorithm>

namespace swarmdrive::sim {

bool NeighbourLaneVisibility::update(sumo::Bridge& bridge, const sumo::VehicleInfo& ego,
                                     double width_m) {
  if (!sublanes_ || ego.lane_id.empty()) {
    side_ = 0;
    return false;
  }
  const sumo::LaneInfo& lane = bridge.lane(ego.lane_id);
  if (lane.internal) {
    side_ = 0;  // junction lanes have no neighbours to re-insert onto
    return false;
  }
  const double half_lane = 0.5 * lane.width_m;
  int side = 0;
  if (ego.lateral_offset_m + 0.5 * width_m > half_lane) {
    side = 1;
  } else if (ego.lateral_offset_m - 0.5 * width_m < -half_lane) {
    side = -1;
  }
  const bool started = side != 0 && (side != side_ || ego.lane_id != lane_);
  side_ = side;
  lane_ = ego.lane_id;
  if (!started) {
    return false;
  }
  const std::vector<std::string> lanes = bridge.edge_lanes(lane.edge_id);
  const int target = lane.index + side;
  if (target < 0 || target >= static_cast<int>(lanes.size())) {
    return false;  // no same-direction neighbour on that side
  }
  const sumo::LaneInfo& neighbour = bridge.lane(lanes[static_cast<std::size_t>(target)]);
  bridge.move_ego_to_lane(ego.id, neighbour.id,
                          std::clamp(ego.lane_pos_m, 0.0, std::max(0.0, neighbour.length_m - 0.1)));
  ++reinsertions_;
  return true;
}

}  // namespace swarmdrive::sim
