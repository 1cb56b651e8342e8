#include "swarmdrive/sumo/world_builder.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <unordered_map>
#include <utility>

#include "swarmdrive/road/lane_geometry.hpp"
#include "swarmdrive/sumo/driving_area.hpp"
#include "swarmdrive/sumo/driving_mode.hpp"
#include "swarmdrive/sumo/network_cache.hpp"
#include "swarmdrive/sumo/obstacle_prediction.hpp"
#include "swarmdrive/sumo/route_tracker.hpp"

namespace swarmdrive::sumo {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/// The ego's state in the snapshot, as the co-simulation tracks it.
world::EgoState ego_state(const EgoTrack& track) {
  world::EgoState e;
  e.pose = track.rear_axle;
  e.speed_mps = track.speed_mps;
  e.accel_mps2 = track.accel_mps2;
  e.yaw_rate_radps = track.yaw_rate_radps;
  e.past_poses = track.past_poses;
  e.past_dt_s = track.past_dt_s;
  e.shape = track.shape;
  e.limits = track.limits;
  return e;
}

}  // namespace

struct WorldBuilder::Impl {
  Impl(Bridge& b, const WorldOptions& o)
      : bridge(b),
        options((require_valid(o), o)),
        net(b, options),
        tracker(net, options),
        predictor(net, options),
        area(net, options),
        mode(net, options) {}

  /// The ego on the reference chain: where it is, how far the area and reference line reach.
  struct Placement {
    Chain chain;
    Vec2 rear;              ///< rear-axle position
    Vec2 front;             ///< front-bumper position
    double ahead_m = 0.0;   ///< the area's reach ahead of the rear axle (m)
    double behind_m = 0.0;  ///< ... and behind it
    double s_rear = 0.0;    ///< rear axle on the chain (m)
    double s_front = 0.0;   ///< front bumper on the chain (m)
    double q_lo = 0.0;      ///< the area's reach on the chain, quantised outwards (m)
    double q_hi = 0.0;
  };

  Bridge& bridge;
  const WorldOptions options;  ///< validated; the parts below keep references to it
  NetworkCache net;
  RouteTracker tracker;
  ObstaclePredictor predictor;
  DrivingAreaBuilder area;
  DrivingModeBuilder mode;
  bool subscribed = false;

  /// The vehicles around the ego and the static shapes, with predictions; `neighbour_speed`
  /// receives the vehicles' speeds by id.
  std::vector<world::Obstacle> obstacles(const EgoTrack& track, const std::string& sumo_lane,
                                         const std::vector<VehicleInfo>& neighbours,
                                         std::unordered_map<std::string, double>& neighbour_speed) {
    std::vector<world::Obstacle> out;
    const Vec2 rear = track.rear_axle.position();
    const EgoBody body{rear - track.shape.rear_overhang_m * track.rear_axle.heading(),
                       track.rear_axle.yaw_rad, track.shape.width_m};
    for (const VehicleInfo& v : neighbours) neighbour_speed[v.id] = v.speed_mps;
    out = predictor.vehicle_obstacles(neighbours, body, sumo_lane, net.sublanes());
    for (const world::Obstacle& o : predictor.shape_obstacles()) out.push_back(o);
    return out;
  }

  /// The reference chain around the ego's target lane and the ego's place on it.
  Placement place(const EgoTrack& track, const Vec2& front) {
    Placement p;
    p.rear = track.rear_axle.position();
    p.front = front;
    p.ahead_m = std::max(
        options.area_ahead_min_m,
        std::max(track.speed_mps, 0.0) * options.area_ahead_time_s + options.area_ahead_extra_m);
    p.behind_m = options.area_behind_m;
    const double quantum = options.area_quantum_m;
    const double local_rear = net.polyline(tracker.lane()).project(p.rear).s_m;
    p.chain = tracker.build_chain(p.behind_m + quantum + options.chain_margin_m - local_rear,
                                  local_rear + p.ahead_m + quantum + options.chain_margin_m);
    const ChainPiece& cur = p.chain.ego_piece();
    const double win_lo = cur.s0 - options.localise_window_m;
    const double win_hi = cur.s0 + cur.length + options.localise_window_m;
    p.s_rear = p.chain.line.project(p.rear, win_lo, win_hi).s_m;
    p.s_front = p.chain.line.project(front, win_lo, win_hi).s_m;
    // Reach, rounded outwards relative to the current lane's start (stable cache key).
    p.q_lo = cur.s0 + quantum * std::floor((p.s_rear - p.behind_m - cur.s0) / quantum);
    p.q_hi = cur.s0 + quantum * std::ceil((p.s_rear + p.ahead_m - cur.s0) / quantum);
    return p;
  }

  /// The reference line over the area's length (on past the route's end along the lead-out).
  world::ReferenceLine reference(const Placement& p, const Pose2& rear_axle) const {
    const double ref_lo = std::max(0.0, p.s_rear - p.behind_m);
    const double ref_hi = std::min(p.chain.line.length(), p.q_hi);
    std::vector<Vec2> ref =
        road::densify(p.chain.line.clip(ref_lo, ref_hi), options.reference_spacing_m);
    if (ref.size() < 2) {
      const Vec2 h = rear_axle.heading();
      ref = road::densify({p.rear - p.behind_m * h, p.rear + p.ahead_m * h},
                          options.reference_spacing_m);
    }
    world::ReferenceLine line;
    line.points = std::move(ref);
    return line;
  }

  /// A lane-wide box along the ego's heading (when nothing of the route is in reach).
  Polygon fallback_area(const Placement& p, const Pose2& rear_axle) const {
    const Vec2 h = rear_axle.heading();
    const Vec2 mid = p.rear + 0.5 * (p.ahead_m - p.behind_m) * h;
    return geometry::oriented_box({mid.x(), mid.y(), rear_axle.yaw_rad}, p.ahead_m + p.behind_m,
                                  options.fallback_box_width_m);
  }

  world::Snapshot build(const EgoTrack& track, Stats& stats) {
    const auto t0 = Clock::now();
    stats = Stats{};
    world::Snapshot snap;
    snap.time_s = bridge.time_s();
    snap.ego = ego_state(track);
    if (!subscribed || tracker.ego_id() != track.id) {
      bridge.subscribe_neighbours(track.id, options.neighbour_radius_m);
      subscribed = true;
      // SUMO's desired-speed rule needs the vehicle's maxSpeed and speedFactor: read once.
      if (!options.desired_speed_mps) mode.set_speed_profile(bridge.speed_profile(track.id));
    }

    const VehicleInfo info = bridge.vehicle(track.id);
    const double front_len = track.shape.length_m - track.shape.rear_overhang_m;
    const Vec2 front = track.rear_axle.position() + front_len * track.rear_axle.heading();
    tracker.localise(info, front);

    const auto t_obs = Clock::now();
    std::unordered_map<std::string, double> neighbour_speed;
    const std::vector<VehicleInfo> neighbours = bridge.neighbours(track.id);
    snap.obstacles = obstacles(track, info.lane_id, neighbours, neighbour_speed);
    stats.obstacles_ms = ms_since(t_obs);
    // The target lane among the lanes of the ego's edge (route, keep right, overtaking).
    // Its desired speed is the one the driving mode gives on the ego's current lane.
    const double lane_limit_mps =
        info.lane_id.empty() ? 0.0 : bridge.lane(info.lane_id).max_speed_mps;
    const double desired_mps =
        desired_speed(options.desired_speed_mps, mode.speed_profile(), lane_limit_mps);
    stats.lane_reason = road::lane_reason_name(tracker.choose_lane(info, neighbours, desired_mps));
    stats.ego_lane = tracker.lane();

    const Placement p = place(track, front);

    const auto t_area = Clock::now();
    snap.area.rings = area.build(AreaRequest{p.chain, tracker.route(), tracker.vclass(),
                                             snap.obstacles, track.rear_axle, track.shape, p.s_rear,
                                             p.s_front, p.q_lo, p.q_hi, info.lane_id});
    stats.passing = area.passing();
    stats.area_lanes = area.lanes();
    stats.area_cached = area.cached();
    stats.ego_patch = area.patched();
    stats.lead_in_m = p.chain.lead_in_m;
    stats.lead_out_m = p.chain.lead_out_m;
    stats.area_ms = ms_since(t_area);
    if (snap.area.rings.empty()) snap.area.rings.push_back(fallback_area(p, track.rear_axle));
    snap.area.reference = reference(p, track.rear_axle);

    const double ref_lo = std::max(0.0, p.s_rear - p.behind_m);
    const double ref_hi = std::min(p.chain.line.length(), p.q_hi);
    snap.mode =
        mode.build(ModeRequest{p.chain, tracker.lane(), track.id, snap.time_s, track.speed_mps,
                               track.limits.max_decel_mps2, p.s_front, ref_lo, ref_hi,
                               neighbour_speed, static_cast<int>(tracker.route().size()) - 1,
                               tracker.vclass(), track.accel_mps2, track.limits.max_jerk_mps3});
    stats.total_ms = ms_since(t0);
    return snap;
  }

  std::vector<std::string> route_ahead(const std::string& id) const {
    if (id == tracker.ego_id() && !tracker.route().empty()) {
      const auto& route = tracker.route();
      return {route.begin() + tracker.edge_index(), route.end()};
    }
    const VehicleInfo v = bridge.vehicle(id);
    const int i = std::clamp(v.route_index, 0, static_cast<int>(v.route.size()));
    return {v.route.begin() + i, v.route.end()};
  }
};

WorldBuilder::WorldBuilder(Bridge& bridge, const WorldOptions& options)
    : impl_(std::make_unique<Impl>(bridge, options)) {}

WorldBuilder::~WorldBuilder() = default;

world::Snapshot WorldBuilder::build(const EgoTrack& ego) {
  return impl_->build(ego, stats_);
}

std::vector<std::string> WorldBuilder::route_ahead(const std::string& ego) const {
  return impl_->route_ahead(ego);
}

std::string WorldBuilder::opposite_lane(const std::string& lane_id) const {
  return impl_->net.opposite_lane(lane_id);
}

}  // namespace swarmdrive::sumo
