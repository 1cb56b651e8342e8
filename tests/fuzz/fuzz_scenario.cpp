// libFuzzer target: the scenario config reader (sim::load_scenario: .ini sections and keys,
// planner options binding and validation, .sumocfg values). SUMO is never started.
//
// Input layout: the scenario file, optionally followed by a line "%%" and command-line overrides,
// one "key=value" per line. An input starting with '<' is read as a .sumocfg, otherwise as an .ini.
// The scenario lives in a scratch folder that holds the files its paths may name: net.net.xml,
// ego.rou.xml, extra.add.xml and traffic.<density>.rou.xml for densities 0, 300 and 600.
// Any input must either load or throw swarmdrive::InputError with a one-line message.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "scenario_fuzz_input.hpp"
#include "swarmdrive/common/error.hpp"
#include "swarmdrive/sim/scenario.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path& scratch_dir() {
  static const fs::path dir = [] {
    fs::path d =
        fs::temp_directory_path() / ("swarmdrive_fuzz_scenario_" + std::to_string(::getpid()));
    fs::create_directories(d);
    for (const char* name : swarmdrive::fuzz::kScenarioScratchFiles) {
      std::ofstream(d / name) << "<xml/>\n";
    }
    return d;
  }();
  // Registered after `dir` is constructed, so it runs before `dir` is destroyed.
  static const bool cleanup = std::atexit([] {
                                std::error_code ec;
                                fs::remove_all(scratch_dir(), ec);
                              }) == 0;
  (void)cleanup;
  return dir;
}

[[noreturn]] void fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "%s: %s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace swarmdrive;
  const fuzz::ScenarioInput in =
      fuzz::split_scenario_input({reinterpret_cast<const char*>(data), size});
  const std::string_view file_text = in.file_text;
  const auto& overrides = in.overrides;
  const fs::path path = scratch_dir() / (in.sumocfg ? "fuzz.sumocfg" : "fuzz.ini");
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(file_text.data(), static_cast<std::streamsize>(file_text.size()));
  }
  try {
    const sim::Scenario s = sim::load_scenario(path.string(), overrides);
    // A loaded scenario is in range (docs/scenarios.md) and can be turned into a command line.
    if (!(s.step_length_s > 0.0 && s.step_length_s <= 1.0) || !(s.duration_s > 0.0) ||
        !std::isfinite(s.duration_s) || s.seed < 0 || s.ego_id.empty() ||
        (s.desired_speed_mps &&
         (!(*s.desired_speed_mps > 0.0) || !std::isfinite(*s.desired_speed_mps)))) {
      fail("loaded scenario out of range", s.file);
    }
    s.planner.validate();
    (void)s.sumo_args(scratch_dir().string());
  } catch (const InputError& e) {
    const std::string what = e.what();
    if (what.empty() || what.find('\n') != std::string::npos) {
      fail("error message is not one line", what);
    }
  }
  return 0;
}
