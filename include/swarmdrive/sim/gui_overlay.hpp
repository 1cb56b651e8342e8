#pragma once
/// sim::GuiOverlay: with `--gui`, draws what the planner sees and does into sumo-gui every cycle
/// — the driving area's outline, the initial swarm (orange), the optimised swarm (green) and the
/// chosen trajectory (blue, bold), like the paper's figures 1 and 2 — and saves the view as a
/// PNG every N cycles (`--screenshots DIR`).
#include <string>

#include "swarmdrive/planner/plan.hpp"
#include "swarmdrive/sumo/bridge.hpp"
#include "swarmdrive/world/snapshot.hpp"

namespace swarmdrive::sim {

struct GuiOverlayOptions {
  std::string screenshot_dir;   ///< "" = no screenshots; else created, one PNG per N cycles
  int screenshot_every = 20;    ///< cycles between screenshots (20 × 50 ms = 1 s of sim time)
  double zoom_percent = 350.0;  ///< sumo-gui zoom while tracking the ego (%); 0 = leave it
};

class GuiOverlay {
 public:
  /// Tracks `ego` in the view. Throws InputError if the screenshot folder cannot be created.
  GuiOverlay(sumo::Bridge& bridge, std::string ego, GuiOverlayOptions options);
  /// Replaces last cycle's drawing with this plan's (plan.initial_swarm / final_swarm need
  /// Planner::plan(..., keep_swarms = true)) and requests the screenshot of this cycle, if due.
  void draw(const world::Snapshot& snapshot, const planner::Plan& plan, int cycle);
  int screenshots() const { return screenshots_; }  ///< requested so far

 private:
  /// The driving area's outline, one closed polyline per ring (stale rings removed).
  void draw_area(const std::vector<geometry::Polygon>& area);
  void draw_swarm(const std::vector<std::vector<geometry::Pose2>>& swarm, const char* prefix,
                  const sumo::Rgba& color, int layer, std::size_t& drawn);

  sumo::Bridge& bridge_;
  std::string ego_;
  GuiOverlayOptions options_;
  bool tracking_ = false;
  std::vector<geometry::Polygon> area_;  ///< the rings drawn last (redrawn only when they change)
  std::size_t initial_drawn_ = 0, final_drawn_ = 0, area_drawn_ = 0;
  int screenshots_ = 0;
};

}  // namespace swarmdrive::sim
