#include "run_command.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <boost/program_options.hpp>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "swarmdrive/common/child_process.hpp"
#include "swarmdrive/common/error.hpp"
#include "swarmdrive/common/exit_code.hpp"
#include "swarmdrive/sim/cosimulation.hpp"
#include "swarmdrive/sim/options_binding.hpp"
#include "swarmdrive/sim/scenario.hpp"

namespace swarmdrive::cli {
namespace {

namespace po = boost::program_options;
namespace fs = std::filesystem;

constexpr int kStyle = po::command_line_style::unix_style ^ po::command_line_style::allow_guessing;

/// True for the scenario keys that may be overridden on the command line.
bool is_scenario_key(const std::string& key) {
  for (const char* section : {"sim.", "ego.", "traffic.", "planner.", "world."}) {
    if (key.rfind(section, 0) == 0) {
      return true;
    }
  }
  return false;
}

/// Takes the scenario-key overrides ("--planner.particles 80", "--sim.duration=20") out of the
/// arguments; what is left goes to the run options.
std::vector<std::pair<std::string, std::string>> take_overrides(std::vector<std::string>& args) {
  std::vector<std::pair<std::string, std::string>> out;
  std::vector<std::string> rest;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& t = args[i];
    if (t.rfind("--", 0) != 0 || !is_scenario_key(t.substr(2))) {
      rest.push_back(t);
      continue;
    }
    std::string key = t.substr(2);
    std::string value;
    if (const auto eq = key.find('='); eq != std::string::npos) {
      value = key.substr(eq + 1);
      key = key.substr(0, eq);
    } else {
      if (i + 1 >= args.size()) {
        throw InputError("--" + key + ": expected a value");
      }
      value = args[++i];
    }
    out.emplace_back(key, value);
  }
  args = rest;
  return out;
}

std::string fixed(double v, int digits) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(digits) << v;
  return os.str();
}

#ifndef SWARMDRIVE_SOURCE_DIR
#define SWARMDRIVE_SOURCE_DIR ""
#endif

/// The interpreter of the plot script (Debian's, with python3-matplotlib).
constexpr const char* kPython = "/usr/bin/python3";

/// scripts/plot_run.py: $SWARMDRIVE_SCRIPTS_DIR if set, else the source tree the executable was
/// built from (SWARMDRIVE_SOURCE_DIR), else ../scripts or ../../scripts next to the executable.
/// "" if none of them has it.
std::string find_plot_script() {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("SWARMDRIVE_SCRIPTS_DIR"); env != nullptr && *env != '\0') {
    dirs.emplace_back(env);
  } else {
    if (*SWARMDRIVE_SOURCE_DIR != '\0') dirs.push_back(fs::path(SWARMDRIVE_SOURCE_DIR) / "scripts");
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
      dirs.push_back(exe.parent_path().parent_path() / "scripts");
      dirs.push_back(exe.parent_path().parent_path().parent_path() / "scripts");
    }
  }
  for (const fs::path& d : dirs) {
    std::error_code ec;
    if (fs::is_regular_file(d / "plot_run.py", ec)) return (d / "plot_run.py").string();
  }
  return {};
}

/// --plots: /usr/bin/python3 plot_run.py OUT_DIR (writes OUT_DIR/plots/*.png). Returns "" on
/// success, else why it failed (a warning: the run's exit code does not change).
std::string make_plots(const std::string& out_dir) {
  const std::string script = find_plot_script();
  if (script.empty()) {
    return "scripts/plot_run.py not found (set SWARMDRIVE_SCRIPTS_DIR to the scripts folder)";
  }
  std::cout.flush();
  std::cerr.flush();
  const process::Spawned child = process::spawn({kPython, script, out_dir});
  if (child.pid < 0) return "cannot start " + std::string(kPython);
  const int status = process::wait_for(child.pid);
  if (status < 0) return "cannot wait for " + std::string(kPython);
  const std::string cmd = std::string(kPython) + " " + script + " " + out_dir;
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return {};
  if (WIFEXITED(status) && WEXITSTATUS(status) == to_int(ExitCode::kNotStarted)) {
    return cmd + ": cannot run " + kPython;
  }
  if (WIFEXITED(status)) return cmd + " exited with " + std::to_string(WEXITSTATUS(status));
  return cmd + " was killed by signal " + std::to_string(WTERMSIG(status));
}

/// One line: where the wall time went (summary.json "timing_s").
std::string timing_line(const sim::Summary& s) {
  std::ostringstream os;
  os << "  time split (wall " << fixed(s.wall_s, 2) << " s):";
  for (const sim::Phase p :
       {sim::Phase::kSumo, sim::Phase::kWorld, sim::Phase::kPlan, sim::Phase::kSafety,
        sim::Phase::kRecord, sim::Phase::kOther, sim::Phase::kStartup}) {
    const double t = s.timing_s[static_cast<std::size_t>(p)];
    os << ' ' << sim::phase_name(p) << ' ' << fixed(t, 2) << " s ("
       << fixed(s.wall_s > 0.0 ? 100.0 * t / s.wall_s : 0.0, 0) << " %)"
       << (p == sim::Phase::kStartup ? "" : ",");
  }
  return os.str();
}

}  // namespace

const char* run_usage() {
  return "       swarmdrive run SCENARIO.ini|FILE.sumocfg [--out DIR] [--overwrite] [--ego ID]\n"
         "                      [--duration S] [--seed N] [--density VEH_H_LANE] [--fcd] [--gui]\n"
         "                      [--stop-on-violation] [--snapshot-every N]\n"
         "                      [--driver swarmdrive|sumo] [--plots] [--until-end]\n"
         "                      [--stuck-after S] [--stuck-progress M] [--stuck-signal-after S]\n"
         "                      [--arrival-tolerance M]\n"
         "                      [--screenshots DIR] [--screenshot-every N]  (with --gui)\n"
         "                      [--sim.<key> V] [--ego.<key> V] [--traffic.<key> V] "
         "[--planner.<key> V]\n"
         "                      [--world.<key> V]\n";
}

namespace {

/// The text values of `run`'s own options (checked after the parse, with the scenario).
struct RunArgs {
  std::vector<std::string> positional;
  std::string sumocfg, out, ego, duration, seed, density;
  std::string snapshot_every = "0";
  std::string screenshot_every = "20";
  std::string driver = "swarmdrive";
  // Empty: not given (the scenario's sim.* key or RunOptions' default applies).
  std::string stuck_after;
  std::string stuck_progress;
  std::string stuck_signal_after = "300";
  std::string arrival_tolerance;
  bool until_end = false;
  bool plots = false;
  bool help = false;
};

po::options_description run_description(RunArgs& a, sim::RunOptions& run) {
  po::options_description d("run options", 110, 60);
  auto add = d.add_options();
  add("help,h", po::bool_switch(&a.help), "show this help");
  add("sumocfg", po::value(&a.sumocfg)->value_name("FILE"), "run a plain SUMO configuration");
  add("out", po::value(&a.out)->value_name("DIR"), "run folder (default runs/<scenario>)");
  add("overwrite", po::bool_switch(&run.overwrite), "replace an existing run folder");
  add("ego", po::value(&a.ego)->value_name("ID"), "ego vehicle id (shorthand for --ego.id)");
  add("duration", po::value(&a.duration)->value_name("S"), "shorthand for --sim.duration");
  add("seed", po::value(&a.seed)->value_name("N"), "shorthand for --sim.seed (SUMO and planner)");
  add("density", po::value(&a.density)->value_name("X"), "shorthand for --traffic.density");
  add("fcd", po::bool_switch(&run.fcd), "also write SUMO's fcd output (fcd.xml)");
  add("gui", po::bool_switch(&run.gui),
      "run sumo-gui instead of sumo (needs a display; headless: xvfb-run -a) and draw the "
      "swarms and the chosen trajectory into it");
  add("screenshots", po::value(&run.screenshots_dir)->value_name("DIR"),
      "with --gui: save the view as DIR/cycle_NNNNNN.png every --screenshot-every cycles");
  add("screenshot-every", po::value(&a.screenshot_every)->value_name("N"),
      "cycles between screenshots (default 20 = 1 s at 50 ms)");
  add("stop-on-violation", po::bool_switch(&run.stop_on_violation),
      "end the run at the first collision or area exit");
  add("snapshot-every", po::value(&a.snapshot_every)->value_name("N"),
      "dump snapshot + swarms every N cycles to DIR/snapshots (0: never)");
  add("driver", po::value(&a.driver)->value_name("NAME"),
      "who drives the ego: swarmdrive (the planner, default) or sumo (SUMO's own driver model, "
      "the baseline)");
  add("stuck-after", po::value(&a.stuck_after)->value_name("S"),
      "end the run as stuck (exit 4) after S s of simulated time without progress (default 60; "
      "0: never)");
  add("stuck-progress", po::value(&a.stuck_progress)->value_name("M"),
      "the distance the ego must drive to count as progress (default 1 m)");
  add("stuck-signal-after", po::value(&a.stuck_signal_after)->value_name("S"),
      "time waiting at a red or yellow signal does not count towards --stuck-after; one wait "
      "longer than S s is stuck (default 300; 0: a wait at a signal counts like any other)");
  add("until-end", po::bool_switch(&a.until_end),
      "after the ego arrived, keep SUMO's traffic running to the run's end");
  add("arrival-tolerance", po::value(&a.arrival_tolerance)->value_name("M"),
      "the ego has arrived when its front bumper is within M m before its arrival position "
      "(default 3)");
  add("plots", po::bool_switch(&a.plots),
      "after the run: /usr/bin/python3 scripts/plot_run.py DIR (figures in DIR/plots)");
  return d;
}

/// The shorthand options as scenario-key overrides.
void add_shorthands(const RunArgs& a, std::vector<std::pair<std::string, std::string>>& overrides) {
  if (!a.ego.empty()) overrides.emplace_back("ego.id", a.ego);
  if (!a.duration.empty()) overrides.emplace_back("sim.duration", a.duration);
  if (!a.seed.empty()) {
    overrides.emplace_back("sim.seed", a.seed);
    overrides.emplace_back("planner.seed", a.seed);
  }
  if (!a.density.empty()) overrides.emplace_back("traffic.density", a.density);
}

std::string scenario_file(const RunArgs& a) {
  if (!a.sumocfg.empty() && !a.positional.empty()) {
    throw InputError("run: give either SCENARIO or --sumocfg, not both");
  }
  if (!a.sumocfg.empty()) return a.sumocfg;
  if (a.positional.size() != 1) {
    throw InputError("run: expected one SCENARIO file (.ini or .sumocfg)");
  }
  return a.positional.front();
}

sim::Driver driver_of(const std::string& name) {
  if (name == "swarmdrive") return sim::Driver::kSwarmdrive;
  if (name == "sumo") return sim::Driver::kSumo;
  throw InputError("--driver: expected swarmdrive or sumo, got '" + name + "'");
}

/// A number option >= 0 (finite).
double non_negative(const std::string& key, const std::string& text) {
  const double v = sim::parse_option_value<double>(key, text);
  if (!(v >= 0.0)) throw InputError(key + ": expected a number >= 0, got '" + text + "'");
  return v;
}

/// The run's ending rules: the scenario's sim.until_end, sim.stuck_after, sim.stuck_progress,
/// sim.arrival_tolerance (checked by load_scenario), then the flags, which override them.
void apply_ending_rules(const RunArgs& a, const sim::Scenario& scenario, sim::RunOptions& run) {
  run.until_end = a.until_end || scenario.until_end.value_or(run.until_end);
  run.stuck_after_s = scenario.stuck_after_s.value_or(run.stuck_after_s);
  run.stuck_progress_m = scenario.stuck_progress_m.value_or(run.stuck_progress_m);
  run.arrival_tolerance_m = scenario.arrival_tolerance_m.value_or(run.arrival_tolerance_m);
  if (!a.stuck_after.empty()) run.stuck_after_s = non_negative("--stuck-after", a.stuck_after);
  if (!a.stuck_progress.empty()) {
    run.stuck_progress_m = non_negative("--stuck-progress", a.stuck_progress);
  }
  if (!a.arrival_tolerance.empty()) {
    run.arrival_tolerance_m = non_negative("--arrival-tolerance", a.arrival_tolerance);
  }
}

/// The checks of the run options that need no scenario.
void finish_run_options(const RunArgs& a, sim::RunOptions& run) {
  run.snapshot_every = sim::parse_option_value<int>("--snapshot-every", a.snapshot_every);
  if (run.snapshot_every < 0) throw InputError("--snapshot-every: expected an integer >= 0");
  if (run.snapshot_every > 0 && run.driver == sim::Driver::kSumo) {
    throw InputError(
        "--snapshot-every: needs --driver swarmdrive (SUMO's driver makes no plan to dump)");
  }
  run.screenshot_every = sim::parse_option_value<int>("--screenshot-every", a.screenshot_every);
  if (run.screenshot_every < 1) throw InputError("--screenshot-every: expected an integer >= 1");
  if (!run.screenshots_dir.empty() && !run.gui) {
    throw InputError("--screenshots: needs --gui (screenshots are taken by sumo-gui)");
  }
  run.stuck_signal_after_s = non_negative("--stuck-signal-after", a.stuck_signal_after);
}

/// The summary line(s) on stdout.
void print_summary(const sim::Summary& s, const std::string& scenario, const sim::RunOptions& run) {
  std::cout << scenario << " (driver " << s.driver << "): " << sim::outcome_name(s.outcome)
            << (s.goal_reached ? ", goal reached" : "");
  if (s.travel_time_s) std::cout << " in " << fixed(*s.travel_time_s, 2) << " s";
  std::cout << " after " << fixed(s.sim_time_s, 2) << " s; " << s.cycles << " cycles, mean speed "
            << fixed(s.mean_speed_mps, 2) << " m/s, min clearance "
            << (std::isnan(s.min_clearance_m) ? std::string("- (nobody near)")
                                              : fixed(s.min_clearance_m, 2) + " m")
            << ", collisions " << s.collisions;
  if (run.driver == sim::Driver::kSwarmdrive) {
    std::cout << ", plan ms p50 " << fixed(sim::percentile(s.plan_ms, 50.0), 2) << " p99 "
              << fixed(sim::percentile(s.plan_ms, 99.0), 2);
  }
  std::cout << ", real-time factor " << fixed(s.wall_s > 0 ? s.sim_time_s / s.wall_s : 0.0, 1);
  if (s.outcome != sim::Outcome::kCompleted && !s.message.empty()) {
    std::cout << "\n  " << s.message;  // why it did not complete
  }
  for (const sim::SafetyEvent& e : s.events) {  // what the safety monitor found, one line each
    std::cout << "\n  " << sim::outcome_name(e.kind)
              << (e.other_id.empty() ? "" : " with " + e.other_id) << " at " << fixed(e.time_s, 2)
              << "-" << fixed(e.end_time_s, 2) << " s, max overlap " << fixed(e.max_overlap_m2, 3)
              << " m²";
  }
  std::cout << '\n' << timing_line(s) << "\n  outputs: " << run.out_dir << '\n';
}

}  // namespace

int run_scenario_command(const std::vector<std::string>& all_args) {
  std::vector<std::string> args = all_args;
  auto overrides = take_overrides(args);
  RunArgs a;
  sim::RunOptions run;
  const po::options_description d = run_description(a, run);
  po::options_description hidden;
  hidden.add_options()("scenario", po::value<std::vector<std::string>>(&a.positional));
  po::options_description all;
  all.add(d).add(hidden);
  po::positional_options_description pos;
  pos.add("scenario", -1);
  po::variables_map vm;
  po::store(po::command_line_parser(args).options(all).positional(pos).style(kStyle).run(), vm);
  po::notify(vm);
  if (a.help) {
    std::cout << "usage:\n" << run_usage() << '\n' << d;
    return to_int(ExitCode::kOk);
  }
  add_shorthands(a, overrides);
  const std::string file = scenario_file(a);
  run.driver = driver_of(a.driver);
  const sim::Scenario scenario = sim::load_scenario(file, overrides);
  finish_run_options(a, run);
  apply_ending_rules(a, scenario, run);
  run.out_dir = a.out.empty() ? (fs::path("runs") / scenario.name).string() : a.out;

  const sim::Summary s = sim::run_cosimulation(scenario, run);
  print_summary(s, scenario.name, run);
  if (s.outcome == sim::Outcome::kInterrupted) return to_int(ExitCode::kInterrupted);  // no plots
  if (a.plots) {
    if (const std::string failed = make_plots(run.out_dir); !failed.empty()) {
      std::cerr << "swarmdrive: warning: --plots: " << failed << " (the run itself is unaffected)"
                << std::endl;
    } else {
      std::cout << "  plots: " << (fs::path(run.out_dir) / "plots").string() << '\n';
    }
  }
  return to_int(sim::exit_code(s.outcome));
}

}  // namespace swarmdrive::cli
