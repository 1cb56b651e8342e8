// `swarmdrive sweep` (docs/sweeps.md): the command line around the sweep module. The scenario
// reader of the sim module checks every job before the first one starts, so a bad value fails
// the sweep at once (exit 2) instead of failing every job.
#include "sweep_command.hpp"

#include <fcntl.h>
#include <sched.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <array>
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
#include "sweep_slurm.hpp"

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

/// `--slurm.<name>` options that take a value: name → (value name, help).
const std::map<std::string, std::pair<const char*, const char*>>& slurm_value_help() {
  static const std::map<std::string, std::pair<const char*, const char*>> help = {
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
  return help;
}

/// The command line of `sweep`, as given.
struct SweepArgs {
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
  std::map<std::string, std::string> slurm_values;  ///< --slurm.<name>: text
  std::vector<std::string> slurm_setup;
  std::string task_list;   ///< --slurm-task (hidden: an array task, from the batch script)
  std::string task_index;  ///< --task-index (hidden; default $SLURM_ARRAY_TASK_ID)
  po::variables_map vm;
  /// True if `option` was given (not only its default).
  bool given(const std::string& option) const {
    return vm.count(option) != 0 && !vm[option].defaulted();
  }
  bool slurm() const { return backend == "slurm"; }
};

/// The options `--help` shows, bound to `a`.
po::options_description visible_options(SweepArgs& a) {
  po::options_description d("sweep options", 110, 60);
  auto add = d.add_options();
  add("help,h", po::bool_switch(&a.help), "show this help");
  add("jobs,j", po::value(&a.jobs_text)->value_name("N"), "jobs at a time (default: the cores)");
  add("out", po::value(&a.out)->value_name("DIR"), "output folder (default runs/sweeps/<sweep>)");
  add("timeout", po::value(&a.timeout_text)->value_name("S"),
      "per-job wall-clock limit in s (default: [sweep] timeout; 0: none)");
  add("dry-run", po::bool_switch(&a.dry_run),
      "check the sweep file and print the jobs (run or skip) without running any");
  add("report-only", po::bool_switch(&a.report_only),
      "rebuild report.md from the output folder's jobs.csv");
  add("backend", po::value(&a.backend)->value_name("B"),
      "local (default: child processes here) or slurm (one Slurm job array)");
  po::options_description sd("Slurm backend (--backend slurm; also [slurm] keys of the sweep file)",
                             110, 60);
  auto add_slurm = sd.add_options();
  for (const auto& [name, h] : slurm_value_help()) {
    add_slurm(("slurm." + name).c_str(), po::value(&a.slurm_values[name])->value_name(h.first),
              h.second);
  }
  add_slurm("slurm.setup", po::value(&a.slurm_setup)->value_name("LINE")->composing(),
            "a shell line of the batch script before the task, e.g. \"module load sumo\" "
            "(repeatable)");
  add_slurm("no-wait", po::bool_switch(&a.no_wait), "submit, print the job id and return");
  add_slurm("collect", po::bool_switch(&a.collect),
            "build jobs.csv and report.md from the output folder (records and Slurm states) "
            "without submitting");
  d.add(sd);
  return d;
}

/// Parses `args` into `a` (whose options `visible` describes).
void parse_args(const std::vector<std::string>& args, const po::options_description& visible,
                SweepArgs& a) {
  po::options_description hidden;
  hidden.add_options()("sweep", po::value<std::vector<std::string>>(&a.positional));
  hidden.add_options()("slurm-task", po::value(&a.task_list));
  hidden.add_options()("task-index", po::value(&a.task_index));
  po::options_description all;
  all.add(visible).add(hidden);
  po::positional_options_description pos;
  pos.add("sweep", -1);
  po::store(po::command_line_parser(args).options(all).positional(pos).style(kStyle).run(), a.vm);
  po::notify(a.vm);
}

/// Two options that exclude each other, and the error when both are given.
struct Conflict {
  const char* a;
  const char* b;
  const char* message;
};
/// Checked first, in this order.
constexpr std::array<Conflict, 1> kConflicts = {{
    {"dry-run", "report-only", "sweep: give either --dry-run or --report-only"},
}};
/// Options only `--backend slurm` takes, checked in this order ("--X: only with --backend
/// slurm"); --jobs is the one the Slurm backend refuses.
constexpr std::array<const char*, 9> kSlurmOnly = {
    "slurm.extra",        "slurm.max-parallel", "slurm.partition", "slurm.poll", "slurm.time",
    "slurm.wait-timeout", "slurm.setup",        "no-wait",         "collect"};
/// The modes: at most one of them.
constexpr std::array<const char*, 4> kModes = {"dry-run", "report-only", "collect", "no-wait"};

/// The option-exclusion rules (docs/sweeps.md); the first broken one throws InputError.
void check_exclusions(const SweepArgs& a) {
  if (a.positional.size() != 1) throw InputError("sweep: expected one SWEEP.ini file");
  for (const Conflict& c : kConflicts) {
    if (a.given(c.a) && a.given(c.b)) throw InputError(c.message);
  }
  if (!a.slurm() && a.backend != "local") {
    throw InputError("--backend: expected local or slurm, got '" + a.backend + "'");
  }
  if (a.slurm() && a.given("jobs")) {
    throw InputError("--jobs: not with --backend slurm (use --slurm.max-parallel N)");
  }
  for (const char* option : kSlurmOnly) {
    if (!a.slurm() && a.given(option)) {
      throw InputError(std::string("--") + option + ": only with --backend slurm");
    }
  }
  const auto modes =
      std::count_if(kModes.begin(), kModes.end(), [&](const char* m) { return a.given(m); });
  if (modes > 1) {
    throw InputError("sweep: give at most one of --dry-run, --report-only, --collect, --no-wait");
  }
}

/// The sweep file's [slurm] options with the command line's on top.
sweep::SlurmOptions slurm_options(const sweep::SweepFile& file, const SweepArgs& a) {
  sweep::SlurmOptions o = file.slurm;
  for (const auto& [name, text] : a.slurm_values) {
    if (a.given("slurm." + name)) sweep::set_slurm_option(o, name, text, "--slurm." + name);
  }
  if (!a.slurm_setup.empty()) o.setup.clear();
  for (const std::string& line : a.slurm_setup) {
    sweep::set_slurm_option(o, "setup", line, "--slurm.setup");
  }
  return o;
}

/// `--report-only`: report.md rebuilt from <out>/jobs.csv.
int report_only(const std::string& sweep_arg, const std::string& out) {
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

/// The local runner's options from the sweep file and the command line.
sweep::RunnerOptions runner_options(const sweep::SweepFile& file, const SweepArgs& a,
                                    const std::string& out) {
  sweep::RunnerOptions options;
  options.out_dir = out;
  options.jobs = default_jobs();
  if (a.given("jobs")) {
    options.jobs = sim::parse_option_value<int>("--jobs", a.jobs_text);
    if (options.jobs < 1)
      throw InputError("--jobs: expected an integer >= 1, got '" + a.jobs_text + "'");
  }
  options.timeout_s = file.timeout_s;
  if (a.given("timeout")) {
    options.timeout_s = sim::parse_option_value<double>("--timeout", a.timeout_text);
    if (options.timeout_s < 0.0) {
      throw InputError("--timeout: expected seconds >= 0 (0: none), got '" + a.timeout_text + "'");
    }
  }
  options.kill_grace_s = file.kill_grace_s;
  options.executable = this_executable();
  options.progress_bar = ::isatty(STDERR_FILENO) == 1;
  return options;
}

/// `--dry-run` (local backend): every job, to run or to skip.
int local_dry_run(const sweep::Grid& grid, const sweep::RunnerOptions& options) {
  const std::vector<sweep::JobResult> state = sweep::resume_state(grid, options);
  std::size_t skip = 0;
  for (std::size_t i = 0; i < grid.jobs.size(); ++i) {
    const sweep::Job& job = grid.jobs[i];
    const bool done = state[i].status == sweep::Status::ok;
    skip += done ? 1 : 0;
    std::cout << (done ? "skip " : "run  ") << job.name << "  :";
    for (const std::string& a : job.run_args(sweep::job_dir(options.out_dir, job))) {
      std::cout << ' ' << a;
    }
    std::cout << '\n';
  }
  std::cout << grid.jobs.size() << " jobs (" << grid.jobs.size() - skip << " to run, " << skip
            << " finished earlier) into " << options.out_dir << '\n';
  return kExitOk;
}

/// The exit code of a sweep whose jobs all ended: 0, 3 if one did not run, 130 interrupted.
int sweep_exit_code(const std::map<std::string, std::size_t>& bad, bool interrupted) {
  if (interrupted) return kExitInterrupted;
  return bad.empty() ? kExitOk : kExitJobsFailed;
}

/// Runs the sweep (either backend) holding the output folder's lock.
int run_sweep(const sweep::Grid& grid, const std::string& sweep_arg, const SweepArgs& a,
              sweep::RunnerOptions options, const sweep::SlurmSweep& slurm_sweep) {
  const std::string& out = options.out_dir;
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw InputError(out + ": cannot create the output folder (" + ec.message() + ")");
  const OutLock lock(out);
  const std::string csv_path = (fs::path(out) / "jobs.csv").string();
  const std::string report_path = (fs::path(out) / "report.md").string();
  std::vector<std::string> dirs;
  for (const sweep::Job& job : grid.jobs) dirs.push_back(job.name);
  options.on_update = [&](const std::vector<sweep::JobResult>& results) {
    const std::string csv = sweep::jobs_csv(grid, results, dirs, a.slurm());
    sweep::write_file_atomic(csv_path, csv);
    sweep::write_file_atomic(
        report_path, sweep::report_markdown(sweep::parse_table(csv),
                                            report_header(sweep_arg, out, sumo_version(results))));
  };
  if (a.slurm()) {
    const SweepOutput output{
        options.on_update, [&](const std::vector<sweep::JobResult>& results, bool interrupted) {
          options.on_update(results);
          return sweep_exit_code(print_summary(results, csv_path, report_path), interrupted);
        }};
    return slurm_sweep_run(grid, slurm_sweep, a.collect, a.no_wait, output);
  }
  std::cerr << "sweep: " << grid.jobs.size() << " jobs, " << options.jobs << " at a time, into "
            << out << '\n';
  const sweep::RunOutcome result = sweep::run_grid(grid, options, std::cerr);
  return sweep_exit_code(print_summary(result.results, csv_path, report_path), result.interrupted);
}

int print_help(const po::options_description& visible) {
  std::cout << "usage:\n"
            << sweep_usage() << '\n'
            << visible
            << "\nexit codes: 0 every job ran (whatever its driving outcome), 2 invalid sweep "
               "input,\n            3 some job failed, crashed, timed out or was interrupted, "
               "130 the sweep was\n            interrupted; with --backend slurm also 3 if "
               "sbatch is missing or "
               "fails\n            (docs/sweeps.md)\n";
  return kExitOk;
}
}  // namespace

const char* sweep_usage() {
  return "       swarmdrive sweep SWEEP.ini [--jobs N] [--out DIR] [--timeout S] [--dry-run]\n"
         "                        [--report-only] [--backend local|slurm] [--slurm.<option> V]\n"
         "                        [--no-wait] [--collect]\n";
}

int sweep_command(const std::vector<std::string>& args) {
  SweepArgs a;
  const po::options_description visible = visible_options(a);
  parse_args(args, visible, a);
  if (a.help) return print_help(visible);
  if (a.vm.count("slurm-task") != 0) return slurm_task(a.task_list, a.task_index);
  check_exclusions(a);
  const std::string& sweep_arg = a.positional.front();

  const sweep::SweepFile file = sweep::parse_sweep_file(sweep_arg, key_catalog());
  const sweep::SlurmOptions slurm = slurm_options(file, a);
  std::string out = a.out.empty() ? (fs::path("runs") / "sweeps" / file.name).string() : a.out;
  out = fs::absolute(out).lexically_normal().string();
  if (a.report_only) return report_only(sweep_arg, out);

  const sweep::RunnerOptions options = runner_options(file, a, out);
  const sweep::Grid grid = sweep::expand_grid(file);
  validate_jobs(file, grid);
  sweep::SlurmSweep slurm_sweep;
  if (a.slurm()) {
    slurm_sweep = {file.file,
                   file.name,
                   out,
                   real_executable(),
                   options.executable,
                   options.timeout_s,
                   options.kill_grace_s,
                   slurm};
  }
  if (a.dry_run) return a.slurm() ? slurm_dry_run(grid, slurm_sweep) : local_dry_run(grid, options);
  return run_sweep(grid, sweep_arg, a, options, slurm_sweep);
}

}  // namespace swarmdrive::cli
