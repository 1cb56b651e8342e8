// The scenario reader's InputErrors carry source (the file or "command line") and key as fields
// (issue 14): the sweep renames an override's source from the fields, not from the message.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/sim/scenario.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using swarmdrive::InputError;
using swarmdrive::sim::load_scenario;
using Overrides = std::vector<std::pair<std::string, std::string>>;

const std::string kScenario =
    (fs::path(SWARMDRIVE_SOURCE_DIR) / "scenarios" / "suburban_main.ini").string();

InputError error_of(const std::string& file, const Overrides& overrides) {
  try {
    (void)load_scenario(file, overrides);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for " << file;
  return InputError("none");
}

TEST(ScenarioInputError, OverrideOutOfRangeNamesCommandLineAndKey) {
  const InputError e = error_of(kScenario, {{"sim.duration", "-1"}});
  EXPECT_EQ(e.source(), swarmdrive::sim::kCommandLineSource);
  EXPECT_EQ(e.key(), "sim.duration");
  EXPECT_NE(e.message().find("must be > 0 s, got -1"), std::string::npos) << e.what();
  EXPECT_EQ(std::string(e.what()), "command line: sim.duration: " + e.message());
}

TEST(ScenarioInputError, OverrideNotANumberNamesCommandLineAndKey) {
  const InputError e = error_of(kScenario, {{"planner.particles", "many"}});
  EXPECT_EQ(e.source(), swarmdrive::sim::kCommandLineSource);
  EXPECT_EQ(e.key(), "planner.particles");
  EXPECT_NE(e.message().find("'many'"), std::string::npos) << e.what();
}

// Values that convert but fail planner::Options::validate(): the key comes from the error's
// field (not read back out of its message), the source from where the key was given.
TEST(ScenarioInputError, InvalidPlannerOverrideNamesCommandLineAndKey) {
  const InputError e = error_of(kScenario, {{"planner.particles", "1"}});
  EXPECT_EQ(e.source(), swarmdrive::sim::kCommandLineSource);
  EXPECT_EQ(e.key(), "planner.particles");
  EXPECT_EQ(e.message(), "must be in [2, 100000], got 1");
  EXPECT_EQ(std::string(e.what()),
            "command line: planner.particles: must be in [2, 100000], got 1");
  const InputError pso = error_of(kScenario, {{"planner.iterations", "-1"}});
  EXPECT_EQ(pso.key(), "planner.iterations") << pso.what();
  EXPECT_EQ(pso.message(), "must be >= 0, got -1");
}

TEST(ScenarioInputError, BadValueInTheFileNamesTheFileAndKey) {
  // The shipped scenario with absolute paths, elsewhere, and a duration that is no number.
  const std::string dir_of = (fs::path(SWARMDRIVE_SOURCE_DIR) / "scenarios").string() + "/";
  std::string ini = swarmdrive::test::slurp(kScenario);
  const auto replace = [&ini](const std::string& from, const std::string& to) {
    const auto at = ini.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    ini.replace(at, from.size(), to);
  };
  replace("net = ../", "net = " + dir_of + "../");
  replace("routes = suburban_main", "routes = " + dir_of + "suburban_main");
  replace("routes = traffic/", "routes = " + dir_of + "traffic/");
  replace("duration = 70", "duration = soon");
  const swarmdrive::test::ScratchDir dir;
  const std::string file = dir.write("bad.ini", ini);
  const InputError e = error_of(file, {});
  EXPECT_EQ(e.source(), file) << e.what();
  EXPECT_EQ(e.key(), "sim.duration") << e.what();
  EXPECT_NE(e.message().find("'soon'"), std::string::npos) << e.what();
}

}  // namespace
