#pragma once
/// sweep::Grid: a sweep file expanded into jobs, each one `swarmdrive run` of one scenario with
/// one density, seed, driver and value of every varied key, in a deterministic order and with a
/// readable, stable folder name (docs/sweeps.md).
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "swarmdrive/sweep/sweep_file.hpp"

namespace swarmdrive::sweep {

/// What the expansion needs to know of a scenario .ini.
struct ScenarioInfo {
  std::string name;              ///< file stem
  std::string density;           ///< its traffic.density, shortest form
  std::string seed;              ///< its sim.seed
  std::string traffic_template;  ///< its traffic.routes, absolute, "{density}" kept
};

/// Reads name, traffic.density, sim.seed and traffic.routes of a scenario .ini (any other key is
/// left to the scenario reader). Throws InputError naming the file.
ScenarioInfo read_scenario_info(const std::string& ini);

/// The densities a traffic template ships: every file matching it with "{density}" standing for
/// a number, sorted ascending, in shortest form. "{density}" must be in the file name.
/// Throws InputError naming `what` if there is none.
std::vector<std::string> shipped_densities(const std::string& traffic_template,
                                           const std::string& what);

struct Job {
  std::string name;           ///< "suburban_main/swarmdrive/d600_s1_planner.particles-30"
  std::string scenario;       ///< scenario name
  std::string scenario_file;  ///< absolute .ini
  std::string driver = "swarmdrive";
  bool pass_driver = false;  ///< the sweep file gives `driver`: pass --driver
  bool fcd = false;          ///< [sweep] fcd = true: pass --fcd
  std::string density;
  std::string seed;
  std::vector<std::string> varied;  ///< values of Grid::varied_keys, same order
  /// every scenario key (fixed and varied) as key → value, passed as --<key> <value>
  std::vector<std::pair<std::string, std::string>> overrides;

  /// The arguments after the executable: run <ini> --out <dir> --overwrite --seed S --density D
  /// [--driver X] [--fcd] [--<key> <value> ...].
  std::vector<std::string> run_args(const std::string& job_dir) const;
  /// The overrides `run` derives from run_args (sim.seed, planner.seed, traffic.density + keys),
  /// for validating the job with the scenario reader.
  std::vector<std::pair<std::string, std::string>> scenario_overrides() const;
};

struct Grid {
  std::vector<std::string> varied_keys;  ///< keys with more than one value, in file order
  std::vector<Job> jobs;  ///< scenario → driver → density → seed → varied keys
};

/// Expands a sweep file. `probe` reads a scenario (default: read_scenario_info). Throws
/// InputError "<sweep file>: ..." for a scenario without the listed or shipped densities, two
/// jobs that would share a folder, or an empty grid.
Grid expand_grid(const SweepFile& sweep,
                 const std::function<ScenarioInfo(const std::string&)>& probe = read_scenario_info);

/// The folder-name form of a value: characters other than [A-Za-z0-9.+-] become '_'; a path is
/// named by its file stem.
std::string name_token(const std::string& value, bool is_path);

}  // namespace swarmdrive::sweep
