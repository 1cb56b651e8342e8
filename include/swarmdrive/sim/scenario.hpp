#pragma once
/// sim::Scenario: one scenario .ini file (Boost.Program_options config syntax; sections [sim],
/// [ego], [traffic], [planner]; keys in docs/scenarios.md) or a plain .sumocfg, plus command-line
/// overrides with the same keys (--planner.particles 80, --traffic.density 300).
#include <string>
#include <vector>

#include "swarmdrive/planner/options.hpp"

namespace swarmdrive::sim {

struct Scenario {
  std::string name;  ///< file stem, e.g. "suburban_main"
  std::string file;  ///< the .ini (or .sumocfg) it came from
  // [sim] — paths resolved relative to the .ini file
  std::string sumocfg;  ///< set when run from a .sumocfg (then net/routes may be empty)
  std::string net;
  std::vector<std::string> routes;  ///< sim.routes + traffic.routes with {density} replaced
  std::vector<std::string> additional;
  double step_length_s = 0.05;  ///< SUMO step = planning period
  double duration_s = 60.0;     ///< simulated time after which the run ends
  long seed = 1;
  double lateral_resolution_m = 0.0;  ///< SUMO sublane model; 0 = off
  // [ego]
  std::string ego_id = "ego";
  std::string goal_edge;  ///< reaching it (front bumper on it) = goal reached; "" = none
  double desired_speed_mps = 13.9;
  // [traffic]
  double density = 0.0;        ///< veh/h/lane, informational + selects traffic.routes
  std::string traffic_routes;  ///< template with {density} (resolved path, placeholder kept)
  // [planner]
  planner::Options planner;

  /// The SUMO command line (after the binary) that runs this scenario headless: the files (-n/-r/-a
  /// or -c), step length, seed, sublanes, begin 0 / end = duration, collision checks at junctions
  /// with action "warn", no teleports, and the outputs <out_dir>/{collisions,tripinfo}.xml and
  /// <out_dir>/sumo.log (docs/outputs.md). out_dir must exist before SUMO starts.
  std::vector<std::string> sumo_args(const std::string& out_dir) const;
};

/// One scenario key besides the planner's (docs/scenarios.md), e.g. for a --help listing or for
/// registering them as command-line options.
struct ScenarioKey {
  std::string key;          ///< "sim.net"
  std::string value_name;   ///< "PATH", "X", "N", "ID"
  bool required = false;    ///< in a scenario .ini
  std::string description;  ///< one line, with unit
};

/// The 12 keys of docs/scenarios.md in file order (sim.*, ego.*, traffic.*). The planner keys are
/// those of cli::planner_option_table().
const std::vector<ScenarioKey>& scenario_keys();

/// Reads a scenario .ini (or a .sumocfg: then ego id/duration come from the overrides) and
/// applies `overrides` (key → value, keys as in the file, e.g. "planner.particles"). Unknown keys
/// or sections, duplicate keys, wrong types, missing files and out-of-range values throw
/// swarmdrive::InputError naming the file and key. Rules and messages: docs/scenarios.md
/// ("Loading a scenario"). Paths in the file are relative to its directory, paths in overrides
/// to the current directory; every path in the result is absolute.
Scenario load_scenario(const std::string& path,
                       const std::vector<std::pair<std::string, std::string>>& overrides = {});

}  // namespace swarmdrive::sim
