#include "swarmdrive/sumo/route_tracker.hpp"

#include <algorithm>
#include <limits>

#include "swarmdrive/common/error.hpp"

namespace swarmdrive::sumo {
namespace {

constexpr int kMaxViaHops = 8;       ///< internal lanes of one link followed at most (loop guard)
constexpr int kMaxLocaliseHops = 6;  ///< lanes the target lane moves on per cycle at most

}  // namespace

std::optional<std::pair<LinkInfo, ChainPiece>> RouteTracker::next_piece(const ChainPiece& p) {
  const int target = p.edge_index + 1;
  if (target >= static_cast<int>(route_.size())) return std::nullopt;
  const LinkInfo* link = net_.link_to_edge(p.lane, route_[static_cast<std::size_t>(target)]);
  if (link == nullptr) return std::nullopt;
  ChainPiece n;
  n.internal = !link->via_lane.empty();
  n.lane = n.internal ? link->via_lane : link->to_lane;
  n.edge_index = n.internal ? p.edge_index : target;
  return std::make_pair(*link, n);
}

/// A normal lane is first looked up through the links that lead to it; if none does (the ego
/// changed lanes right after a junction, or SUMO mapped it onto a lane its link does not lead
/// to), any link into p's edge serves, so that the area still covers the junction lane the ego's
/// rear is on.
std::optional<ChainPiece> RouteTracker::previous_piece(const ChainPiece& p) {
  if (auto q = previous_piece(p, true)) return q;
  return p.internal ? std::nullopt : previous_piece(p, false);
}

std::optional<ChainPiece> RouteTracker::previous_piece(const ChainPiece& p, bool exact_lane) {
  const int ei = p.internal ? p.edge_index : p.edge_index - 1;
  if (ei < 0 || ei + 1 >= static_cast<int>(route_.size())) return std::nullopt;
  const std::string& next_edge = route_[static_cast<std::size_t>(ei) + 1];
  for (const std::string& l : net_.lanes(route_[static_cast<std::size_t>(ei)])) {
    for (const LinkInfo& link : net_.links(l)) {
      if (net_.edge_of(link.to_lane) != next_edge) continue;
      if (!p.internal && exact_lane && link.to_lane != p.lane) continue;
      std::string prev = l;
      LinkInfo prev_link = link;
      std::string cur = link.via_lane;
      for (int hops = 0; hops < kMaxViaHops; ++hops) {
        const bool reached = exact_lane || p.internal ? link.to_lane == p.lane
                                                      : net_.edge_of(link.to_lane) == next_edge;
        if (cur == p.lane || (cur.empty() && reached)) {
          ChainPiece q;
          q.lane = prev;
          q.internal = net_.lane_info(prev).internal;
          q.edge_index = ei;
          q.out = prev_link;
          return q;
        }
        if (cur.empty()) break;
        const LinkInfo* next = net_.link_to_lane(cur, link.to_lane);
        if (next == nullptr) break;
        prev = cur;
        prev_link = *next;
        cur = next->via_lane;
      }
    }
  }
  return std::nullopt;
}

Chain RouteTracker::build_chain(double behind_need_m, double ahead_need_m) {
  Chain c;
  ChainPiece cur;
  cur.lane = lane_;
  cur.edge_index = edge_index_;
  cur.internal = net_.lane_info(lane_).internal;
  std::vector<ChainPiece> back;
  double acc = 0.0;
  bool route_starts = false;  // no lane leads back along the route
  for (ChainPiece p = cur;
       acc < behind_need_m && static_cast<int>(back.size()) < options_.max_chain_pieces;) {
    auto q = previous_piece(p);
    if (!q) {
      route_starts = true;
      break;
    }
    acc += net_.polyline(q->lane).length();
    back.push_back(*q);
    p = *q;
  }
  if (route_starts && acc < behind_need_m) {
    c.lead_in_m = std::min(behind_need_m - acc, options_.lead_in_max_m);
  }
  c.pieces.assign(back.rbegin(), back.rend());
  c.current = static_cast<int>(c.pieces.size());
  c.pieces.push_back(cur);
  acc = net_.polyline(cur.lane).length();
  while (acc < ahead_need_m && static_cast<int>(c.pieces.size()) < options_.max_chain_pieces) {
    auto n = next_piece(c.pieces.back());
    if (!n) break;
    c.pieces.back().out = n->first;
    acc += net_.polyline(n->second.lane).length();
    c.pieces.push_back(n->second);
  }
  // The route ends here (its last edge reached, not a missing link): a straight lead-out makes
  // up what the reach ahead still needs, so that the ego drives through its destination.
  const ChainPiece& last = c.pieces.back();
  const bool route_ends = !last.internal && last.edge_index + 1 >= static_cast<int>(route_.size());
  if (route_ends && acc < ahead_need_m) {
    c.lead_out_m = std::min(ahead_need_m - acc, options_.lead_out_max_m);
  }
  const Polyline& first = net_.polyline(c.pieces.front().lane);
  if (c.lead_in_m > 0.0 && first.valid()) {
    c.line.append(first.point_at(-c.lead_in_m));  // extrapolated along its first segment
  } else {
    c.lead_in_m = 0.0;
  }
  for (ChainPiece& p : c.pieces) {
    const auto& pts = net_.polyline(p.lane).points();
    c.line.append(pts.front());
    p.s0 = c.line.length();
    for (std::size_t i = 1; i < pts.size(); ++i) c.line.append(pts[i]);
    p.length = c.line.length() - p.s0;
  }
  const Polyline& end = net_.polyline(c.pieces.back().lane);
  if (c.lead_out_m > 0.0 && end.valid()) {
    c.line.append(end.point_at(end.length() + c.lead_out_m));  // along its last segment
  } else {
    c.lead_out_m = 0.0;
  }
  return c;
}

bool RouteTracker::accept_sumo_lane(const VehicleInfo& info) {
  if (info.lane_id.empty()) return false;
  const LaneInfo& l = net_.lane_info(info.lane_id);
  if (!allows(l, vclass_)) return false;
  const int n = static_cast<int>(route_.size());
  const int lookahead = options_.localise_edges_ahead;
  if (!l.internal) {
    for (int j = edge_index_; j < std::min(n, edge_index_ + lookahead); ++j) {
      if (route_[static_cast<std::size_t>(j)] == l.edge_id) {
        edge_index_ = j;
        lane_ = l.id;
        return true;
      }
    }
    return false;
  }
  // An internal lane counts if it leads to the next route edge from a lane of this one.
  for (int j = edge_index_; j + 1 < std::min(n, edge_index_ + lookahead); ++j) {
    for (const LinkInfo& link : net_.links(l.id)) {
      if (net_.edge_of(link.to_lane) != route_[static_cast<std::size_t>(j) + 1]) continue;
      ChainPiece p;
      p.lane = l.id;
      p.edge_index = j;
      p.internal = true;
      if (!previous_piece(p)) continue;
      edge_index_ = j;
      lane_ = l.id;
      return true;
    }
  }
  return false;
}

road::LaneReason RouteTracker::choose_lane(const VehicleInfo& info,
                                           const std::vector<VehicleInfo>& neighbours,
                                           double desired_speed_mps) {
  if (info.lane_id.empty() || info.lane_id != lane_)
    return road::LaneReason::kStay;  // off the route
  const LaneTarget::Result r =
      lane_target_.target(net_.bridge(), info, vclass_, neighbours, desired_speed_mps);
  lane_ = r.lane;
  return r.reason;
}

void RouteTracker::localise(const VehicleInfo& info, const Vec2& front) {
  if (ego_id_ != info.id || route_.empty()) {
    ego_id_ = info.id;
    route_ = info.route;
    edge_index_ = std::max(0, info.route_index);
    lane_.clear();
    if (!info.vclass.empty()) vclass_ = info.vclass;
  } else if (!info.route.empty() && info.route != route_ && info.route.back() == route_.back()) {
    // Re-routed to the same goal (e.g. Bridge::set_route): adopt if it has our edge.
    const auto it = std::find(info.route.begin(), info.route.end(),
                              route_[static_cast<std::size_t>(edge_index_)]);
    if (it != info.route.end()) {
      route_ = info.route;
      edge_index_ = static_cast<int>(it - info.route.begin());
    }
  }
  if (route_.empty()) throw SimulationError("world builder: ego '" + info.id + "' has no route");
  if (accept_sumo_lane(info)) return;
  // SUMO's lane is not on our route (e.g. the opposite lane while passing): keep our lane and
  // follow it along the route as the ego moves on.
  if (lane_.empty()) {
    double best = std::numeric_limits<double>::infinity();
    for (const std::string& l : net_.lanes(route_[static_cast<std::size_t>(edge_index_)])) {
      if (!allows(net_.lane_info(l), vclass_)) continue;
      const double d = net_.polyline(l).project(front).distance_m;
      if (d < best) {
        best = d;
        lane_ = l;
      }
    }
    if (lane_.empty()) {
      throw SimulationError("world builder: ego '" + info.id + "' is not near its route edge '" +
                            route_[static_cast<std::size_t>(edge_index_)] + "'");
    }
  }
  for (int hops = 0; hops < kMaxLocaliseHops; ++hops) {
    const Polyline& pl = net_.polyline(lane_);
    if (pl.project(front).s_m <= pl.length()) break;
    ChainPiece p;
    p.lane = lane_;
    p.edge_index = edge_index_;
    p.internal = net_.lane_info(lane_).internal;
    auto n = next_piece(p);
    if (!n) break;
    lane_ = n->second.lane;
    edge_index_ = n->second.edge_index;
  }
}

}  // namespace swarmdrive::sumo
