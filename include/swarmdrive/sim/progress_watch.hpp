#pragma once
/// sim::ProgressWatch: tells a run whose ego no longer makes progress ("stuck") from one that
/// drives, and why it is stuck. SUMO-free (docs/outputs.md, "stuck").
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "swarmdrive/geometry/pose.hpp"
#include "swarmdrive/world/snapshot.hpp"

namespace swarmdrive::sim {

/// The ego is stuck when it has driven less than `min_progress_m` in the last `stuck_after_s`
/// seconds of simulated time (the distance is its odometer: what cycles.csv's speeds add up to),
/// not counting the time it waits at a red or yellow signal: a signal's red lasts as long as its
/// program says (netconvert's guessed programs: up to ~75 s of a 90 s cycle), SUMO's drivers wait
/// it out too. A wait at one signal longer than `signal_after_s` is stuck all the same (a signal
/// that never turns green for the ego).
class ProgressWatch {
 public:
  /// `stuck_after_s` <= 0: never stuck. `start_s`: the takeover (progress is counted from it).
  /// `signal_after_s` <= 0: a wait at a signal counts like any other.
  ProgressWatch(double stuck_after_s, double min_progress_m, double start_s,
                double signal_after_s = 0.0);
  /// After each step: the simulation time, the ego's odometer (m) and whether it waits at a red
  /// or yellow signal (its active stop line's reason). Returns true while stuck.
  bool update(double time_s, double odometer_m, bool at_signal = false);
  /// Since when (s) the ego has made no progress (the last time it had driven min_progress_m).
  double since_s() const { return since_s_; }
  /// Of the time since since_s(), how much (s) the ego waited at a signal.
  double signal_wait_s() const { return signal_wait_s_; }

 private:
  double stuck_after_s_;
  double min_progress_m_;
  double signal_after_s_;
  double since_s_;
  double since_odometer_m_ = 0.0;
  double last_time_s_;
  double signal_wait_s_ = 0.0;  ///< waited at a signal since since_s_ (s)
  double signal_run_s_ = 0.0;   ///< ... in the current uninterrupted wait (s)
};

/// Why a stuck ego does not move, from the last cycle.
enum class StuckCause {
  kNoValidTrajectory,  ///< the planner found no valid trajectory (fallback: brake)
  kBlockedByVehicle,   ///< a road user right ahead (StuckReport::vehicle)
  kSignal,             ///< waiting at a red or yellow signal's stop line
  kRightOfWay,         ///< waiting at a stop sign or yield line
  /// Standing on the destination edge close to (kShortOfDestination_m) but not at its arrival
  /// position (or not on arrivalLane): e.g. the driving area ends before it.
  kShortOfDestination,
  kUnknown,  ///< none of these (e.g. SUMO's driver standing for its own reasons)
};
/// "no_valid_trajectory", "blocked_by_vehicle", "signal", "right_of_way",
/// "short_of_destination", "unknown".
std::string_view stuck_cause_name(StuckCause cause);

/// summary.json "stuck": where, since when and why.
struct StuckReport {
  double since_s = 0.0;         ///< last progress (s)
  double time_s = 0.0;          ///< when the run was declared stuck (s)
  double x_m = 0.0, y_m = 0.0;  ///< ego rear axle
  std::string edge, lane;       ///< SUMO's edge and lane of the ego ("" off the network)
  StuckCause cause = StuckCause::kUnknown;
  std::string vehicle;    ///< with kBlockedByVehicle: the road user ahead
  std::string stop_line;  ///< the active stop line's reason ("red", "yield", ...) or ""
};

/// The nearest road user ahead of the ego: its footprint within `max_gap_m` of the ego's and its
/// centre in front of the ego's front bumper, less than a lane (half the ego's width + 1.5 m)
/// to the side. `pose`: rear axle; `front_offset_m`: rear axle → front bumper. "" if none.
std::string vehicle_ahead(const geometry::Pose2& pose, double front_offset_m, double half_width_m,
                          const world::Polygon& footprint,
                          const std::vector<std::pair<std::string, world::Polygon>>& others,
                          double max_gap_m);

/// How close (m) to its arrival position a stuck ego counts as kShortOfDestination.
inline constexpr double kShortOfDestination_m = 10.0;

/// The cause, checked in this order: the planner's last plan was a fallback (`fallback`); a
/// vehicle ahead (`vehicle`, non-empty); a stop line (red/yellow: signal; stop_sign/yield: right
/// of way); `metres_to_go` (on the destination edge) <= kShortOfDestination_m; else unknown.
StuckCause stuck_cause(bool fallback, const std::string& vehicle,
                       const std::optional<world::StopLine>& stop_line,
                       std::optional<double> metres_to_go);

}  // namespace swarmdrive::sim
