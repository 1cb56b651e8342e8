#pragma once
/// sumo::RouteTracker: the ego's route and where it is on it — the route (taken from SUMO at the
/// first build, kept while SUMO maps the ego elsewhere, re-adopted when SUMO re-routes it to the
/// same goal), the route index and the target lane, and the reference chain: the lanes behind and
/// ahead of the ego along the route, joined into one polyline.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "swarmdrive/sumo/lane_target.hpp"
#include "swarmdrive/sumo/network_cache.hpp"
#include "swarmdrive/sumo/world_options.hpp"

namespace swarmdrive::sumo {

/// One lane of the reference chain (the ego's lane, the lanes behind and ahead on the route).
struct ChainPiece {
  std::string lane;
  int edge_index = 0;  ///< route index of its edge; junction-internal: the edge before
  bool internal = false;
  double s0 = 0.0;              ///< chain arc length of the lane's start (m)
  double length = 0.0;          ///< m
  std::optional<LinkInfo> out;  ///< the link to the next piece
};

/// The lanes around the ego along the route, and their centre lines joined.
struct Chain {
  std::vector<ChainPiece> pieces;
  /// The pieces' centre lines, s = 0 at the start of the lead-in (if any), else of the first piece;
  /// the lead-out (if any) continues the last piece's.
  Polyline line;
  /// Length of the straight lead-in before the first piece, along its start direction, where
  /// no lane leads back along the route (m; WorldOptions::lead_in_max_m).
  double lead_in_m = 0.0;
  /// Length of the straight lead-out after the last piece, along its end direction, where the
  /// route ends (its last edge is the last piece; m; WorldOptions::lead_out_max_m).
  double lead_out_m = 0.0;
  int current = 0;  ///< index of the ego's piece
  const ChainPiece& ego_piece() const { return pieces[static_cast<std::size_t>(current)]; }
};

class RouteTracker {
 public:
  RouteTracker(NetworkCache& net, const WorldOptions& options)
      : net_(net), options_(options), lane_target_(options.lane_choice) {}

  /// Takes (first call, or another ego) or updates the route from SUMO's view of the ego and
  /// finds the ego's target lane from SUMO's lane or, if that is off the route, by following the
  /// previous target lane along the route past `front` (the ego's front bumper). Throws
  /// swarmdrive::SimulationError if the ego has no route or is not near its route edge.
  void localise(const VehicleInfo& info, const Vec2& front);

  /// After localise(): while SUMO has the ego on a lane of its route edge, the target lane becomes
  /// the lane choice's pick among that edge's lanes (SUMO's best lanes, permissions, the
  /// `neighbours` next to the ego; lane_target.hpp); returns why. Otherwise the target stays.
  road::LaneReason choose_lane(const VehicleInfo& info, const std::vector<VehicleInfo>& neighbours,
                               double desired_speed_mps);

  /// The chain from behind_need_m before the current lane's start to ahead_need_m past it (m),
  /// as far as the route and the links reach; where they end behind the ego, a straight lead-in
  /// makes up what is missing (up to lead_in_max_m); where the route ends ahead of it, a straight
  /// lead-out (up to lead_out_max_m).
  Chain build_chain(double behind_need_m, double ahead_need_m);

  /// The next piece along the route after `p` with the link to it; nullopt at the route's end.
  std::optional<std::pair<LinkInfo, ChainPiece>> next_piece(const ChainPiece& p);
  /// The piece before `p` on the route; nullopt where the route starts or no link leads to p.
  std::optional<ChainPiece> previous_piece(const ChainPiece& p);

  const std::string& ego_id() const { return ego_id_; }
  const std::vector<std::string>& route() const { return route_; }
  int edge_index() const { return edge_index_; }
  const std::string& lane() const { return lane_; }  ///< the ego's target lane
  const std::string& vclass() const { return vclass_; }

 private:
  std::optional<ChainPiece> previous_piece(const ChainPiece& p, bool exact_lane);
  bool accept_sumo_lane(const VehicleInfo& info);

  NetworkCache& net_;
  const WorldOptions& options_;
  std::string ego_id_;
  std::vector<std::string> route_;
  int edge_index_ = 0;
  std::string lane_;
  std::string vclass_ = "passenger";
  LaneTarget lane_target_;  ///< the lane choice, with its memory (held choices)
};

}  // namespace swarmdrive::sumo
