#pragma once
// The scenario fuzzer's input layout, shared by the fuzz target (fuzz_scenario.cpp) and the unit
// test that replays its regressions (tests/unit/sim_fuzz_regression_test.cpp): the scenario file,
// optionally followed by a line "%%" and command-line overrides, one "key=value" per line (lines
// without '=' are ignored). An input starting with '<' is a .sumocfg, otherwise an .ini.
#include <array>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace swarmdrive::fuzz {

/// The files the scenario's scratch folder holds (paths in the scenario may name them).
inline constexpr std::array<const char*, 6> kScenarioScratchFiles = {
    "net.net.xml",       "ego.rou.xml",         "extra.add.xml",
    "traffic.0.rou.xml", "traffic.300.rou.xml", "traffic.600.rou.xml"};

struct ScenarioInput {
  std::string_view file_text;  ///< the scenario file (a view into the input)
  std::vector<std::pair<std::string, std::string>> overrides;
  bool sumocfg = false;  ///< file_text is a .sumocfg
};

inline ScenarioInput split_scenario_input(std::string_view input) {
  ScenarioInput in;
  in.file_text = input;
  if (const auto sep = input.find("\n%%\n"); sep != std::string_view::npos) {
    in.file_text = input.substr(0, sep + 1);
    std::string_view rest = input.substr(sep + 4);
    while (!rest.empty()) {
      const auto nl = rest.find('\n');
      const std::string_view line = rest.substr(0, nl);
      rest = nl == std::string_view::npos ? std::string_view() : rest.substr(nl + 1);
      if (const auto eq = line.find('='); eq != std::string_view::npos) {
        in.overrides.emplace_back(std::string(line.substr(0, eq)),
                                  std::string(line.substr(eq + 1)));
      }
    }
  }
  in.sumocfg = !in.file_text.empty() && in.file_text.front() == '<';
  return in;
}

}  // namespace swarmdrive::fuzz
