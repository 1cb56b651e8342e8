#pragma once
/// sweep::SweepFile: a sweep file (Boost.Program_options ini syntax, docs/sweeps.md) — the
/// scenarios to run and the values to vary. Parsing is strict: an unknown section or key, a
/// duplicate key or value, an empty or malformed value is an InputError naming the file and key.
#include <map>
#include <set>
#include <string>
#include <vector>

#include "swarmdrive/sweep/slurm.hpp"

namespace swarmdrive::sweep {

/// The drivers `swarmdrive run --driver` knows.
inline const std::vector<std::string>& known_drivers() {
  static const std::vector<std::string> d = {"swarmdrive", "sumo"};
  return d;
}

/// The scenario keys a sweep file may set (given by the caller, e.g. the CLI from
/// sim::scenario_keys() and the planner keys, so this module needs no SUMO).
struct KeyCatalog {
  std::set<std::string> keys;       ///< every key a scenario accepts: "sim.duration", ...
  std::set<std::string> path_keys;  ///< values are paths: resolved against the sweep file's folder
  /// values are comma-separated path lists (sim.routes): alternatives are separated by '|' only
  std::set<std::string> path_list_keys;
};

/// One scenario key and its values (one value: set for every job; several: varied).
struct KeyValues {
  std::string key;                  ///< "planner.particles"
  std::vector<std::string> values;  ///< in file order; path values absolute
};

/// The literal that stands for "every density the scenario ships" (docs/sweeps.md).
inline constexpr const char* kShipped = "shipped";

struct SweepFile {
  std::string file;  ///< absolute, normalised path of the sweep file
  std::string name;  ///< its stem ("density")
  /// [sweep] scenarios: absolute .ini paths, in file order
  std::vector<std::string> scenarios;
  /// [sweep] density: numbers in shortest form, or {kShipped}; empty: each scenario's own
  std::vector<std::string> densities;
  /// [density] <scenario name> = ...: per-scenario lists (same syntax), by scenario name
  std::map<std::string, std::vector<std::string>> scenario_densities;
  /// [sweep] seed: non-negative integers ("1..5" = 1,2,3,4,5); empty: each scenario's sim.seed
  std::vector<std::string> seeds;
  /// [sweep] driver: from known_drivers(); empty: not given (swarmdrive, --driver not passed)
  std::vector<std::string> drivers;
  /// [sim] [ego] [traffic] [planner...] keys, in file order
  std::vector<KeyValues> keys;
  /// [sweep] fcd: every job also writes SUMO's floating-car data (`run --fcd`, fcd.xml)
  bool fcd = false;
  double timeout_s = 0.0;      ///< [sweep] timeout: per-job wall-clock limit (s; 0: none)
  double kill_grace_s = 10.0;  ///< [sweep] kill_grace: SIGTERM → SIGKILL delay (s, > 0)
  /// [slurm] partition, time, max_parallel, extra, setup, poll, wait_timeout: defaults of the
  /// --slurm.* options (which take precedence)
  SlurmOptions slurm;
};

/// Reads and checks a sweep file. Throws InputError "<path>: <key>: <what was expected>".
SweepFile parse_sweep_file(const std::string& path, const KeyCatalog& catalog);

/// A value list as in a sweep file: split at '|' if the text holds one, else at ','; entries
/// trimmed; "A..B" (integers, A <= B) expands to A, A+1, ..., B. `what` names the key in errors
/// (InputError "<what>: ..."): empty entries, duplicate values, a reversed or huge range.
std::vector<std::string> parse_value_list(const std::string& text, const std::string& what,
                                          bool split_at_comma = true);

}  // namespace swarmdrive::sweep
