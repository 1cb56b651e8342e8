// Reads a SUMO configuration's settings with pugixml (src/sim/sumocfg.hpp).
#include "sumocfg.hpp"

#include <array>
#include <filesystem>
#include <map>
#include <string_view>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/common/text.hpp"
#include "swarmdrive/sim/options_binding.hpp"
#include "xml_file.hpp"

namespace swarmdrive::sim::detail {
namespace {

namespace fs = std::filesystem;

/// The options read here with their synonyms in SUMO 1.15 (checked with `sumo -c ...
/// --save-configuration`: <net>, <n>, <routes>, <r>, <b>, <e> are accepted).
constexpr std::array<std::pair<std::string_view, std::string_view>, 8> kSynonyms = {{
    {"net", "net-file"},
    {"n", "net-file"},
    {"routes", "route-files"},
    {"r", "route-files"},
    {"additional", "additional-files"},
    {"a", "additional-files"},
    {"b", "begin"},
    {"e", "end"},
}};

std::string canonical(std::string_view name) {
  for (const auto& [alias, option] : kSynonyms) {
    if (alias == name) return std::string(option);
  }
  return std::string(name);
}

using text::trim;

/// Option name → value text, the first occurrence of each (SUMO rejects an option set twice).
std::map<std::string, std::string> read_options(const std::string& path) {
  pugi::xml_document doc;
  parse_xml(path, read_file_bytes(path), doc);
  std::map<std::string, std::string> options;
  for_each_element(doc, [&](const pugi::xml_node& e) {
    pugi::xml_attribute value = e.attribute("value");
    if (!value) value = e.attribute("v");
    std::string text;
    if (value) {
      text = value.value();
    } else {
      text = std::string(trim(e.child_value()));  // <end>60</end>
      if (text.empty()) return;
    }
    options.emplace(canonical(e.name()), std::move(text));
  });
  return options;
}

/// A comma-separated file list, each entry trimmed and resolved relative to `dir`.
std::vector<std::string> paths(const std::string& list, const fs::path& dir) {
  std::vector<std::string> out;
  std::size_t begin = 0;
  while (begin <= list.size()) {
    const std::size_t comma = std::min(list.find(',', begin), list.size());
    const std::string_view item = trim(std::string_view(list).substr(begin, comma - begin));
    if (!item.empty()) {
      fs::path p{std::string(item)};
      if (p.is_relative()) p = dir / p;
      out.push_back(fs::absolute(p).lexically_normal().string());
    }
    begin = comma + 1;
  }
  return out;
}

}  // namespace

SumocfgSettings read_sumocfg_settings(const std::string& path) {
  const std::map<std::string, std::string> options = read_options(path);
  const fs::path dir = fs::absolute(path).parent_path();
  const auto find = [&](const char* name) -> const std::string* {
    const auto it = options.find(name);
    return it == options.end() ? nullptr : &it->second;
  };
  // "<end value>: expected a number, got 'soon'", named by the file.
  const auto number = [&](const char* name, auto type) -> std::optional<decltype(type)> {
    const std::string* text = find(name);
    if (text == nullptr) return std::nullopt;
    try {
      std::string key = "<";  // (built step by step: GCC 12 -Wrestrict false positive)
      key.append(name).append(" value>");
      return parse_option_value<decltype(type)>(key, *text);
    } catch (const InputError& e) {
      throw InputError(path + ": " + e.what());
    }
  };
  // Times may also be SUMO's "H:M:S".
  const auto time = [&](const char* name) -> std::optional<double> {
    const std::string* text = find(name);
    if (text == nullptr) return std::nullopt;
    if (const auto t = parse_sumo_time(*text)) return t;
    return number(name, 0.0);  // throws the usual message
  };
  SumocfgSettings c;
  if (const std::string* net = find("net-file")) {
    const std::vector<std::string> p = paths(*net, dir);
    if (!p.empty()) c.net_file = p.front();
  }
  if (const std::string* r = find("route-files")) c.route_files = paths(*r, dir);
  if (const std::string* a = find("additional-files")) c.additional_files = paths(*a, dir);
  c.begin_s = time("begin");
  c.end_s = time("end");
  c.step_length_s = number("step-length", 0.0);
  c.time_to_teleport_s = number("time-to-teleport", 0.0);
  if (const auto seed = number("seed", 0)) c.seed = *seed;
  c.lateral_resolution_m = number("lateral-resolution", 0.0);
  return c;
}

}  // namespace swarmdrive::sim::detail
