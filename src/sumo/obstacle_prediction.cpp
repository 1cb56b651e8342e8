#include "swarmdrive/sumo/obstacle_prediction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace swarmdrive::sumo {
namespace {

constexpr int kMaxRouteLanes = 12;  ///< lanes appended to a vehicle's route path at most

}  // namespace

Polyline ObstaclePredictor::route_path(const VehicleInfo& v, double needed_m,
                                       std::vector<std::string>* lanes_out) {
  Polyline path(net_.sumo_polyline(v.lane_id).points());
  if (lanes_out != nullptr) lanes_out->push_back(v.lane_id);
  const LaneInfo& first = net_.lane_info(v.lane_id);
  int ei = std::max(0, v.route_index);
  const int n = static_cast<int>(v.route.size());
  if (!first.internal) {
    for (int j = ei; j < n; ++j) {
      if (v.route[static_cast<std::size_t>(j)] == first.edge_id) {
        ei = j;
        break;
      }
    }
  }
  std::string cur = v.lane_id;
  for (int hops = 0; hops < kMaxRouteLanes && path.length() < needed_m && ei + 1 < n; ++hops) {
    const LinkInfo* link = net_.link_to_edge(cur, v.route[static_cast<std::size_t>(ei) + 1]);
    if (link == nullptr) break;
    cur = link->via_lane.empty() ? link->to_lane : link->via_lane;
    if (link->via_lane.empty()) ++ei;
    path.append(net_.sumo_polyline(cur).points());
    if (lanes_out != nullptr) lanes_out->push_back(cur);
  }
  return path;
}

double ObstaclePredictor::follow_cap(const Polyline& path, double s_c, double d_m,
                                     const VehicleInfo& v, const EgoBody& ego,
                                     double reach_m) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const auto p = path.project(ego.rear_bumper, s_c, s_c + reach_m);
  if (p.s_m <= s_c || p.s_m > s_c + reach_m) return kInf;
  if (std::abs(p.d_m - d_m) > 0.5 * (ego.width_m + v.width_m) + options_.follow_lateral_m) {
    return kInf;
  }
  if (std::cos(path.segment_yaw(p.segment) - ego.yaw_rad) < options_.follow_aligned_cos) {
    return kInf;
  }
  return std::max(s_c, p.s_m - options_.follow_gap_m - 0.5 * v.length_m);
}

bool ObstaclePredictor::sees_ego(const std::vector<std::string>& path_lanes,
                                 const std::string& lane_id, const Vec2& rear) {
  const auto on_path = [&](const std::string& l) {
    return std::find(path_lanes.begin(), path_lanes.end(), l) != path_lanes.end();
  };
  if (on_path(lane_id)) return true;
  for (const std::string& l : path_lanes) {
    const Polyline& pl = net_.sumo_polyline(l);
    if (!pl.valid()) continue;
    const auto proj = pl.project(rear);
    if (proj.s_m >= 0.0 && proj.s_m <= pl.length() &&
        std::abs(proj.d_m) < 0.5 * net_.lane_info(l).width_m) {
      return true;
    }
  }
  if (!net_.lane_info(lane_id).internal) return false;
  for (const LinkInfo& link : net_.links(lane_id)) {
    if (on_path(link.to_lane) || (!link.via_lane.empty() && on_path(link.via_lane))) return true;
  }
  return false;
}

world::Obstacle ObstaclePredictor::vehicle_obstacle(const VehicleInfo& v, const EgoBody& ego,
                                                    const std::string& ego_lane, bool sublanes) {
  world::Obstacle o;
  o.id = v.id;
  o.shape = geometry::oriented_box({0.0, 0.0, 0.0}, v.length_m, v.width_m);
  o.prediction_dt_s = options_.prediction_dt_s;
  o.speed_mps = v.speed_mps;
  const Vec2 c = v.front.position() - 0.5 * v.length_m * v.front.heading();
  const Pose2 centre{c.x(), c.y(), v.front.yaw_rad};
  if (!v.is_person && v.stopped && std::abs(v.speed_mps) < options_.static_speed_mps) {
    o.is_static = true;
    o.predicted = {centre};
    return o;
  }
  // Constant speed along the lane and route; off the lanes (or without a route) straight on.
  const double horizon_m =
      std::abs(v.speed_mps) * options_.prediction_steps * options_.prediction_dt_s;
  Polyline path;
  double s0 = 0.0;
  double d = 0.0;
  bool against_lane = false;  // SUMO's opposite-direction overtaking: on a lane of the other way
  std::vector<std::string> path_lanes;
  if (!v.is_person && !v.lane_id.empty() && !v.route.empty()) {
    const Polyline& own = net_.sumo_polyline(v.lane_id);
    if (own.valid()) {
      const auto here = own.project(c);
      against_lane =
          here.distance_m < options_.on_lane_m &&
          std::cos(own.segment_yaw(here.segment) - v.front.yaw_rad) < options_.against_lane_cos;
    }
    if (against_lane) {
      // It drives up its lane the wrong way (overtaking): along the lane reversed, then straight
      // on (pose_at extrapolates). Its route edges are not where it is.
      std::vector<Vec2> reversed = own.points();
      std::reverse(reversed.begin(), reversed.end());
      path = Polyline(reversed);
      const auto proj = path.project(c);
      s0 = proj.s_m;
      d = proj.d_m;
    } else {
      // At least sees_ahead_m ahead: also where a slow vehicle's lanes meet the ego's.
      path = route_path(v, v.lane_pos_m + std::max(horizon_m, options_.sees_ahead_m) + v.length_m,
                        &path_lanes);
      if (path.valid()) {
        const double w = options_.route_match_window_m;
        const auto proj = path.project(c, v.lane_pos_m - v.length_m - w, v.lane_pos_m + w);
        if (proj.distance_m < options_.on_lane_m) {
          s0 = proj.s_m;
          d = proj.d_m;
        } else {
          path = Polyline();
        }
      }
    }
  }
  if (!path.valid()) {
    path = Polyline({c, c + (horizon_m + options_.straight_extra_m) * v.front.heading()});
  }
  // Whether SUMO's car following sees the ego ahead (sees_ego). Without sublanes SUMO knows
  // only the lane it maps the ego onto; with them a straddling ego is also seen from the
  // neighbour lane (sim::NeighbourLaneVisibility), so every vehicle counts. A vehicle that
  // drives the wrong way up its lane overtakes by its own rules and does not follow the ego.
  o.reacts_to_ego = !against_lane && (sublanes || ego_lane.empty() ||
                                      sees_ego(path_lanes, ego_lane, ego.rear_bumper));
  const double cap = v.speed_mps > 0.0 && o.reacts_to_ego
                         ? follow_cap(path, s0, d, v, ego, horizon_m + v.length_m)
                         : std::numeric_limits<double>::infinity();
  o.predicted.reserve(static_cast<std::size_t>(options_.prediction_steps) + 1);
  for (int k = 0; k <= options_.prediction_steps; ++k) {
    const double s = std::min(s0 + v.speed_mps * k * options_.prediction_dt_s, cap);
    o.predicted.push_back(path.pose_at(s, d));
  }
  o.predicted.front() = centre;
  return o;
}

const std::vector<world::Obstacle>& ObstaclePredictor::shape_obstacles() {
  if (!static_shapes_) {
    static_shapes_.emplace();
    for (const ShapeInfo& s : net_.bridge().shapes(options_.static_shape_types)) {
      Polygon outline = clean_ring(Polygon{s.outline}, 1e-6);
      if (outline.vertices.size() < 3 || !geometry::is_simple(outline)) {
        outline = convex_hull(s.outline);
      }
      if (outline.vertices.size() < 3) continue;
      world::Obstacle o;
      o.id = "shape:" + s.id;
      o.shape = geometry::counter_clockwise(std::move(outline));
      o.is_static = true;
      o.predicted = {Pose2{0.0, 0.0, 0.0}};
      o.prediction_dt_s = options_.prediction_dt_s;
      static_shapes_->push_back(std::move(o));
    }
  }
  return *static_shapes_;
}

}  // namespace swarmdrive::sumo
