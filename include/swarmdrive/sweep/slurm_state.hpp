#pragma once
/// States of the tasks of a Slurm job array, from `sacct` or `scontrol show job`, and how they
/// combine with the jobs' own records into the statuses of jobs.csv (docs/sweeps.md).
#include <cstddef>
#include <map>
#include <string>

#include "swarmdrive/sweep/results.hpp"

namespace swarmdrive::sweep {

/// A task's state: its first word ("CANCELLED by 0" → "CANCELLED") and "<code>:<signal>".
struct TaskState {
  std::string state;      ///< PENDING, RUNNING, COMPLETED, FAILED, TIMEOUT, CANCELLED, ...
  std::string exit_code;  ///< as Slurm prints it ("0:0", "3:0", "0:15"); "" if not given
};
using TaskStates = std::map<std::size_t, TaskState>;  ///< by array task index

/// `sacct -j ID -P -n --format=JobID,State,ExitCode` output: lines "ID_i|STATE|c:s" (steps such
/// as ID_i.batch and other jobs are skipped; "ID_[2-7%2]" pending ranges expanded).
TaskStates parse_sacct(const std::string& text, const std::string& job_id);

/// `scontrol show job -o ID` output: one line per task (or pending range) with ArrayJobId=,
/// ArrayTaskId=, JobState=, ExitCode=.
TaskStates parse_scontrol(const std::string& text, const std::string& job_id);

/// "0-3,5,7-9%2" (or "[..]") → 0,1,2,3,5,7,8,9; false if malformed.
bool expand_task_ids(const std::string& text, std::vector<std::size_t>& out);

/// Slurm has not finished with the task (PENDING, RUNNING, CONFIGURING, COMPLETING, SUSPENDED,
/// REQUEUED, RESIZING, ...): not one of the ended states.
bool is_active_state(const std::string& state);

/// A job's result from its record alone, whatever the status it records: the status ("running"
/// → pending), exit code, wall time and, for ok, its summary (resumable_result's checks); a
/// record of other arguments or none → pending.
JobResult recorded_result(const nlohmann::json& record, const std::vector<std::string>& args,
                          const std::string& job_dir);

/// Combines a job's recorded result with its task's Slurm state (nullptr: unknown) and sets
/// slurm_state: ok stays ok; TIMEOUT, DEADLINE → timeout; CANCELLED, PREEMPTED → interrupted;
/// an active state keeps the record's status (pending while it runs); other ended states
/// (COMPLETED, FAILED, NODE_FAIL, OUT_OF_MEMORY, BOOT_FAIL, ...) keep the record's ended status, or
/// failed without one.
void merge_task_state(JobResult& result, const TaskState* state);

}  // namespace swarmdrive::sweep
