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
#include <iostream>
#include <map>
#include <set>
#include <thread>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/sim/options_binding.hpp"
#include "swarmdrive/sim/scenario.hpp"
#include "swarmdrive/sweep/grid.hpp"
#include "swarmdrive/sweep/report.hpp"
#include "swarmdrive/sweep/runner.hpp"
#include "swarmdrive/sweep/sweep_file.hpp"
#include "swarmdrive/sweep/text.hpp"

#ifndef SWARMDRIVE_VERSION
#define SWARMDRIVE_VERSION "unknown"
#endif

namespace swarmdrive::cli {
namespace {

namespace po = boost::program_options;
namespace fs = std::filesystem;

constexpr int kStyle = po::command_line_style::unix_style ^ po::command_line_style::allow_guessing;
constexpr int kExitOk = 0;
constexpr int kExitJobsFailed = 3;
constexpr int kExitInterrupted = 130;
/// Test hook (docs/sweeps.md): the program each job runs instead of this executable.
constexpr const char* kChildEnv = "SWARMDRIVE_SWEEP_CHILD";

/// The scenario keys a sweep file may set, from the scenario reader and the planner binding.
sweep::KeyCatalog key_catalog() {
  sweep::KeyCatalog c;
  for (const sim::ScenarioKey& k : sim::scenario_keys()) {
    c.keys.insert(k.key);
    if (k.value_name == "PATH") c.path_keys.insert(k.key);
    if (k.value_name == "PATHS") c.path_list_keys.insert(k.key);
  }
  for (const sim::OptionInfo& o : sim::planner_option_table()) c.keys.insert(o.key);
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
      std::string what = e.what();
      const std::string cl = "command line: ";
      if (what.rfind(cl, 0) == 0) what = what.substr(cl.size());
      throw InputError(file.file + ": " + job.scenario + ": " + what);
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

std::string this_executable() {
  if (const char* env = std::getenv(kChildEnv); env != nullptr && *env != '\0') return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error("cannot find this executable (/proc/self/exe: " + ec.message() + ")");
  return exe.string();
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
  return {sweep_arg, out, sweep::utc_now(), sweep::machine_description(), SWARMDRIVE_VERSION, sumo};
}

}  // namespace

const char* sweep_usage() {
  return "       swarmdrive sweep SWEEP.ini [--jobs N] [--out DIR] [--timeout S] [--dry-run]\n"
         "                        [--report-only]\n";
}

int sweep_command(const std::vector<std::string>& args) {
  std::vector<std::string> positional;
  std::string jobs_text;
  std::string out;
  std::string timeout_text;
  bool dry_run = false;
  bool report_only = false;
  bool help = false;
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
  po::options_description hidden;
  hidden.add_options()("sweep", po::value<std::vector<std::string>>(&positional));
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
                 "130 the sweep was\n            interrupted (docs/sweeps.md)\n";
    return kExitOk;
  }
  if (positional.size() != 1) throw InputError("sweep: expected one SWEEP.ini file");
  if (dry_run && report_only) throw InputError("sweep: give either --dry-run or --report-only");
  const std::string& sweep_arg = positional.front();

  const sweep::SweepFile file = sweep::parse_sweep_file(sweep_arg, key_catalog());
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
    const std::string csv = sweep::jobs_csv(grid, results, dirs);
    sweep::write_file_atomic(csv_path, csv);
    sweep::write_file_atomic(
        report_path, sweep::report_markdown(sweep::parse_table(csv),
                                            report_header(sweep_arg, out, sumo_version(results))));
  };

  std::cerr << "sweep: " << grid.jobs.size() << " jobs, " << options.jobs << " at a time, into "
            << out << '\n';
  const sweep::RunOutcome result = sweep::run_grid(grid, options, std::cerr);
  std::size_t ok = 0;
  std::size_t skipped = 0;
  std::map<std::string, std::size_t> bad;
  for (const auto& r : result.results) {
    if (r.status == sweep::Status::ok) {
      ++ok;
      skipped += r.skipped ? 1 : 0;
    } else {
      ++bad[sweep::to_string(r.status)];
    }
  }
  std::cerr << "sweep: " << ok << '/' << grid.jobs.size() << " jobs ran";
  if (skipped > 0) std::cerr << " (" << skipped << " from an earlier run)";
  for (const auto& [status, n] : bad) std::cerr << ", " << n << ' ' << status;
  std::cerr << "\n  " << csv_path << "\n  " << report_path << '\n';
  if (result.interrupted) return kExitInterrupted;
  return bad.empty() ? kExitOk : kExitJobsFailed;
}

}  // namespace swarmdrive::cli
