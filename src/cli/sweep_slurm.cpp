// The Slurm flow of `swarmdrive sweep` (sweep_slurm.hpp, docs/sweeps.md).
#include "sweep_slurm.hpp"

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/common/exit_code.hpp"
#include "swarmdrive/sim/options_binding.hpp"
#include "swarmdrive/sweep/runner.hpp"
#include "swarmdrive/sweep/slurm.hpp"
#include "swarmdrive/sweep/task_list.hpp"

namespace swarmdrive::cli {
namespace {

namespace fs = std::filesystem;

/// --collect, or nothing left to submit: the results from the records and the last
/// submission's task states.
int collect_sweep(const sweep::Grid& grid, const sweep::SlurmSweep& s, bool collect,
                  const SweepOutput& output) {
  if (!collect) std::cerr << "sweep: nothing to submit: every job finished earlier\n";
  std::optional<sweep::TaskList> tasks;
  if (fs::exists(sweep::task_list_path(s.out_dir))) {
    tasks = sweep::read_task_list(sweep::task_list_path(s.out_dir));
  }
  const std::string id = sweep::last_job_id(s.out_dir);
  std::string source;
  const sweep::TaskStates states =
      id.empty() ? sweep::TaskStates{} : sweep::current_states(s.out_dir, id, &source);
  if (collect) {
    std::cerr << "sweep: collecting " << s.out_dir;
    if (id.empty()) {
      std::cerr << " (no Slurm submission)\n";
    } else {
      std::cerr << " (Slurm job " << id << ", task states "
                << (source.empty() ? std::string("unknown: neither sacct nor scontrol knows it")
                                   : "from " + source)
                << ")\n";
    }
  }
  return output.finish(sweep::collect_results(grid, s.out_dir, tasks ? &*tasks : nullptr, states),
                       false);
}

}  // namespace

int slurm_task(const std::string& list_path, std::string index_text) {
  if (index_text.empty()) {
    const char* env = std::getenv("SLURM_ARRAY_TASK_ID");
    if (env == nullptr || *env == '\0') {
      throw InputError("--slurm-task: expected --task-index N or $SLURM_ARRAY_TASK_ID");
    }
    index_text = env;
  }
  const int index = sim::parse_option_value<int>("--task-index", index_text);
  if (index < 0)
    throw InputError("--task-index: expected an integer >= 0, got '" + index_text + "'");
  const sweep::TaskList list = sweep::read_task_list(list_path);
  return sweep::run_task(list, static_cast<std::size_t>(index), std::cerr);
}

int slurm_dry_run(const sweep::Grid& grid, const sweep::SlurmSweep& s) {
  sweep::RunnerOptions resume;
  resume.out_dir = s.out_dir;
  const std::vector<sweep::JobResult> state = sweep::resume_state(grid, resume);
  const sweep::Submission sub = sweep::prepare_submission(grid, state, s);
  const std::size_t n = sub.tasks.jobs.size();
  const std::string& out = s.out_dir;
  if (n == 0) {
    std::cout << "nothing to submit: all " << grid.jobs.size() << " jobs finished earlier in "
              << out << '\n';
    return to_int(ExitCode::kOk);
  }
  std::cout << "# " << sweep::script_path(out) << '\n' << sub.script << "\n# command:";
  for (const std::string& a : sub.sbatch) std::cout << ' ' << sweep::shell_quote(a);
  std::cout << "\n\n# tasks (" << sweep::task_list_path(out) << ")\n";
  for (std::size_t i = 0; i < n; ++i) {
    const sweep::Job& job = sub.tasks.jobs[i];
    std::cout << "task " << i << "  " << job.name << "  :";
    for (const std::string& a : job.run_args(sweep::job_dir(out, job))) std::cout << ' ' << a;
    std::cout << '\n';
  }
  std::cout << grid.jobs.size() << " jobs (" << n << " to submit as one array, "
            << grid.jobs.size() - n << " finished earlier) into " << out << '\n';
  return to_int(ExitCode::kOk);
}

int slurm_sweep_run(const sweep::Grid& grid, const sweep::SlurmSweep& s, bool collect, bool no_wait,
                    const SweepOutput& output) {
  sweep::RunnerOptions resume;
  resume.out_dir = s.out_dir;
  const std::vector<sweep::JobResult> state = sweep::resume_state(grid, resume);
  const sweep::Submission sub = sweep::prepare_submission(grid, state, s);
  if (collect || sub.tasks.jobs.empty()) return collect_sweep(grid, s, collect, output);
  output.write(state);
  const std::string id = sweep::submit(sub, s);
  const std::size_t n = sub.tasks.jobs.size();
  std::cerr << "sweep: submitted Slurm job " << id << ": " << n << " of " << grid.jobs.size()
            << " jobs as an array"
            << (s.slurm.max_parallel > 0
                    ? ", " + std::to_string(s.slurm.max_parallel) + " at a time"
                    : std::string())
            << ", into " << s.out_dir << '\n';
  if (no_wait) {
    std::cout << id << '\n';
    std::cerr << "sweep: collect with: swarmdrive sweep ... --backend slurm --collect --out "
              << s.out_dir << '\n';
    return to_int(ExitCode::kOk);
  }
  const auto update = [&](const sweep::TaskStates& states) {
    output.write(sweep::collect_results(grid, s.out_dir, &sub.tasks, states));
  };
  const sweep::WaitResult w = sweep::wait_for_array(id, n, s, std::cerr, update);
  if (!w.states.empty()) sweep::save_states(s.out_dir, id, w.states);
  return output.finish(sweep::collect_results(grid, s.out_dir, &sub.tasks, w.states),
                       w.interrupted);
}

}  // namespace swarmdrive::cli
