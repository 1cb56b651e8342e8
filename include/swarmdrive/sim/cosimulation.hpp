#pragma once
/// sim::CoSimulation: owns the loop. SUMO steps in process; every step the ego's surroundings
/// become a Snapshot, the planner plans, the ego is moved along the plan and the safety monitor
/// and recorder take note.
#include <string>

#include "swarmdrive/sim/recorder.hpp"
#include "swarmdrive/sim/scenario.hpp"

namespace swarmdrive::sim {

/// Who drives the ego (`swarmdrive run --driver`).
enum class Driver {
  kSwarmdrive,  ///< the PSO planner: SUMO's control of the ego is taken over
  kSumo,        ///< the baseline: SUMO's own car-following and lane changing (its vType)
};
/// "swarmdrive" or "sumo" (summary.json "driver").
const char* driver_name(Driver driver);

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
};

/// Exit codes of `swarmdrive run` (docs/cli.md).
enum ExitCode : int {
  kExitCompleted = 0,
  kExitViolation = 1,
  kExitInvalidInput = 2,
  kExitSimulationFailure = 3,
};

/// Runs the scenario to the end and returns the summary (also written to out_dir). With
/// Driver::kSumo the ego is left to SUMO and observed: the same world builder (driving area),
/// safety monitor, goal detection and recorder, no plan (snapshot_every must be 0).
Summary run_cosimulation(const Scenario& scenario, const RunOptions& options);

}  // namespace swarmdrive::sim
