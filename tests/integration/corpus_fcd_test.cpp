// Drives the ego on a few corpus scenarios (scripts/make_corpus.py, networks nobody here drew:
// a signalised grid, a motorway with ramps, a random network) and judges each run only from what
// SUMO reports, with scripts/check_fcd.py (docs/corpus.md): no footprint overlap with any vehicle
// (FCD), no SUMO collision with the ego, no red-light crossing, and the destination reached.
//
// CorpusFcdBaseline.* runs SUMO's own driver (--driver sumo): it proves the pipeline (corpus,
// FCD, check). CorpusFcd.* runs the planner and asserts the issue-12 targets (it found a red
// crossing at a stop line: fixed by WorldOptions::stop_line_margin_m). Both are in the test
// executable test_corpus, label `corpus` (not part of `-L integration`).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "integration_support.hpp"

namespace {

namespace fs = std::filesystem;
using swarmdrive::integration::shell;
using swarmdrive::integration::text_of;

/// The corpus networks these tests run: short ego routes (about 1.1 km), low density.
const std::vector<std::string> kScenarios = {"grid_1l_tls_s21", "ramps_3l_s41", "rand_1l_s14"};
const char* kDensity = "30";

struct Checked {
  int run_exit = -1;
  int check_exit = -1;
  nlohmann::json summary;
  nlohmann::json check;
  std::string log;
};

/// `swarmdrive run <scenario>.ini --fcd --density 30 [--driver X]`, then check_fcd.py
/// --require-arrival on its folder.
Checked run_and_check(const std::string& scenario, const std::string& driver) {
  const std::string tag = scenario + "_" + driver;  // ctest -j runs tests in parallel processes
  const fs::path corpus = fs::path(SWARMDRIVE_TEST_WORK_DIR) / ("corpus_test_" + tag);
  const fs::path out = fs::path(SWARMDRIVE_TEST_WORK_DIR) / ("corpus_run_" + tag);
  fs::remove_all(out);
  fs::remove_all(corpus);
  Checked c;
  // The scenario from its fixed seed (make_corpus.py is deterministic).
  const std::string make_log = corpus.string() + ".log";
  const int made = shell("SUMO_HOME=/usr/share/sumo /usr/bin/python3 " +
                         std::string(SWARMDRIVE_SOURCE_DIR) + "/scripts/make_corpus.py --out " +
                         corpus.string() + " --only " + scenario + " > " + make_log + " 2>&1");
  EXPECT_EQ(made, 0) << text_of(make_log);
  const fs::path ini = corpus / (scenario + ".ini");
  const std::string run_log = out.string() + ".log";
  c.run_exit = shell("SUMO_HOME=/usr/share/sumo " + std::string(SWARMDRIVE_BINARY) + " run " +
                     ini.string() + " --out " + out.string() + " --fcd --density " + kDensity +
                     " --driver " + driver + " > " + run_log + " 2>&1");
  c.log = text_of(run_log);
  std::ifstream js(out / "summary.json");
  if (js) c.summary = nlohmann::json::parse(js);
  const fs::path routes = corpus / (scenario + ".rou.xml");
  const fs::path traffic = corpus / "traffic" / (scenario + "." + kDensity + ".rou.xml");
  const std::string check_log = out.string() + ".check.log";
  c.check_exit = shell(
      "/usr/bin/python3 " + std::string(SWARMDRIVE_SOURCE_DIR) + "/scripts/check_fcd.py " +
      out.string() + " " + (corpus / "nets" / (scenario + ".net.xml")).string() + " --routes " +
      routes.string() + "," + traffic.string() + " --require-arrival > " + check_log + " 2>&1");
  c.log += text_of(check_log);
  std::ifstream cj(out / "fcd_check.json");
  if (cj) c.check = nlohmann::json::parse(cj);
  if (c.check_exit == 0) fs::remove(out / "fcd.xml");  // keep the evidence of failures only
  return c;
}

/// What both drivers must show by SUMO's account.
void expect_independent_check_passes(const Checked& c) {
  ASSERT_FALSE(c.check.is_null()) << c.log;
  const std::string verdict = c.check.value("verdict", "");
  EXPECT_EQ(c.check_exit, 0) << c.log;
  EXPECT_EQ(c.check.at("overlaps").get<int>(), 0) << c.check.at("overlap_episodes").dump();
  EXPECT_EQ(c.check.at("sumo_collisions").get<int>(), 0)
      << c.check.at("sumo_collision_entries").dump();
  EXPECT_EQ(c.check.at("red_crossings").get<int>(), 0) << c.check.at("crossings").dump();
  EXPECT_TRUE(c.check.at("reached").get<bool>()) << verdict;
  // reached with progress: (nearly) the whole route driven, not a jump onto the last edge
  const double length = c.check.at("route_length_m").get<double>();
  EXPECT_GE(length, 1000.0);
  EXPECT_GE(c.check.at("distance_covered_m").get<double>(),
            length - c.check.at("goal_edge_length_m").get<double>() - 50.0)
      << verdict;
  EXPECT_EQ(c.check.at("unknown_signal_states").get<int>(), 0);
}

class CorpusFcdBaseline : public ::testing::TestWithParam<std::string> {};
class CorpusFcd : public ::testing::TestWithParam<std::string> {};

TEST_P(CorpusFcdBaseline, SumoDriverReachesTheGoalWithoutOverlapOrRedLight) {
  const Checked c = run_and_check(GetParam(), "sumo");
  ASSERT_FALSE(c.summary.is_null()) << c.log;
  expect_independent_check_passes(c);
}

TEST_P(CorpusFcd, PlannerReachesTheGoalWithoutOverlapOrRedLight) {
  const Checked c = run_and_check(GetParam(), "swarmdrive");
  ASSERT_FALSE(c.summary.is_null()) << c.log;
  EXPECT_EQ(c.run_exit, 0) << c.log;
  EXPECT_TRUE(c.summary.at("goal_reached").get<bool>()) << c.summary.dump();
  expect_independent_check_passes(c);
}

INSTANTIATE_TEST_SUITE_P(Corpus, CorpusFcdBaseline, ::testing::ValuesIn(kScenarios));
INSTANTIATE_TEST_SUITE_P(Corpus, CorpusFcd, ::testing::ValuesIn(kScenarios));

}  // namespace
