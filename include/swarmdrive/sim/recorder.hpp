#pragma once
/// sim::Recorder: cycles.csv (one row per cycle, flushed as it goes) and summary.json in the run
/// folder. Columns: docs/outputs.md.
#include <array>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "swarmdrive/planner/plan.hpp"
#include "swarmdrive/sim/outcome.hpp"
#include "swarmdrive/sim/phase_timer.hpp"
#include "swarmdrive/sim/progress_watch.hpp"
#include "swarmdrive/sim/safety_monitor.hpp"

namespace swarmdrive::sim {

/// One row of cycles.csv.
struct CycleRecord {
  double time_s = 0.0;
  double x = 0.0, y = 0.0, yaw_rad = 0.0;  ///< ego rear axle
  double speed_mps = 0.0, accel_mps2 = 0.0, jerk_mps3 = 0.0, yaw_rate_radps = 0.0;
  const planner::Plan* plan = nullptr;  ///< costs, valid particles, iterations, timing
  double min_clearance_m = 0.0;         ///< exact footprint distance to the nearest road user
  std::string stop_line;                ///< "" or the active stop line's reason
  int obstacles = 0;
};

/// summary.json "destination": where the ego's trip ends (sim/destination.hpp).
struct DestinationReport {
  std::string rule = "route_end";           ///< "route_end" or "goal_edge" (ego.goal_edge)
  std::string edge;                         ///< the destination edge (last known)
  std::optional<double> arrival_pos_m;      ///< arrival position along it (m), once known
  std::optional<int> arrival_lane;          ///< arrivalLane, if given
  std::optional<double> arrival_speed_mps;  ///< arrivalSpeed, if given (not a condition)
  double tolerance_m = 0.0;                 ///< the arrival test's tolerance (m)
};

struct Summary {
  std::string scenario;
  long seed = 0;
  std::string driver = "swarmdrive";      ///< who drove the ego: "swarmdrive" or "sumo" (baseline)
  Outcome outcome = Outcome::kCompleted;  ///< how the run ended (summary.json "outcome")
  bool goal_reached = false;
  /// From the ego's departure (takeover) to reaching the goal (s); none if not reached.
  std::optional<double> travel_time_s;
  std::optional<double> arrival_speed_mps;  ///< the ego's speed when it arrived (m/s)
  DestinationReport destination;
  std::optional<StuckReport> stuck;  ///< with outcome "stuck": where, since when and why
  double sim_time_s = 0.0;
  double distance_m = 0.0;
  double mean_speed_mps = 0.0;
  int collisions = 0;
  /// Smallest footprint distance to any other road user (m); NaN (JSON null) if nobody came
  /// within the neighbour radius during the run.
  double min_clearance_m = 0.0;
  double max_abs_accel_mps2 = 0.0;
  double rms_jerk_mps3 = 0.0;
  std::vector<double> plan_ms;  ///< per cycle, for mean/p50/p95/p99/max
  int cycles = 0;
  int fallback_cycles = 0;
  int budget_exceeded_cycles = 0;   ///< plans cut short by planner.time_budget_ms (anytime result)
  std::vector<SafetyEvent> events;  ///< every collision / driving-area exit episode, in order
  int off_network_cycles = 0;       ///< cycles with the ego mapped onto no SUMO lane
  double wall_s = 0.0;              ///< for the real-time factor
  std::array<double, kNumPhases> timing_s{};  ///< wall time per Phase (s), sums to wall_s
  std::string swarmdrive_version;
  std::string sumo_version;
  std::string message;  ///< why the run ended (for failures)
  /// Settings swarmdrive chose differently from the configuration (Scenario::notices), one line
  /// each; also printed to stderr at the start.
  std::vector<std::string> notices;
};

class Recorder {
 public:
  /// Creates `dir` (with parents) if needed, opens <dir>/cycles.csv (truncating it) and writes the
  /// header. Throws InputError naming the path if it cannot be created or written.
  explicit Recorder(const std::string& dir);
  /// Appends and flushes one row. Plan columns are empty when row.plan is null. Throws
  /// SimulationError if the write fails (e.g. disk full).
  void record(const CycleRecord& row);
  /// Writes <dir>/summary.json (atomically: <dir>/summary.json.tmp + rename). Throws
  /// SimulationError if it cannot be written.
  void write_summary(const Summary& summary) const;
  const std::string& dir() const { return dir_; }
  const std::string& csv_path() const { return csv_path_; }  ///< <dir>/cycles.csv

 private:
  std::string dir_;
  std::string csv_path_;
  std::ofstream csv_;
};

/// The header of cycles.csv, in column order (docs/outputs.md).
std::vector<std::string> cycle_columns();

/// p-th percentile (0..100) of values (linear interpolation between the closest ranks, i.e.
/// rank p/100·(n − 1) of the sorted values); 0 for an empty list. NaN values are ignored; p
/// outside [0, 100] or NaN throws std::invalid_argument.
double percentile(std::vector<double> values, double p);

}  // namespace swarmdrive::sim
