// `swarmdrive sweep` (docs/sweeps.md): the command line around the sweep module. The scenario
// reader of the sim module checks every job before the first one starts, so a bad value fails
// the sweep at once (exit 2) instead of failing every job.
#include "sweep_command.hpp"

#include <fcntl.h>
#include <sched.h>
#include <sys/file.h>
#include <unistd.h>

#include <boost/program_options.hpp>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <thread>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/common/exit_code.hpp"
#include "swarmdrive/common/version.hpp"
#include "swarmdrive/sim/options_binding.hpp"
#include "swarmdrive/sim/scenario.hpp"
#include "swarmdrive/sweep/files.hpp"
#include "swarmdrive/sweep/grid.hpp"
#include "swarmdrive/sweep/report.hpp"
#include "swarmdrive/sweep/runner.hpp"
#include "swarmdrive/sweep/slurm_executor.hpp"
#include "swarmdrive/sweep/sweep_file.hpp"

namespace swarmdrive::cli {
namespace {

namespace po = boost::program_options;
namespace fs = std::filesystem;

constexpr int kStyle = po::command_line_style::unix_style ^ po::command_line_style::allow_guessing;
constexpr int kExitOk = to_int(ExitCode::kOk);
constexpr int kExitJobsFailed = to_int(ExitCode::kFailure);  ///< a job did not run
constexpr int kExitInterrupted = to_int(ExitCode::kInterrupted);
/// Test hook (docs/sweeps.md): the program each job runs instead of this executable.
constexpr const char* kChildEnv = "SWARMDRIVE_SWEEP_CHILD";

/// The scenario keys a sweep file may set, from the scenario reader and the planner and world
/// bindings.
sweep::KeyCatalog key_catalog() {
  sweep::KeyCatalog c;
  for (const sim::ScenarioKey& k : sim::scenario_keys()) {
    c.keys.insert(k.key);
    if (k.value_name == "PATH") c.path_keys.insert(k.key);
    if (k.value_name == "PATHS") c.path_list_keys.insert(k.key);
  }
  for (const sim::OptionInfo& o : sim::planner_option_table()) c.keys.insert(o.key);
  for (const sim::OptionInfo& o : sim::world_option_table()) c.keys.insert(o.key);
  return c;
}

/// Every job through the scenario reader (as `run` will read it): the first bad one is an
/// InputError "<sweep file>: <scenario>: <key>: <what>".
void validate_jobs(const sweep::SweepFile& file, const sweep::Grid& grid) {
  std::set<std::string> checked;  // seeds and drivers do not change what the reader checks
  for (const sweep::Job& job : grid.jobs) {
    std::string id = job.scenario_file + '\n' + job.density;
    for (const auto& [k, v] : job.overrides) id += '\n' + k + '=' + v;
    if (!checked.insert(id).second) continue;
    try {
      (void)sim::load_scenario(job.scenario_file, job.scenario_overrides());
    } catch (const InputError& e) {
      // The job's overrides are the sweep file's values, not the user's command line.
      const bool override = e.source() == sim::kCommandLineSource;
      throw InputError(file.file, job.scenario,
                       override ? InputError::compose("", e.key(), e.message()) : e.what());
    }
  }
}

/// The cores this process may run on (as nproc counts them).
int default_jobs() {
  cpu_set_t set;
  if (::sched_getaffinity(0, sizeof(set), &set) == 0 && CPU_COUNT(&set) > 0) {
    return CPU_COUNT(&set);
  }
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

/// This executable (/proc/self/exe).
std::string real_executable() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error("cannot find this executable (/proc/self/exe: " + ec.message() + ")");
  return exe.string();
}

/// The program each job runs: this executable, or the test hook's.
std::string this_executable() {
  if (const char* env = std::getenv(kChildEnv); env != nullptr && *env != '\0') return env;
  return real_executable();
}

/// Holds an exclusive lock on <out>/.sweep.lock: two sweeps must not write one folder.
class OutLock {
 public:
  explicit OutLock(const std::string& out) {
    const std::string path = (fs::path(out) / ".sweep.lock").string();
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) {
      throw InputError(out + ": cannot write the output folder (" + std::strerror(errno) + ")");
    }
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      throw InputError(out + ": another sweep is writing this folder");
    }
  }
  ~OutLock() { ::close(fd_); }
  OutLock(const OutLock&) = delete;
  OutLock& operator=(const OutLock&) = delete;

 private:
  int fd_ = -1;
};

/// The SUMO version of the first summary that names one.
std::string sumo_version(const std::vector<sweep::JobResult>& results) {
  for (const auto& r : results) {
    if (r.summary.is_object() && r.summary.contains("sumo_version") &&
        r.summary["sumo_version"].is_string()) {
      return r.summary["sumo_version"].get<std::string>();
    }
  }
  return {};
}

sweep::ReportHeader report_header(const std::string& sweep_arg, const std::string& out,
                                  const std::string& sumo) {
  return {sweep_arg, out, sweep::utc_now(), sweep::machine_description(), std::string(kVersion),
          sumo};
}

/// `sweep --slurm-task TASKS.json [--task-index N]`: one array task (default index:
/// $SLURM_ARRAY_TASK_ID).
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

/// Prints "N/M jobs ran ..." and the output paths; returns the counts of the statuses not ok.
std::map<std::string, std::size_t> print_summary(const std::vector<sweep::JobResult>& results,
                                                 const std::string& csv_path,
                                                 const std::string& report_path) {
  std::size_t ok = 0;
  std::size_t skipped = 0;
  std::map<std::string, std::size_t> bad;
  for (const auto& r : results) {
    if (r.status == sweep::Status::ok) {
      ++ok;
      skipped += r.skipped ? 1 : 0;
    } else {
      ++bad[sweep::to_string(r.status)];
    }
  }
  std::cerr << "sweep: " << ok << '/' << results.size() << " jobs ran";
  if (skipped > 0) std::cerr << " (" << skipped << " from an earlier run)";
  for (const auto& [status, n] : bad) std::cerr << ", " << n << ' ' << status;
  std::cerr << "\n  " << csv_path << "\n  " << report_path << '\n';
  return bad;
}

/// The Slurm backend after the checks, holding the output folder's lock: --collect, or submit
/// and (unless --no-wait) wait and collect. `write` writes jobs.csv and report.md.
int slurm_sweep_run(const sweep::Grid& grid, const sweep::SlurmSweep& s, bool collect, bool no_wait,
                    const std::function<void(const std::vector<sweep::JobResult>&)>& write) {
  const std::string csv_path = (fs::path(s.out_dir) / "jobs.csv").string();
  const std::string report_path = (fs::path(s.out_dir) / "report.md").string();
  const auto finish = [&](const std::vector<sweep::JobResult>& results, bool interrupted) {
    write(results);
    const auto bad = print_summary(results, csv_path, report_path);
    if (interrupted) return kExitInterrupted;
    return bad.empty() ? kExitOk : kExitJobsFailed;
  };
  sweep::RunnerOptions resume;
  resume.out_dir = s.out_dir;
  const std::vector<sweep::JobResult> state = sweep::resume_state(grid, resume);
  const sweep::Submission sub = sweep::prepare_submission(grid, state, s);
  if (collect || sub.tasks.jobs.empty()) {
    // From the records and the last submission's states (also when nothing is left to submit).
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
    return finish(sweep::collect_results(grid, s.out_dir, tasks ? &*tasks : nullptr, states),
                  false);
  }
  write(state);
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
    return kExitOk;
  }
  const auto update = [&](const sweep::TaskStates& states) {
    write(sweep::collect_results(grid, s.out_dir, &sub.tasks, states));
  };
  const sweep::WaitResult w = sweep::wait_for_array(id, n, s, std::cerr, update);
  if (!w.states.empty()) sweep::save_states(s.out_dir, id, w.states);
  const std::vector<sweep::JobResult> results =
      sweep::collect_results(grid, s.out_dir, &sub.tasks, w.states);
  return finish(results, w.interrupted);
}

}  // namespace

const char* sweep_usage() {
  return "       swarmdrive sweep SWEEP.ini [--jobs N] [--out DIR] [--timeout S] [--dry-run]\n"
         "                        [--report-only] [--backend local|slurm] [--slurm.<option> V]\n"
         "                        [--no-wait] [--collect]\n";
}

int sweep_command(const std::vector<std::string>& args) {
  std::vector<std::string> positional;
  std::string jobs_text;
  std::string out;
  std::string timeout_text;
  bool dry_run = false;
  bool report_only = false;
  bool help = false;
  std::string backend = "local";
  bool no_wait = false;
  bool collect = false;
  std::map<std::string, std::string> slurm_values;  // --slurm.<name>: text
  std::vector<std::string> slurm_setup;
  std::string task_list;
  std::string task_index;
  po::options_description d("sweep options", 110, 60);
  auto add = d.add_options();
  add("help,h", po::bool_switch(&help), "show this help");
  add("jobs,j", po::value(&jobs_text)->value_name("N"), "jobs at a time (default: the cores)");
  add("out", po::value(&out)->value_name("DIR"), "output folder (default runs/sweeps/<sweep>)");
  add("timeout", po::value(&timeout_text)->value_name("S"),
      "per-job wall-clock limit in s (default: [sweep] timeout; 0: none)");
  add("dry-run", po::bool_switch(&dry_run),
      "check the sweep file and print the jobs (run or skip) without running any");
  add("report-only", po::bool_switch(&report_only),
      "rebuild report.md from the output folder's jobs.csv");
  add("backend", po::value(&backend)->value_name("B"),
      "local (default: child processes here) or slurm (one Slurm job array)");
  po::options_description sd("Slurm backend (--backend slurm; also [slurm] keys of the sweep file)",
                             110, 60);
  auto add_slurm = sd.add_options();
  const std::map<std::string, std::pair<const char*, const char*>> slurm_help = {
      {"partition", {"P", "sbatch --partition (default: the cluster's)"}},
      {"time",
       {"T",
        "time limit per array task, Slurm's format (M, H:M:S, D-H:M:S; default: "
        "the partition's)"}},
      {"max-parallel", {"N", "array tasks running at a time (--array=...%N; default: no limit)"}},
      {"extra", {"ARGS", "more sbatch arguments, split shell-like (\"--mem=2G --qos=short\")"}},
      {"poll", {"S", "state polling period while waiting, s (default 5)"}},
      {"wait-timeout",
       {"S", "stop waiting after S s, leaving the array running (default 0: none)"}},
  };
  for (const auto& [name, h] : slurm_help) {
    add_slurm(("slurm." + name).c_str(), po::value(&slurm_values[name])->value_name(h.first),
              h.second);
  }
  add_slurm("slurm.setup", po::value(&slurm_setup)->value_name("LINE")->composing(),
            "a shell line of the batch script before the task, e.g. \"module load sumo\" "
            "(repeatable)");
  add_slurm("no-wait", po::bool_switch(&no_wait), "submit, print the job id and return");
  add_slurm("collect", po::bool_switch(&collect),
            "build jobs.csv and report.md from the output folder (records and Slurm states) "
            "without submitting");
  d.add(sd);
  po::options_description hidden;
  hidden.add_options()("sweep", po::value<std::vector<std::string>>(&positional));
  hidden.add_options()("slurm-task", po::value(&task_list));   // an array task (the batch script)
  hidden.add_options()("task-index", po::value(&task_index));  // default $SLURM_ARRAY_TASK_ID
  po::options_description all;
  all.add(d).add(hidden);
  po::positional_options_description pos;
  pos.add("sweep", -1);
  po::variables_map vm;
  po::store(po::command_line_parser(args).options(all).positional(pos).style(kStyle).run(), vm);
  po::notify(vm);
  if (help) {
    std::cout << "usage:\n"
              << sweep_usage() << '\n'
              << d
              << "\nexit codes: 0 every job ran (whatever its driving outcome), 2 invalid sweep "
                 "input,\n            3 some job failed, crashed, timed out or was interrupted, "
                 "130 the sweep was\n            interrupted; with --backend slurm also 3 if "
                 "sbatch is missing or "
                 "fails\n            (docs/sweeps.md)\n";
    return kExitOk;
  }
  if (vm.count("slurm-task") != 0) return slurm_task(task_list, task_index);
  if (positional.size() != 1) throw InputError("sweep: expected one SWEEP.ini file");
  if (dry_run && report_only) throw InputError("sweep: give either --dry-run or --report-only");
  if (backend != "local" && backend != "slurm") {
    throw InputError("--backend: expected local or slurm, got '" + backend + "'");
  }
  const bool slurm = backend == "slurm";
  if (slurm && vm.count("jobs") != 0) {
    throw InputError("--jobs: not with --backend slurm (use --slurm.max-parallel N)");
  }
  if (!slurm) {
    for (const auto& [name, text] : slurm_values) {
      if (vm.count("slurm." + name) != 0) {
        throw InputError("--slurm." + name + ": only with --backend slurm");
      }
    }
    if (!slurm_setup.empty() || no_wait || collect) {
      throw InputError(std::string(!slurm_setup.empty() ? "--slurm.setup"
                                   : no_wait            ? "--no-wait"
                                                        : "--collect") +
                       ": only with --backend slurm");
    }
  }
  if (static_cast<int>(dry_run) + static_cast<int>(report_only) + static_cast<int>(collect) +
          static_cast<int>(no_wait) >
      1) {
    throw InputError("sweep: give at most one of --dry-run, --report-only, --collect, --no-wait");
  }
  const std::string& sweep_arg = positional.front();

  const sweep::SweepFile file = sweep::parse_sweep_file(sweep_arg, key_catalog());
  sweep::SlurmOptions slurm_options = file.slurm;
  for (const auto& [name, text] : slurm_values) {
    if (vm.count("slurm." + name) != 0) {
      sweep::set_slurm_option(slurm_options, name, text, "--slurm." + name);
    }
  }
  if (!slurm_setup.empty()) slurm_options.setup.clear();
  for (const std::string& line : slurm_setup) {
    sweep::set_slurm_option(slurm_options, "setup", line, "--slurm.setup");
  }
  if (out.empty()) out = (fs::path("runs") / "sweeps" / file.name).string();
  out = fs::absolute(out).lexically_normal().string();

  if (report_only) {
    const std::string csv = (fs::path(out) / "jobs.csv").string();
    const sweep::Table table = sweep::parse_table(sweep::read_file(csv));
    if (table.column("status") < 0 || table.column("scenario") < 0) {
      throw InputError(csv + ": not a sweep's jobs.csv (no status or scenario column)");
    }
    std::string sumo;
    const int c_dir = table.column("dir");
    for (const auto& row : table.rows) {
      if (!sumo.empty() || c_dir < 0) break;
      const auto s = sweep::read_summary((fs::path(out) / row[c_dir]).string());
      if (s.is_object()) sumo = s.value("sumo_version", std::string());
    }
    sweep::write_file_atomic((fs::path(out) / "report.md").string(),
                             sweep::report_markdown(table, report_header(sweep_arg, out, sumo)));
    std::cerr << "sweep: " << (fs::path(out) / "report.md").string() << " rebuilt from "
              << table.rows.size() << " jobs\n";
    return kExitOk;
  }

  sweep::RunnerOptions options;
  options.out_dir = out;
  options.jobs = default_jobs();
  if (vm.count("jobs") != 0) {
    options.jobs = sim::parse_option_value<int>("--jobs", jobs_text);
    if (options.jobs < 1)
      throw InputError("--jobs: expected an integer >= 1, got '" + jobs_text + "'");
  }
  options.timeout_s = file.timeout_s;
  if (vm.count("timeout") != 0) {
    options.timeout_s = sim::parse_option_value<double>("--timeout", timeout_text);
    if (options.timeout_s < 0.0) {
      throw InputError("--timeout: expected seconds >= 0 (0: none), got '" + timeout_text + "'");
    }
  }
  options.kill_grace_s = file.kill_grace_s;
  options.executable = this_executable();
  options.progress_bar = ::isatty(STDERR_FILENO) == 1;

  const sweep::Grid grid = sweep::expand_grid(file);
  validate_jobs(file, grid);

  sweep::SlurmSweep slurm_sweep;
  if (slurm) {
    slurm_sweep = {file.file,
                   file.name,
                   out,
                   real_executable(),
                   options.executable,
                   options.timeout_s,
                   options.kill_grace_s,
                   slurm_options};
  }
  if (dry_run && slurm) {
    const std::vector<sweep::JobResult> state = sweep::resume_state(grid, options);
    const sweep::Submission sub = sweep::prepare_submission(grid, state, slurm_sweep);
    const std::size_t n = sub.tasks.jobs.size();
    if (n == 0) {
      std::cout << "nothing to submit: all " << grid.jobs.size() << " jobs finished earlier in "
                << out << '\n';
      return kExitOk;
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
    return kExitOk;
  }
  if (dry_run) {
    const std::vector<sweep::JobResult> state = sweep::resume_state(grid, options);
    std::size_t skip = 0;
    for (std::size_t i = 0; i < grid.jobs.size(); ++i) {
      const sweep::Job& job = grid.jobs[i];
      const bool done = state[i].status == sweep::Status::ok;
      skip += done ? 1 : 0;
      std::cout << (done ? "skip " : "run  ") << job.name << "  :";
      for (const std::string& a : job.run_args(sweep::job_dir(out, job))) std::cout << ' ' << a;
      std::cout << '\n';
    }
    std::cout << grid.jobs.size() << " jobs (" << grid.jobs.size() - skip << " to run, " << skip
              << " finished earlier) into " << out << '\n';
    return kExitOk;
  }

  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw InputError(out + ": cannot create the output folder (" + ec.message() + ")");
  const OutLock lock(out);
  const std::string csv_path = (fs::path(out) / "jobs.csv").string();
  const std::string report_path = (fs::path(out) / "report.md").string();
  std::vector<std::string> dirs;
  for (const sweep::Job& job : grid.jobs) dirs.push_back(job.name);
  options.on_update = [&](const std::vector<sweep::JobResult>& results) {
    const std::string csv = sweep::jobs_csv(grid, results, dirs, slurm);
    sweep::write_file_atomic(csv_path, csv);
    sweep::write_file_atomic(
        report_path, sweep::report_markdown(sweep::parse_table(csv),
                                            report_header(sweep_arg, out, sumo_version(results))));
  };

  if (slurm) return slurm_sweep_run(grid, slurm_sweep, collect, no_wait, options.on_update);

  std::cerr << "sweep: " << grid.jobs.size() << " jobs, " << options.jobs << " at a time, into "
            << out << '\n';
  const sweep::RunOutcome result = sweep::run_grid(grid, options, std::cerr);
  const auto bad = print_summary(result.results, csv_path, report_path);
  if (result.interrupted) return kExitInterrupted;
  return bad.empty() ? kExitOk : kExitJobsFailed;
}

}  // namespace swarmdrive::cli
