#include "swarmdrive/sumo/obstacle_prediction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "swarmdrive/road/stop_profile.hpp"

namespace swarmdrive::sumo {
namespace {

constexpr int kMaxRouteLanes = 12;  ///< lanes appended to a vehicle's route path at most
constexpr double kInf = std::numeric_limits<double>::infinity();

/// SUMO link states a vehicle stops for: red, red-yellow (before green), yellow (if it can).
bool red(char state) {
  return state == 'r' || state == 'u';
}
bool yellow(char state) {
  return state == 'y';
}

}  // namespace

Polyline ObstaclePredictor::route_path(const VehicleInfo& v, double needed_m,
                                       std::vector<std::string>* lanes_out,
                                       std::vector<PathLink>* links_out) {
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
    if (links_out != nullptr && !net_.lane_info(cur).internal) {
      links_out->push_back({path.length(), cur, link->to_lane, link->via_lane});
    }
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

struct ObstaclePredictor::Motion {
  const VehicleInfo* v = nullptr;
  world::Obstacle o;  ///< id, shape, speed, static, reacts_to_ego; predicted by predict_poses
  Pose2 centre;
  Polyline path;
  double s0 = 0.0;            ///< centre on the path (m)
  double d = 0.0;             ///< lateral offset from the path (m)
  bool on_lanes = false;      ///< the path follows its lanes and route (may queue, stop at signals)
  double follow_cap = kInf;   ///< see follow_cap
  double signal_stop = kInf;  ///< see signal_stop
  double queue_stop = kInf;   ///< behind the leader's rest (resolve_queues)
  int leader = -1;            ///< index of the vehicle ahead on the path that it may queue behind
  bool rests = false;         ///< it stands at the horizon's end
};

const std::vector<LinkInfo>& ObstaclePredictor::fresh_links(const std::string& lane) {
  const double now = net_.bridge().time_s();
  if (now != links_time_s_) {
    links_now_.clear();
    links_time_s_ = now;
  }
  auto it = links_now_.find(lane);
  if (it == links_now_.end()) it = links_now_.emplace(lane, net_.bridge().links(lane)).first;
  return it->second;
}

double ObstaclePredictor::signal_stop(const std::vector<PathLink>& links, double s_c,
                                      const VehicleInfo& v) {
  const double front_s = s_c + 0.5 * v.length_m;
  const double reach_m =
      std::max(v.speed_mps, 0.0) * options_.prediction_steps * options_.prediction_dt_s;
  for (const PathLink& l : links) {
    if (l.end_s_m < front_s) continue;  // its front is past that lane's end: in the junction
    const double room = l.end_s_m - options_.signal_stop_offset_m - front_s;
    if (room > reach_m) break;  // not reached within the horizon
    char state = 'G';
    for (const LinkInfo& f : fresh_links(l.from_lane)) {
      if (f.to_lane == l.to_lane && f.via_lane == l.via_lane) state = f.state;
    }
    if (!red(state) && !yellow(state)) continue;
    // SUMO's vehicles stop at a yellow if they can at their decel, at a red even harder.
    const double can_mps2 =
        red(state) ? options_.signal_red_stop_decel_mps2 : options_.signal_stop_decel_mps2;
    if (road::stop_decel(std::max(v.speed_mps, 0.0), room, 0.0) <= can_mps2) {
      return l.end_s_m - options_.signal_stop_offset_m - 0.5 * v.length_m;
    }
    // Too close to stop: SUMO's vehicle drives on through it.
  }
  return kInf;
}

ObstaclePredictor::Motion ObstaclePredictor::motion(const VehicleInfo& v, const EgoBody& ego,
                                                    const std::string& ego_lane, bool sublanes) {
  Motion m;
  m.v = &v;
  world::Obstacle& o = m.o;
  o.id = v.id;
  o.shape = geometry::oriented_box({0.0, 0.0, 0.0}, v.length_m, v.width_m);
  o.prediction_dt_s = options_.prediction_dt_s;
  o.speed_mps = v.speed_mps;
  const Vec2 c = v.front.position() - 0.5 * v.length_m * v.front.heading();
  m.centre = Pose2{c.x(), c.y(), v.front.yaw_rad};
  if (!v.is_person && v.stopped && std::abs(v.speed_mps) < options_.static_speed_mps) {
    o.is_static = true;
    return m;
  }
  // Constant speed along the lane and route; off the lanes (or without a route) straight on.
  const double horizon_m =
      std::abs(v.speed_mps) * options_.prediction_steps * options_.prediction_dt_s;
  bool against_lane = false;  // SUMO's opposite-direction overtaking: on a lane of the other way
  std::vector<std::string> path_lanes;
  std::vector<PathLink> path_links;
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
      m.path = Polyline(reversed);
      const auto proj = m.path.project(c);
      m.s0 = proj.s_m;
      m.d = proj.d_m;
    } else {
      // At least sees_ahead_m ahead: also where a slow vehicle's lanes meet the ego's.
      m.path = route_path(v, v.lane_pos_m + std::max(horizon_m, options_.sees_ahead_m) + v.length_m,
                          &path_lanes, &path_links);
      if (m.path.valid()) {
        const double w = options_.route_match_window_m;
        const auto proj = m.path.project(c, v.lane_pos_m - v.length_m - w, v.lane_pos_m + w);
        if (proj.distance_m < options_.on_lane_m) {
          m.s0 = proj.s_m;
          m.d = proj.d_m;
          m.on_lanes = true;
        } else {
          m.path = Polyline();
        }
      }
    }
  }
  if (!m.path.valid()) {
    m.path = Polyline({c, c + (horizon_m + options_.straight_extra_m) * v.front.heading()});
  }
  // Whether SUMO's car following sees the ego ahead (sees_ego). Without sublanes SUMO knows
  // only the lane it maps the ego onto; with them a straddling ego is also seen from the
  // neighbour lane (sim::NeighbourLaneVisibility), so every vehicle counts. A vehicle that
  // drives the wrong way up its lane overtakes by its own rules and does not follow the ego.
  o.reacts_to_ego = !against_lane && (sublanes || ego_lane.empty() ||
                                      sees_ego(path_lanes, ego_lane, ego.rear_bumper));
  if (v.speed_mps > 0.0 && o.reacts_to_ego) {
    m.follow_cap = follow_cap(m.path, m.s0, m.d, v, ego, horizon_m + v.length_m);
  }
  if (options_.predict_stops && m.on_lanes) m.signal_stop = signal_stop(path_links, m.s0, v);
  return m;
}

void ObstaclePredictor::predict_poses(Motion& m) const {
  world::Obstacle& o = m.o;
  o.predicted.clear();
  if (o.is_static) {
    o.predicted = {m.centre};
    m.rests = true;
    return;
  }
  const double v = m.v->speed_mps;
  const int steps = options_.prediction_steps;
  const double dt = options_.prediction_dt_s;
  const double stop = std::min(m.signal_stop, m.queue_stop);
  const double decel = std::isinf(stop) ? 0.0 : road::stop_decel(v, stop - m.s0, m.v->accel_mps2);
  o.predicted.reserve(static_cast<std::size_t>(steps) + 1);
  double s = m.s0;
  for (int k = 0; k <= steps; ++k) {
    s = std::min(m.s0 + v * k * dt, m.follow_cap);
    if (decel > 0.0) s = std::min(s, road::braking_s(m.s0, v, decel, k * dt));
    o.predicted.push_back(m.path.pose_at(s, m.d));
  }
  o.predicted.front() = m.centre;
  const double horizon_s = steps * dt;
  m.rests = v < options_.static_speed_mps || m.follow_cap <= m.s0 + v * horizon_s ||
            (decel > 0.0 && v / decel <= horizon_s);
}

void ObstaclePredictor::resolve_queues(std::vector<Motion>& ms) const {
  if (!options_.predict_stops) return;
  const int n = static_cast<int>(ms.size());
  // The leader: the nearest vehicle ahead on the path, in its lane, heading the same way.
  for (int i = 0; i < n; ++i) {
    Motion& m = ms[static_cast<std::size_t>(i)];
    if (m.o.is_static || !m.on_lanes || m.v->speed_mps <= 0.0) continue;
    double best = kInf;
    for (int j = 0; j < n; ++j) {
      const Motion& l = ms[static_cast<std::size_t>(j)];
      if (j == i || l.v->stopped || l.v->is_person) continue;  // parked cars are passed
      const auto p = m.path.project(l.centre.position(), m.s0, m.path.length());
      if (p.s_m <= m.s0 || p.s_m > m.path.length() || p.s_m >= best) continue;
      if (std::abs(p.d_m - m.d) > 0.5 * (m.v->width_m + l.v->width_m) + options_.follow_lateral_m)
        continue;
      if (std::cos(m.path.segment_yaw(p.segment) - l.centre.yaw_rad) < options_.follow_aligned_cos)
        continue;
      best = p.s_m;
      m.leader = j;
    }
  }
  // Stop behind the leader's rest; a queue settles from its head back, one vehicle a pass.
  for (int pass = 0; pass < n; ++pass) {
    bool changed = false;
    for (Motion& m : ms) {
      if (m.leader < 0) continue;
      const Motion& l = ms[static_cast<std::size_t>(m.leader)];
      double q = kInf;
      if (l.rests) {
        const auto p =
            m.path.project(l.o.predicted.back().position(), m.s0 - m.v->length_m, m.path.length());
        q = p.s_m - 0.5 * (l.v->length_m + m.v->length_m) - options_.queue_gap_m;
      }
      if (q == m.queue_stop) continue;
      m.queue_stop = q;
      predict_poses(m);
      changed = true;
    }
    if (!changed) break;
  }
}

std::vector<world::Obstacle> ObstaclePredictor::vehicle_obstacles(
    const std::vector<VehicleInfo>& vehicles, const EgoBody& ego, const std::string& ego_lane,
    bool sublanes) {
  std::vector<Motion> ms;
  ms.reserve(vehicles.size());
  for (const VehicleInfo& v : vehicles) {
    ms.push_back(motion(v, ego, ego_lane, sublanes));
    predict_poses(ms.back());
  }
  resolve_queues(ms);
  std::vector<world::Obstacle> out;
  out.reserve(ms.size());
  for (Motion& m : ms) out.push_back(std::move(m.o));
  return out;
}

world::Obstacle ObstaclePredictor::vehicle_obstacle(const VehicleInfo& v, const EgoBody& ego,
                                                    const std::string& ego_lane, bool sublanes) {
  Motion m = motion(v, ego, ego_lane, sublanes);
  predict_poses(m);
  return std::move(m.o);
}

const std::vector<world::Obstacle>& ObstaclePredictor::shape_obstacles() {
  if (!static_shapes_) {
    static_shapes_.emplace();
    for (const ShapeInfo& s : net_.bridge().shapes(options_.static_shape_types)) {
      Polygon outline = road::clean_ring(Polygon{s.outline}, 1e-6);
      if (outline.vertices.size() < 3 || !geometry::is_simple(outline)) {
        outline = geometry::convex_hull(s.outline);  // < 3 vertices: skipped below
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
