#pragma once
/// sim::CoSimulation: owns the loop. SUMO steps in process; every step the ego's surroundings
/// become a Snapshot, the ego's driver (the planner, or SUMO's own model) moves the ego, and the
/// safety monitor and recorder take note. How the run ended is a sim::Outcome (outcome.hpp).
#include <string>

#include "swarmdrive/sim/destination.hpp"
#include "swarmdrive/sim/ego_driver.hpp"
#include "swarmdrive/sim/outcome.hpp"
#include "swarmdrive/sim/recorder.hpp"
#include "swarmdrive/sim/scenario.hpp"

namespace swarmdrive::sim {

struct RunOptions {
  std::string out_dir;     ///< run folder (created)
  bool overwrite = false;  ///< replace an existing run folder
  bool stop_on_violation = false;
  bool fcd = false;             ///< also write SUMO's fcd output
  bool gui = false;             ///< sumo-gui (through libtraci) with the planner's swarms drawn in
  std::string screenshots_dir;  ///< with gui: save the view here (PNG) every screenshot_every
  int screenshot_every = 20;    ///< cycles between screenshots (>= 1)
  int snapshot_every = 0;  ///< dump snapshot + swarms every N cycles (0: never; swarmdrive only)
  Driver driver = Driver::kSwarmdrive;
  /// `--stuck-after`: the run ends as `stuck` (exit 4) once the ego has driven less than
  /// stuck_progress_m in this much simulated time (s); 0 = never.
  double stuck_after_s = 60.0;
  double stuck_progress_m = 1.0;  ///< `--stuck-progress`: what counts as progress (m)
  /// `--stuck-signal-after`: time waiting at a red or yellow signal does not count towards
  /// stuck_after_s, but one wait longer than this (s) is stuck (ProgressWatch); 0 = a wait at a
  /// signal counts like any other.
  double stuck_signal_after_s = 300.0;
  /// `--until-end`: after the ego arrived, keep SUMO's traffic running to the run's end.
  bool until_end = false;
  /// `--arrival-tolerance`: how far (m) before its arrival position the ego's front bumper may
  /// stop and still have arrived (Destination::tolerance_m).
  double arrival_tolerance_m = kArrivalTolerance_m;
};

/// Runs the scenario until the ego arrives at its destination (the end of its route, or
/// ego.goal_edge; it then leaves the simulation as SUMO's vehicles do), is stuck, or the run's
/// end comes, and returns the summary (also written to out_dir). With
/// Driver::kSumo the ego is left to SUMO and observed: the same world builder (driving area),
/// safety monitor, goal detection and recorder, no plan (snapshot_every must be 0). Bad input
/// throws InputError (before any cycle: the run folder keeps no outputs but sumo.log); a SUMO
/// failure during the run ends it with Outcome::kSimulationError.
Summary run_cosimulation(const Scenario& scenario, const RunOptions& options);

}  // namespace swarmdrive::sim
