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

// The planner keys come from the one binding the CLI uses as well.
#include "swarmdrive/sim/options_binding.hpp"

namespace swarmdrive::sim {
namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace {

const char* const kCommandLine = "command line";
constexpr double kSumocfgDefaultDuration_s = 3600.0;

/// Shortest text that parses back to exactly v: "0.05", "600", "0.8".
std::string format_number(double v) {
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return {buf.data(), r.ptr};
}

std::string trim_copy(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return std::string(s);
}

bool is_planner_key(const std::string& key) {
  return key.rfind("planner.", 0) == 0;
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
    throw InputError(source(key) + ": " + key + ": " + what);
  }
  /// The key's value as T ("<source>: <key>: expected a number, got 'x'").
  template <class T>
  T number(const std::string& key) const {
    try {
      return parse_option_value<T>(key, text(key));
    } catch (const InputError& e) {
      throw InputError(source(key) + ": " + e.what());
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

/// Registers the scenario keys (as text: converted and checked by load_scenario) and the planner
/// keys (bound to `planner`) on one description.
po::options_description scenario_description(planner::Options& planner) {
  po::options_description desc;
  auto add = desc.add_options();
  for (const ScenarioKey& k : scenario_keys()) {
    add(k.key.c_str(), po::value<std::string>()->value_name(k.value_name), k.description.c_str());
  }
  add_planner_options(desc, planner);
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

std::string read_text(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path + ": is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file (" + std::strerror(errno) + ")");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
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

/// The value of `<tag value="..."/>` in a SUMO configuration ("" if absent): the first element
/// `tag` with a `value` attribute (quoted with " or '). Comments are stripped before.
/// A scanner, not std::regex: libstdc++'s regex recurses once per character and overflowed the
/// stack on a 100 kB attribute (segfault; found by tests/fuzz/fuzz_scenario).
std::string sumocfg_value(const std::string& xml, const std::string& tag) {
  const auto space = [](char ch) { return ch == ' ' || ch == '\t' || ch == '\n' || ch == '\r'; };
  const std::string open = "<" + tag;
  for (std::size_t pos = xml.find(open); pos != std::string::npos; pos = xml.find(open, pos + 1)) {
    std::size_t i = pos + open.size();
    if (i >= xml.size() || !space(xml[i])) continue;  // a longer tag name, e.g. <end-time
    // Attributes up to the end of the element: name = "value" or name = 'value'.
    while (i < xml.size()) {
      while (i < xml.size() && space(xml[i])) ++i;
      if (i >= xml.size() || xml[i] == '>' || xml[i] == '/') break;
      const std::size_t name_begin = i;
      while (i < xml.size() && !space(xml[i]) && xml[i] != '=' && xml[i] != '>' && xml[i] != '/') {
        ++i;
      }
      const std::string_view name(xml.data() + name_begin, i - name_begin);
      while (i < xml.size() && space(xml[i])) ++i;
      if (i >= xml.size() || xml[i] != '=') break;  // malformed: SUMO will say so
      ++i;
      while (i < xml.size() && space(xml[i])) ++i;
      if (i >= xml.size() || (xml[i] != '"' && xml[i] != '\'')) break;
      const char quote = xml[i++];
      const std::size_t end = xml.find(quote, i);
      if (end == std::string::npos) return {};
      if (name == "value") return xml.substr(i, end - i);
      i = end + 1;
    }
  }
  return {};
}

/// The text without its <!-- --> comments (an unclosed one runs to the end). One pass: erasing
/// in place from the front was quadratic in the number of comments.
std::string strip_xml_comments(const std::string& xml) {
  std::string out;
  out.reserve(xml.size());
  std::size_t from = 0;
  for (std::size_t open = xml.find("<!--"); open != std::string::npos;
       open = xml.find("<!--", from)) {
    out.append(xml, from, open - from);
    const std::size_t close = xml.find("-->", open + 4);
    if (close == std::string::npos) return out;
    from = close + 3;
  }
  out.append(xml, from, std::string::npos);
  return out;
}

/// Reads step length, seed, end time and lateral resolution of a .sumocfg into `s` (those
/// present); overrides are applied afterwards.
void read_sumocfg(const std::string& path, Scenario& s) {
  const std::string xml = strip_xml_comments(read_text(path));
  const auto number = [&](const std::string& tag, auto fallback) {
    using T = decltype(fallback);
    const std::string text = sumocfg_value(xml, tag);
    if (text.empty()) return fallback;
    try {
      return parse_option_value<T>("<" + tag + " value>", text);
    } catch (const InputError& e) {
      throw InputError(path + ": " + e.what());
    }
  };
  s.step_length_s = number("step-length", s.step_length_s);
  s.seed = number("seed", static_cast<int>(s.seed));
  s.lateral_resolution_m = number("lateral-resolution", s.lateral_resolution_m);
  const double end = number("end", -1.0);
  // SUMO's default end is -1 (no end): the run then lasts kSumocfgDefaultDuration_s.
  s.duration_s = end > 0.0 ? end : kSumocfgDefaultDuration_s;
}

/// Range checks of the [sim] and [ego] values (both file kinds).
void check_ranges(const Values& v, const Scenario& s) {
  if (!(s.step_length_s > 0.0 && s.step_length_s <= 1.0)) {
    v.fail("sim.step_length", "must be in (0, 1] s, got " + format_number(s.step_length_s));
  }
  if (!(s.duration_s > 0.0)) {
    v.fail("sim.duration", "must be > 0 s, got " + format_number(s.duration_s));
  }
  if (s.seed < 0) v.fail("sim.seed", "must be >= 0, got " + std::to_string(s.seed));
  if (!(s.lateral_resolution_m >= 0.0)) {
    v.fail("sim.lateral_resolution",
           "must be >= 0 m (0: sublane model off), got " + format_number(s.lateral_resolution_m));
  }
  if (s.ego_id.empty()) v.fail("ego.id", "must not be empty");
  if (!(s.desired_speed_mps > 0.0)) {
    v.fail("ego.desired_speed", "must be > 0 m/s, got " + format_number(s.desired_speed_mps));
  }
}

}  // namespace

const std::vector<ScenarioKey>& scenario_keys() {
  static const std::vector<ScenarioKey> keys = {
      {"sim.net", "PATH", true, "SUMO network (--net-file)"},
      {"sim.routes", "PATHS", true, "comma-separated route files: ego + parked cars"},
      {"sim.additional", "PATHS", false, "comma-separated additional files (default: none)"},
      {"sim.step_length", "X", true, "SUMO step = planning period (s, in (0, 1])"},
      {"sim.duration", "X", true, "simulated time after which the run ends (s, > 0)"},
      {"sim.seed", "N", true, "SUMO random seed (>= 0)"},
      {"sim.lateral_resolution", "X", false, "SUMO sublane resolution (m; 0: sublane model off)"},
      {"ego.id", "ID", true, "id of the ego vehicle in sim.routes"},
      {"ego.goal_edge", "ID", true, "edge the ego must reach (front bumper on it)"},
      {"ego.desired_speed", "X", true, "the planner's desired speed (m/s, > 0)"},
      {"traffic.density", "X", true, "background traffic density (veh/h/lane, >= 0)"},
      {"traffic.routes", "PATH", true, "background traffic file; {density} = traffic.density"},
  };
  return keys;
}

Scenario load_scenario(const std::string& path,
                       const std::vector<std::pair<std::string, std::string>>& overrides) {
  Scenario s;
  const bool from_sumocfg = fs::path(path).extension() == ".sumocfg";
  const std::string text = read_text(path);  // InputError if missing
  s.file = fs::absolute(path).lexically_normal().string();
  s.name = fs::path(path).stem().string();
  const fs::path file_dir = fs::path(s.file).parent_path();
  const fs::path cwd = fs::current_path();

  po::options_description desc = scenario_description(s.planner);
  po::variables_map vm;

  // Overrides first: po::store keeps the first value stored for a key, so they take precedence
  // over the file's.
  std::set<std::string> overridden;
  {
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
        throw InputError(std::string(kCommandLine) + ": unknown key '" + key + "'");
      }
      if (from_sumocfg && is_file_key(key)) {
        throw InputError(std::string(kCommandLine) + ": " + key +
                         ": not applicable to a .sumocfg scenario (SUMO reads net and routes "
                         "from " +
                         path + ")");
      }
      if (!overridden.insert(key).second) {
        throw InputError(std::string(kCommandLine) + ": key '" + key + "' given more than once");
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
  }

  // (po::store above also stored the planner defaults, so a .sumocfg needs no parse of its own.)
  if (!from_sumocfg) {
    check_sections(text, path, allowed_sections(desc));
    try {
      std::istringstream in(text);
      const po::parsed_options parsed =
          po::parse_config_file(in, desc, /*allow_unregistered=*/true);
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

  const Values v(path, vm, overridden);

  // Planner keys: run each binding notifier (converts the text into s.planner) with its source.
  for (const auto& [key, value] : vm) {
    if (!is_planner_key(key) || value.empty()) continue;
    try {
      desc.find(key, false).semantic()->notify(value.value());
    } catch (const InputError& e) {
      throw InputError(v.source(key) + ": " + e.what());
    }
  }
  try {
    validate_options(s.planner);
  } catch (const InputError& e) {
    // The message starts with the key ("planner.particles: must be ..."): name its source.
    const std::string what = e.what();
    const std::string key = what.substr(0, what.find(':'));
    throw InputError(v.source(key) + ": " + what);
  }

  if (from_sumocfg) {
    s.sumocfg = s.file;
    read_sumocfg(s.file, s);
    s.ego_id = v.text_or("ego.id", s.ego_id);
    s.goal_edge = v.text_or("ego.goal_edge", "");
  } else {
    for (const ScenarioKey& k : scenario_keys()) {
      if (k.required && !v.has(k.key)) {
        throw InputError(path + ": missing required key '" + k.key + "'");
      }
    }
    s.ego_id = trim_copy(v.text("ego.id"));
    s.goal_edge = trim_copy(v.text("ego.goal_edge"));
  }
  s.step_length_s = v.number_or<double>("sim.step_length", s.step_length_s);
  s.duration_s = v.number_or<double>("sim.duration", s.duration_s);
  s.seed = v.number_or<int>("sim.seed", static_cast<int>(s.seed));
  s.lateral_resolution_m = v.number_or<double>("sim.lateral_resolution", s.lateral_resolution_m);
  s.desired_speed_mps = v.number_or<double>("ego.desired_speed", s.desired_speed_mps);
  check_ranges(v, s);
  if (from_sumocfg) return s;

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
  return s;
}

std::vector<std::string> Scenario::sumo_args(const std::string& out_dir) const {
  const auto join = [](const std::vector<std::string>& items) {
    std::string out;
    for (const std::string& item : items) out += (out.empty() ? "" : ",") + item;
    return out;
  };
  const fs::path out(out_dir);
  std::vector<std::string> args;
  if (!sumocfg.empty()) {
    args = {"-c", sumocfg};
  } else {
    args = {"-n", net, "-r", join(routes)};
    if (!additional.empty()) {
      args.insert(args.end(), {"-a", join(additional)});
    }
  }
  args.insert(args.end(),
              {"--step-length", format_number(step_length_s), "--seed", std::to_string(seed),
               "--begin", "0", "--end", format_number(duration_s)});
  if (lateral_resolution_m > 0.0) {
    args.insert(args.end(), {"--lateral-resolution", format_number(lateral_resolution_m)});
  }
  args.insert(args.end(),
              {"--collision.check-junctions", "true", "--collision.action", "warn",
               "--collision.mingap-factor", "0", "--collision-output",
               (out / "collisions.xml").string(), "--tripinfo-output",
               (out / "tripinfo.xml").string(), "--time-to-teleport", "-1", "--no-step-log", "true",
               "--duration-log.disable", "true", "--log", (out / "sumo.log").string()});
  return args;
}

}  // namespace swarmdrive::sim
