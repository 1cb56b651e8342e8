#pragma once
/// sumo::ObstaclePredictor: SUMO's vehicles and shapes as world::Obstacles with predicted motion —
/// constant speed along each vehicle's lane and route (followers of the ego stop behind it),
/// straight on off the lanes, the wrong way up a lane for SUMO's opposite-direction overtakers;
/// stopped vehicles and SUMO polygons of the configured types as static obstacles.
#include <optional>
#include <string>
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

  /// Vehicle `v` as an obstacle. `ego_lane`: the lane SUMO has the ego on ("" off the network);
  /// `sublanes`: SUMO's sublane model is on (then vehicles in a neighbouring lane may see an ego
  /// straddling into theirs).
  world::Obstacle vehicle_obstacle(const VehicleInfo& v, const EgoBody& ego,
                                   const std::string& ego_lane, bool sublanes);

  /// The SUMO shapes of options.static_shape_types as static obstacles (read once).
  const std::vector<world::Obstacle>& shape_obstacles();

  /// The vehicle's lane and the lanes of its route after it, at least `needed_m` long if the
  /// route reaches that far (their ids appended to `lanes_out` if given).
  Polyline route_path(const VehicleInfo& v, double needed_m,
                      std::vector<std::string>* lanes_out = nullptr);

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
  NetworkCache& net_;
  const WorldOptions& options_;
  std::optional<std::vector<world::Obstacle>> static_shapes_;
};

}  // namespace swarmdrive::sumo
