#pragma once
/// The Slurm flow of `swarmdrive sweep --backend slurm` (docs/sweeps.md): one array task, the dry
/// run, and submit / wait / collect. The command line around it is sweep_command.cpp.
#include <functional>
#include <string>
#include <vector>

#include "swarmdrive/sweep/grid.hpp"
#include "swarmdrive/sweep/results.hpp"
#include "swarmdrive/sweep/slurm_executor.hpp"

namespace swarmdrive::cli {

/// What a Slurm sweep hands back to the command: `write` writes jobs.csv and report.md from the
/// results; `finish` writes them a last time, prints the summary and returns the exit code.
struct SweepOutput {
  std::function<void(const std::vector<sweep::JobResult>&)> write;
  std::function<int(const std::vector<sweep::JobResult>&, bool interrupted)> finish;
};

/// `sweep --slurm-task TASKS.json [--task-index N]`: one array task (`index_text` "": the index
/// is $SLURM_ARRAY_TASK_ID). Returns the task's exit code.
int slurm_task(const std::string& list_path, std::string index_text);

/// `--backend slurm --dry-run`: prints the batch script, the sbatch command and the tasks.
int slurm_dry_run(const sweep::Grid& grid, const sweep::SlurmSweep& s);

/// The Slurm backend after the checks, holding the output folder's lock: --collect, or submit
/// and (unless --no-wait) wait and collect.
int slurm_sweep_run(const sweep::Grid& grid, const sweep::SlurmSweep& s, bool collect, bool no_wait,
                    const SweepOutput& output);

}  // namespace swarmdrive::cli
