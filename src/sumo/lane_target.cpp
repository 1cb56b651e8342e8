#include "swarmdrive/sumo/lane_target.hpp"

#include <algorithm>

#include "swarmdrive/sumo/network_cache.hpp"

namespace swarmdrive::sumo {

LaneTarget::Result LaneTarget::target(const Bridge& bridge, const VehicleInfo& ego,
                                      const std::string& vclass,
                                      const std::vector<VehicleInfo>& neighbours,
                                      double desired_speed_mps) {
  Result stay{ego.lane_id, road::LaneReason::kStay};
  if (ego.lane_id.empty() || !chooser_.options().enabled) return stay;
  const LaneInfo& own = bridge.lane(ego.lane_id);
  if (own.internal) return stay;
  const std::vector<std::string> lanes = bridge.edge_lanes(own.edge_id);
  const std::vector<BestLane> best = bridge.best_lanes(ego.id);

  road::LaneChoiceInput in;
  in.lanes.resize(lanes.size());
  in.current = -1;
  int covered = 0;
  for (std::size_t i = 0; i < lanes.size(); ++i) {
    road::LaneOption& o = in.lanes[i];
    o.allowed = allows(bridge.lane(lanes[i]), vclass);
    o.route_m = 0.0;  // not among SUMO's best lanes: no way on along the route
    for (const BestLane& b : best) {
      if (b.lane_id != lanes[i]) continue;
      o.route_m = b.length_m - ego.lane_pos_m;
      ++covered;
    }
    if (lanes[i] == ego.lane_id) in.current = static_cast<int>(i);
  }
  // Best lanes of another edge (SUMO updates them as the vehicle moves): no decision this cycle.
  if (in.current < 0 || covered == 0) return stay;
  in.speed_mps = ego.speed_mps;
  in.desired_speed_mps = std::min(desired_speed_mps, own.max_speed_mps);

  std::vector<road::LaneVehicle> traffic;
  for (const VehicleInfo& v : neighbours) {
    if (v.is_person || v.lane_id.empty()) continue;
    const auto it = std::find(lanes.begin(), lanes.end(), v.lane_id);
    if (it == lanes.end()) continue;
    traffic.push_back(
        {static_cast<int>(it - lanes.begin()), v.lane_pos_m, v.length_m, v.speed_mps});
  }
  road::fill_traffic(in.lanes, ego.lane_pos_m, ego.length_m, traffic);

  const road::LaneDecision d = chooser_.decide(own.edge_id, in, bridge.time_s());
  return {lanes[static_cast<std::size_t>(d.target)], d.reason};
}

}  // namespace swarmdrive::sumo
