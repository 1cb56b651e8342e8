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

#include "swarmdrive/sumo/world_builder.hpp"

namespace swarmdrive::sim {

/// How the ego is handed to SUMO while it passes in the opposite lane: keepRoute 3 would map it
/// back onto its own lane (oncoming SUMO traffic would not see it), so while its footprint
/// reaches into the opposite lane it is placed with keepRoute 2 onto that lane; on the first step
/// back its SUMO route (which keepRoute 2 rewrote) is restored to the world builder's route.
class OppositeLanePassing {
 public:
  struct Placement {
    int keep_route = 3;
    std::string edge_hint;
    int lane_hint = -1;
  };
  /// Before moving the ego to `centre` (its geometric centre at the next step; width_m its
  /// width).
  Placement place(const sumo::Bridge& bridge, const sumo::WorldBuilder& world,
                  const world::Snapshot& snapshot, const geometry::Vec2& centre, double width_m);
  /// After the SUMO step: restores the route once the ego is back.
  void after_step(sumo::Bridge& bridge, const sumo::WorldBuilder& world, const std::string& ego);

  bool in_opposite_lane() const { return in_opposite_; }
  int episodes() const { return episodes_; }

 private:
  bool in_opposite_ = false;
  bool restore_route_ = false;
  int episodes_ = 0;
};

}  // namespace swarmdrive::sim
