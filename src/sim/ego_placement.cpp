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

#include "swarmdrive/planner/scene.hpp"

namespace swarmdrive::sim {

namespace {
constexpr double kOppositeOverlap_m = 0.3;
}  // namespace

OppositeLanePassing::Placement OppositeLanePassing::place(const sumo::Bridge& bridge,
                                                          const sumo::WorldBuilder& world,
                                                          const world::Snapshot& snapshot,
                                                          const geometry::Vec2& centre,
                                                          double width_m) {
  Placement p;
  const sumo::WorldBuilder::Stats& st = world.last_stats();
  const bool was = in_opposite_;
  in_opposite_ = false;
  if (st.passing && !st.ego_lane.empty() && snapshot.area.reference.points.size() >= 2) {
    const std::string opposite = world.opposite_lane(st.ego_lane);
    if (!opposite.empty()) {
      const sumo::LaneInfo& own = bridge.lane(st.ego_lane);
      const planner::ReferencePath ref = geometry::Polyline(snapshot.area.reference.points);
      // Right-hand traffic: the opposite lane is to the left of the ego's own lane.
      // Mapped onto the opposite lane as soon as its footprint reaches 0.3 m into it: SUMO
      // without sublanes checks collisions per lane, so an ego still mapped onto its own lane
      // would "hit" the parked car it passes, and oncoming cars would not see it.
      in_opposite_ =
          ref.project(centre).d_m + 0.5 * width_m > 0.5 * own.width_m + kOppositeOverlap_m;
      if (in_opposite_) {
        const sumo::LaneInfo& lane = bridge.lane(opposite);
        p = {2, lane.edge_id, lane.index};
        episodes_ += was ? 0 : 1;
        return p;
      }
      if (was) {  // back: map it onto its own lane, then restore the route after the step
        p = {2, own.edge_id, own.index};
        restore_route_ = true;
        return p;
      }
    }
  }
  if (was) {
    restore_route_ = true;
  }
  return p;
}

void OppositeLanePassing::after_step(sumo::Bridge& bridge, const sumo::WorldBuilder& world,
                                     const std::string& ego) {
  if (!restore_route_ || !bridge.has_vehicle(ego)) {
    return;
  }
  const std::vector<std::string> route = world.route_ahead(ego);
  if (!route.empty()) {
    bridge.set_route(ego, route);
  }
  restore_route_ = false;
}

}  // namespace swarmdrive::sim
