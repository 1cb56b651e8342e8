#pragma once
/// sumo::ObstaclePredictor: SUMO's vehicles and shapes as world::Obstacles with predicted motion —
/// constant speed along each vehicle's lane and route (followers of the ego stop behind it;
/// vehicles before a red light or behind a queue that comes to rest brake to a stop there),
/// straight on off the lanes, the wrong way up a lane for SUMO's opposite-direction overtakers;
/// stopped vehicles and SUMO polygons of the configured types as static obstacles.
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "swarmdrive/sumo/network_cache.hpp"
#include "swarmdrive/sumo/world_options.hpp"
#include "swarmdrive/world/snapshot.hpp"

namespace swarmdrive::sumo {

/// The ego's body as far as predictions of the vehicles behind it need it.
struct EgoBody {
  Vec2 rear_bumper;
  double yaw_rad = 0.0;
  double width_m = 1.8;
};

class ObstaclePredictor {
 public:
  ObstaclePredictor(NetworkCache& net, const WorldOptions& options)
      : net_(net), options_(options) {}

  /// The vehicles as obstacles, in their order. `ego_lane`: the lane SUMO has the ego on (""
  /// off the network); `sublanes`: SUMO's sublane model is on (then vehicles in a neighbouring
  /// lane may see an ego straddling into theirs). With options.predict_stops a vehicle brakes to
  /// a stop before a red light on its route (signal_stop) and behind the nearest vehicle of
  /// `vehicles` ahead of it on its path that comes to rest within the horizon (a queue, resolved
  /// from its head backwards); parked (stopped) vehicles are passed, not queued behind.
  std::vector<world::Obstacle> vehicle_obstacles(const std::vector<VehicleInfo>& vehicles,
                                                 const EgoBody& ego, const std::string& ego_lane,
                                                 bool sublanes);
  /// One vehicle alone (no queue) as vehicle_obstacles predicts it.
  world::Obstacle vehicle_obstacle(const VehicleInfo& v, const EgoBody& ego,
                                   const std::string& ego_lane, bool sublanes);

  /// The SUMO shapes of options.static_shape_types as static obstacles (read once).
  const std::vector<world::Obstacle>& shape_obstacles();

  /// The vehicle's lane and the lanes of its route after it, at least `needed_m` long if the
  /// route reaches that far (their ids appended to `lanes_out` if given).
  /// `links_out`, if given, receives the links the path takes out of normal (not internal) lanes,
  /// with the path's arc length at that lane's end.
  struct PathLink {
    double end_s_m = 0.0;  ///< arc length of the lane's end on the path (m)
    std::string from_lane;
    std::string to_lane;
    std::string via_lane;
  };
  Polyline route_path(const VehicleInfo& v, double needed_m,
                      std::vector<std::string>* lanes_out = nullptr,
                      std::vector<PathLink>* links_out = nullptr);

  /// Arc length on the vehicle's path (centre at s_c) at which it stands before the first link
  /// of `links` ahead of its front whose signal is red or red-yellow this step
  /// (signal_red_stop_decel_mps2) or yellow (signal_stop_decel_mps2), if it can stop for it at
  /// that deceleration (links it cannot stop for it passes): the link's
  /// lane end − signal_stop_offset_m − half its length; +inf if none.
  double signal_stop(const std::vector<PathLink>& links, double s_c, const VehicleInfo& v);

  /// Arc length on `path` beyond which a vehicle there (centre at s_c, lateral offset d_m) would
  /// run into the ego from behind: the ego's rear bumper minus follow_gap_m and half the
  /// vehicle's length; +inf unless the ego is ahead on the path within reach_m, heading the same
  /// way. The vehicle is predicted to stop there (SUMO's followers brake for it).
  double follow_cap(const Polyline& path, double s_c, double d_m, const VehicleInfo& v,
                    const EgoBody& ego, double reach_m) const;

  /// Whether SUMO shows the ego (on `lane_id`, rear bumper at `rear`) to a vehicle whose lanes
  /// ahead are `path_lanes`: the ego's lane is one of them, or a junction-internal lane leading
  /// into one, or the ego's rear still lies on one (SUMO's partial lane occupation).
  bool sees_ego(const std::vector<std::string>& path_lanes, const std::string& lane_id,
                const Vec2& rear);

 private:
  struct Motion;
  /// `v` on its path, with its follow cap and signal stop (no poses yet).
  Motion motion(const VehicleInfo& v, const EgoBody& ego, const std::string& ego_lane,
                bool sublanes);
  /// Stop points behind the vehicles ahead that come to rest (queues), over all of `m`.
  void resolve_queues(std::vector<Motion>& m) const;
  /// The predicted poses of `m` (and whether it comes to rest within the horizon).
  void predict_poses(Motion& m) const;
  /// This step's links leaving `lane` (with their signal states), read once per step.
  const std::vector<LinkInfo>& fresh_links(const std::string& lane);

  NetworkCache& net_;
  const WorldOptions& options_;
  double links_time_s_ = -1.0;
  std::unordered_map<std::string, std::vector<LinkInfo>> links_now_;
  std::optional<std::vector<world::Obstacle>> static_shapes_;
};

}  // namespace swarmdrive::sumo
