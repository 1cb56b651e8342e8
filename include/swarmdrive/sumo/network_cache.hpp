#pragma once
/// sumo::NetworkCache: the static network as the world builder needs it — lane polylines, links
/// (topology only: the signal states of their first query), the lanes of an edge, the route link
/// from a lane to an edge, and the opposite-direction lane of a lane (the .net.xml's <neigh>
/// pairing, else a reverse-named edge alongside). Everything is cached after the first query.
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "swarmdrive/road/lane_geometry.hpp"
#include "swarmdrive/sumo/bridge.hpp"
#include "swarmdrive/sumo/net_file.hpp"
#include "swarmdrive/sumo/speed_restrictions.hpp"
#include "swarmdrive/sumo/world_options.hpp"

namespace swarmdrive::sumo {

/// Lane → <neigh lane> of a .net.xml (net/edge/lane/neigh); empty map for no network.
std::unordered_map<std::string, std::string> read_net_neighbours(const NetFile& net);

/// Candidate ids of the reverse edge of `edge` by common naming conventions ("eb1"/"wb1",
/// "east"/"west", "A_B"/"B_A", "x_in"/"x_out", "E"/"-E"), most specific first.
std::vector<std::string> reverse_edge_names(const std::string& edge);

/// How far (m) the start of lane shape `to` lies to the side of the line that continues lane
/// shape `from` past its end (along its last segment): 0 for a lane that goes straight on.
double lateral_offset_m(const std::vector<Vec2>& from, const std::vector<Vec2>& to);

/// The lane admits vClass `vclass` (an empty allow list admits every class).
bool allows(const LaneInfo& lane, const std::string& vclass);

class NetworkCache {
 public:
  NetworkCache(Bridge& bridge, const WorldOptions& options) : bridge_(bridge), options_(options) {}

  Bridge& bridge() const { return bridge_; }
  const LaneInfo& lane_info(const std::string& id) const { return bridge_.lane(id); }
  const std::string& edge_of(const std::string& lane_id) const {
    return lane_info(lane_id).edge_id;
  }
  /// The centre line the ego drives along lane `id`: SUMO's lane shape, but for a junction-
  /// internal lane that turns tighter than WorldOptions::turn_min_radius_m its widest fillet
  /// (turn_fillet.hpp). The reference chain, the ego's localisation and the area use this one.
  const Polyline& polyline(const std::string& id);
  /// SUMO's own lane shape, as SUMO's vehicles follow it (obstacle prediction): the very object
  /// polyline(id) returns unless that is a fillet.
  const Polyline& sumo_polyline(const std::string& id);
  /// The links leaving lane `id` (their states are those of the first query: use Bridge::links
  /// for this step's signal states).
  const std::vector<LinkInfo>& links(const std::string& id);
  /// The lanes of `edge`, rightmost first.
  const std::vector<std::string>& lanes(const std::string& edge);

  /// The link from `from` to route edge `target`: a straight one ("s") first; among those, the
  /// one whose lane on `target` starts nearest the line that continues `from` (lateral_offset_m:
  /// on a --ramps.guess net lane 0 of a motorway leads both straight on and, shifted 3.2 m to the
  /// side within the junction, onto the added exit lane); on a tie (0.1 m) the one keeping the
  /// lane index, else the first; nullptr if none leads there.
  const LinkInfo* link_to_edge(const std::string& from, const std::string& target);
  /// The link leaving internal lane `from` towards `to_lane` (its next internal part or the lane).
  const LinkInfo* link_to_lane(const std::string& from, const std::string& to_lane);
  /// The internal lanes of `link` in driving order.
  std::vector<std::string> via_chain(const LinkInfo& link);

  /// The outline of junction `id` as a clean simple ring (SUMO's junction shape); no vertices if
  /// SUMO gives none or it is not a simple polygon of 3 or more vertices.
  const Polygon& junction_shape(const std::string& id);

  /// The opposite-direction lane next to `lane_id`, "" if none (WorldBuilder::opposite_lane).
  std::string opposite_lane(const std::string& lane_id);

  /// SUMO's sublane model is on (option lateral-resolution > 0); read once.
  bool sublanes();

  /// The lane's speed limit (m/s) for vClass `vclass` as SUMO applies it: the per-vClass
  /// restriction of its edge's type in the .net.xml (read once from Bridge::net_file;
  /// read_speed_restrictions), else its own speed (Lane::getMaxSpeed).
  double speed_limit(const std::string& lane_id, const std::string& vclass);

 private:
  /// The innermost lane of a reverse-named edge that runs alongside `lane_id` on its left in the
  /// other direction, "" if none.
  std::string opposite_by_name(const std::string& lane_id);

  Bridge& bridge_;
  const WorldOptions& options_;
  std::unordered_map<std::string, Polyline> polylines_;
  /// SUMO's shape of the lanes whose polylines_ entry is a fillet (the others: polylines_ itself).
  std::unordered_map<std::string, Polyline> sumo_shapes_;
  std::unordered_map<std::string, std::vector<LinkInfo>> topology_;
  std::unordered_map<std::string, std::vector<std::string>> lanes_of_edge_;
  std::unordered_map<std::string, std::string> opposites_;
  std::unordered_map<std::string, Polygon> junction_shapes_;
  std::optional<std::unordered_map<std::string, std::string>> net_neighbours_;
  std::optional<bool> sublanes_on_;
  std::optional<SpeedRestrictions> restrictions_;
};

}  // namespace swarmdrive::sumo
