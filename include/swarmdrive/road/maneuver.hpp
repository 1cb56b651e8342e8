#pragma once
/// The maneuver layer (SUMO-free): from the links ahead on the reference path (traffic lights,
/// stop signs, yield links) it decides the driving mode's stop line, and from the lane speed
/// limits ahead the cycle's speed limit. Keeps the per-run state (stop signs completed, yield
/// links committed to).
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "swarmdrive/world/snapshot.hpp"

namespace swarmdrive::road {

/// A link (junction connection) ahead on the reference path.
struct LinkAhead {
  std::string key;        ///< the approach (incoming lane id): memory of yield decisions
  std::string junction;   ///< junction id: memory of completed stop signs
  std::string via_lane;   ///< the link's junction-internal lane ("" if none), for foe queries
  char state = 'G';       ///< SUMO link state (G g r y u s w m M o O =)
  double stop_s_m = 0.0;  ///< stop line = end of the incoming lane, arc length on the reference (m)
};

struct ManeuverOptions {
  double stop_gap_s = 4.0;      ///< yield / stop sign: go when no foe reaches the link sooner
  double stop_rest_s = 1.0;     ///< stop sign: time at rest at the line before going (s)
  double rest_speed_mps = 0.1;  ///< the ego is at rest below this speed
  double near_line_m = 4.0;     ///< stop sign: at rest within this distance before the line (m)
  double passed_tolerance_m =
      0.5;                ///< links whose line the front bumper passed by more are ignored
  double memory_s = 5.0;  ///< forget a link not seen ahead for this long (s)
  /// Yellow / red: time before the ego's braking can begin (s): the plan's frozen horizon
  /// (0.3 s) and one planning period (0.05 s). See ManeuverLayer::stop_line.
  double reaction_s = 0.35;
};

/// The ego as the maneuver layer sees it.
struct ManeuverEgo {
  double time_s = 0.0;
  double front_s_m = 0.0;  ///< front bumper's arc length on the reference line (m)
  double speed_mps = 0.0;
  double max_decel_mps2 = 4.0;
  double accel_mps2 = 0.0;  ///< the ego's acceleration now (m/s²)
  double max_jerk_mps3 = std::numeric_limits<double>::infinity();  ///< its jerk limit (m/s³)
};

/// True if a foe vehicle reaches the link within stop_gap_s.
using FoeCheck = std::function<bool(const LinkAhead&)>;

class ManeuverLayer {
 public:
  explicit ManeuverLayer(const ManeuverOptions& options = {}) : options_(options) {}

  /// The active stop line for this cycle: the first link ahead (in order of stop_s_m) that the
  /// ego must stop at — red/red-yellow ("red"), yellow ("yellow"), a stop sign not yet completed
  /// ("stop_sign": stop, be at rest >= stop_rest_s near the line, then go when no foe approaches),
  /// a yield link with an approaching foe ("yield"; a completed stop sign counts as one). Once
  /// the ego goes through a yield link within its braking distance it stays committed.
  /// A yellow the ego cannot stop for any more — its stopping distance (stop_distance() with its
  /// acceleration, jerk and decel limits after reaction_s) is longer than the gap to the line —
  /// is driven through, as SUMO's drivers do, and the ego stays committed to that link while the
  /// light turns red, as long as it still cannot stop before the line.
  std::optional<world::StopLine> stop_line(const std::vector<LinkAhead>& links,
                                           const ManeuverEgo& ego, const FoeCheck& foe_approaching);

  bool stop_sign_completed(const std::string& junction) const;
  const ManeuverOptions& options() const { return options_; }

 private:
  struct StopSign {
    double rest_since_s = -1.0;  ///< < 0: not at rest at the line
    bool completed = false;
    double last_seen_s = 0.0;
  };
  struct Commit {
    double last_seen_s = 0.0;
  };
  void forget_old(double time_s);

  ManeuverOptions options_;
  std::unordered_map<std::string, StopSign> stop_signs_;  ///< by junction
  std::unordered_map<std::string, Commit> committed_;     ///< yield links gone through, by key
};

/// A lane speed limit starting ahead.
struct LimitAhead {
  double distance_m = 0.0;  ///< from the front bumper to where the limit starts (m)
  double limit_mps = 0.0;
};

/// The cycle's speed limit (m/s): the current lane's, lowered by each lower limit v_l that starts
/// d m ahead to the braking profile sqrt(v_l² + 2·decel·d), i.e. only once the lower limit is
/// within the braking distance at decel_mps2 (> 0), reaching v_l where it starts.
double speed_limit_ahead(double current_limit_mps, const std::vector<LimitAhead>& ahead,
                         double decel_mps2);

}  // namespace swarmdrive::road
