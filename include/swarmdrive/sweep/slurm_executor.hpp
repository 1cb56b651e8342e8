#pragma once
/// The Slurm executor of a sweep (docs/sweeps.md "On a cluster (Slurm)"): submits the pending
/// jobs as one job array, waits for it (polling `scontrol show job`; an interrupt cancels it with
/// `scancel`), and collects the results from the jobs' records on the shared file system and the
/// tasks' Slurm states (`sacct` if the cluster keeps accounting, else the last poll).
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "swarmdrive/sweep/grid.hpp"
#include "swarmdrive/sweep/results.hpp"
#include "swarmdrive/sweep/slurm.hpp"
#include "swarmdrive/sweep/slurm_state.hpp"
#include "swarmdrive/sweep/task_list.hpp"

namespace swarmdrive::sweep {

struct SlurmSweep {
  std::string sweep_file;        ///< absolute sweep file
  std::string sweep_name;        ///< its stem (the array's job name)
  std::string out_dir;           ///< absolute output folder on the shared file system
  std::string executable;        ///< absolute swarmdrive executable the batch script runs
  std::string child_executable;  ///< the program each job runs (swarmdrive, or the test hook)
  double timeout_s = 0.0;        ///< per-job wall-clock limit (s; 0: none)
  double kill_grace_s = 10.0;    ///< SIGTERM → SIGKILL delay (s)
  SlurmOptions slurm;
};

/// What a submission sends: the task list (the jobs not finished earlier, in grid order), the
/// batch script and the sbatch command line.
struct Submission {
  TaskList tasks;
  std::string script;
  std::vector<std::string> sbatch;
};

/// The submission of the jobs whose `state` is not ok (resume_state). Writes nothing.
Submission prepare_submission(const Grid& grid, const std::vector<JobResult>& state,
                              const SlurmSweep& sweep);

/// Submits: refuses (InputError) while an earlier array of this output folder is still active;
/// removes the tasks' old records, writes tasks.json, sweep.sbatch, runs sbatch and writes
/// job_id. Returns the job id. Throws Error if sbatch is missing or fails.
std::string submit(const Submission& submission, const SlurmSweep& sweep);

/// The job id of the output folder's last submission ("" if none).
std::string last_job_id(const std::string& out_dir);

/// The tasks' states: from sacct if it answers, else from scontrol ("" source: neither knows).
TaskStates query_states(const std::string& job_id, std::string* source = nullptr);

/// Saves the tasks' states of job `job_id` to <out>/slurm/states.json, so that a later --collect
/// knows them after the controller has forgotten the job (and without accounting).
void save_states(const std::string& out_dir, const std::string& job_id, const TaskStates& states);

/// The states save_states wrote for `job_id` (empty if none or of another job).
TaskStates saved_states(const std::string& out_dir, const std::string& job_id);

/// The states of the output folder's last submission: query_states, else saved_states (saving
/// what the query found). `source`: "sacct", "scontrol", "states.json" or "".
TaskStates current_states(const std::string& out_dir, const std::string& job_id,
                          std::string* source = nullptr);

struct WaitResult {
  TaskStates states;         ///< the last states seen (sacct's after the end, if it answers)
  bool interrupted = false;  ///< SIGINT/SIGTERM/SIGHUP: the array was cancelled
  bool gave_up = false;      ///< slurm.wait_timeout_s passed; the array goes on
};

/// Polls the array every slurm.poll_s until no task is active (or the controller has forgotten
/// the job), printing a line on `progress` when the counts change and calling `on_change` with
/// the states. An interrupt runs `scancel <job>` and waits (at most kill_grace_s + 60 s) for the
/// tasks to end; a second one stops waiting at once.
WaitResult wait_for_array(const std::string& job_id, std::size_t tasks, const SlurmSweep& sweep,
                          std::ostream& progress,
                          const std::function<void(const TaskStates&)>& on_change = {});

/// The results of every job of the grid: its record (logs/<job>.json, written by the task) and,
/// for the tasks of `tasks`, their Slurm state (merge_task_state).
std::vector<JobResult> collect_results(const Grid& grid, const std::string& out_dir,
                                       const TaskList* tasks, const TaskStates& states);

}  // namespace swarmdrive::sweep
