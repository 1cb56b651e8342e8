// sim::Scenario: scenario .ini / .sumocfg loader and the SUMO command line (docs/scenarios.md).
#include "swarmdrive/sim/scenario.hpp"

#include <array>
#include <boost/program_options.hpp>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string_view>
#include <system_error>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/common/text.hpp"

// The planner keys come from the one binding the CLI uses as well.
#include "sumocfg.hpp"
#include "swarmdrive/sim/options_binding.hpp"
#include "xml_file.hpp"

namespace swarmdrive::sim {
namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace {

const char* const kCommandLine = kCommandLineSource;
constexpr double kSumocfgDefaultDuration_s = 3600.0;

using text::format_number;

/// text::trim as a string.
std::string trim_copy(std::string_view s) {
  return std::string(text::trim(s));
}

bool is_planner_key(const std::string& key) {
  return key.rfind("planner.", 0) == 0;
}

bool is_world_key(const std::string& key) {
  return key.rfind("world.", 0) == 0;
}

/// Keys a .sumocfg scenario cannot take: SUMO reads net and routes from the .sumocfg itself.
bool is_file_key(const std::string& key) {
  return key == "sim.net" || key == "sim.routes" || key == "sim.additional" ||
         key == "traffic.density" || key == "traffic.routes";
}

/// The parsed key → text values with where each came from (the file or the command line).
class Values {
 public:
  Values(std::string file, const po::variables_map& vm, std::set<std::string> overridden)
      : file_(std::move(file)), vm_(vm), overridden_(std::move(overridden)) {}

  bool overridden(const std::string& key) const { return overridden_.count(key) > 0; }
  /// "command line" for an override, else the file.
  const std::string& source(const std::string& key) const {
    static const std::string cl = kCommandLine;
    return overridden(key) ? cl : file_;
  }
  bool has(const std::string& key) const {
    const auto it = vm_.find(key);
    return it != vm_.end() && !it->second.empty() && !it->second.defaulted();
  }
  const std::string& text(const std::string& key) const { return vm_.at(key).as<std::string>(); }
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw InputError(source(key), key, what);
  }
  /// The key's value as T ("<source>: <key>: expected a number, got 'x'").
  template <class T>
  T number(const std::string& key) const {
    try {
      return parse_option_value<T>(key, text(key));
    } catch (const InputError& e) {
      throw e.with_source(source(key));
    }
  }
  template <class T>
  T number_or(const std::string& key, T fallback) const {
    return has(key) ? number<T>(key) : fallback;
  }
  std::string text_or(const std::string& key, const std::string& fallback) const {
    return has(key) ? text(key) : fallback;
  }

 private:
  std::string file_;
  const po::variables_map& vm_;
  std::set<std::string> overridden_;
};

/// Registers the scenario keys (as text: converted and checked by load_scenario), the planner
/// keys (bound to `planner`) and the world keys (bound to `world`) on one description.
po::options_description scenario_description(planner::Options& planner, sumo::WorldOptions& world) {
  po::options_description desc;
  auto add = desc.add_options();
  for (const ScenarioKey& k : scenario_keys()) {
    add(k.key.c_str(), po::value<std::string>()->value_name(k.value_name), k.description.c_str());
  }
  add_planner_options(desc, planner);
  add_world_options(desc, world);
  return desc;
}

/// Sections a file may use: every proper dotted prefix of a key ("sim", "planner.weight", ...).
std::set<std::string> allowed_sections(const po::options_description& desc) {
  std::set<std::string> sections;
  for (const auto& option : desc.options()) {
    const std::string& name = option->long_name();
    for (std::size_t pos = name.find('.'); pos != std::string::npos;
         pos = name.find('.', pos + 1)) {
      sections.insert(name.substr(0, pos));
    }
  }
  return sections;
}

/// Boost's config parser ignores a section header without keys; an unknown one is an error here.
void check_sections(const std::string& text, const std::string& file,
                    const std::set<std::string>& allowed) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    const std::string s = trim_copy(line);
    if (s.size() >= 2 && s.front() == '[' && s.back() == ']') {
      const std::string name = trim_copy(std::string_view(s).substr(1, s.size() - 2));
      if (allowed.count(name) == 0) throw InputError(file + ": unknown section '[" + name + "]'");
    }
  }
}

/// p relative to base (unless absolute), absolute and normalised.
std::string resolve(const std::string& p, const fs::path& base) {
  fs::path path(p);
  if (path.is_relative()) path = base / path;
  return fs::absolute(path).lexically_normal().string();
}

/// A comma-separated path list; empty entries are an error.
std::vector<std::string> split_paths(const Values& v, const std::string& key) {
  std::vector<std::string> out;
  const std::string& text = v.text(key);
  if (trim_copy(text).empty()) return out;
  std::size_t begin = 0;
  while (true) {
    const std::size_t comma = text.find(',', begin);
    const std::string item = trim_copy(std::string_view(text).substr(
        begin, comma == std::string::npos ? std::string::npos : comma - begin));
    if (item.empty()) v.fail(key, "empty entry in the comma-separated list '" + text + "'");
    out.push_back(item);
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  return out;
}

void require_file(const Values& v, const std::string& key, const std::string& path,
                  const std::string& note = "") {
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (!fs::exists(status)) v.fail(key, "file not found: " + path + note);
  if (!fs::is_regular_file(status)) v.fail(key, "not a regular file: " + path + note);
}

using detail::kSumoDefaultSeed;
using detail::kSumoDefaultStep_s;
using detail::whole_ms;

/// The .sumocfg's begin, end, seed and sublanes into `s` (overrides are applied afterwards).
void apply_sumocfg(const std::string& path, Scenario& s) {
  s.sumocfg_settings = detail::read_sumocfg_settings(path);
  const SumocfgSettings& c = s.sumocfg_settings;
  s.begin_s = c.begin_s.value_or(0.0);
  s.seed = c.seed.value_or(kSumoDefaultSeed);
  s.lateral_resolution_m = c.lateral_resolution_m.value_or(0.0);
  // SUMO's end -1 (or any end <= 0) means none: the run then lasts kSumocfgDefaultDuration_s.
  if (c.end_s && *c.end_s > 0.0) {
    s.duration_s = *c.end_s - s.begin_s;
  } else {
    s.duration_s = kSumocfgDefaultDuration_s;
  }
}

/// For a .sumocfg: SUMO steps at the configuration's own step-length when it divides the
/// planning period (both in SUMO's whole milliseconds), else at the planning period, with a
/// notice (issue 12, "Step lengths").
void choose_sumo_step(const std::string& path, Scenario& s) {
  const std::optional<double>& own = s.sumocfg_settings.step_length_s;
  const double step = own.value_or(kSumoDefaultStep_s);
  if (!(step > 0.0)) {
    throw InputError(path + ": <step-length value>: must be > 0 s, got " + format_number(step));
  }
  const long long step_ms = whole_ms(step);
  const long long period_ms = whole_ms(s.planning_period_s);
  if (step_ms > 0 && step_ms <= period_ms && period_ms % step_ms == 0) {
    s.step_length_s = step;
    return;
  }
  s.step_length_s = s.planning_period_s;
  const std::string p = format_number(s.planning_period_s);
  s.notices.push_back("SUMO step " + p + " s instead of " +
                      (own ? "the configuration's step-length " + format_number(step) + " s"
                           : "SUMO's default step-length 1 s (the configuration sets none)") +
                      ": it does not divide the planning period of " + p +
                      " s, so the other vehicles move in " + p + " s steps");
}

/// The run's ending rules (sim.until_end, sim.stuck_*, sim.arrival_tolerance), checked here:
/// "<source>: <key>: expected a number >= 0 <unit>, got '<text>'".
void apply_ending_values(const Values& v, Scenario& s) {
  if (v.has("sim.until_end")) s.until_end = v.number<bool>("sim.until_end");
  const auto non_negative = [&](const std::string& key, const char* unit) {
    const double x = v.number<double>(key);
    if (!(x >= 0.0))
      v.fail(key, std::string("expected a number >= 0 ") + unit + ", got '" +
                      trim_copy(v.text(key)) + "'");
    return x;
  };
  if (v.has("sim.stuck_after")) s.stuck_after_s = non_negative("sim.stuck_after", "s");
  if (v.has("sim.stuck_progress")) s.stuck_progress_m = non_negative("sim.stuck_progress", "m");
  if (v.has("sim.arrival_tolerance")) {
    s.arrival_tolerance_m = non_negative("sim.arrival_tolerance", "m");
  }
}

/// The [sim] and [ego] numbers from the file or the overrides into `s` (a .sumocfg's own values
/// are in `s` already and stay unless overridden).
void apply_sim_values(const Values& v, Scenario& s) {
  const bool from_sumocfg = !s.sumocfg.empty();
  s.planning_period_s = v.number_or<double>("sim.step_length", s.planning_period_s);
  s.step_length_s = s.planning_period_s;
  s.begin_s = v.number_or<double>("sim.begin", s.begin_s);
  const std::optional<double>& end = s.sumocfg_settings.end_s;
  const bool has_end = end && *end > 0.0;
  if (from_sumocfg && v.has("sim.begin") && !v.has("sim.duration")) {
    // A new begin keeps the configuration's end (or the default duration without one).
    s.duration_s = has_end ? *end - s.begin_s : kSumocfgDefaultDuration_s;
  }
  s.duration_s = v.number_or<double>("sim.duration", s.duration_s);
  if (from_sumocfg && !v.has("sim.duration") && !has_end) {
    s.notices.push_back("the configuration sets no end: the run ends " +
                        format_number(kSumocfgDefaultDuration_s) +
                        " s after its begin (sim.duration)");
  }
  s.seed = v.number_or<int>("sim.seed", static_cast<int>(s.seed));
  s.lateral_resolution_m = v.number_or<double>("sim.lateral_resolution", s.lateral_resolution_m);
  if (v.has("ego.desired_speed")) s.desired_speed_mps = v.number<double>("ego.desired_speed");
  apply_ending_values(v, s);
}

/// Range checks of the [sim] and [ego] values (both file kinds).
void check_ranges(const Values& v, const Scenario& s) {
  if (!(s.planning_period_s > 0.0 && s.planning_period_s <= 1.0)) {
    v.fail("sim.step_length", "must be in (0, 1] s, got " + format_number(s.planning_period_s));
  }
  if (whole_ms(s.planning_period_s) < 1) {
    v.fail("sim.step_length",
           "must be a whole number of milliseconds (SUMO's time resolution), got " +
               format_number(s.planning_period_s));
  }
  if (!(s.begin_s >= 0.0)) {
    v.fail("sim.begin", "must be >= 0 s, got " + format_number(s.begin_s));
  }
  if (!(s.duration_s > 0.0)) {
    if (!s.sumocfg.empty() && !v.has("sim.duration") && !v.has("sim.begin")) {
      throw InputError(s.file + ": <end value>: " + format_number(*s.sumocfg_settings.end_s) +
                       " s is not after <begin value> " + format_number(s.begin_s) +
                       " s (nothing to run)");
    }
    v.fail("sim.duration", "must be > 0 s, got " + format_number(s.duration_s));
  }
  if (s.seed < 0) v.fail("sim.seed", "must be >= 0, got " + std::to_string(s.seed));
  if (!(s.lateral_resolution_m >= 0.0)) {
    v.fail("sim.lateral_resolution",
           "must be >= 0 m (0: sublane model off), got " + format_number(s.lateral_resolution_m));
  }
  if (s.ego_id.empty()) v.fail("ego.id", "must not be empty");
  if (s.desired_speed_mps && !(*s.desired_speed_mps > 0.0)) {
    v.fail("ego.desired_speed", "must be > 0 m/s, got " + format_number(*s.desired_speed_mps));
  }
}

}  // namespace

const std::vector<ScenarioKey>& scenario_keys() {
  static const std::vector<ScenarioKey> keys = {
      {"sim.net", "PATH", true, "SUMO network (--net-file)"},
      {"sim.routes", "PATHS", true, "comma-separated route files: ego + parked cars"},
      {"sim.additional", "PATHS", false, "comma-separated additional files (default: none)"},
      {"sim.step_length", "X", true, "planning period = SUMO step of an .ini (s, in (0, 1])"},
      {"sim.begin", "X", false, "simulation begin (s, >= 0; default: the .sumocfg's, else 0)"},
      {"sim.duration", "X", true,
       "simulated time from the begin after which the run ends (s, > 0)"},
      {"sim.seed", "N", true, "SUMO random seed (>= 0)"},
      {"sim.lateral_resolution", "X", false, "SUMO sublane resolution (m; 0: sublane model off)"},
      {"sim.until_end", "BOOL", false,
       "after the ego arrived, keep SUMO's traffic running to the run's end (default false)"},
      {"sim.stuck_after", "X", false,
       "no progress for this long ends the run as stuck (s, >= 0; 0: never; default 60)"},
      {"sim.stuck_progress", "X", false,
       "the distance that counts as progress (m, >= 0; default 1)"},
      {"sim.arrival_tolerance", "X", false,
       "arrived when the front bumper is this close before the arrival position (m, >= 0; "
       "default 3)"},
      {"ego.id", "ID", true, "id of the ego vehicle in sim.routes"},
      {"ego.goal_edge", "ID", false,
       "edge the ego must reach (front bumper 20 m on it; default: its route's end)"},
      {"ego.desired_speed", "X", false,
       "the planner's desired speed (m/s, > 0; default: SUMO's rule)"},
      {"traffic.density", "X", true, "background traffic density (veh/h/lane, >= 0)"},
      {"traffic.routes", "PATH", true, "background traffic file; {density} = traffic.density"},
  };
  return keys;
}

namespace {

/// Stores the overrides in vm first (po::store keeps the first value stored for a key, so they
/// take precedence over the file's); returns their keys.
std::set<std::string> store_overrides(
    const po::options_description& desc, po::variables_map& vm,
    const std::vector<std::pair<std::string, std::string>>& overrides, const std::string& path,
    bool from_sumocfg) {
  std::set<std::string> overridden;
  po::parsed_options parsed(&desc);
  for (const auto& [key, value] : overrides) {
    // An empty key matches every option and find_nothrow() throws ambiguous_option for it,
    // uncaught (terminate; found by tests/fuzz): such a key is simply unknown.
    const po::option_description* known = nullptr;
    try {
      known = key.empty() ? nullptr : desc.find_nothrow(key, /*approx=*/false);
    } catch (const po::error&) {
      known = nullptr;
    }
    if (known == nullptr) {
      throw InputError(kCommandLine, "", "unknown key '" + key + "'");
    }
    if (from_sumocfg && is_file_key(key)) {
      throw InputError(
          kCommandLine, key,
          "not applicable to a .sumocfg scenario (SUMO reads net and routes from " + path + ")");
    }
    if (!overridden.insert(key).second) {
      throw InputError(kCommandLine, "", "key '" + key + "' given more than once");
    }
    po::option o(key, {value});
    o.original_tokens = {"--" + key, value};
    parsed.options.push_back(std::move(o));
  }
  try {
    po::store(parsed, vm);
  } catch (const po::error& e) {
    throw to_input_error(e, kCommandLine);
  }
  return overridden;
}

/// Stores the .ini's keys in vm: unknown sections and keys and duplicates are errors.
void store_ini_file(const std::string& text, const std::string& path,
                    const po::options_description& desc, po::variables_map& vm) {
  check_sections(text, path, allowed_sections(desc));
  try {
    std::istringstream in(text);
    const po::parsed_options parsed = po::parse_config_file(in, desc, /*allow_unregistered=*/true);
    std::set<std::string> seen;
    for (const po::option& o : parsed.options) {
      if (o.unregistered) throw InputError(path + ": unknown key '" + o.string_key + "'");
      if (!seen.insert(o.string_key).second) {
        throw InputError(path + ": key '" + o.string_key + "' given more than once");
      }
    }
    po::store(parsed, vm);
  } catch (const po::error& e) {
    throw to_input_error(e, path);
  }
}

/// Planner and world keys: runs each binding notifier (converts the text into `planner` or
/// `world`; the world defaults are not converted back from text) with its source, then
/// validates the planner options and the world options, once.
void apply_bound_keys(const po::options_description& desc, const po::variables_map& vm,
                      const Values& v, planner::Options& planner, const sumo::WorldOptions& world) {
  for (const auto& [key, value] : vm) {
    if (value.empty()) continue;
    if (!is_planner_key(key) && !(is_world_key(key) && !value.defaulted())) continue;
    try {
      desc.find(key, false).semantic()->notify(value.value());
    } catch (const InputError& e) {
      throw e.with_source(v.source(key));
    }
  }
  try {
    validate_options(planner);
    validate_world_options(world);
  } catch (const InputError& e) {
    throw e.with_source(v.source(e.key()));  // the key's source: the file or the command line
  }
}

/// An .ini's net, route and additional files, resolved and checked.
void resolve_ini_files(const Values& v, Scenario& s, const fs::path& file_dir) {
  const fs::path cwd = fs::current_path();
  const auto base = [&](const std::string& key) { return v.overridden(key) ? cwd : file_dir; };
  if (trim_copy(v.text("sim.net")).empty()) v.fail("sim.net", "must not be empty");
  s.net = resolve(trim_copy(v.text("sim.net")), base("sim.net"));
  require_file(v, "sim.net", s.net);
  const std::vector<std::string> routes = split_paths(v, "sim.routes");
  if (routes.empty()) v.fail("sim.routes", "must name at least one route file");
  for (const std::string& r : routes) {
    s.routes.push_back(resolve(r, base("sim.routes")));
    require_file(v, "sim.routes", s.routes.back());
  }
  if (v.has("sim.additional")) {
    for (const std::string& a : split_paths(v, "sim.additional")) {
      s.additional.push_back(resolve(a, base("sim.additional")));
      require_file(v, "sim.additional", s.additional.back());
    }
  }

  s.density = v.number<double>("traffic.density");
  if (!(s.density >= 0.0)) {
    v.fail("traffic.density", "must be >= 0 veh/h/lane, got " + format_number(s.density));
  }
  const std::string templ = trim_copy(v.text("traffic.routes"));
  if (templ.empty()) v.fail("traffic.routes", "must not be empty");
  s.traffic_routes = resolve(templ, base("traffic.routes"));
  std::string traffic = s.traffic_routes;
  const std::string placeholder = "{density}";
  const std::string density_text = format_number(s.density);
  for (auto pos = traffic.find(placeholder); pos != std::string::npos;
       pos = traffic.find(placeholder, pos + density_text.size())) {
    traffic.replace(pos, placeholder.size(), density_text);
  }
  // A missing traffic file usually means a density without generated traffic: say which.
  require_file(v, "traffic.routes", traffic, " (traffic.density = " + density_text + ")");
  s.routes.push_back(traffic);
}

}  // namespace

Scenario load_scenario(const std::string& path,
                       const std::vector<std::pair<std::string, std::string>>& overrides) {
  Scenario s;
  const bool from_sumocfg = fs::path(path).extension() == ".sumocfg";
  const std::string text = detail::read_file_bytes(path);  // InputError if missing
  s.file = fs::absolute(path).lexically_normal().string();
  s.name = fs::path(path).stem().string();

  po::options_description desc = scenario_description(s.planner, s.world);
  po::variables_map vm;
  const std::set<std::string> overridden = store_overrides(desc, vm, overrides, path, from_sumocfg);
  // (Storing the overrides also stored the planner defaults: a .sumocfg needs no parse of its own.)
  if (!from_sumocfg) store_ini_file(text, path, desc, vm);
  const Values v(path, vm, overridden);
  apply_bound_keys(desc, vm, v, s.planner, s.world);

  if (from_sumocfg) {
    s.sumocfg = s.file;
    apply_sumocfg(s.file, s);
    s.ego_id = v.text_or("ego.id", s.ego_id);
    s.goal_edge = v.text_or("ego.goal_edge", "");
  } else {
    for (const ScenarioKey& k : scenario_keys()) {
      if (k.required && !v.has(k.key)) {
        throw InputError(path + ": missing required key '" + k.key + "'");
      }
    }
    s.ego_id = trim_copy(v.text("ego.id"));
    s.goal_edge = trim_copy(v.text_or("ego.goal_edge", ""));
  }
  apply_sim_values(v, s);
  check_ranges(v, s);
  if (from_sumocfg) {
    choose_sumo_step(path, s);
  } else {
    resolve_ini_files(v, s, fs::path(s.file).parent_path());
  }
  return s;
}

}  // namespace swarmdrive::sim
