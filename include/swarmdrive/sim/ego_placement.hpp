#pragma once
/// sim::NeighbourLaneVisibility: keeps the ego visible to traffic in a neighbouring lane. SUMO's
/// vehicles see an ego that straddles a lane boundary only with the sublane model on and after
/// the ego has been re-inserted once onto that lane (Vehicle::moveTo) on the step its footprint
/// starts to overlap it (docs/sumo_bridge.md, measured on SUMO 1.15).
#include <string>

#include "swarmdrive/sumo/bridge.hpp"

namespace swarmdrive::sim {

class NeighbourLaneVisibility {
 public:
  /// `sublanes`: the scenario runs SUMO's sublane model (otherwise re-inserting does not help).
  explicit NeighbourLaneVisibility(bool sublanes) : sublanes_(sublanes) {}

  /// After each SUMO step: if the ego's footprint (width_m) has just started to overlap the lane
  /// left or right of the lane SUMO has it on, re-insert it there. Returns true if it did.
  bool update(sumo::Bridge& bridge, const sumo::VehicleInfo& ego, double width_m);

  int reinsertions() const { return reinsertions_; }

 private:
  bool sublanes_;
  int side_ = 0;  ///< -1 right, +1 left, 0 none: the neighbour lane overlapped at the last step
  std::string lane_;
  int reinsertions_ = 0;
};

}  // namespace swarmdrive::sim
