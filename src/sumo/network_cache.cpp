#include "swarmdrive/sumo/network_cache.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <utility>

#include "net_file_document.hpp"
#include "swarmdrive/common/error.hpp"
#include "swarmdrive/road/turn_fillet.hpp"

namespace swarmdrive::sumo {
namespace {

constexpr std::size_t kMaxViaLanes = 8;  ///< a link's internal lanes followed at most (loop guard)
/// Links whose lateral offsets (lateral_offset_m) differ by at most this are a tie (m).
constexpr double kLinkOffsetTie_m = 0.1;

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

double lateral_offset_m(const std::vector<Vec2>& from, const std::vector<Vec2>& to) {
  if (from.size() < 2 || to.empty()) return 0.0;
  const Vec2 end = from.back();
  const Vec2 d = end - from[from.size() - 2];
  const double n = d.norm();
  if (n <= 0.0) return (to.front() - end).norm();
  return std::abs(geometry::cross(d / n, to.front() - end));
}

bool allows(const LaneInfo& lane, const std::string& vclass) {
  return lane.allowed.empty() ||
         std::find(lane.allowed.begin(), lane.allowed.end(), vclass) != lane.allowed.end();
}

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

std::unordered_map<std::string, std::string> read_net_neighbours(const NetFile& net) {
  std::unordered_map<std::string, std::string> out;
  for (const pugi::xml_node edge : net_root(net).children("edge")) {
    for (const pugi::xml_node lane : edge.children("lane")) {
      const std::string id = lane.attribute("id").value();
      const pugi::xml_node neigh = lane.child("neigh");
      if (!id.empty() && neigh) out.emplace(id, neigh.attribute("lane").value());
    }
  }
  return out;
}

const Polyline& NetworkCache::polyline(const std::string& id) {
  auto it = polylines_.find(id);
  if (it != polylines_.end()) return it->second;
  const LaneInfo& lane = bridge_.lane(id);
  std::vector<Vec2> fillet;
  if (lane.internal && options_.turn_min_radius_m > 0.0)
    fillet = road::widest_fillet(lane.shape, options_.turn_min_radius_m);
  if (fillet.empty()) return polylines_.emplace(id, Polyline(lane.shape)).first->second;
  sumo_shapes_.emplace(id, Polyline(lane.shape));  // SUMO's own, for sumo_polyline()
  return polylines_.emplace(id, Polyline(fillet)).first->second;
}

const Polyline& NetworkCache::sumo_polyline(const std::string& id) {
  const Polyline& own = polyline(id);  // caches SUMO's shape apart only if this is a fillet
  const auto it = sumo_shapes_.find(id);
  return it == sumo_shapes_.end() ? own : it->second;
}

const std::vector<LinkInfo>& NetworkCache::links(const std::string& id) {
  auto it = topology_.find(id);
  if (it == topology_.end()) it = topology_.emplace(id, bridge_.links(id)).first;
  return it->second;
}

const std::vector<std::string>& NetworkCache::lanes(const std::string& edge) {
  auto it = lanes_of_edge_.find(edge);
  if (it == lanes_of_edge_.end()) it = lanes_of_edge_.emplace(edge, bridge_.edge_lanes(edge)).first;
  return it->second;
}

const LinkInfo* NetworkCache::link_to_edge(const std::string& from, const std::string& target) {
  const LaneInfo& own = lane_info(from);
  const auto straight = [](const LinkInfo& l) { return l.direction == "s"; };
  const LinkInfo* best = nullptr;
  double best_offset = 0.0;
  for (const LinkInfo& l : links(from)) {
    if (edge_of(l.to_lane) != target) continue;
    const LaneInfo& to = lane_info(l.to_lane);
    const double offset = lateral_offset_m(own.shape, to.shape);
    bool better = best == nullptr;
    if (!better && straight(l) != straight(*best)) {
      better = straight(l);  // a straight link first
    } else if (!better && offset < best_offset - kLinkOffsetTie_m) {
      better = true;  // then the one that continues the lane's line
    } else if (!better && offset <= best_offset + kLinkOffsetTie_m) {
      // a tie: the one keeping the lane index, else the first
      better = to.index == own.index && lane_info(best->to_lane).index != own.index;
    }
    if (better) {
      best = &l;
      best_offset = offset;
    }
  }
  return best;
}

const LinkInfo* NetworkCache::link_to_lane(const std::string& from, const std::string& to_lane) {
  for (const LinkInfo& l : links(from)) {
    if (l.to_lane == to_lane) return &l;
  }
  return nullptr;
}

std::vector<std::string> NetworkCache::via_chain(const LinkInfo& link) {
  std::vector<std::string> out;
  std::string cur = link.via_lane;
  while (!cur.empty() && out.size() < kMaxViaLanes) {
    out.push_back(cur);
    const LinkInfo* next = link_to_lane(cur, link.to_lane);
    cur = next == nullptr ? std::string() : next->via_lane;
  }
  return out;
}

std::string NetworkCache::opposite_lane(const std::string& lane_id) {
  const auto cached = opposites_.find(lane_id);
  if (cached != opposites_.end()) return cached->second;
  std::string result;
  if (!net_neighbours_) net_neighbours_ = read_net_neighbours(bridge_.net_file());
  const auto neigh = net_neighbours_->find(lane_id);
  if (neigh != net_neighbours_->end()) {
    result = neigh->second;
  } else {
    result = opposite_by_name(lane_id);
  }
  opposites_.emplace(lane_id, result);
  return result;
}

std::string NetworkCache::opposite_by_name(const std::string& lane_id) {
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
    const bool antiparallel = std::cos(yaw - mid.yaw_rad) < options_.opposite_antiparallel_cos;
    const Vec2 to_foot = ol.pose_at(proj.s_m).position() - mid.position();
    const bool on_left = geometry::cross(mid.heading(), to_foot) > 0.0;
    if (antiparallel && on_left &&
        std::abs(proj.distance_m - expected) < options_.opposite_distance_tol_m) {
      return o;
    }
  }
  return {};
}

double NetworkCache::speed_limit(const std::string& lane_id, const std::string& vclass) {
  if (!restrictions_) restrictions_ = read_speed_restrictions(bridge_.net_file());
  return restricted_speed(*restrictions_, lane_id, vclass, lane_info(lane_id).max_speed_mps);
}

const Polygon& NetworkCache::junction_shape(const std::string& id) {
  auto it = junction_shapes_.find(id);
  if (it != junction_shapes_.end()) return it->second;
  Polygon ring = road::clean_ring(Polygon{bridge_.junction_shape(id)});
  if (ring.vertices.size() < 3 || !geometry::is_simple(ring)) ring.vertices.clear();
  return junction_shapes_.emplace(id, std::move(ring)).first->second;
}

bool NetworkCache::sublanes() {
  if (!sublanes_on_) {
    double res = 0.0;
    try {
      res = std::stod(bridge_.option("lateral-resolution"));
    } catch (const std::exception&) {
      res = 0.0;  // unknown: lane-based
    }
    sublanes_on_ = res > 0.0;
  }
  return *sublanes_on_;
}

}  // namespace swarmdrive::sumo
