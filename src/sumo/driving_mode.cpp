#include "swarmdrive/sumo/driving_mode.hpp"

#include <algorithm>
#include <limits>
#include <utility>
#include <vector>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/sumo/lane_ids.hpp"

namespace swarmdrive::sumo {

double desired_speed(const std::optional<double>& wish_mps,
                     const std::optional<SpeedProfile>& vehicle, double lane_limit_mps) {
  if (wish_mps) return std::min(*wish_mps, lane_limit_mps);
  return vehicle_limit(wish_mps, vehicle, lane_limit_mps);
}

double vehicle_limit(const std::optional<double>& wish_mps,
                     const std::optional<SpeedProfile>& vehicle, double lane_limit_mps) {
  if (wish_mps || !vehicle) return lane_limit_mps;
  return std::min(vehicle->max_speed_mps, lane_limit_mps * vehicle->speed_factor);
}

double arrival_position_on_lane(const std::optional<double>& arrival_pos_m, double length_m) {
  if (!arrival_pos_m) return length_m;
  const double pos = *arrival_pos_m < 0.0 ? length_m + *arrival_pos_m : *arrival_pos_m;
  return std::clamp(pos, 0.0, length_m);
}

std::optional<double> DrivingModeBuilder::arrival_limit(const ModeRequest& r,
                                                        double comfort_decel_mps2) const {
  if (!options_.arrival_speed_mps || r.last_route_edge < 0) return std::nullopt;
  for (int k = r.chain.current; k < static_cast<int>(r.chain.pieces.size()); ++k) {
    const ChainPiece& p = r.chain.pieces[static_cast<std::size_t>(k)];
    if (p.internal || p.edge_index != r.last_route_edge) continue;
    const double window_s = p.s0 + arrival_position_on_lane(options_.arrival_pos_m, p.length) -
                            options_.arrival_window_m - options_.arrival_lead_m;
    const double v = std::max(*options_.arrival_speed_mps, options_.arrival_creep_mps);
    return road::speed_limit_ahead(std::numeric_limits<double>::infinity(),
                                   {road::LimitAhead{window_s - r.s_front, v}}, comfort_decel_mps2);
  }
  return std::nullopt;
}

std::vector<road::LinkAhead> DrivingModeBuilder::links_ahead(const ModeRequest& r) {
  std::vector<road::LinkAhead> out;
  const Chain& chain = r.chain;
  for (int k = chain.current; k < static_cast<int>(chain.pieces.size()); ++k) {
    const ChainPiece& p = chain.pieces[static_cast<std::size_t>(k)];
    if (p.s0 > r.ref_hi) break;
    const double end_s = p.s0 + p.length;
    if (!p.out || end_s > r.ref_hi) continue;
    road::LinkAhead l;
    l.key = p.lane;
    l.via_lane = p.out->via_lane;
    l.junction = junction_of_internal_lane(!p.out->via_lane.empty() ? p.out->via_lane : p.lane);
    l.state = p.out->state;
    for (const LinkInfo& fresh : net_.bridge().links(p.lane)) {  // the signal state of this step
      if (fresh.to_lane == p.out->to_lane && fresh.via_lane == p.out->via_lane)
        l.state = fresh.state;
    }
    l.stop_s_m = end_s - r.ref_lo - options_.stop_line_margin_m;
    out.push_back(std::move(l));
  }
  return out;
}

world::DrivingMode DrivingModeBuilder::build(const ModeRequest& r) {
  world::DrivingMode mode;
  const std::optional<double>& wish = options_.desired_speed_mps;
  const double current_limit_mps = net_.speed_limit(r.lane, r.vclass);
  mode.desired_speed_mps = desired_speed(wish, profile_, current_limit_mps);

  std::vector<road::LimitAhead> limits;
  for (int k = r.chain.current + 1; k < static_cast<int>(r.chain.pieces.size()); ++k) {
    const ChainPiece& p = r.chain.pieces[static_cast<std::size_t>(k)];
    if (p.s0 > r.ref_hi) break;
    limits.push_back(
        {p.s0 - r.s_front, vehicle_limit(wish, profile_, net_.speed_limit(p.lane, r.vclass))});
  }
  const double comfort_decel = options_.comfort_decel_fraction * r.max_decel_mps2;
  mode.speed_limit_mps = road::speed_limit_ahead(vehicle_limit(wish, profile_, current_limit_mps),
                                                 limits, comfort_decel);
  if (const std::optional<double> arrival =
          arrival_limit(r, options_.arrival_decel_fraction * r.max_decel_mps2)) {
    mode.speed_limit_mps = std::min(mode.speed_limit_mps, *arrival);
    mode.desired_speed_mps = std::min(mode.desired_speed_mps, *arrival);
  }

  Bridge& bridge = net_.bridge();
  const road::ManeuverEgo me{r.time_s,         r.s_front - r.ref_lo, r.speed_mps,
                             r.max_decel_mps2, r.accel_mps2,         r.max_jerk_mps3};
  const road::FoeCheck foe = [&](const road::LinkAhead& link) {
    if (link.via_lane.empty()) return false;
    for (const auto& [id, dist] :
         bridge.foes_approaching(link.via_lane, options_.stop_gap_s * options_.foe_speed_max_mps)) {
      if (id == r.ego_id) continue;
      double v = 0.0;
      const auto it = r.neighbour_speed.find(id);
      if (it != r.neighbour_speed.end()) {
        v = it->second;
      } else {
        try {
          v = bridge.vehicle(id).speed_mps;
        } catch (const Error&) {
          continue;
        }
      }
      if (v < options_.static_speed_mps) continue;  // standing foes are obstacles, not approaching
      if (dist / v < options_.stop_gap_s) return true;
    }
    return false;
  };
  mode.stop_line = maneuver_.stop_line(links_ahead(r), me, foe);
  mode.lateral_bias_m = 0.0;
  return mode;
}

}  // namespace swarmdrive::sumo
