// The task list of a Slurm submission and running one of its tasks (task_list.hpp).
#include "swarmdrive/sweep/task_list.hpp"

#include <nlohmann/json.hpp>
#include <ostream>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/common/exit_code.hpp"
#include "swarmdrive/sweep/files.hpp"
#include "swarmdrive/sweep/runner.hpp"

namespace swarmdrive::sweep {

std::string task_list_json(const TaskList& list) {
  nlohmann::json tasks = nlohmann::json::array();
  for (const Job& job : list.jobs) {
    nlohmann::json overrides = nlohmann::json::array();
    for (const auto& [k, v] : job.overrides) overrides.push_back({k, v});
    tasks.push_back({{"job", job.name},
                     {"args", job.run_args(job_dir(list.out_dir, job))},
                     {"scenario", job.scenario},
                     {"scenario_file", job.scenario_file},
                     {"driver", job.driver},
                     {"pass_driver", job.pass_driver},
                     {"fcd", job.fcd},
                     {"density", job.density},
                     {"seed", job.seed},
                     {"varied", job.varied},
                     {"overrides", overrides}});
  }
  const nlohmann::json j = {{"sweep_file", list.sweep_file},     {"out_dir", list.out_dir},
                            {"executable", list.executable},     {"timeout_s", list.timeout_s},
                            {"kill_grace_s", list.kill_grace_s}, {"tasks", tasks}};
  return j.dump(2) + '\n';
}

TaskList read_task_list(const std::string& path) {
  const std::string text = read_file(path);
  TaskList list;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    list.sweep_file = j.at("sweep_file").get<std::string>();
    list.out_dir = j.at("out_dir").get<std::string>();
    list.executable = j.at("executable").get<std::string>();
    list.timeout_s = j.at("timeout_s").get<double>();
    list.kill_grace_s = j.at("kill_grace_s").get<double>();
    for (const nlohmann::json& t : j.at("tasks")) {
      Job job;
      job.name = t.at("job").get<std::string>();
      job.scenario = t.at("scenario").get<std::string>();
      job.scenario_file = t.at("scenario_file").get<std::string>();
      job.driver = t.at("driver").get<std::string>();
      job.pass_driver = t.at("pass_driver").get<bool>();
      job.fcd = t.value("fcd", false);  // task lists written before the key had none
      job.density = t.at("density").get<std::string>();
      job.seed = t.at("seed").get<std::string>();
      job.varied = t.at("varied").get<std::vector<std::string>>();
      for (const nlohmann::json& kv : t.at("overrides")) {
        job.overrides.emplace_back(kv.at(0).get<std::string>(), kv.at(1).get<std::string>());
      }
      list.jobs.push_back(std::move(job));
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not a sweep task list (" + e.what() + ")");
  }
  return list;
}

int run_task(const TaskList& list, std::size_t index, std::ostream& progress) {
  if (index >= list.jobs.size()) {
    throw InputError("--task-index: expected 0.." + std::to_string(list.jobs.size() - 1) +
                     " (the tasks of the list), got " + std::to_string(index));
  }
  Grid grid;
  grid.jobs.push_back(list.jobs[index]);
  RunnerOptions options;
  options.out_dir = list.out_dir;
  options.executable = list.executable;
  options.jobs = 1;
  options.timeout_s = list.timeout_s;
  options.kill_grace_s = list.kill_grace_s;
  const RunOutcome outcome = run_grid(grid, options, progress);
  if (outcome.interrupted) return to_int(ExitCode::kInterrupted);
  return to_int(outcome.results.front().status == Status::ok ? ExitCode::kOk : ExitCode::kFailure);
}

}  // namespace swarmdrive::sweep
