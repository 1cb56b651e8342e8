// Inputs the scenario fuzzer (tests/fuzz/fuzz_scenario.cpp) found crashing sim::load_scenario,
// kept in tests/fuzz/regressions/scenario/: each must now give a clear one-line InputError.
// The files use the fuzzer's layout: the scenario, optionally a line "%%" and "key=value"
// overrides; they are loaded from a folder with the files the fuzzer's scratch folder holds.
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "../fuzz/scenario_fuzz_input.hpp"
#include "swarmdrive/common/error.hpp"
#include "swarmdrive/sim/scenario.hpp"
#include "test_support.hpp"

namespace swarmdrive::sim {
namespace {

namespace fs = std::filesystem;

struct Regression {
  const char* file;                ///< in tests/fuzz/regressions/scenario/
  std::vector<std::string> parts;  ///< every one must be in the message
};

/// Loads a regression input as the fuzzer does; returns the error message ("" if it loaded, then
/// `loaded` holds the scenario).
std::string load_like_the_fuzzer(const std::string& input, Scenario* loaded = nullptr) {
  const test::ScratchDir dir;
  for (const char* name : fuzz::kScenarioScratchFiles) {
    dir.write(name, "<xml/>\n");
  }
  const fuzz::ScenarioInput in = fuzz::split_scenario_input(input);
  const std::string path =
      dir.write(in.sumocfg ? "fuzz.sumocfg" : "fuzz.ini", std::string(in.file_text));
  try {
    const Scenario s = load_scenario(path, in.overrides);
    if (loaded != nullptr) *loaded = s;
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

class ScenarioFuzzRegression : public ::testing::TestWithParam<Regression> {};

TEST_P(ScenarioFuzzRegression, GivesAClearError) {
  const Regression& r = GetParam();
  const fs::path file =
      fs::path(SWARMDRIVE_SOURCE_DIR) / "tests/fuzz/regressions/scenario" / r.file;
  ASSERT_TRUE(fs::is_regular_file(file)) << file;
  const std::string message = load_like_the_fuzzer(test::slurp(file));
  ASSERT_FALSE(message.empty()) << r.file << " loaded without an error";
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  for (const std::string& p : r.parts) {
    EXPECT_NE(message.find(p), std::string::npos) << p << " / " << message;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Inputs, ScenarioFuzzRegression,
    ::testing::Values(
        // frozen_horizon = 1e300: Options::frozen_controls() converted 3.3e300 steps to int (UB).
        Regression{
            "frozen_horizon_1e300.ini",
            {"fuzz.ini: planner.frozen_horizon", "must be shorter than the trajectory", "1e+300"}},
        // An override with an empty key ("=" after %%): boost's find_nothrow() threw
        // ambiguous_option (it matches every key), uncaught: std::terminate. As found, and
        // minimised.
        Regression{"override_with_empty_key_found.ini", {"command line: unknown key ''"}},
        Regression{"override_with_empty_key.ini", {"command line: unknown key ''"}}),
    [](const auto& p) {
      std::string name = p.param.file;
      for (char& ch : name) {
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      }
      return name;
    });

// The same frozen-horizon overflow reached through a command-line override and through a tiny Δt.
TEST(ScenarioFuzzRegression, FrozenHorizonOverflowFromOverridesAndDt) {
  const fs::path ini =
      fs::path(SWARMDRIVE_SOURCE_DIR) / "tests/fuzz/corpus/scenario/suburban_main.ini";
  const std::string text = test::slurp(ini);
  const std::string big = load_like_the_fuzzer(text + "\n%%\nplanner.frozen_horizon=1e300\n");
  EXPECT_NE(big.find("command line: planner.frozen_horizon: must be shorter"), std::string::npos)
      << big;
  const std::string tiny_dt = load_like_the_fuzzer(text + "\n%%\nplanner.dt=1e-300\n");
  EXPECT_NE(tiny_dt.find("planner.frozen_horizon: must be shorter"), std::string::npos) << tiny_dt;
}

// A .sumocfg whose <seed value="1(/> lost its closing quote: the value runs to the next quote,
// lines later. The scanner quoted it whole over several lines; pugixml finds the document is not
// well-formed and says where, in one line.
TEST(ScenarioFuzzRegression, SumocfgValueOverSeveralLinesGivesAOneLineError) {
  const fs::path file = fs::path(SWARMDRIVE_SOURCE_DIR) /
                        "tests/fuzz/regressions/scenario/sumocfg_multiline_value.sumocfg";
  ASSERT_TRUE(fs::is_regular_file(file)) << file;
  const std::string message = load_like_the_fuzzer(test::slurp(file));
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  EXPECT_NE(message.find("fuzz.sumocfg: not well-formed XML (line "), std::string::npos) << message;
}

// A .sumocfg with a 150 kB attribute: the std::regex that read its values recursed per character
// and overflowed the stack (segfault of `swarmdrive run` from about 100 kB on). pugixml parses
// without recursion: the malformed file is a one-line error, a well-formed one with the same
// 150 kB attribute loads.
TEST(ScenarioFuzzRegression, SumocfgWithAHugeAttributeLoads) {
  const fs::path file = fs::path(SWARMDRIVE_SOURCE_DIR) /
                        "tests/fuzz/regressions/scenario/sumocfg_long_attribute.sumocfg";
  ASSERT_TRUE(fs::is_regular_file(file)) << file;
  const std::string message = load_like_the_fuzzer(test::slurp(file));
  EXPECT_NE(message.find("fuzz.sumocfg: not well-formed XML (line 4)"), std::string::npos)
      << message;
  Scenario s;
  const std::string big(150 * 1024, 'a');
  ASSERT_EQ(load_like_the_fuzzer("<configuration><time><end value=\"5\"/><step-length " + big +
                                     "=\"x\" value=\"0.025\"/></time></configuration>",
                                 &s),
            "");
  EXPECT_EQ(s.duration_s, 5.0);
  EXPECT_EQ(s.step_length_s, 0.025);
}

// Deep nesting cannot overflow the stack either (the element walk is iterative).
TEST(ScenarioFuzzRegression, SumocfgNestedDeeplyLoads) {
  std::string cfg = "<configuration>";
  for (int i = 0; i < 200000; ++i) cfg += "<a>";
  cfg += "<end value=\"7\"/>";
  for (int i = 0; i < 200000; ++i) cfg += "</a>";
  cfg += "</configuration>";
  Scenario s;
  ASSERT_EQ(load_like_the_fuzzer(cfg, &s), "");
  EXPECT_EQ(s.duration_s, 7.0);
}

// The values of a .sumocfg: double or single quotes, any attribute order, comments skipped,
// a longer tag name is not the tag (read by pugixml now; the test from the scanner stays).
TEST(ScenarioFuzzRegression, SumocfgValuesAreReadWithoutRegex) {
  Scenario s;
  const std::string cfg =
      "<configuration>\n  <!-- <end value=\"99\"/> -->\n  <end-time value=\"7\"/>\n"
      "  <end\n   foo='value=\"1\"' value='12.5'/>\n  <step-length value = \"0.025\" />\n"
      "  <seed a=\"b\" value=\"42\"/>\n</configuration>\n";
  ASSERT_EQ(load_like_the_fuzzer(cfg, &s), "");
  EXPECT_EQ(s.duration_s, 12.5);
  EXPECT_EQ(s.step_length_s, 0.025);
  EXPECT_EQ(s.seed, 42);
}

}  // namespace
}  // namespace swarmdrive::sim
