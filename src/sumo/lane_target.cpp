#include "swarmdrive/sumo/lane_target.hpp"

#include <algorithm>
#include <optional>
#include <utility>

#include "swarmdrive/sumo/network_cache.hpp"

namespace swarmdrive::sumo {
namespace {

/// Internal lanes followed from a neighbour on a junction towards the ego's edge.
constexpr int kMaxInternalHops = 4;

/// For a vehicle on a junction-internal lane that leads into one of `lanes` (the ego's edge):
/// that lane's index and the vehicle's front position on it (m; negative: short of its start).
std::optional<std::pair<int, double>> entering(const Bridge& bridge,
                                               const std::vector<std::string>& lanes,
                                               const VehicleInfo& v) {
  std::string lane = v.lane_id;
  double to_go = bridge.lane(lane).length_m - v.lane_pos_m;
  for (int hop = 0; hop < kMaxInternalHops; ++hop) {
    const std::vector<LinkInfo> links = bridge.links(lane);
    if (links.size() != 1) return std::nullopt;  // an internal lane has one successor
    const LinkInfo& l = links.front();
    if (!l.via_lane.empty()) to_go += bridge.lane(l.via_lane).length_m;
    const auto it = std::find(lanes.begin(), lanes.end(), l.to_lane);
    if (it != lanes.end()) return std::make_pair(static_cast<int>(it - lanes.begin()), -to_go);
    if (l.to_lane.empty() || !bridge.lane(l.to_lane).internal) return std::nullopt;
    to_go += bridge.lane(l.to_lane).length_m;
    lane = l.to_lane;
  }
  return std::nullopt;
}

}  // namespace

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
  in.rear_pos_m = ego.lane_pos_m - ego.length_m;
  in.desired_speed_mps = std::min(desired_speed_mps, own.max_speed_mps);

  std::vector<road::LaneVehicle> traffic;
  for (const VehicleInfo& v : neighbours) {
    if (v.is_person || v.lane_id.empty()) continue;
    const auto it = std::find(lanes.begin(), lanes.end(), v.lane_id);
    if (it == lanes.end()) {
      // Coming out of the junction behind the ego onto one of its edge's lanes: a follower
      // there (SUMO's lane view has it on that lane a moment later).
      if (v.lane_id.front() != ':') continue;
      if (const auto e = entering(bridge, lanes, v)) {
        traffic.push_back({e->first, e->second, v.length_m, v.speed_mps});
      }
      continue;
    }
    traffic.push_back(
        {static_cast<int>(it - lanes.begin()), v.lane_pos_m, v.length_m, v.speed_mps});
  }
  road::fill_traffic(in.lanes, ego.lane_pos_m, ego.length_m, traffic);

  const road::LaneDecision d = chooser_.decide(own.edge_id, in, bridge.time_s());
  return {lanes[static_cast<std::size_t>(d.target)], d.reason};
}

}  // namespace swarmdrive::sumo
