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
  for (const char* section : {"sim.", "ego.", "traffic.", "planner."}) {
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
  const pid_t pid = ::fork();
  if (pid < 0) return "cannot start " + std::string(kPython);
  if (pid == 0) {
    ::execl(kPython, kPython, script.c_str(), out_dir.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return "cannot wait for " + std::string(kPython);
  }
  const std::string cmd = std::string(kPython) + " " + script + " " + out_dir;
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return {};
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) return cmd + ": cannot run " + kPython;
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
         "                      [--driver swarmdrive|sumo] [--plots]\n"
         "                      [--screenshots DIR] [--screenshot-every N]  (with --gui)\n"
         "                      [--sim.<key> V] [--ego.<key> V] [--traffic.<key> V] "
         "[--planner.<key> V]\n";
}

int run_scenario_command(const std::vector<std::string>& all_args) {
  std::vector<std::string> args = all_args;
  auto overrides = take_overrides(args);
  std::vector<std::string> positional;
  std::string sumocfg;
  std::string out;
  std::string ego;
  std::string duration;
  std::string seed;
  std::string density;
  std::string snapshot_every = "0";
  std::string screenshot_every = "20";
  std::string driver = "swarmdrive";
  bool plots = false;
  sim::RunOptions run;
  bool help = false;
  po::options_description d("run options", 110, 60);
  auto add = d.add_options();
  add("help,h", po::bool_switch(&help), "show this help");
  add("sumocfg", po::value(&sumocfg)->value_name("FILE"), "run a plain SUMO configuration");
  add("out", po::value(&out)->value_name("DIR"), "run folder (default runs/<scenario>)");
  add("overwrite", po::bool_switch(&run.overwrite), "replace an existing run folder");
  add("ego", po::value(&ego)->value_name("ID"), "ego vehicle id (shorthand for --ego.id)");
  add("duration", po::value(&duration)->value_name("S"), "shorthand for --sim.duration");
  add("seed", po::value(&seed)->value_name("N"), "shorthand for --sim.seed (SUMO and planner)");
  add("density", po::value(&density)->value_name("X"), "shorthand for --traffic.density");
  add("fcd", po::bool_switch(&run.fcd), "also write SUMO's fcd output (fcd.xml)");
  add("gui", po::bool_switch(&run.gui),
      "run sumo-gui instead of sumo (needs a display; headless: xvfb-run -a) and draw the "
      "swarms and the chosen trajectory into it");
  add("screenshots", po::value(&run.screenshots_dir)->value_name("DIR"),
      "with --gui: save the view as DIR/cycle_NNNNNN.png every --screenshot-every cycles");
  add("screenshot-every", po::value(&screenshot_every)->value_name("N"),
      "cycles between screenshots (default 20 = 1 s at 50 ms)");
  add("stop-on-violation", po::bool_switch(&run.stop_on_violation),
      "end the run at the first collision or area exit");
  add("snapshot-every", po::value(&snapshot_every)->value_name("N"),
      "dump snapshot + swarms every N cycles to DIR/snapshots (0: never)");
  add("driver", po::value(&driver)->value_name("NAME"),
      "who drives the ego: swarmdrive (the planner, default) or sumo (SUMO's own driver model, "
      "the baseline)");
  add("plots", po::bool_switch(&plots),
      "after the run: /usr/bin/python3 scripts/plot_run.py DIR (figures in DIR/plots)");
  po::options_description hidden;
  hidden.add_options()("scenario", po::value<std::vector<std::string>>(&positional));
  po::options_description all;
  all.add(d).add(hidden);
  po::positional_options_description pos;
  pos.add("scenario", -1);
  const po::parsed_options parsed =
      po::command_line_parser(args).options(all).positional(pos).style(kStyle).run();
  po::variables_map vm;
  po::store(parsed, vm);
  po::notify(vm);
  if (help) {
    std::cout << "usage:\n" << run_usage() << '\n' << d;
    return to_int(ExitCode::kOk);
  }
  if (!ego.empty()) overrides.emplace_back("ego.id", ego);
  if (!duration.empty()) overrides.emplace_back("sim.duration", duration);
  if (!seed.empty()) {
    overrides.emplace_back("sim.seed", seed);
    overrides.emplace_back("planner.seed", seed);
  }
  if (!density.empty()) overrides.emplace_back("traffic.density", density);
  std::string file = sumocfg;
  if (!sumocfg.empty() && !positional.empty()) {
    throw InputError("run: give either SCENARIO or --sumocfg, not both");
  }
  if (file.empty()) {
    if (positional.size() != 1) {
      throw InputError("run: expected one SCENARIO file (.ini or .sumocfg)");
    }
    file = positional.front();
  }
  if (driver == "swarmdrive") {
    run.driver = sim::Driver::kSwarmdrive;
  } else if (driver == "sumo") {
    run.driver = sim::Driver::kSumo;
  } else {
    throw InputError("--driver: expected swarmdrive or sumo, got '" + driver + "'");
  }
  const sim::Scenario scenario = sim::load_scenario(file, overrides);
  run.snapshot_every = sim::parse_option_value<int>("--snapshot-every", snapshot_every);
  if (run.snapshot_every < 0) throw InputError("--snapshot-every: expected an integer >= 0");
  if (run.snapshot_every > 0 && run.driver == sim::Driver::kSumo) {
    throw InputError(
        "--snapshot-every: needs --driver swarmdrive (SUMO's driver makes no plan to dump)");
  }
  run.screenshot_every = sim::parse_option_value<int>("--screenshot-every", screenshot_every);
  if (run.screenshot_every < 1) throw InputError("--screenshot-every: expected an integer >= 1");
  if (!run.screenshots_dir.empty() && !run.gui) {
    throw InputError("--screenshots: needs --gui (screenshots are taken by sumo-gui)");
  }
  run.out_dir = out.empty() ? (fs::path("runs") / scenario.name).string() : out;

  const sim::Summary s = sim::run_cosimulation(scenario, run);
  std::vector<double> ms = s.plan_ms;
  std::cout << scenario.name << " (driver " << s.driver << "): " << sim::outcome_name(s.outcome)
            << (s.goal_reached ? ", goal reached" : "");
  if (s.travel_time_s) std::cout << " in " << fixed(*s.travel_time_s, 2) << " s";
  std::cout << " after " << fixed(s.sim_time_s, 2) << " s; " << s.cycles << " cycles, mean speed "
            << fixed(s.mean_speed_mps, 2) << " m/s, min clearance "
            << (std::isnan(s.min_clearance_m) ? std::string("- (nobody near)")
                                              : fixed(s.min_clearance_m, 2) + " m")
            << ", collisions " << s.collisions;
  if (run.driver == sim::Driver::kSwarmdrive) {
    std::cout << ", plan ms p50 " << fixed(sim::percentile(ms, 50.0), 2) << " p99 "
              << fixed(sim::percentile(ms, 99.0), 2);
  }
  std::cout << ", real-time factor " << fixed(s.wall_s > 0 ? s.sim_time_s / s.wall_s : 0.0, 1);
  for (const sim::SafetyEvent& e : s.events) {  // what the safety monitor found, one line each
    std::cout << "\n  " << sim::outcome_name(e.kind) << (e.other_id.empty() ? "" : " with " + e.other_id) << " at "
              << fixed(e.time_s, 2) << "-" << fixed(e.end_time_s, 2) << " s, max overlap "
              << fixed(e.max_overlap_m2, 3) << " m²";
  }
  std::cout << '\n' << timing_line(s) << "\n  outputs: " << run.out_dir << '\n';
  if (s.outcome == sim::Outcome::kInterrupted) return to_int(ExitCode::kInterrupted);  // no plots
  if (plots) {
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
