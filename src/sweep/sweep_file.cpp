// sweep::parse_sweep_file: the strict reader of sweep files (docs/sweeps.md).
#include "swarmdrive/sweep/sweep_file.hpp"

#include <algorithm>
#include <boost/program_options.hpp>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <system_error>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/common/text.hpp"
#include "swarmdrive/sweep/files.hpp"

namespace swarmdrive::sweep {
namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace {

constexpr long kMaxRange = 100000;  ///< values one "A..B" may expand to

/// Sections a sweep file may have besides the scenario keys' own ("sim", "planner.weight").
const std::set<std::string>& own_sections() {
  static const std::set<std::string> s = {"sweep", "density", "slurm"};
  return s;
}

/// Keys a sweep file sets through [sweep] instead, with the hint for the error.
std::string reserved_hint(const std::string& key) {
  if (key == "sim.seed" || key == "planner.seed") return "set seeds with [sweep] seed";
  if (key == "traffic.density") return "set densities with [sweep] density or [density]";
  return {};
}

bool parse_integer(const std::string& text, long& out) {
  if (text.empty() || text.size() > 18) return false;
  std::size_t i = text[0] == '-' ? 1 : 0;
  if (i == text.size()) return false;
  for (std::size_t k = i; k < text.size(); ++k) {
    if (text[k] < '0' || text[k] > '9') return false;
  }
  out = std::stol(text);
  return true;
}

/// Every proper dotted prefix of every catalog key ("planner", "planner.weight").
std::set<std::string> key_sections(const KeyCatalog& catalog) {
  std::set<std::string> sections;
  for (const std::string& key : catalog.keys) {
    for (auto pos = key.find('.'); pos != std::string::npos; pos = key.find('.', pos + 1)) {
      sections.insert(key.substr(0, pos));
    }
  }
  return sections;
}

/// Boost's parser drops a section header without keys: check every header here.
void check_sections(const std::string& text, const std::string& file,
                    const std::set<std::string>& allowed) {
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    const std::string s(text::trim(line));
    if (s.size() >= 2 && s.front() == '[' && s.back() == ']') {
      const std::string name(text::trim(std::string_view(s).substr(1, s.size() - 2)));
      if (allowed.count(name) == 0 && own_sections().count(name) == 0) {
        throw InputError(file + ": line " + std::to_string(number) + ": unknown section '[" + name +
                         "]'");
      }
    }
  }
}

std::string resolve(const std::string& p, const fs::path& base) {
  fs::path path(p);
  if (path.is_relative()) path = base / path;
  return fs::absolute(path).lexically_normal().string();
}

/// A density list: numbers >= 0 in shortest form, or exactly {kShipped}.
std::vector<std::string> parse_densities(const std::string& text, const std::string& what) {
  std::vector<std::string> values = parse_value_list(text, what);
  if (std::find(values.begin(), values.end(), kShipped) != values.end()) {
    if (values.size() != 1) {
      throw InputError(what + ": '" + std::string(kShipped) +
                       "' stands for every shipped density and cannot be combined with other "
                       "values, got '" +
                       text + "'");
    }
    return values;
  }
  std::set<double> seen;
  for (std::string& v : values) {
    const std::optional<double> d = text::parse_number<double>(v);
    if (!d || *d < 0.0) {
      throw InputError(what + ": expected densities >= 0 (veh/h/lane) or '" +
                       std::string(kShipped) + "', got '" + v + "'");
    }
    if (!seen.insert(*d).second) throw InputError(what + ": density " + v + " given twice");
    v = text::format_number(*d);
  }
  return values;
}

double parse_seconds(const std::string& text, const std::string& what, bool allow_zero) {
  const std::optional<double> v = text::parse_number<double>(text);
  if (!v || *v < 0.0 || (!allow_zero && *v == 0.0)) {
    throw InputError(what + ": expected a number of seconds " + (allow_zero ? ">= 0" : "> 0") +
                     ", got '" + text + "'");
  }
  return *v;
}

}  // namespace

std::vector<std::string> parse_value_list(const std::string& text, const std::string& what,
                                          bool split_at_comma) {
  const bool bar = text.find('|') != std::string::npos || !split_at_comma;
  std::vector<std::string> out;
  std::set<std::string> seen;
  const auto add = [&](const std::string& v) {
    if (!seen.insert(v).second) throw InputError(what + ": value '" + v + "' given twice");
    out.push_back(v);
  };
  for (const std::string& item : text::split(text, bar ? '|' : ',')) {
    if (item.empty()) {
      throw InputError(what + ": empty entry in the list '" + text + "'");
    }
    const auto dots = item.find("..");
    long a = 0;
    long b = 0;
    if (dots != std::string::npos &&
        parse_integer(std::string(text::trim(std::string_view(item).substr(0, dots))), a) &&
        parse_integer(std::string(text::trim(std::string_view(item).substr(dots + 2))), b)) {
      if (b < a || b - a >= kMaxRange) {
        throw InputError(what + ": range '" + item + "' must go upwards and span at most " +
                         std::to_string(kMaxRange) + " values");
      }
      for (long v = a; v <= b; ++v) add(std::to_string(v));
      continue;
    }
    add(item);
  }
  return out;
}

namespace {

/// A key of the [sweep] section (`k`: the name after "sweep.") into `s`.
void set_sweep_key(SweepFile& s, const std::string& k, const std::string& value,
                   const std::string& where, const std::string& path, const fs::path& dir) {
  std::error_code ec;
  if (k == "scenarios") {
    for (const std::string& p : parse_value_list(value, where)) {
      const std::string abs = resolve(p, dir);
      if (!fs::is_regular_file(abs, ec)) {
        throw InputError(where + ": scenario file not found: " + abs);
      }
      if (fs::path(abs).extension() != ".ini") {
        throw InputError(where + ": expected scenario .ini files, got '" + p + "'");
      }
      s.scenarios.push_back(abs);
    }
  } else if (k == "density") {
    s.densities = parse_densities(value, where);
  } else if (k == "seed") {
    for (const std::string& v : parse_value_list(value, where)) {
      long seed = 0;
      if (!parse_integer(v, seed) || seed < 0) {
        throw InputError(where + ": expected integers >= 0 (or A..B), got '" + v + "'");
      }
      s.seeds.push_back(std::to_string(seed));
    }
  } else if (k == "driver") {
    for (const std::string& v : parse_value_list(value, where)) {
      const auto& d = known_drivers();
      if (std::find(d.begin(), d.end(), v) == d.end()) {
        throw InputError(where + ": expected swarmdrive or sumo, got '" + v + "'");
      }
      s.drivers.push_back(v);
    }
  } else if (k == "fcd") {
    if (value != "true" && value != "false") {
      throw InputError(where + ": expected true or false, got '" + value + "'");
    }
    s.fcd = value == "true";
  } else if (k == "timeout") {
    s.timeout_s = parse_seconds(value, where, /*allow_zero=*/true);
  } else if (k == "kill_grace") {
    s.kill_grace_s = parse_seconds(value, where, /*allow_zero=*/false);
  } else {
    throw InputError(path + ": unknown key '" + "sweep." + k +
                     "' (expected scenarios, density, seed, driver, fcd, timeout, kill_grace)");
  }
}

/// The values a scenario key sweeps over; paths resolved against the sweep file's folder.
KeyValues scenario_key_values(const KeyCatalog& catalog, const std::string& key,
                              const std::string& value, const std::string& where,
                              const fs::path& dir) {
  if (const std::string hint = reserved_hint(key); !hint.empty()) {
    throw InputError(where + ": not allowed in a sweep file (" + hint + ")");
  }
  const bool list_key = catalog.path_list_keys.count(key) != 0;
  KeyValues kv{key, parse_value_list(value, where, /*split_at_comma=*/!list_key)};
  if (catalog.path_keys.count(key) == 0 && !list_key) return kv;
  for (std::string& v : kv.values) {
    if (!list_key) {
      v = resolve(v, dir);
      continue;
    }
    std::string joined;
    for (const std::string& part : text::split(v, ',')) {
      if (part.empty()) {
        throw InputError(where + ": empty entry in the path list '" + v + "'");
      }
      if (!joined.empty()) joined += ',';
      joined += resolve(part, dir);
    }
    v = joined;
  }
  return kv;
}

/// The sweep file's entries, in file order (boost's config-file syntax).
std::vector<po::option> read_entries(const std::string& text, const std::string& path) {
  const po::options_description none;
  try {
    std::istringstream in(text);
    return po::parse_config_file(in, none, /*allow_unregistered=*/true).options;
  } catch (const po::error& e) {
    throw InputError(path + ": " + e.what());
  }
}

/// The checks after every key: sweep.scenarios given, with distinct names, and each
/// [density] entry naming one of them.
void check_scenarios(SweepFile& s, const std::string& path,
                     const std::vector<std::pair<std::string, std::string>>& density_entries) {
  if (s.scenarios.empty()) throw InputError(path + ": missing required key 'sweep.scenarios'");
  std::set<std::string> names;
  for (const std::string& sc : s.scenarios) {
    if (!names.insert(fs::path(sc).stem().string()).second) {
      throw InputError(path + ": sweep.scenarios: two scenarios are named '" +
                       fs::path(sc).stem().string() + "' (job folders are named by file stem)");
    }
  }
  for (const auto& [name, value] : density_entries) {
    const std::string where = path + ": density." + name;
    if (names.count(name) == 0) {
      throw InputError(where + ": no scenario named '" + name + "' in sweep.scenarios");
    }
    s.scenario_densities[name] = parse_densities(value, where);
  }
}

}  // namespace

SweepFile parse_sweep_file(const std::string& path, const KeyCatalog& catalog) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path + ": is a directory, not a sweep file");
  const std::string text = read_file(path);
  SweepFile s;
  s.file = fs::absolute(path).lexically_normal().string();
  s.name = fs::path(path).stem().string();
  const fs::path dir = fs::path(s.file).parent_path();
  check_sections(text, path, key_sections(catalog));

  std::set<std::string> seen;
  std::vector<std::pair<std::string, std::string>> density_entries;  // [density], file order
  for (const po::option& o : read_entries(text, path)) {
    const std::string& key = o.string_key;
    const std::string value =
        o.value.empty() ? std::string() : std::string(text::trim(o.value.front()));
    const std::string where = path + ": " + key;
    if (!seen.insert(key).second)
      throw InputError(path + ": key '" + key + "' given more than once");
    if (value.empty()) throw InputError(where + ": expected a value");
    if (key.rfind("sweep.", 0) == 0) {
      set_sweep_key(s, key.substr(6), value, where, path, dir);
    } else if (key.rfind("slurm.", 0) == 0) {
      set_slurm_option(s.slurm, key.substr(6), value, where);
    } else if (key.rfind("density.", 0) == 0) {
      density_entries.emplace_back(key.substr(8), value);
    } else if (catalog.keys.count(key) != 0) {
      s.keys.push_back(scenario_key_values(catalog, key, value, where, dir));
    } else {
      throw InputError(path + ": unknown key '" + key + "'");
    }
  }
  check_scenarios(s, path, density_entries);
  return s;
}

}  // namespace swarmdrive::sweep
