#pragma once
/// sumo::LaneTarget: the SUMO side of the lane choice. Once per cycle it reads the ego's best
/// lanes (Bridge::best_lanes), its edge's lanes and their vClass permissions and the neighbours
/// on them, hands the plain numbers to the road::LaneChooser (road/lane_choice.hpp) and returns the
/// target lane's id, for the route tracker to build the reference chain from.
#include <string>
#include <vector>

#include "swarmdrive/road/lane_choice.hpp"
#include "swarmdrive/sumo/bridge.hpp"

namespace swarmdrive::sumo {

class LaneTarget {
 public:
  explicit LaneTarget(const road::LaneChoiceOptions& options = {}) : chooser_(options) {}

  struct Result {
    std::string lane;  ///< the target lane (the ego's own lane when nothing calls for a change)
    road::LaneReason reason = road::LaneReason::kStay;
  };

  /// The target lane for the ego SUMO has on `ego.lane_id` (a normal lane of its route; on a
  /// junction-internal lane, or when SUMO's best lanes do not cover the ego's edge, the ego's
  /// lane with kStay). `vclass`: the ego's; `desired_speed_mps`: its wish, capped here by the
  /// lane's limit.
  Result target(const Bridge& bridge, const VehicleInfo& ego, const std::string& vclass,
                const std::vector<VehicleInfo>& neighbours, double desired_speed_mps);

  const road::LaneChoiceOptions& options() const { return chooser_.options(); }

 private:
  road::LaneChooser chooser_;
};

}  // namespace swarmdrive::sumo
