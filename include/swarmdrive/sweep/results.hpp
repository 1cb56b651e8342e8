#pragma once
/// sweep results: the status of each job, its record file (<out>/logs/<job>.json), the metrics
/// read from its summary.json, and jobs.csv (docs/sweeps.md).
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "swarmdrive/sweep/grid.hpp"

namespace swarmdrive::sweep {

enum class Status {
  ok,           ///< run exited 0, 1, 4 or 5 with a complete summary.json (whatever its outcome)
  failed,       ///< run exited otherwise (2 invalid input, 3 simulation failure, 127 not started)
                ///< or exited 0/1 without a complete summary.json
  crashed,      ///< killed by a signal the sweep did not send
  timeout,      ///< exceeded the per-job timeout (SIGTERM, SIGKILL after the grace period)
  interrupted,  ///< stopped because the sweep was interrupted (or the run itself exited 130)
  pending,      ///< not run (yet)
};

const char* to_string(Status s);
std::optional<Status> status_from_string(const std::string& s);

struct JobResult {
  Status status = Status::pending;
  /// exit code of the run; -N if it was killed by signal N; empty if it did not end
  std::optional<int> exit_code;
  double wall_s = -1.0;    ///< wall-clock time of the process (s), measured by the sweep; < 0: none
  nlohmann::json summary;  ///< the job's summary.json if complete, else null
  bool skipped = false;    ///< finished in an earlier sweep: not run again
  std::string slurm_state;  ///< Slurm backend: the array task's state ("" unknown, or local)
};

/// The JSON in the file at `path`, or null if it is missing or does not parse.
nlohmann::json read_json_file(const std::string& path);
/// The job's summary.json if it is complete (parses as an object with an "outcome"), else null.
nlohmann::json read_summary(const std::string& job_dir);

/// The status of a process that ended with waitpid status `wait_status`, given whether the sweep
/// terminated it for a timeout or an interrupt and its summary (read_summary).
Status classify(int wait_status, bool timed_out, bool interrupted, const nlohmann::json& summary);

/// The exit_code column of a waitpid status: the exit code, or -N for signal N.
int exit_code_of(int wait_status);

/// The job's record, written by the sweep before it starts the job and when it ends:
/// {"job", "args", "status", "exit_code", "wall_s"} ("running" while it runs).
nlohmann::json job_record(const Job& job, const std::vector<std::string>& args,
                          const std::string& status, const JobResult* result);

/// A finished job of an earlier sweep, if its record says ok for the same arguments and its
/// summary.json is complete with an outcome other than "interrupted"; else nullopt (run it).
std::optional<JobResult> resumable_result(const nlohmann::json& record,
                                          const std::vector<std::string>& args,
                                          const std::string& job_dir);

/// The header of jobs.csv for a grid: job, scenario, driver, density, seed, the varied keys,
/// status, exit_code, [slurm_state,] the metric columns (metric_columns()), dir. `slurm_state`:
/// the Slurm backend's column of the array tasks' states.
std::vector<std::string> jobs_csv_header(const Grid& grid, bool slurm_state = false);

/// The metric columns of jobs.csv, after exit_code and before dir (outcome ... real_time_factor,
/// swarmdrive_version, wall_s).
const std::vector<std::string>& metric_columns();

/// jobs.csv: the header and one row per job, in grid order. `dirs` are the job folders relative to
/// the sweep's output folder.
std::string jobs_csv(const Grid& grid, const std::vector<JobResult>& results,
                     const std::vector<std::string>& dirs, bool slurm_state = false);

/// A CSV file read back: the header and the rows (each padded or cut to the header's length).
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  /// index of a column, or -1
  int column(const std::string& name) const;
};
Table parse_table(const std::string& csv_text);

}  // namespace swarmdrive::sweep
