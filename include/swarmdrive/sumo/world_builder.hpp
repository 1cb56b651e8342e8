#pragma once
/// sumo::WorldBuilder: SUMO state → world::Snapshot (obstacles with predictions, driving area as
/// the CGAL union of the route's lane polygons, reference line, driving mode from the maneuver
/// layer). Holds per-run state (e.g. stop-sign phases). build() orchestrates the parts, each in a
/// file of its own: NetworkCache (lanes, links, opposite lanes), RouteTracker (route, target lane,
/// reference chain), ObstaclePredictor, DrivingAreaBuilder (with its cache), DrivingModeBuilder.
#include <memory>
#include <string>
#include <vector>

#include "swarmdrive/sumo/bridge.hpp"
#include "swarmdrive/sumo/world_options.hpp"
#include "swarmdrive/world/snapshot.hpp"

namespace swarmdrive::sumo {

/// What the co-simulation tracks of the ego between cycles.
struct EgoTrack {
  std::string id;
  Pose2 rear_axle;  ///< current rear-axle pose
  double speed_mps = 0.0;
  double accel_mps2 = 0.0;
  double yaw_rate_radps = 0.0;
  std::vector<Pose2> past_poses;  ///< at −k·past_dt_s, oldest first
  double past_dt_s = 0.3;
  geometry::VehicleShape shape;
  world::VehicleLimits limits;
};

class WorldBuilder {
 public:
  /// Throws std::invalid_argument naming the field if `options` are not valid.
  WorldBuilder(Bridge& bridge, const WorldOptions& options);
  ~WorldBuilder();
  WorldBuilder(const WorldBuilder&) = delete;
  WorldBuilder& operator=(const WorldBuilder&) = delete;

  /// The snapshot of the current SUMO step. On the first call it subscribes to the ego's
  /// neighbours (neighbour_radius_m) and takes the ego's route from SUMO; afterwards it keeps
  /// that route (SUMO may replace it when moveToXY maps the ego onto the opposite lane) unless
  /// SUMO reports a new route to the same goal. Throws swarmdrive::SimulationError if the ego is
  /// not in the network.
  world::Snapshot build(const EgoTrack& ego);
  /// The ego's route edges from its current position on (what the area follows).
  std::vector<std::string> route_ahead(const std::string& ego) const;

  /// The opposite-direction lane next to `lane_id` (the innermost lane of the reverse edge), ""
  /// if none: the net file's <neigh> pairing (--opposites.guess), else an edge named as the
  /// reverse ("eb1"/"wb1", "east"/"west", "A_B"/"B_A", "x_in"/"x_out") whose innermost lane runs
  /// alongside in the other direction. libsumo 1.15 has no Lane/Edge getOpposite. Cached.
  std::string opposite_lane(const std::string& lane_id) const;

  /// What the last build() did and how long it took (wall clock).
  struct Stats {
    double total_ms = 0.0;
    double obstacles_ms = 0.0;  ///< neighbours + predictions
    double area_ms = 0.0;       ///< lane strips + union (≈ 0 when cached)
    bool area_cached = false;   ///< the union of the previous cycle was reused
    int area_lanes = 0;         ///< lane pieces in the area
    bool passing = false;       ///< a passing lane was added
    double lead_in_m = 0.0;     ///< straight lead-in behind the route's start (WorldOptions)
    double lead_out_m = 0.0;    ///< straight lead-out past the route's end (WorldOptions)
    bool ego_patch = false;     ///< the ego's footprint was off the lanes: a box joined the area
    std::string ego_lane;       ///< the ego's target lane
    /// Why the lane choice picked it: "stay", "route", "keep_right", "overtake" (lane_choice.hpp).
    std::string lane_reason = "stay";
  };
  const Stats& last_stats() const { return stats_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;  ///< route tracking, caches, maneuver layer (stop signs)
  Stats stats_;
};

}  // namespace swarmdrive::sumo
