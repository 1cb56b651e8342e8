#pragma once
/// The task list of a Slurm submission (<out>/slurm/tasks.json): the jobs of the array, task
/// index → job, with everything a task needs to run its job exactly as the local runner would
/// (same `run` arguments, per-job timeout, log and record), so a task reads no sweep file.
#include <cstddef>
#include <iosfwd>
#include <string>
#include <vector>

#include "swarmdrive/sweep/grid.hpp"

namespace swarmdrive::sweep {

struct TaskList {
  std::string sweep_file;      ///< the sweep file, for people reading the list
  std::string out_dir;         ///< absolute output folder of the sweep
  std::string executable;      ///< the program each job runs (swarmdrive, or the test hook)
  double timeout_s = 0.0;      ///< per-job wall-clock limit (s; 0: none)
  double kill_grace_s = 10.0;  ///< SIGTERM → SIGKILL delay (s)
  std::vector<Job> jobs;       ///< task i runs jobs[i]
};

/// tasks.json text: {"sweep_file", "out_dir", "executable", "timeout_s", "kill_grace_s",
/// "tasks": [{"job", "args", "scenario", "scenario_file", "driver", "pass_driver", "density",
/// "seed", "varied", "overrides"}]} ("args" for readers; the task rebuilds them from the rest).
std::string task_list_json(const TaskList& list);

/// Reads tasks.json. Throws InputError "<path>: ..." if it is missing or malformed.
TaskList read_task_list(const std::string& path);

/// Runs task `index` of the list with the local runner (one job: its log, record and timeout;
/// SIGTERM from Slurm stops the job as an interrupt). Progress lines on `progress`. Returns the
/// task's exit code: 0 the job ran (status ok, or finished earlier), 3 it did not, 130 the task
/// was interrupted. Throws InputError for an index outside the list.
int run_task(const TaskList& list, std::size_t index, std::ostream& progress);

}  // namespace swarmdrive::sweep
