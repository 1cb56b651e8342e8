#pragma once
/// sumo::DrivingAreaBuilder: the driving area as the union of lane strips — the route's lanes
/// around the ego (every lane of a route edge that continues the route, with its junction lanes,
/// and the shapes of those junctions: WorldOptions::junction_area),
/// passing lanes around static blockers (the adjacent same-direction lane, else the opposite
/// lane), the passing lanes the ego still overlaps; the union is reused while its pieces stay the
/// same. The ego's footprint is always inside: where the lanes stop behind the route's start the
/// chain's lead-in continues them (past the route's end its lead-out), and a footprint SUMO put
/// partly off the lanes gets a patch.
#include <set>
#include <string>
#include <unordered_set>
#include <vector>

#include "swarmdrive/geometry/footprint.hpp"
#include "swarmdrive/sumo/network_cache.hpp"
#include "swarmdrive/sumo/route_tracker.hpp"
#include "swarmdrive/sumo/world_options.hpp"
#include "swarmdrive/world/snapshot.hpp"

namespace swarmdrive::sumo {

/// A lane part in the driving area: lane arc lengths [s0, s1] (m); s0 < 0 for the chain's
/// lead-in (the lane's first segment extended backwards), s1 > the lane's length for its lead-out
/// (the last segment extended forwards).
struct AreaPiece {
  std::string lane;
  double s0 = 0.0;
  double s1 = 0.0;
  bool join_start = false;  ///< lengthened by strip_join_m at its start (joins the lane before)
  bool join_end = false;    ///< ... at its end
  bool operator==(const AreaPiece&) const = default;
};

/// A blocking static obstacle: its arc-length range on the chain (m) and the chain piece.
struct Blocker {
  double s_min = 0.0;
  double s_max = 0.0;
  int piece = 0;
};

/// What the area is built from in one cycle.
struct AreaRequest {
  const Chain& chain;
  const std::vector<std::string>& route;
  const std::string& vclass;
  const std::vector<world::Obstacle>& obstacles;
  Pose2 rear_axle;  ///< the ego's rear-axle pose
  const geometry::VehicleShape& shape;
  double s_rear = 0.0;   ///< the ego's rear axle on the chain (m)
  double s_front = 0.0;  ///< its front bumper on the chain (m)
  double lo = 0.0;       ///< the area's reach on the chain (m), quantised
  double hi = 0.0;
  std::string sumo_lane;  ///< the lane SUMO has the ego on ("" off the network)
};

class DrivingAreaBuilder {
 public:
  DrivingAreaBuilder(NetworkCache& net, const WorldOptions& options)
      : net_(net), options_(options) {}

  /// The area's rings for this cycle (even-odd union, lane_union's convention).
  const std::vector<Polygon>& build(const AreaRequest& request);
  bool cached() const { return cached_; }  ///< the last build reused the previous union
  int lanes() const { return static_cast<int>(key_.size()); }  ///< lane pieces in the area
  bool passing() const { return !passing_lanes_.empty(); }     ///< a passing lane is open

  /// The route's lanes along the chain within chain arc lengths [lo, hi] (m), and the lanes of
  /// their edges in `ego_lanes` (where the ego is, though they may leave the route).
  std::vector<AreaPiece> route_area(const Chain& c, const std::vector<std::string>& route,
                                    const std::string& vclass, double lo, double hi,
                                    const std::unordered_set<std::string>& ego_lanes = {});
  /// `sumo_lane` and every lane of its edge (of a junction-internal lane: of the edges it leads
  /// to) that the ego's 3-circle cover, widened by ego_lane_margin_m, reaches into at one of five
  /// points of its axis: the lanes the ego is on (the one it leaves and the one it enters while
  /// it changes lanes).
  std::unordered_set<std::string> ego_lanes(const std::string& sumo_lane, const Pose2& rear_axle,
                                            const geometry::VehicleShape& shape);
  /// The static obstacles that block the chain's lane near the ego.
  std::vector<Blocker> blockers(const Chain& c, const std::vector<world::Obstacle>& obstacles,
                                double s_rear, double s_front, const Vec2& ego_pos);
  /// The strips' union as rings.
  std::vector<Polygon> area_polygons(const std::vector<AreaPiece>& pieces);
  /// The lane strips of the pieces (simple polygons; a strip that is not simple as pieces),
  /// preceded by the shape of each junction of an internal-lane piece (WorldOptions::
  /// junction_area); an internal lane driven along its fillet (NetworkCache::polyline) adds the
  /// strip of SUMO's own shape too.
  std::vector<Polygon> area_strips(const std::vector<AreaPiece>& pieces);

  /// The ego's footprint rectangle (sampled along its outline) lies inside the rings (even-odd).
  static bool footprint_inside(const std::vector<Polygon>& rings, const Pose2& rear_axle,
                               const geometry::VehicleShape& shape);
  /// The box that joins the area when the footprint is not inside: the footprint widened by
  /// ego_patch_margin_m per side and lengthened by ego_patch_ahead_m ahead.
  Polygon ego_patch(const Pose2& rear_axle, const geometry::VehicleShape& shape) const;
  bool patched() const { return patched_; }  ///< the last build added the ego patch

 private:
  /// Adds lane `id` starting at chain arc length `start_s` (m), clipped to [lo, hi] and to lane
  /// arc lengths [min_s, length + lead_out_m] (min_s < 0: on into the chain's lead-in;
  /// lead_out_m > 0: on past the lane's end into the chain's lead-out).
  void add_area_lane(std::vector<AreaPiece>& out, std::unordered_set<std::string>& seen,
                     const std::string& id, double start_s, double lo, double hi, bool join_start,
                     bool join_end, double min_s = 0.0, double lead_out_m = 0.0);
  /// Passing lanes for the blockers: the adjacent same-direction lanes of the blocked lane, else
  /// (allow_opposite_lane) its opposite lane, each around the blocker within [lo, hi].
  void add_passing(std::vector<AreaPiece>& area, const Chain& c, const std::string& vclass,
                   const std::vector<Blocker>& blocks, double lo, double hi,
                   std::set<std::string>& opened);
  /// Keeps last cycle's passing lanes that the ego still overlaps (it may not have returned yet):
  /// any point of its axis, widened by the radius of a 3-circle cover plus a margin, on the lane.
  void keep_overlapped_passing(std::vector<AreaPiece>& area, const Pose2& rear_axle,
                               const geometry::VehicleShape& shape, std::set<std::string>& opened);

  NetworkCache& net_;
  const WorldOptions& options_;
  std::vector<AreaPiece> key_;  ///< the pieces of the cached union
  std::vector<Polygon> rings_;  ///< the cached union
  bool cached_ = false;
  bool patched_ = false;                 ///< rings_ hold the ego patch (not the key's union alone)
  std::set<std::string> passing_lanes_;  ///< the passing lanes open in the last cycle
};

}  // namespace swarmdrive::sumo
