#pragma once
/// The run folder of `swarmdrive run` (docs/outputs.md): its file names, preparing it, removing
/// the outputs of a run that failed before its first cycle, and the cycle dumps. The file names are
/// common/run_files.hpp.
#include <string>

#include "swarmdrive/planner/plan.hpp"
#include "swarmdrive/world/snapshot.hpp"

namespace swarmdrive::sim {

/// Creates the run folder. One with a summary.json or cycles.csv is an earlier run: InputError
/// naming the folder unless `overwrite`, which removes that run's files (run_files::kAll and
/// run_files::kSnapshotsDir) first. InputError if the folder cannot be created.
void prepare_out_dir(const std::string& out_dir, bool overwrite);

/// Removes the outputs of a run that failed before its first cycle (bad input found by SUMO or
/// the ego check), so the folder holds no header-only cycles.csv or empty SUMO outputs and a
/// corrected re-run needs no --overwrite. sumo.log stays: it has SUMO's explanation. Declare it
/// before the Bridge, so it runs after SUMO closed its files; it acts only while an exception
/// thrown after its construction unwinds, and not at all once disarmed.
class StartupCleanup {
 public:
  explicit StartupCleanup(std::string dir);
  ~StartupCleanup();
  StartupCleanup(const StartupCleanup&) = delete;
  StartupCleanup& operator=(const StartupCleanup&) = delete;
  void disarm() { armed_ = false; }

 private:
  std::string dir_;
  int exceptions_;
  bool armed_ = true;
};

/// Writes <out>/snapshots/cycle_NNNNNN.json: the snapshot and the plan with both swarms, for
/// replaying (`swarmdrive plan`) and the scene plots. InputError if it cannot be written.
void write_cycle_dump(const std::string& out_dir, int cycle, const world::Snapshot& snapshot,
                      const planner::Plan& plan);

}  // namespace swarmdrive::sim
