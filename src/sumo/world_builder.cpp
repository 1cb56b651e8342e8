#include "swarmdrive/sumo/world_builder.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/sumo/lane_geometry.hpp"
#include "swarmdrive/sumo/lane_union.hpp"
#include "swarmdrive/sumo/maneuver.hpp"

namespace swarmdrive::sumo {
namespace {

constexpr double kAreaQuantum_m = 10.0;     ///< area reach rounded outwards to this (cache key)
constexpr double kStripInflation_m = 0.03;  ///< strips widened per side: adjacent lanes overlap
constexpr double kStripJoin_m = 0.25;       ///< strips lengthened where a lane joins the next
/// Junction-internal lanes widened by this per side on top: a turning car's front swings out of
/// its lane (radius 8 m: ~0.45 m at the front circle), and the junction offers the room.
constexpr double kJunctionInflation_m = 0.25;
constexpr double kReferenceSpacing_m = 2.0;  ///< max point spacing of the reference line
constexpr double kAheadTime_s = 7.5;         ///< area ahead = max(min, speed · this + extra)
constexpr double kAheadExtra_m = 20.0;
constexpr double kPassingLookahead_m = 60.0;  ///< static blockers this far ahead open a lane
constexpr double kPassingBehind_m = 30.0;     ///< ... until their end is this far behind the ego
constexpr double kPassingMargin_m = 40.0;     ///< passing lane opened this far around a blocker
constexpr double kBlockingOverlap_m = 0.8;    ///< lateral overlap with the ego lane that blocks
constexpr double kFoeSpeedMax_mps = 20.0;     ///< foe query range = stop_gap_s · this
constexpr double kStaticSpeed_mps = 0.1;      ///< stopped vehicles slower than this are static
constexpr double kOnLane_m = 3.0;             ///< farther from its lane: constant velocity
constexpr double kFollowGap_m = 2.0;          ///< followers predicted to stop this far behind
constexpr double kFollowLateral_m = 0.3;      ///< ... when laterally overlapping the ego + this
constexpr double kFollowAlignedCos = 0.866;   ///< ... and heading within 30° of the ego
/// A vehicle heading more than 120° away from its lane's direction drives it the wrong way
/// (SUMO's overtaking through the opposite lane).
constexpr double kAgainstLaneCos = -0.5;
constexpr double kSeesAhead_m = 60.0;  ///< a vehicle's lanes this far ahead can hold the ego
constexpr int kMaxChainPieces = 60;

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

bool allows(const LaneInfo& lane, const std::string& vclass) {
  return lane.allowed.empty() ||
         std::find(lane.allowed.begin(), lane.allowed.end(), vclass) != lane.allowed.end();
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// Candidate ids of the reverse edge of `edge` by common naming conventions.
std::vector<std::string> reverse_edge_names(const std::string& edge) {
  std::vector<std::string> out;
  static const std::pair<std::string, std::string> kPrefixes[] = {
      {"eb", "wb"},     {"wb", "eb"},     {"nb", "sb"},       {"sb", "nb"},
      {"east", "west"}, {"west", "east"}, {"north", "south"}, {"south", "north"}};
  for (const auto& [a, b] : kPrefixes) {
    if (edge.rfind(a, 0) == 0) out.push_back(b + edge.substr(a.size()));
  }
  if (ends_with(edge, "_in")) out.push_back(edge.substr(0, edge.size() - 3) + "_out");
  if (ends_with(edge, "_out")) out.push_back(edge.substr(0, edge.size() - 4) + "_in");
  const auto us = edge.find('_');
  if (us != std::string::npos && edge.find('_', us + 1) == std::string::npos) {
    out.push_back(edge.substr(us + 1) + "_" + edge.substr(0, us));  // "A_B" → "B_A"
  }
  out.push_back(!edge.empty() && edge.front() == '-' ? edge.substr(1) : "-" + edge);
  return out;
}

/// The value of attribute `name` in an XML line, "" if absent.
std::string xml_attribute(const std::string& line, const std::string& name) {
  const std::string key = name + "=\"";
  const auto b = line.find(key);
  if (b == std::string::npos) return {};
  const auto e = line.find('"', b + key.size());
  return e == std::string::npos ? std::string() : line.substr(b + key.size(), e - b - key.size());
}

/// Lane → <neigh lane> of a .net.xml (netconvert writes one element per line); empty map if the
/// file cannot be read.
std::unordered_map<std::string, std::string> read_net_neighbours(const std::string& path) {
  std::unordered_map<std::string, std::string> out;
  std::ifstream in(path);
  std::string line;
  std::string lane;
  while (std::getline(in, line)) {
    if (line.find("<lane ") != std::string::npos) {
      lane = line.find("/>") == std::string::npos ? xml_attribute(line, "id") : std::string();
    } else if (line.find("<neigh ") != std::string::npos && !lane.empty()) {
      out.emplace(lane, xml_attribute(line, "lane"));
    } else if (line.find("</lane>") != std::string::npos) {
      lane.clear();
    }
  }
  return out;
}

/// An obstacle's footprint in world coordinates at its first predicted pose.
Polygon world_footprint(const world::Obstacle& o) {
  return geometry::to_world(o.predicted.front(), o.shape);
}

}  // namespace

struct WorldBuilder::Impl {
  Impl(Bridge& b, const WorldOptions& o)
      : bridge(b), options(o), maneuver(ManeuverOptions{.stop_gap_s = o.stop_gap_s}) {}

  /// One lane of the reference chain (the ego's lane, the lanes behind and ahead on the route).
  struct Piece {
    std::string lane;
    int edge_index = 0;  ///< route index of its edge; junction-internal: the edge before
    bool internal = false;
    double s0 = 0.0;              ///< chain arc length of the lane's start (m)
    double length = 0.0;          ///< m
    std::optional<LinkInfo> out;  ///< the link to the next piece
  };
  struct Chain {
    std::vector<Piece> pieces;
    Polyline line;
    int current = 0;
  };
  /// A lane part in the driving area: lane arc lengths [s0, s1] (m).
  struct AreaPiece {
    std::string lane;
    double s0 = 0.0;
    double s1 = 0.0;
    bool join_start = false;
    bool join_end = false;
    bool operator==(const AreaPiece&) const = default;
  };

  Bridge& bridge;
  WorldOptions options;
  ManeuverLayer maneuver;

  // Route tracking.
  std::string ego_id;
  std::vector<std::string> route;
  int edge_index = 0;
  std::string lane;  ///< the ego's target lane
  std::string vclass = "passenger";
  bool subscribed = false;

  // Static network caches (links keep the states of their first query: topology only).
  std::unordered_map<std::string, Polyline> polylines;
  std::unordered_map<std::string, std::vector<LinkInfo>> topology;
  std::unordered_map<std::string, std::vector<std::string>> lanes_of_edge;
  std::unordered_map<std::string, std::string> opposites;
  std::optional<std::unordered_map<std::string, std::string>> net_neighbours;
  std::optional<std::vector<world::Obstacle>> static_shapes;

  // Area cache and passing memory.
  std::vector<AreaPiece> area_key;
  std::vector<Polygon> area_rings;
  std::set<std::string> passing_lanes;

  // --- network access

  const LaneInfo& lane_info(const std::string& id) const { return bridge.lane(id); }

  const Polyline& polyline(const std::string& id) {
    auto it = polylines.find(id);
    if (it == polylines.end()) it = polylines.emplace(id, Polyline(bridge.lane(id).shape)).first;
    return it->second;
  }

  const std::vector<LinkInfo>& links(const std::string& id) {
    auto it = topology.find(id);
    if (it == topology.end()) it = topology.emplace(id, bridge.links(id)).first;
    return it->second;
  }

  const std::vector<std::string>& lanes(const std::string& edge) {
    auto it = lanes_of_edge.find(edge);
    if (it == lanes_of_edge.end()) it = lanes_of_edge.emplace(edge, bridge.edge_lanes(edge)).first;
    return it->second;
  }

  const std::string& edge_of(const std::string& lane_id) const {
    return bridge.lane(lane_id).edge_id;
  }

  /// The link from `from` to route edge `target`: straight first, then the one keeping the lane
  /// index, else the first one.
  const LinkInfo* link_to_edge(const std::string& from, const std::string& target) {
    const int index = lane_info(from).index;
    const auto score = [&](const LinkInfo& l) {
      return (l.direction == "s" ? 2 : 0) + (lane_info(l.to_lane).index == index ? 1 : 0);
    };
    const LinkInfo* best = nullptr;
    for (const LinkInfo& l : links(from)) {
      if (edge_of(l.to_lane) != target) continue;
      if (best == nullptr || score(l) > score(*best)) best = &l;
    }
    return best;
  }

  /// The link leaving internal lane `from` towards `to_lane` (its next internal part or the lane).
  const LinkInfo* link_to_lane(const std::string& from, const std::string& to_lane) {
    for (const LinkInfo& l : links(from)) {
      if (l.to_lane == to_lane) return &l;
    }
    return nullptr;
  }

  /// The internal lanes of `link` in driving order.
  std::vector<std::string> via_chain(const LinkInfo& link) {
    std::vector<std::string> out;
    std::string cur = link.via_lane;
    while (!cur.empty() && out.size() < 8) {
      out.push_back(cur);
      const LinkInfo* next = link_to_lane(cur, link.to_lane);
      cur = next == nullptr ? std::string() : next->via_lane;
    }
    return out;
  }

  // --- the reference chain

  std::optional<std::pair<LinkInfo, Piece>> next_piece(const Piece& p) {
    const int target = p.edge_index + 1;
    if (target >= static_cast<int>(route.size())) return std::nullopt;
    const LinkInfo* link = link_to_edge(p.lane, route[static_cast<std::size_t>(target)]);
    if (link == nullptr) return std::nullopt;
    Piece n;
    n.internal = !link->via_lane.empty();
    n.lane = n.internal ? link->via_lane : link->to_lane;
    n.edge_index = n.internal ? p.edge_index : target;
    return std::make_pair(*link, n);
  }

  /// The piece before `p` on the route. A normal lane is first looked up through the links that
  /// lead to it; if none does (the ego changed lanes right after a junction, or SUMO mapped it
  /// onto a lane its link does not lead to), any link into p's edge serves, so that the area
  /// still covers the junction lane the ego's rear is on.
  std::optional<Piece> previous_piece(const Piece& p) {
    if (auto q = previous_piece(p, true)) return q;
    return p.internal ? std::nullopt : previous_piece(p, false);
  }

  std::optional<Piece> previous_piece(const Piece& p, bool exact_lane) {
    const int ei = p.internal ? p.edge_index : p.edge_index - 1;
    if (ei < 0 || ei + 1 >= static_cast<int>(route.size())) return std::nullopt;
    const std::string& next_edge = route[static_cast<std::size_t>(ei) + 1];
    for (const std::string& l : lanes(route[static_cast<std::size_t>(ei)])) {
      for (const LinkInfo& link : links(l)) {
        if (edge_of(link.to_lane) != next_edge) continue;
        if (!p.internal && exact_lane && link.to_lane != p.lane) continue;
        std::string prev = l;
        LinkInfo prev_link = link;
        std::string cur = link.via_lane;
        for (int hops = 0; hops < 8; ++hops) {
          const bool reached = exact_lane || p.internal ? link.to_lane == p.lane
                                                        : edge_of(link.to_lane) == next_edge;
          if (cur == p.lane || (cur.empty() && reached)) {
            Piece q;
            q.lane = prev;
            q.internal = lane_info(prev).internal;
            q.edge_index = ei;
            q.out = prev_link;
            return q;
          }
          if (cur.empty()) break;
          const LinkInfo* next = link_to_lane(cur, link.to_lane);
          if (next == nullptr) break;
          prev = cur;
          prev_link = *next;
          cur = next->via_lane;
        }
      }
    }
    return std::nullopt;
  }

  Chain build_chain(double behind_need_m, double ahead_need_m) {
    Chain c;
    Piece cur;
    cur.lane = lane;
    cur.edge_index = edge_index;
    cur.internal = lane_info(lane).internal;
    std::vector<Piece> back;
    double acc = 0.0;
    for (Piece p = cur; acc < behind_need_m && static_cast<int>(back.size()) < kMaxChainPieces;) {
      auto q = previous_piece(p);
      if (!q) break;
      acc += polyline(q->lane).length();
      back.push_back(*q);
      p = *q;
    }
    c.pieces.assign(back.rbegin(), back.rend());
    c.current = static_cast<int>(c.pieces.size());
    c.pieces.push_back(cur);
    acc = polyline(cur.lane).length();
    while (acc < ahead_need_m && static_cast<int>(c.pieces.size()) < kMaxChainPieces) {
      auto n = next_piece(c.pieces.back());
      if (!n) break;
      c.pieces.back().out = n->first;
      acc += polyline(n->second.lane).length();
      c.pieces.push_back(n->second);
    }
    for (Piece& p : c.pieces) {
      const auto& pts = polyline(p.lane).points();
      c.line.append(pts.front());
      p.s0 = c.line.length();
      for (std::size_t i = 1; i < pts.size(); ++i) c.line.append(pts[i]);
      p.length = c.line.length() - p.s0;
    }
    return c;
  }

  // --- localisation

  bool accept_sumo_lane(const VehicleInfo& info) {
    if (info.lane_id.empty()) return false;
    const LaneInfo& l = lane_info(info.lane_id);
    if (!allows(l, vclass)) return false;
    const int n = static_cast<int>(route.size());
    if (!l.internal) {
      for (int j = edge_index; j < std::min(n, edge_index + 3); ++j) {
        if (route[static_cast<std::size_t>(j)] == l.edge_id) {
          edge_index = j;
          lane = l.id;
          return true;
        }
      }
      return false;
    }
    // An internal lane counts if it leads to the next route edge from a lane of this one.
    for (int j = edge_index; j + 1 < std::min(n, edge_index + 3); ++j) {
      for (const LinkInfo& link : links(l.id)) {
        if (edge_of(link.to_lane) != route[static_cast<std::size_t>(j) + 1]) continue;
        Piece p;
        p.lane = l.id;
        p.edge_index = j;
        p.internal = true;
        if (!previous_piece(p)) continue;
        edge_index = j;
        lane = l.id;
        return true;
      }
    }
    return false;
  }

  void localise(const VehicleInfo& info, const Vec2& front) {
    if (ego_id != info.id || route.empty()) {
      ego_id = info.id;
      route = info.route;
      edge_index = std::max(0, info.route_index);
      lane.clear();
      if (!info.vclass.empty()) vclass = info.vclass;
    } else if (!info.route.empty() && info.route != route && info.route.back() == route.back()) {
      // Re-routed to the same goal (e.g. Bridge::set_route): adopt if it has our edge.
      const auto it = std::find(info.route.begin(), info.route.end(),
                                route[static_cast<std::size_t>(edge_index)]);
      if (it != info.route.end()) {
        route = info.route;
        edge_index = static_cast<int>(it - info.route.begin());
      }
    }
    if (route.empty()) throw SimulationError("world builder: ego '" + info.id + "' has no route");
    if (accept_sumo_lane(info)) return;
    // SUMO's lane is not on our route (e.g. the opposite lane while passing): keep our lane and
    // follow it along the route as the ego moves on.
    if (lane.empty()) {
      double best = std::numeric_limits<double>::infinity();
      for (const std::string& l : lanes(route[static_cast<std::size_t>(edge_index)])) {
        if (!allows(lane_info(l), vclass)) continue;
        const double d = polyline(l).project(front).distance_m;
        if (d < best) {
          best = d;
          lane = l;
        }
      }
      if (lane.empty()) {
        throw SimulationError("world builder: ego '" + info.id + "' is not near its route edge '" +
                              route[static_cast<std::size_t>(edge_index)] + "'");
      }
    }
    for (int hops = 0; hops < 6; ++hops) {
      const Polyline& pl = polyline(lane);
      if (pl.project(front).s_m <= pl.length()) break;
      Piece p;
      p.lane = lane;
      p.edge_index = edge_index;
      p.internal = lane_info(lane).internal;
      auto n = next_piece(p);
      if (!n) break;
      lane = n->second.lane;
      edge_index = n->second.edge_index;
    }
  }

  // --- opposite lanes

  std::string opposite_lane(const std::string& lane_id) {
    const auto cached = opposites.find(lane_id);
    if (cached != opposites.end()) return cached->second;
    std::string result;
    if (!net_neighbours) {
      std::string net;
      try {
        net = bridge.option("net-file");
      } catch (const Error&) {
      }
      net_neighbours =
          net.empty() ? std::unordered_map<std::string, std::string>{} : read_net_neighbours(net);
    }
    const auto neigh = net_neighbours->find(lane_id);
    if (neigh != net_neighbours->end()) {
      result = neigh->second;
    } else {
      result = opposite_by_name(lane_id);
    }
    opposites.emplace(lane_id, result);
    return result;
  }

  /// The innermost lane of a reverse-named edge that runs alongside `lane_id` on its left in the
  /// other direction, "" if none.
  std::string opposite_by_name(const std::string& lane_id) {
    const LaneInfo& x = lane_info(lane_id);
    if (x.internal) return {};
    const auto& own = lanes(x.edge_id);
    if (own.empty() || own.back() != lane_id) return {};  // only the innermost lane has one
    const Polyline& xl = polyline(lane_id);
    if (!xl.valid()) return {};
    const Pose2 mid = xl.pose_at(0.5 * xl.length());
    for (const std::string& edge : reverse_edge_names(x.edge_id)) {
      std::vector<std::string> cand;
      try {
        cand = lanes(edge);
      } catch (const Error&) {
        continue;
      }
      if (cand.empty()) continue;
      const std::string& o = cand.back();
      const Polyline& ol = polyline(o);
      if (!ol.valid()) continue;
      const auto proj = ol.project(mid.position());
      const double expected = 0.5 * (x.width_m + lane_info(o).width_m);
      const double yaw = ol.segment_yaw(proj.segment);
      const bool antiparallel = std::cos(yaw - mid.yaw_rad) < -0.8;
      const Vec2 to_foot = ol.pose_at(proj.s_m).position() - mid.position();
      const bool on_left = geometry::cross(mid.heading(), to_foot) > 0.0;
      if (antiparallel && on_left && std::abs(proj.distance_m - expected) < 1.0) return o;
    }
    return {};
  }

  // --- obstacles

  /// SUMO's sublane model is on (option lateral-resolution > 0); read once.
  bool sublanes() {
    if (!sublanes_on) {
      double res = 0.0;
      try {
        res = std::stod(bridge.option("lateral-resolution"));
      } catch (const std::exception&) {
        res = 0.0;  // unknown: lane-based
      }
      sublanes_on = res > 0.0;
    }
    return *sublanes_on;
  }
  std::optional<bool> sublanes_on;

  /// The vehicle's lane and the lanes of its route after it, long enough for the prediction
  /// (their ids appended to `lanes_out` if given).
  Polyline route_path(const VehicleInfo& v, double needed_m,
                      std::vector<std::string>* lanes_out = nullptr) {
    Polyline path(polyline(v.lane_id).points());
    if (lanes_out != nullptr) lanes_out->push_back(v.lane_id);
    const LaneInfo& first = lane_info(v.lane_id);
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
    for (int hops = 0; hops < 12 && path.length() < needed_m && ei + 1 < n; ++hops) {
      const LinkInfo* link = link_to_edge(cur, v.route[static_cast<std::size_t>(ei) + 1]);
      if (link == nullptr) break;
      cur = link->via_lane.empty() ? link->to_lane : link->via_lane;
      if (link->via_lane.empty()) ++ei;
      path.append(polyline(cur).points());
      if (lanes_out != nullptr) lanes_out->push_back(cur);
    }
    return path;
  }

  /// The ego's body as far as predictions of the vehicles behind it need it.
  struct EgoBody {
    Vec2 rear_bumper;
    double yaw_rad = 0.0;
    double width_m = 1.8;
  };

  /// Arc length on `path` beyond which a vehicle there (centre at s_c, lateral offset d_m) would
  /// run into the ego from behind: the ego's rear bumper minus kFollowGap_m and half the vehicle's
  /// length; +inf unless the ego is ahead on the path, heading the same way. The vehicle is
  /// predicted to stop there instead of driving through the ego (SUMO's followers brake for it).
  double follow_cap(const Polyline& path, double s_c, double d_m, const VehicleInfo& v,
                    const EgoBody& ego, double reach_m) const {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    const auto p = path.project(ego.rear_bumper, s_c, s_c + reach_m);
    if (p.s_m <= s_c || p.s_m > s_c + reach_m) return kInf;
    if (std::abs(p.d_m - d_m) > 0.5 * (ego.width_m + v.width_m) + kFollowLateral_m) return kInf;
    if (std::cos(path.segment_yaw(p.segment) - ego.yaw_rad) < kFollowAlignedCos) return kInf;
    return std::max(s_c, p.s_m - kFollowGap_m - 0.5 * v.length_m);
  }

  /// Whether SUMO shows the ego (on `lane_id`, rear bumper at `rear`) to a vehicle whose lanes
  /// ahead are `path_lanes`: the ego's lane is one of them, or a junction-internal lane leading
  /// into one, or the ego's rear still lies on one (SUMO's partial lane occupation).
  bool sees_ego(const std::vector<std::string>& path_lanes, const std::string& lane_id,
                const Vec2& rear) {
    const auto on_path = [&](const std::string& l) {
      return std::find(path_lanes.begin(), path_lanes.end(), l) != path_lanes.end();
    };
    if (on_path(lane_id)) return true;
    for (const std::string& l : path_lanes) {
      const Polyline& pl = polyline(l);
      if (!pl.valid()) continue;
      const auto proj = pl.project(rear);
      if (proj.s_m >= 0.0 && proj.s_m <= pl.length() &&
          std::abs(proj.d_m) < 0.5 * lane_info(l).width_m) {
        return true;
      }
    }
    if (!lane_info(lane_id).internal) return false;
    for (const LinkInfo& link : links(lane_id)) {
      if (on_path(link.to_lane) || (!link.via_lane.empty() && on_path(link.via_lane))) return true;
    }
    return false;
  }

  /// `ego_lane`: the lane SUMO has the ego on ("" off the network); `sublanes`: SUMO's sublane
  /// model is on (then vehicles in a neighbouring lane may see an ego straddling into theirs).
  world::Obstacle vehicle_obstacle(const VehicleInfo& v, const EgoBody& ego,
                                   const std::string& ego_lane, bool sublanes) {
    world::Obstacle o;
    o.id = v.id;
    o.shape = geometry::oriented_box({0.0, 0.0, 0.0}, v.length_m, v.width_m);
    o.prediction_dt_s = options.prediction_dt_s;
    o.speed_mps = v.speed_mps;
    const Vec2 c = v.front.position() - 0.5 * v.length_m * v.front.heading();
    const Pose2 centre{c.x(), c.y(), v.front.yaw_rad};
    if (!v.is_person && v.stopped && std::abs(v.speed_mps) < kStaticSpeed_mps) {
      o.is_static = true;
      o.predicted = {centre};
      return o;
    }
    // Constant speed along the lane and route; off the lanes (or without a route) straight on.
    const double horizon_m =
        std::abs(v.speed_mps) * options.prediction_steps * options.prediction_dt_s;
    Polyline path;
    double s0 = 0.0;
    double d = 0.0;
    bool against_lane = false;  // SUMO's opposite-direction overtaking: on a lane of the other way
    std::vector<std::string> path_lanes;
    if (!v.is_person && !v.lane_id.empty() && !v.route.empty()) {
      const Polyline& own = polyline(v.lane_id);
      if (own.valid()) {
        const auto here = own.project(c);
        against_lane = here.distance_m < kOnLane_m &&
                       std::cos(own.segment_yaw(here.segment) - v.front.yaw_rad) < kAgainstLaneCos;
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
        // At least kSeesAhead_m ahead: also where a slow vehicle's lanes meet the ego's.
        path = route_path(v, v.lane_pos_m + std::max(horizon_m, kSeesAhead_m) + v.length_m,
                          &path_lanes);
        if (path.valid()) {
          const auto proj = path.project(c, v.lane_pos_m - v.length_m - 10.0, v.lane_pos_m + 10.0);
          if (proj.distance_m < kOnLane_m) {
            s0 = proj.s_m;
            d = proj.d_m;
          } else {
            path = Polyline();
          }
        }
      }
    }
    if (!path.valid()) path = Polyline({c, c + (horizon_m + 10.0) * v.front.heading()});
    // Whether SUMO's car following sees the ego ahead (sees_ego). Without sublanes SUMO knows
    // only the lane it maps the ego onto; with them a straddling ego is also seen from the
    // neighbour lane (sim::NeighbourLaneVisibility), so every vehicle counts. A vehicle that
    // drives the wrong way up its lane overtakes by its own rules and does not follow the ego.
    o.reacts_to_ego = !against_lane && (sublanes || ego_lane.empty() ||
                                        sees_ego(path_lanes, ego_lane, ego.rear_bumper));
    const double cap = v.speed_mps > 0.0 && o.reacts_to_ego
                           ? follow_cap(path, s0, d, v, ego, horizon_m + v.length_m)
                           : std::numeric_limits<double>::infinity();
    o.predicted.reserve(static_cast<std::size_t>(options.prediction_steps) + 1);
    for (int k = 0; k <= options.prediction_steps; ++k) {
      const double s = std::min(s0 + v.speed_mps * k * options.prediction_dt_s, cap);
      o.predicted.push_back(path.pose_at(s, d));
    }
    o.predicted.front() = centre;
    return o;
  }

  const std::vector<world::Obstacle>& shape_obstacles() {
    if (!static_shapes) {
      static_shapes.emplace();
      for (const ShapeInfo& s : bridge.shapes(options.static_shape_types)) {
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
        o.prediction_dt_s = options.prediction_dt_s;
        static_shapes->push_back(std::move(o));
      }
    }
    return *static_shapes;
  }

  // --- driving area

  /// Adds lane `id` starting at chain arc length `start_s` (m), clipped to [lo, hi].
  void add_area_lane(std::vector<AreaPiece>& out, std::unordered_set<std::string>& seen,
                     const std::string& id, double start_s, double lo, double hi, bool join_start,
                     bool join_end) {
    if (!seen.insert(id).second) return;
    const double len = polyline(id).length();
    const double a = std::max(0.0, lo - start_s);
    const double b = std::min(len, hi - start_s);
    // Slivers left by the reach are dropped; short lanes inside the reach are kept whole (a short
    // junction lane must not leave a gap).
    const bool whole = a <= 0.0 && b >= len;
    if (b - a < (whole ? Polyline::kMinSpacing_m : 0.5)) return;
    out.push_back({id, a, b, join_start && a <= 1e-9, join_end && b >= len - 1e-9});
  }

  std::vector<AreaPiece> route_area(const Chain& c, double lo, double hi) {
    std::vector<AreaPiece> out;
    std::unordered_set<std::string> seen;
    const int n = static_cast<int>(c.pieces.size());
    for (int k = 0; k < n; ++k) {
      const Piece& p = c.pieces[static_cast<std::size_t>(k)];
      if (p.s0 > hi || p.s0 + p.length < lo) continue;
      add_area_lane(out, seen, p.lane, p.s0, lo, hi, k > 0, k + 1 < n);
      if (p.internal) continue;
      // Every lane of this edge that continues the route, and its junction lanes (also behind
      // the ego, so that an ego straddling two lanes stays inside the area).
      const int ei = p.edge_index;
      const bool last = ei + 1 >= static_cast<int>(route.size());
      const double junction_s = p.s0 + p.length;
      for (const std::string& l : lanes(route[static_cast<std::size_t>(ei)])) {
        if (!allows(lane_info(l), vclass)) continue;
        std::vector<const LinkInfo*> onward;
        if (!last) {
          for (const LinkInfo& link : links(l)) {
            if (edge_of(link.to_lane) == route[static_cast<std::size_t>(ei) + 1])
              onward.push_back(&link);
          }
        }
        if (!last && onward.empty() && l != p.lane) continue;
        add_area_lane(out, seen, l, p.s0, lo, hi, k > 0, !onward.empty());
        for (const LinkInfo* link : onward) {
          double s = junction_s;
          for (const std::string& via : via_chain(*link)) {
            add_area_lane(out, seen, via, s, lo, hi, true, true);
            s += polyline(via).length();
          }
        }
      }
    }
    return out;
  }

  /// A blocking static obstacle: its arc-length range on the chain (m) and the chain piece.
  struct Blocker {
    double s_min = 0.0;
    double s_max = 0.0;
    int piece = 0;
  };

  std::vector<Blocker> blockers(const Chain& c, const std::vector<world::Obstacle>& obstacles,
                                double s_rear, double s_front, const Vec2& ego_pos) {
    std::vector<Blocker> out;
    const double lo = s_rear - kPassingBehind_m;
    const double hi = s_front + kPassingLookahead_m;
    for (const world::Obstacle& o : obstacles) {
      if (!o.is_static) continue;
      const Polygon fp = world_footprint(o);
      if (fp.vertices.empty()) continue;
      if ((fp.vertices.front() - ego_pos).norm() > kPassingLookahead_m + 60.0) continue;
      double s_min = std::numeric_limits<double>::infinity();
      double s_max = -s_min;
      double d_min = s_min;
      double d_max = -s_min;
      for (const Vec2& v : fp.vertices) {
        const auto proj = c.line.project(v, lo - 10.0, hi + 10.0);
        s_min = std::min(s_min, proj.s_m);
        s_max = std::max(s_max, proj.s_m);
        d_min = std::min(d_min, proj.d_m);
        d_max = std::max(d_max, proj.d_m);
      }
      if (s_max < lo || s_min > hi) continue;
      const double s_mid = 0.5 * (s_min + s_max);
      int piece = -1;
      for (int k = 0; k < static_cast<int>(c.pieces.size()); ++k) {
        const Piece& p = c.pieces[static_cast<std::size_t>(k)];
        if (s_mid >= p.s0 && s_mid <= p.s0 + p.length) piece = k;
      }
      if (piece < 0 || c.pieces[static_cast<std::size_t>(piece)].internal) continue;
      const double hw = 0.5 * lane_info(c.pieces[static_cast<std::size_t>(piece)].lane).width_m;
      const double overlap = std::min(d_max, hw) - std::max(d_min, -hw);
      if (overlap > kBlockingOverlap_m) out.push_back({s_min, s_max, piece});
    }
    return out;
  }

  /// Passing lanes for the blockers: the adjacent same-direction lanes of the blocked lane, else
  /// (allow_opposite_lane) its opposite lane, each around the blocker within [lo, hi].
  void add_passing(std::vector<AreaPiece>& area, const Chain& c, const std::vector<Blocker>& blocks,
                   double lo, double hi, std::set<std::string>& opened) {
    std::unordered_set<std::string> seen;
    for (const AreaPiece& a : area) seen.insert(a.lane);
    for (const Blocker& b : blocks) {
      const Piece& p = c.pieces[static_cast<std::size_t>(b.piece)];
      const LaneInfo& x = lane_info(p.lane);
      const auto& edge = lanes(x.edge_id);
      // Quantised so that the area stays cached while the blocker stays where it is.
      const double a_s =
          std::max(lo, kAreaQuantum_m * std::floor((b.s_min - kPassingMargin_m) / kAreaQuantum_m));
      const double b_s =
          std::min(hi, kAreaQuantum_m * std::ceil((b.s_max + kPassingMargin_m) / kAreaQuantum_m));
      if (b_s <= a_s) continue;
      std::vector<std::string> same;
      for (int di : {1, -1}) {
        const int idx = x.index + di;
        if (idx < 0 || idx >= static_cast<int>(edge.size())) continue;
        const std::string& l = edge[static_cast<std::size_t>(idx)];
        if (allows(lane_info(l), vclass)) same.push_back(l);
      }
      if (!same.empty()) {
        for (const std::string& l : same) {
          opened.insert(l);
          add_area_lane(area, seen, l, p.s0, a_s, b_s, false, false);
        }
        continue;
      }
      if (!options.allow_opposite_lane) continue;
      const std::string o = opposite_lane(p.lane);
      if (o.empty()) continue;
      // Map the chain range onto the opposite lane's own arc length (it runs the other way).
      const Polyline& ol = polyline(o);
      const double s_a = ol.project(c.line.point_at(a_s)).s_m;
      const double s_b = ol.project(c.line.point_at(b_s)).s_m;
      opened.insert(o);
      if (seen.insert(o).second) {
        const double a = std::clamp(std::min(s_a, s_b), 0.0, ol.length());
        const double e = std::clamp(std::max(s_a, s_b), 0.0, ol.length());
        if (e - a >= 0.5) area.push_back({o, a, e, false, false});
      }
    }
  }

  /// Keeps last cycle's passing lanes that the ego still overlaps (it may not have returned yet):
  /// any point of its axis, widened by the radius of a 3-circle cover plus a margin, on the lane.
  void keep_overlapped_passing(std::vector<AreaPiece>& area, const Pose2& rear_axle,
                               const geometry::VehicleShape& shape, std::set<std::string>& opened) {
    std::unordered_set<std::string> seen;
    for (const AreaPiece& a : area) seen.insert(a.lane);
    const double radius = std::hypot(shape.length_m / 6.0, 0.5 * shape.width_m) + 0.3;
    for (const std::string& l : passing_lanes) {
      if (opened.count(l) != 0) continue;
      const Polyline& pl = polyline(l);
      const double reach = 0.5 * lane_info(l).width_m + radius;
      std::optional<Polyline::Projection> hit;
      for (int k = 0; k <= 4; ++k) {
        const double x = -shape.rear_overhang_m + shape.length_m * k / 4.0;
        const auto proj = pl.project(geometry::to_world(rear_axle, Vec2(x, 0.0)));
        if (std::abs(proj.d_m) < reach && proj.s_m >= 0.0 && proj.s_m <= pl.length()) hit = proj;
      }
      if (!hit) continue;
      opened.insert(l);
      if (!seen.insert(l).second) continue;
      // The lane's direction relative to the ego decides which way "ahead" is along it.
      const bool along = std::cos(pl.segment_yaw(hit->segment) - rear_axle.yaw_rad) >= 0.0;
      const double s_q = kAreaQuantum_m * std::round(hit->s_m / kAreaQuantum_m);
      const double a = std::clamp(s_q - (along ? 2.0 : 4.0) * kAreaQuantum_m, 0.0, pl.length());
      const double b = std::clamp(s_q + (along ? 4.0 : 2.0) * kAreaQuantum_m, 0.0, pl.length());
      if (b - a >= 0.5) area.push_back({l, a, b, false, false});
    }
  }

  std::vector<Polygon> area_polygons(const std::vector<AreaPiece>& pieces) {
    std::vector<Polygon> strips;
    for (const AreaPiece& a : pieces) {
      const std::vector<Vec2> centre = polyline(a.lane).clip(a.s0, a.s1);
      const LaneInfo& info = lane_info(a.lane);
      const double w =
          info.width_m + 2.0 * (kStripInflation_m + (info.internal ? kJunctionInflation_m : 0.0));
      const double es = a.join_start ? kStripJoin_m : 0.0;
      const double ee = a.join_end ? kStripJoin_m : 0.0;
      Polygon strip = lane_strip(centre, w, es, ee);
      if (strip.vertices.size() >= 3 && geometry::is_simple(strip)) {
        strips.push_back(std::move(strip));
      } else {
        for (Polygon& piece : lane_strip_pieces(centre, w, es, ee))
          strips.push_back(std::move(piece));
      }
    }
    return lane_union(strips);
  }

  // --- the cycle

  world::Snapshot build(const EgoTrack& track, Stats& stats) {
    const auto t0 = Clock::now();
    stats = Stats{};
    world::Snapshot snap;
    snap.time_s = bridge.time_s();
    snap.ego.pose = track.rear_axle;
    snap.ego.speed_mps = track.speed_mps;
    snap.ego.accel_mps2 = track.accel_mps2;
    snap.ego.yaw_rate_radps = track.yaw_rate_radps;
    snap.ego.past_poses = track.past_poses;
    snap.ego.past_dt_s = track.past_dt_s;
    snap.ego.shape = track.shape;
    snap.ego.limits = track.limits;

    if (!subscribed || ego_id != track.id) {
      bridge.subscribe_neighbours(track.id, options.neighbour_radius_m);
      subscribed = true;
    }
    const VehicleInfo info = bridge.vehicle(track.id);
    const double front_len = track.shape.length_m - track.shape.rear_overhang_m;
    const Vec2 rear = track.rear_axle.position();
    const Vec2 front = rear + front_len * track.rear_axle.heading();
    localise(info, front);
    stats.ego_lane = lane;

    // Obstacles.
    const auto t_obs = Clock::now();
    const std::vector<VehicleInfo> neighbours = bridge.neighbours(track.id);
    const EgoBody body{rear - track.shape.rear_overhang_m * track.rear_axle.heading(),
                       track.rear_axle.yaw_rad, track.shape.width_m};
    std::unordered_map<std::string, double> neighbour_speed;
    snap.obstacles.reserve(neighbours.size() + 8);
    for (const VehicleInfo& v : neighbours) {
      neighbour_speed[v.id] = v.speed_mps;
      snap.obstacles.push_back(vehicle_obstacle(v, body, info.lane_id, sublanes()));
    }
    for (const world::Obstacle& o : shape_obstacles()) snap.obstacles.push_back(o);
    stats.obstacles_ms = ms_since(t_obs);

    // The reference chain around the ego.
    const double ahead_m = std::max(options.area_ahead_min_m,
                                    std::max(track.speed_mps, 0.0) * kAheadTime_s + kAheadExtra_m);
    const double behind_m = options.area_behind_m;
    const double local_rear = polyline(lane).project(rear).s_m;
    const Chain chain = build_chain(behind_m + kAreaQuantum_m + 10.0 - local_rear,
                                    local_rear + ahead_m + kAreaQuantum_m + 10.0);
    const Piece& cur = chain.pieces[static_cast<std::size_t>(chain.current)];
    const double win_lo = cur.s0 - 40.0;
    const double win_hi = cur.s0 + cur.length + 40.0;
    const double s_rear = chain.line.project(rear, win_lo, win_hi).s_m;
    const double s_front = chain.line.project(front, win_lo, win_hi).s_m;
    // Reach, rounded outwards relative to the current lane's start (stable cache key).
    const auto quantise_down = [&](double s) {
      return cur.s0 + kAreaQuantum_m * std::floor((s - cur.s0) / kAreaQuantum_m);
    };
    const auto quantise_up = [&](double s) {
      return cur.s0 + kAreaQuantum_m * std::ceil((s - cur.s0) / kAreaQuantum_m);
    };
    const double q_lo = quantise_down(s_rear - behind_m);
    const double q_hi = quantise_up(s_rear + ahead_m);

    // Driving area: the route's lanes, passing lanes, cached union.
    const auto t_area = Clock::now();
    std::vector<AreaPiece> area = route_area(chain, q_lo, q_hi);
    std::set<std::string> opened;
    if (options.allow_passing) {
      const auto blocks = blockers(chain, snap.obstacles, s_rear, s_front, rear);
      add_passing(area, chain, blocks, q_lo, q_hi, opened);
      keep_overlapped_passing(area, track.rear_axle, track.shape, opened);
    }
    passing_lanes = opened;
    stats.passing = !opened.empty();
    stats.area_lanes = static_cast<int>(area.size());
    if (area != area_key || area_rings.empty()) {
      area_rings = area_polygons(area);
      area_key = area;
    } else {
      stats.area_cached = true;
    }
    stats.area_ms = ms_since(t_area);

    // Reference line over the area's length.
    const double ref_lo = std::max(0.0, s_rear - behind_m);
    const double ref_hi = std::min(chain.line.length(), q_hi);
    std::vector<Vec2> ref = densify(chain.line.clip(ref_lo, ref_hi), kReferenceSpacing_m);
    if (ref.size() < 2) {  // past the end of the route: straight on
      const Vec2 h = track.rear_axle.heading();
      ref = densify({rear - behind_m * h, rear + ahead_m * h}, kReferenceSpacing_m);
    }
    snap.area.reference.points = std::move(ref);
    snap.area.rings = area_rings;
    if (snap.area.rings.empty()) {  // nothing of the route in reach: a lane-wide box
      const Vec2 h = track.rear_axle.heading();
      const Vec2 mid = rear + 0.5 * (ahead_m - behind_m) * h;
      snap.area.rings.push_back(geometry::oriented_box({mid.x(), mid.y(), track.rear_axle.yaw_rad},
                                                       ahead_m + behind_m, 3.5));
    }

    // Driving mode.
    const LaneInfo& current_lane = lane_info(lane);
    snap.mode.desired_speed_mps = std::min(options.desired_speed_mps, current_lane.max_speed_mps);
    std::vector<LimitAhead> limits;
    std::vector<LinkAhead> links_ahead;
    for (int k = chain.current; k < static_cast<int>(chain.pieces.size()); ++k) {
      const Piece& p = chain.pieces[static_cast<std::size_t>(k)];
      if (p.s0 > ref_hi) break;
      if (k > chain.current) limits.push_back({p.s0 - s_front, lane_info(p.lane).max_speed_mps});
      const double end_s = p.s0 + p.length;
      if (!p.out || end_s > ref_hi) continue;
      LinkAhead l;
      l.key = p.lane;
      l.via_lane = p.out->via_lane;
      l.junction = junction_of_internal_lane(!p.out->via_lane.empty() ? p.out->via_lane : p.lane);
      l.state = p.out->state;
      for (const LinkInfo& fresh : bridge.links(p.lane)) {  // the signal state of this step
        if (fresh.to_lane == p.out->to_lane && fresh.via_lane == p.out->via_lane)
          l.state = fresh.state;
      }
      l.stop_s_m = end_s - ref_lo;
      links_ahead.push_back(std::move(l));
    }
    const double comfort_decel = 0.5 * track.limits.max_decel_mps2;
    snap.mode.speed_limit_mps =
        speed_limit_ahead(current_lane.max_speed_mps, limits, comfort_decel);
    const ManeuverEgo me{snap.time_s, s_front - ref_lo, track.speed_mps,
                         track.limits.max_decel_mps2};
    const FoeCheck foe = [&](const LinkAhead& link) {
      if (link.via_lane.empty()) return false;
      for (const auto& [id, dist] :
           bridge.foes_approaching(link.via_lane, options.stop_gap_s * kFoeSpeedMax_mps)) {
        if (id == track.id) continue;
        double v = 0.0;
        const auto it = neighbour_speed.find(id);
        if (it != neighbour_speed.end()) {
          v = it->second;
        } else {
          try {
            v = bridge.vehicle(id).speed_mps;
          } catch (const Error&) {
            continue;
          }
        }
        if (v < kStaticSpeed_mps) continue;  // standing foes are obstacles, not approaching
        if (dist / v < options.stop_gap_s) return true;
      }
      return false;
    };
    snap.mode.stop_line = maneuver.stop_line(links_ahead, me, foe);
    snap.mode.lateral_bias_m = 0.0;
    stats.total_ms = ms_since(t0);
    return snap;
  }

  std::vector<std::string> route_ahead(const std::string& id) const {
    if (id == ego_id && !route.empty()) {
      return {route.begin() + edge_index, route.end()};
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
  return impl_->opposite_lane(lane_id);
}

}  // namespace swarmdrive::sumo
