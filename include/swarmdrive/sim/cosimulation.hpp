#pragma once
/// sim::CoSimulation: owns the loop. SUMO steps in process; every step the ego's surroundings
/// become a Snapshot, the planner plans, the ego is moved along the plan and the safety monitor
/// and recorder take note.
#include <string>

#include "swarmdrive/sim/recorder.hpp"
#include "swarmdrive/sim/scenario.hpp"

namespace swarmdrive::sim {

struct RunOptions {
  std::string out_dir;     ///< run folder (created)
  bool overwrite = false;  ///< replace an existing run folder
  bool stop_on_violation = false;
  bool fcd = false;  ///< also write SUMO's fcd output
  bool gui = false;
  int snapshot_every = 0;  ///< dump snapshot + swarms every N cycles (0: never)
};

/// Exit codes of `swarmdrive run` (docs/cli.md).
enum ExitCode : int {
  kExitCompleted = 0,
  kExitViolation = 1,
  kExitInvalidInput = 2,
  kExitSimulationFailure = 3,
};

/// Runs the scenario to the end and returns the summary (also written to out_dir).
Summary run_cosimulation(const Scenario& scenario, const RunOptions& options);

}  // namespace swarmdrive::sim
