#include "run_command.hpp"

#include <boost/program_options.hpp>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "swarmdrive/common/error.hpp"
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

}  // namespace

const char* run_usage() {
  return "       swarmdrive run SCENARIO.ini|FILE.sumocfg [--out DIR] [--overwrite] [--ego ID]\n"
         "                      [--duration S] [--seed N] [--density VEH_H_LANE] [--fcd] [--gui]\n"
         "                      [--stop-on-violation] [--snapshot-every N]\n"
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
  add("gui", po::bool_switch(&run.gui), "run sumo-gui instead of sumo (needs a display)");
  add("stop-on-violation", po::bool_switch(&run.stop_on_violation),
      "end the run at the first collision or area exit");
  add("snapshot-every", po::value(&snapshot_every)->value_name("N"),
      "dump snapshot + swarms every N cycles to DIR/snapshots (0: never)");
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
    return 0;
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
  const sim::Scenario scenario = sim::load_scenario(file, overrides);
  run.snapshot_every = sim::parse_option_value<int>("--snapshot-every", snapshot_every);
  if (run.snapshot_every < 0) throw InputError("--snapshot-every: expected an integer >= 0");
  run.out_dir = out.empty() ? (fs::path("runs") / scenario.name).string() : out;

  const sim::Summary s = sim::run_cosimulation(scenario, run);
  std::vector<double> ms = s.plan_ms;
  std::cout << scenario.name << ": " << s.outcome << (s.goal_reached ? ", goal reached" : "")
            << " after " << fixed(s.sim_time_s, 2) << " s; " << s.cycles << " cycles, mean speed "
            << fixed(s.mean_speed_mps, 2) << " m/s, min clearance " << fixed(s.min_clearance_m, 2)
            << " m, collisions " << s.collisions << ", plan ms p50 "
            << fixed(sim::percentile(ms, 50.0), 2) << " p99 " << fixed(sim::percentile(ms, 99.0), 2)
            << ", real-time factor " << fixed(s.wall_s > 0 ? s.sim_time_s / s.wall_s : 0.0, 1)
            << "\n  outputs: " << run.out_dir << '\n';
  if (s.outcome == "completed") return sim::kExitCompleted;
  if (s.outcome == "collision" || s.outcome == "left_driving_area") return sim::kExitViolation;
  if (s.outcome == "interrupted") return 130;
  return sim::kExitSimulationFailure;
}

}  // namespace swarmdrive::cli
