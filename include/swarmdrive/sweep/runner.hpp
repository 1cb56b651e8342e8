#pragma once
/// sweep::run_grid: runs the jobs of a grid as child processes, N at a time, each in its own
/// process group with its stdout+stderr in <out>/logs/<job>.log; a per-job wall-clock timeout
/// (SIGTERM, then SIGKILL after a grace period); SIGINT/SIGTERM to the sweep forwards SIGTERM to
/// the running jobs, waits for them and records them as interrupted; a job finished in an earlier
/// sweep with the same arguments is skipped (docs/sweeps.md).
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "swarmdrive/sweep/grid.hpp"
#include "swarmdrive/sweep/results.hpp"

namespace swarmdrive::sweep {

struct RunnerOptions {
  std::string out_dir;         ///< the sweep's output folder (absolute)
  std::string executable;      ///< the program each job runs (the swarmdrive executable)
  int jobs = 1;                ///< jobs at a time (>= 1)
  double timeout_s = 0.0;      ///< per-job wall-clock limit (s; 0: none)
  double kill_grace_s = 10.0;  ///< SIGTERM → SIGKILL delay (s)
  bool progress_bar = false;   ///< one redrawn line (a terminal) instead of plain lines
  /// Called with every result whenever one changes (at the start, after each job, at the end):
  /// writes jobs.csv and report.md.
  std::function<void(const std::vector<JobResult>&)> on_update;
};

struct RunOutcome {
  std::vector<JobResult> results;  ///< one per job, grid order
  bool interrupted = false;        ///< SIGINT or SIGTERM reached the sweep
};

/// Folder of a job: <out>/<job name>.
std::string job_dir(const std::string& out_dir, const Job& job);
/// Log of a job: <out>/logs/<job name>.log (outside the job folder, which `run` replaces).
std::string log_path(const std::string& out_dir, const Job& job);
/// Record of a job: <out>/logs/<job name>.json (results.hpp job_record).
std::string record_path(const std::string& out_dir, const Job& job);

/// The results a sweep would start from: finished jobs of an earlier sweep (skipped), the rest
/// pending.
std::vector<JobResult> resume_state(const Grid& grid, const RunnerOptions& options);

/// Runs the pending jobs; progress on `progress`. Throws swarmdrive::Error if a job cannot be
/// started for a reason of the sweep itself (its log cannot be written, fork fails).
RunOutcome run_grid(const Grid& grid, const RunnerOptions& options, std::ostream& progress);

}  // namespace swarmdrive::sweep
