// The run folder (sim/run_folder.hpp) and its one list of file names (common/run_files.hpp):
// SUMO's output options and the Recorder name the listed files, --overwrite removes exactly the
// listed files and the snapshots folder, a failed start removes all of them but sumo.log.
#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/common/run_files.hpp"
#include "swarmdrive/sim/recorder.hpp"
#include "swarmdrive/sim/run_folder.hpp"
#include "swarmdrive/sim/scenario.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
namespace run_files = swarmdrive::run_files;
using swarmdrive::InputError;
using Scratch = swarmdrive::test::ScratchDir;

/// The value after `flag` in SUMO's arguments ("" if absent).
std::string arg_after(const std::vector<std::string>& args, std::string_view flag) {
  for (std::size_t i = 0; i + 1 < args.size(); ++i) {
    if (args[i] == flag) return args[i + 1];
  }
  return {};
}

TEST(RunFolder, EveryNameListedOnceAndSumoWritesListedFiles) {
  for (std::size_t i = 0; i < run_files::kAll.size(); ++i) {
    for (std::size_t j = i + 1; j < run_files::kAll.size(); ++j) {
      EXPECT_NE(std::string_view(run_files::kAll[i]), run_files::kAll[j]);
    }
  }
  swarmdrive::sim::Scenario s;
  s.net = "/n.net.xml";
  s.routes = {"/r.rou.xml"};
  const std::vector<std::string> args = s.sumo_args("/tmp/run");
  EXPECT_EQ(arg_after(args, "--tripinfo-output"), "/tmp/run/" + std::string(run_files::kTripinfo));
  EXPECT_EQ(arg_after(args, "--collision-output"),
            "/tmp/run/" + std::string(run_files::kCollisions));
  EXPECT_EQ(arg_after(args, "--log"), "/tmp/run/" + std::string(run_files::kSumoLog));
}

TEST(RunFolder, RecorderWritesTheListedCyclesAndSummary) {
  const Scratch dir;
  {
    swarmdrive::sim::Recorder r(dir.path());
    r.write_summary(swarmdrive::sim::Summary{});
  }
  EXPECT_TRUE(fs::is_regular_file(dir.path(run_files::kCycles)));
  EXPECT_TRUE(fs::is_regular_file(dir.path(run_files::kSummary)));
  EXPECT_FALSE(fs::exists(dir.path(run_files::kSummaryTmp)));
}

TEST(RunFolder, OverwriteRemovesEveryListedFileAndTheSnapshotsOnly) {
  const Scratch dir;
  for (const char* f : run_files::kAll) dir.write(f, "old\n");
  dir.write(std::string(run_files::kSnapshotsDir) + "/cycle_000001.json", "{}\n");
  dir.write("notes.txt", "mine\n");
  EXPECT_THROW(swarmdrive::sim::prepare_out_dir(dir.path(), false), InputError);
  swarmdrive::sim::prepare_out_dir(dir.path(), true);
  for (const char* f : run_files::kAll) EXPECT_FALSE(fs::exists(dir.path(f))) << f;
  EXPECT_FALSE(fs::exists(dir.path(run_files::kSnapshotsDir)));
  EXPECT_TRUE(fs::exists(dir.path("notes.txt")));  // not a run's file: kept
}

TEST(RunFolder, FailedStartRemovesTheListedFilesButSumoLog) {
  const Scratch dir;
  for (const char* f : run_files::kAll) dir.write(f, "partial\n");
  try {
    const swarmdrive::sim::StartupCleanup cleanup(dir.path());
    throw std::runtime_error("start failed");
  } catch (const std::runtime_error&) {
  }
  for (const char* f : run_files::kAll) {
    EXPECT_EQ(fs::exists(dir.path(f)), std::string_view(f) == run_files::kSumoLog) << f;
  }
}

}  // namespace
