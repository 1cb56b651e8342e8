#pragma once
/// sim::Scenario: one scenario .ini file (Boost.Program_options config syntax; sections [sim],
/// [ego], [traffic], [planner]; keys in docs/scenarios.md) or a plain .sumocfg, plus command-line
/// overrides with the same keys (--planner.particles 80, --traffic.density 300).
#include <optional>
#include <string>
#include <vector>

#include "swarmdrive/planner/options.hpp"
#include "swarmdrive/sumo/world_options.hpp"

namespace swarmdrive::sim {

/// The InputError::source() of a key given as an override (`run --sim.duration 60`) instead of
/// in the scenario file.
inline constexpr const char* kCommandLineSource = "command line";

/// What a .sumocfg sets itself (empty / nullopt: not set there), read with SUMO's rules (any
/// section, synonyms such as <net>/<b>/<e>, `value`/`v` attribute or element text). Paths are
/// absolute (SUMO resolves them relative to the .sumocfg).
struct SumocfgSettings {
  std::string net_file;
  std::vector<std::string> route_files;        ///< <route-files>, in order
  std::vector<std::string> additional_files;   ///< <additional-files>, in order
  std::optional<double> begin_s;               ///< <begin> (s); SUMO's default 0
  std::optional<double> end_s;                 ///< <end> (s); SUMO's default -1 = no end
  std::optional<double> step_length_s;         ///< <step-length> (s); SUMO's default 1
  std::optional<double> time_to_teleport_s;    ///< <time-to-teleport> (s); SUMO's default 300
  std::optional<long> seed;                    ///< <seed>; SUMO's default 23423
  std::optional<double> lateral_resolution_m;  ///< <lateral-resolution> (m)
};

struct Scenario {
  std::string name;  ///< file stem, e.g. "suburban_main"
  std::string file;  ///< the .ini (or .sumocfg) it came from
  // [sim] — paths resolved relative to the .ini file
  std::string sumocfg;  ///< set when run from a .sumocfg (then net/routes may be empty)
  std::string net;
  std::vector<std::string> routes;  ///< sim.routes + traffic.routes with {density} replaced
  std::vector<std::string> additional;
  /// The planner plans every planning period (s): sim.step_length, default 0.05.
  double planning_period_s = 0.05;
  /// SUMO's step (s): = planning_period_s for an .ini; for a .sumocfg its own step-length when
  /// that divides the planning period (in SUMO's whole milliseconds), else planning_period_s
  /// (with a notice). Always divides planning_period_s: see steps_per_plan().
  double step_length_s = 0.05;
  double begin_s = 0.0;      ///< simulated time at which the run begins (s, >= 0)
  double duration_s = 60.0;  ///< simulated time from begin_s after which the run ends (s)
  long seed = 1;
  double lateral_resolution_m = 0.0;  ///< SUMO sublane model; 0 = off
  // The run's ending rules (sim.until_end, sim.stuck_after, sim.stuck_progress,
  // sim.arrival_tolerance): nullopt = not in the file (nor overridden); the `run` command's flags
  // --until-end, --stuck-after, --stuck-progress, --arrival-tolerance override them, and
  // sim::RunOptions' defaults apply to what neither sets.
  std::optional<bool> until_end;              ///< keep SUMO's traffic running after arrival
  std::optional<double> stuck_after_s;        ///< no progress for this long = stuck (s, >= 0)
  std::optional<double> stuck_progress_m;     ///< what counts as progress (m, >= 0)
  std::optional<double> arrival_tolerance_m;  ///< front bumper this close = arrived (m, >= 0)
  // [ego]
  std::string ego_id = "ego";
  std::string goal_edge;  ///< reaching it (front bumper on it) = goal reached; "" = none
  /// The planner's desired speed (m/s) when set; nullopt (ego.desired_speed not given): the
  /// world builder applies SUMO's rule min(vType maxSpeed, lane speed × speedFactor).
  std::optional<double> desired_speed_mps;
  // [traffic]
  double density = 0.0;        ///< veh/h/lane, informational + selects traffic.routes
  std::string traffic_routes;  ///< template with {density} (resolved path, placeholder kept)
  // [planner]
  planner::Options planner;
  /// [world]: the world builder's tunables (world.<field> keys, docs/scenarios.md); the
  /// co-simulation sets the prediction, desired-speed and arrival fields itself.
  sumo::WorldOptions world;
  /// A .sumocfg's own settings (all empty for an .ini).
  SumocfgSettings sumocfg_settings;
  /// One-line notices about settings swarmdrive chose differently from the configuration (e.g.
  /// the SUMO step), for the log and summary.json. Never silently: each says what and why.
  std::vector<std::string> notices;

  /// Simulated time at which the run ends (s): begin_s + duration_s.
  double end_s() const { return begin_s + duration_s; }
  /// SUMO steps per planning period (>= 1): the loop plans, then steps SUMO this many times.
  int steps_per_plan() const;

  /// The SUMO command line (after the binary) that runs this scenario headless. An .ini: its
  /// files (-n/-r/-a), step length, seed, sublanes, --begin/--end, no teleports. A .sumocfg (-c):
  /// only what differs from the configuration (--step-length, --seed, --begin, --end when
  /// overridden); its own time-to-teleport is kept. Both: collision checks at junctions with
  /// action "warn" and the outputs <out_dir>/{collisions,tripinfo}.xml and <out_dir>/sumo.log
  /// (docs/outputs.md). out_dir must exist before SUMO starts.
  /// A .sumocfg whose SUMO teleports (its time-to-teleport, SUMO's default 300 s, > 0) also gets
  /// `--additional-files` = its own additional files + <out_dir>/ego_no_teleport.add.xml, the
  /// vType sumo::Bridge::take_over copies so that the ego is never teleported; write_sumo_files
  /// writes that file.
  std::vector<std::string> sumo_args(const std::string& out_dir) const;
  /// Writes the files sumo_args(out_dir) names besides the scenario's own (the ego's no-teleport
  /// vType), into the existing out_dir. Throws SimulationError if it cannot.
  void write_sumo_files(const std::string& out_dir) const;
  /// SUMO teleports vehicles stuck in a jam (a .sumocfg with time-to-teleport > 0).
  bool sumo_teleports() const;
};

/// One scenario key besides the planner's (docs/scenarios.md), e.g. for a --help listing or for
/// registering them as command-line options.
struct ScenarioKey {
  std::string key;          ///< "sim.net"
  std::string value_name;   ///< "PATH", "X", "N", "ID"
  bool required = false;    ///< in a scenario .ini
  std::string description;  ///< one line, with unit
};

/// The 17 keys of docs/scenarios.md in file order (sim.*, ego.*, traffic.*). The planner keys are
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
