#pragma once
/// The Slurm backend's options and batch script (docs/sweeps.md "On a cluster (Slurm)"): the
/// pending jobs of a sweep become one job array, `sbatch --array=0-(N-1)%max`, whose task i
/// runs `swarmdrive sweep --slurm-task <out>/slurm/tasks.json --task-index i`.
#include <string>
#include <vector>

namespace swarmdrive::sweep {

struct SlurmOptions {
  std::string partition;           ///< sbatch --partition ("": the cluster's default)
  std::string time;                ///< sbatch --time per array task, Slurm's format ("": default)
  int max_parallel = 0;            ///< array tasks running at a time (the array's %N; 0: no limit)
  std::vector<std::string> extra;  ///< more sbatch arguments, split shell-like
  std::vector<std::string> setup;  ///< shell lines of the script before the task ("module load")
  double poll_s = 5.0;             ///< state polling period while waiting (s, > 0)
  double wait_timeout_s = 0.0;     ///< stop waiting after this long (s; 0: wait until the end)
};

/// The option names set_slurm_option accepts (command line --slurm.<name>, [slurm] <name> with
/// '-' or '_').
const std::vector<std::string>& slurm_option_names();

/// Sets one option from text. `key` is a name of slurm_option_names() ('_' = '-'); `setup` adds a
/// line. Throws InputError "<what>: expected ..., got '<value>'" (`what` names the option).
void set_slurm_option(SlurmOptions& options, const std::string& key, const std::string& value,
                      const std::string& what);

/// Slurm's time formats: M, M:S, H:M:S, D-H, D-H:M, D-H:M:S, UNLIMITED, INFINITE.
bool valid_slurm_time(const std::string& text);

/// A command line split as /bin/sh would split words ('…', "…", \x; no expansion). Throws
/// InputError "<what>: ..." for an unclosed quote.
std::vector<std::string> split_shell_words(const std::string& text, const std::string& what);

/// Single-quoted for /bin/sh unless it is made of safe characters only.
std::string shell_quote(const std::string& s);

/// What the batch script needs.
struct BatchScript {
  std::string sweep_name;  ///< job name: swarmdrive-<sweep_name>
  std::string out_dir;     ///< absolute: the shared folder of the sweep
  std::string executable;  ///< absolute swarmdrive executable the tasks run
  std::string task_list;   ///< absolute tasks.json
  std::size_t tasks = 0;   ///< array size (>= 1)
};

/// The text of the batch script (bash, #SBATCH lines, setup lines, one exec).
std::string batch_script(const BatchScript& script, const SlurmOptions& options);

/// The sbatch command line: sbatch --parsable <extra...> <script>.
std::vector<std::string> sbatch_command(const SlurmOptions& options, const std::string& script);

/// Files of a submission inside the sweep's output folder.
std::string slurm_dir(const std::string& out_dir);       ///< <out>/slurm
std::string task_list_path(const std::string& out_dir);  ///< <out>/slurm/tasks.json
std::string script_path(const std::string& out_dir);     ///< <out>/slurm/sweep.sbatch
std::string job_id_path(const std::string& out_dir);     ///< <out>/slurm/job_id
std::string slurm_log_dir(const std::string& out_dir);   ///< <out>/logs/slurm (%A_%a.out)

}  // namespace swarmdrive::sweep
