// sweep::expand_grid and job naming (grid.hpp, docs/sweeps.md).
#include "swarmdrive/sweep/grid.hpp"

#include <algorithm>
#include <boost/program_options.hpp>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <system_error>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/common/text.hpp"
#include "swarmdrive/sweep/files.hpp"

namespace swarmdrive::sweep {
namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace {

constexpr std::size_t kMaxJobs = 100000;
constexpr const char* kPlaceholder = "{density}";

}  // namespace

ScenarioInfo read_scenario_info(const std::string& ini) {
  const std::string text = read_file(ini);
  ScenarioInfo info;
  info.name = fs::path(ini).stem().string();
  std::map<std::string, std::string> values;
  try {
    std::istringstream in(text);
    const po::options_description none;
    for (const po::option& o : po::parse_config_file(in, none, true).options) {
      if (!o.value.empty()) values.emplace(o.string_key, text::trim(o.value.front()));
    }
  } catch (const po::error& e) {
    throw InputError(ini + ": " + e.what());
  }
  const auto get = [&](const std::string& key) {
    const auto it = values.find(key);
    if (it == values.end() || it->second.empty()) {
      throw InputError(ini + ": missing required key '" + key + "'");
    }
    return it->second;
  };
  const std::optional<double> density = text::parse_number<double>(get("traffic.density"));
  if (!density) {
    throw InputError(ini + ": traffic.density: expected a number, got '" + get("traffic.density") +
                     "'");
  }
  info.density = text::format_number(*density);
  info.seed = get("sim.seed");
  fs::path templ(get("traffic.routes"));
  if (templ.is_relative()) templ = fs::absolute(ini).parent_path() / templ;
  info.traffic_template = templ.lexically_normal().string();
  return info;
}

std::vector<std::string> shipped_densities(const std::string& traffic_template,
                                           const std::string& what) {
  const fs::path templ(traffic_template);
  const std::string file = templ.filename().string();
  const auto at = file.find(kPlaceholder);
  if (at == std::string::npos ||
      templ.parent_path().string().find(kPlaceholder) != std::string::npos) {
    throw InputError(what + ": traffic.routes '" + traffic_template +
                     "' has no {density} in its file name, so no densities are shipped");
  }
  const std::string prefix = file.substr(0, at);
  const std::string suffix = file.substr(at + std::string(kPlaceholder).size());
  std::vector<double> found;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(templ.parent_path(), ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() <= prefix.size() + suffix.size() || name.rfind(prefix, 0) != 0 ||
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) {
      continue;
    }
    const std::string middle =
        name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
    const std::optional<double> d = text::parse_number<double>(middle);
    if (d && *d >= 0.0 && middle == text::format_number(*d) && entry.is_regular_file(ec)) {
      found.push_back(*d);
    }
  }
  if (found.empty()) {
    throw InputError(what + ": no traffic file matches " + traffic_template);
  }
  std::sort(found.begin(), found.end());
  std::vector<std::string> out;
  for (const double d : found) out.push_back(text::format_number(d));
  return out;
}

std::string name_token(const std::string& value, bool is_path) {
  std::string v = value;
  if (is_path) {
    // A path list names its files' stems joined by '+'.
    std::string stems;
    for (const std::string& p : text::split(value, ',')) {
      if (!stems.empty()) stems += '+';
      stems += fs::path(p).stem().string();
    }
    v = stems;
  }
  for (char& ch : v) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                    (ch >= '0' && ch <= '9') || ch == '.' || ch == '+' || ch == '-';
    if (!ok) ch = '_';
  }
  return v.empty() ? "_" : v;
}

std::vector<std::string> Job::run_args(const std::string& job_dir) const {
  std::vector<std::string> a = {"run",    scenario_file, "--out",     job_dir, "--overwrite",
                                "--seed", seed,          "--density", density};
  if (pass_driver) {
    a.emplace_back("--driver");
    a.push_back(driver);
  }
  if (fcd) a.emplace_back("--fcd");
  for (const auto& [key, value] : overrides) {
    a.push_back("--" + key);
    a.push_back(value);
  }
  return a;
}

std::vector<std::pair<std::string, std::string>> Job::scenario_overrides() const {
  std::vector<std::pair<std::string, std::string>> o = {
      {"sim.seed", seed}, {"planner.seed", seed}, {"traffic.density", density}};
  o.insert(o.end(), overrides.begin(), overrides.end());
  return o;
}

namespace {

/// The densities of one scenario: its own [density] entry, else the sweep's, else the
/// scenario's; 'shipped' expanded from its traffic template (or the sweep's traffic.routes).
std::vector<std::string> densities_of(const SweepFile& sweep, const ScenarioInfo& info) {
  const auto own = sweep.scenario_densities.find(info.name);
  std::vector<std::string> densities =
      own != sweep.scenario_densities.end() ? own->second : sweep.densities;
  if (densities.empty()) densities = {info.density};
  if (densities.size() != 1 || densities.front() != kShipped) return densities;
  // A traffic.routes given by the sweep file replaces the scenario's template for 'shipped'.
  const KeyValues* routes_key = nullptr;
  for (const KeyValues& kv : sweep.keys) {
    if (kv.key == "traffic.routes") routes_key = &kv;
  }
  std::string templ = info.traffic_template;
  if (routes_key != nullptr) {
    if (routes_key->values.size() != 1) {
      throw InputError(sweep.file + ": density." + info.name + ": '" + kShipped +
                       "' needs a single traffic.routes, the sweep file varies it");
    }
    templ = routes_key->values.front();
  }
  return shipped_densities(templ, sweep.file + ": " + info.name);
}

/// Adds `base` once per combination of the varied keys' values (an odometer: the last key
/// changes fastest), each named after its values; throws if two share a name or the grid grows
/// past kMaxJobs.
void add_varied_jobs(const SweepFile& sweep, const Job& base,
                     const std::vector<const KeyValues*>& varied, std::set<std::string>& names,
                     Grid& grid) {
  // Keys whose values are paths (absolute after parsing) are named by file stem.
  const auto is_path_value = [](const std::string& v) { return !v.empty() && v.front() == '/'; };
  std::vector<std::size_t> index(varied.size(), 0);
  while (true) {
    Job job = base;
    for (std::size_t k = 0; k < varied.size(); ++k) {
      const std::string& value = varied[k]->values[index[k]];
      job.varied.push_back(value);
      job.overrides.emplace_back(varied[k]->key, value);
      job.name += "_" + varied[k]->key + "-" + name_token(value, is_path_value(value));
    }
    if (!names.insert(job.name).second) {
      throw InputError(sweep.file + ": two jobs would share the folder '" + job.name +
                       "' (values that differ only in characters a folder name "
                       "cannot hold, or paths with the same file name)");
    }
    grid.jobs.push_back(std::move(job));
    if (grid.jobs.size() > kMaxJobs) {
      throw InputError(sweep.file + ": the grid has more than " + std::to_string(kMaxJobs) +
                       " jobs");
    }
    std::size_t k = varied.size();
    while (k > 0 && ++index[k - 1] == varied[k - 1]->values.size()) index[--k] = 0;
    if (k == 0) break;
  }
}

}  // namespace

Grid expand_grid(const SweepFile& sweep,
                 const std::function<ScenarioInfo(const std::string&)>& probe) {
  Grid grid;
  std::vector<const KeyValues*> varied;
  std::vector<std::pair<std::string, std::string>> fixed;
  for (const KeyValues& kv : sweep.keys) {
    if (kv.values.size() > 1) {
      grid.varied_keys.push_back(kv.key);
      varied.push_back(&kv);
    } else {
      fixed.emplace_back(kv.key, kv.values.front());
    }
  }
  const std::vector<std::string> drivers =
      sweep.drivers.empty() ? std::vector<std::string>{"swarmdrive"} : sweep.drivers;
  std::set<std::string> names;
  for (const std::string& ini : sweep.scenarios) {
    const ScenarioInfo info = probe(ini);
    const std::vector<std::string> densities = densities_of(sweep, info);
    const std::vector<std::string> seeds =
        sweep.seeds.empty() ? std::vector<std::string>{info.seed} : sweep.seeds;
    for (const std::string& driver : drivers) {
      for (const std::string& density : densities) {
        for (const std::string& seed : seeds) {
          Job job;
          job.scenario = info.name;
          job.scenario_file = ini;
          job.driver = driver;
          job.pass_driver = !sweep.drivers.empty();
          job.fcd = sweep.fcd;
          job.density = density;
          job.seed = seed;
          job.overrides = fixed;
          job.name = info.name + "/" + driver + "/d" + name_token(density, false) + "_s" + seed;
          add_varied_jobs(sweep, job, varied, names, grid);
        }
      }
    }
  }
  return grid;
}

}  // namespace swarmdrive::sweep
