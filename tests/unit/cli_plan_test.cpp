// The swarmdrive executable, run as a user would (docs/cli.md): exit codes, error messages, output.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "swarmdrive/planner/cost_terms.hpp"
#include "test_support.hpp"

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

using swarmdrive::test::quote;
using TempDir = swarmdrive::test::ScratchDir;
using Result = swarmdrive::test::CommandResult;

std::string data(const std::string& name) {
  return quote(std::string(SWARMDRIVE_TEST_DATA) + "/" + name);
}

/// Runs `swarmdrive <args>` (args already shell-quoted where needed).
Result run(const std::string& args) {
  return swarmdrive::test::run_swarmdrive(args);
}

/// Expects exit code 2 and one stderr line "swarmdrive: error: <...>" that contains every `part`.
void expect_input_error(const Result& r, std::initializer_list<std::string> parts) {
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(r.err.rfind("swarmdrive: error: ", 0), 0U) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "not one line: " << r.err;
  for (const std::string& part : parts) EXPECT_NE(r.err.find(part), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

/// Small, fast planner settings for tests that do not care about plan quality.
const std::string kQuick =
    " --planner.particles 12 --planner.iterations 3 --planner.min_valid_initial 2";

json parse_output(const Result& r) {
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.find('\n'), r.out.size() - 1) << "stdout is not one JSON line";
  return json::parse(r.out);
}

// ---------------------------------------------------------------------------------------------

TEST(CliBasics, VersionAndHelp) {
  const Result v = run("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_EQ(v.out.rfind("swarmdrive ", 0), 0U) << v.out;

  const Result h = run("--help");
  EXPECT_EQ(h.code, 0);
  EXPECT_TRUE(h.err.empty()) << h.err;
  // Every planner key is registered, with its default.
  for (const char* key : {"--planner.particles N (=60)",
                          "--planner.iterations N (=50)",
                          "--planner.dt X (=0.3)",
                          "--planner.poses N (=25)",
                          "--planner.frozen_horizon X (=0.3)",
                          "--planner.threads N (=1)",
                          "--planner.seed N (=1)",
                          "--planner.w_v X (=0.7298)",
                          "--planner.w_p X (=1.49618)",
                          "--planner.w_g X (=1.49618)",
                          "--planner.time_budget_ms X (=0)",
                          "--planner.target_fitness X (=-inf)",
                          "--planner.stagnation_iterations N (=0)",
                          "--planner.min_diversity X (=0)",
                          "--planner.drop_fraction X (=0.3)",
                          "--planner.min_valid_initial N (=6)",
                          "--planner.ego_circles N (=3)",
                          "--planner.safety_margin X (=0.15)",
                          "--planner.shape.speed_scale X (=5)",
                          "--planner.fallback_decel X (=3)",
                          "--planner.weight.obstacle X (=2)"}) {
    EXPECT_NE(h.out.find(key), std::string::npos) << key;
  }
  for (const char* term : swarmdrive::planner::kCostTermNames) {
    EXPECT_NE(h.out.find(std::string("--planner.weight.") + term + " X"), std::string::npos)
        << term;
  }
  EXPECT_EQ(run("plan --help").out, h.out);
}

TEST(CliBasics, UsageErrors) {
  const Result none = run("");
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(none.err.find("swarmdrive: error: "), std::string::npos) << none.err;
  expect_input_error(run("fly"), {"fly", "unknown command"});
  expect_input_error(run("--bogus"), {"--bogus", "unknown option"});
  expect_input_error(run("plan"), {"expected a snapshot file"});
  expect_input_error(run("plan " + data("free_road.json") + " other.json"),
                     {"other.json", "unexpected argument"});
}

// ---------------------------------------------------------------------------------------------
// Snapshot errors.

TEST(CliSnapshot, MissingFileIsNamed) {
  expect_input_error(run("plan /nonexistent/snapshot.json"),
                     {"swarmdrive: error: /nonexistent/snapshot.json: ", "cannot open"});
}

TEST(CliSnapshot, MalformedJson) {
  const TempDir dir;
  const std::string path =
      dir.write("bad.json", "{\"schema\": \"swarmdrive.snapshot/1\",\n  \"ego\": [}\n");
  expect_input_error(run("plan " + quote(path)), {path + ": malformed JSON", "line 2"});
}

TEST(CliSnapshot, InvalidFieldIsNamed) {
  const TempDir dir;
  json j = json::parse(std::ifstream(std::string(SWARMDRIVE_TEST_DATA) + "/free_road.json"));
  j["ego"]["pose"] = {0.0, 0.0};
  const std::string path = dir.write("pose.json", j.dump());
  expect_input_error(run("plan " + quote(path)),
                     {path + ": /ego/pose: expected [x, y, yaw] of 3 numbers"});

  j = json::parse(std::ifstream(std::string(SWARMDRIVE_TEST_DATA) + "/free_road.json"));
  j["obstacles"][1]["shape"] = {{0.0, 0.0}, {2.0, 2.0}, {2.0, 0.0}, {0.0, 2.0}};
  const std::string bow = dir.write("bow.json", j.dump());
  expect_input_error(run("plan " + quote(bow)), {bow + ": obstacles[1].shape: "});
}

// ---------------------------------------------------------------------------------------------
// Option errors.

TEST(CliOptions, UnknownOptionIsNamed) {
  expect_input_error(run("plan " + data("free_road.json") + " --planner.partcles 30"),
                     {"--planner.partcles", "unknown option"});
  // No abbreviations: a prefix of a key is not that key.
  expect_input_error(run("plan " + data("free_road.json") + " --planner.part 30"),
                     {"--planner.part", "unknown option"});
}

TEST(CliOptions, WrongTypeNamesKeyAndValue) {
  expect_input_error(run("plan " + data("free_road.json") + " --planner.particles many"),
                     {"planner.particles", "expected an integer", "'many'"});
  expect_input_error(run("plan " + data("free_road.json") + " --planner.particles 3.5"),
                     {"planner.particles", "'3.5'"});
  expect_input_error(run("plan " + data("free_road.json") + " --planner.dt fast"),
                     {"planner.dt", "expected a number", "'fast'"});
  expect_input_error(run("plan " + data("free_road.json") + " --planner.dt nan"),
                     {"planner.dt", "'nan'"});
  expect_input_error(run("plan " + data("free_road.json") + " --planner.seed -1"),
                     {"planner.seed", "'-1'"});
  expect_input_error(run("plan " + data("free_road.json") + " --threads two"),
                     {"--threads", "'two'"});
}

TEST(CliOptions, InvalidValuesAreRejectedByValidate) {
  expect_input_error(run("plan " + data("free_road.json") + " --planner.particles 0"),
                     {"planner.particles", "got 0"});
  // PSO fields are reported under their CLI key.
  expect_input_error(run("plan " + data("free_road.json") + " --planner.iterations -1"),
                     {"planner.iterations: "});
  expect_input_error(run("plan " + data("free_road.json") + " --planner.w_v=-1"),
                     {"planner.w_v: "});
  expect_input_error(run("plan " + data("free_road.json") + " --repeat 0"), {"--repeat", "'0'"});
}

TEST(CliOptions, MissingValueAndRepetition) {
  expect_input_error(run("plan " + data("free_road.json") + " --planner.particles"),
                     {"--planner.particles", "expected a value"});
  expect_input_error(
      run("plan " + data("free_road.json") + " --planner.particles 20 --planner.particles 30"),
      {"--planner.particles", "more than once"});
  expect_input_error(run("plan " + data("free_road.json") + " --threads 2 --planner.threads 2"),
                     {"--threads"});
}

TEST(CliOptions, UnwritableOutIsAnInputError) {
  expect_input_error(run("plan " + data("free_road.json") + " --out /nonexistent/dir/plan.json"),
                     {"/nonexistent/dir/plan.json", "cannot open"});
}

TEST(CliConfig, ConfigErrorsNameFileAndKey) {
  const TempDir dir;
  const std::string bad_type =
      dir.write("a.ini", "[sim]\nduration = 3\n[planner]\nparticles = many\n");
  expect_input_error(run("plan " + data("free_road.json") + " --config " + quote(bad_type)),
                     {bad_type + ": planner.particles: expected an integer, got 'many'"});
  const std::string unknown = dir.write("b.ini", "[planner]\nparticls = 30\n");
  expect_input_error(run("plan " + data("free_road.json") + " --config " + quote(unknown)),
                     {unknown + ": planner.particls: unknown key"});
  const std::string invalid = dir.write("c.ini", "[planner]\niterations = -2\n");
  expect_input_error(run("plan " + data("free_road.json") + " --config " + quote(invalid)),
                     {invalid + ": planner.iterations: "});
  expect_input_error(run("plan " + data("free_road.json") + " --config /nonexistent.ini"),
                     {"/nonexistent.ini: cannot open"});
}

// ---------------------------------------------------------------------------------------------
// Planning (needs the planner).

TEST(CliPlan, ParkedCarsIsOptimised) {
  const Result r = run("plan " + data("parked_cars.json"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const json j = parse_output(r);
  const json& plan = j.at("plan");
  EXPECT_EQ(plan.at("status"), "optimised");
  const json& t = plan.at("trajectory");
  ASSERT_EQ(t.at("poses").size(), 25U);
  EXPECT_EQ(t.at("poses")[0].size(), 3U);
  EXPECT_EQ(t.at("controls").size(), 24U);
  EXPECT_EQ(t.at("controls")[0].size(), 2U);
  for (const char* column :
       {"speed_mps", "accel_mps2", "jerk_mps3", "yaw_rate_radps", "curvature_1pm"}) {
    EXPECT_EQ(t.at(column).size(), 24U) << column;
  }
  EXPECT_EQ(t.at("dt_s"), 0.3);
  // The first pose is the ego's start (the snapshot's rear-axle pose at the origin).
  EXPECT_NEAR(t.at("poses")[0][0].get<double>(), 0.0, 1e-9);
  for (const char* term : swarmdrive::planner::kCostTermNames) {
    EXPECT_TRUE(plan.at("costs").contains(term)) << term;
    EXPECT_TRUE(plan.at("weighted_costs").contains(term)) << term;
  }
  EXPECT_GT(plan.at("valid_final").get<int>(), 0);
  EXPECT_GT(plan.at("min_clearance_m").get<double>(), 0.0);
  EXPECT_FALSE(plan.at("warm_started").get<bool>());
  EXPECT_TRUE(plan.at("warnings").is_array());
  EXPECT_FALSE(plan.contains("initial_swarm"));
  EXPECT_EQ(j.at("timing_ms").at("repeats"), 1);
  EXPECT_EQ(j.at("threads"), 1);
  EXPECT_EQ(j.at("seed"), 1);
}

TEST(CliPlan, RepeatsThreadsAndSeedsAreReportedAndDeterministic) {
  const std::string base = "plan " + data("blocked_lane.json") + kQuick;
  const json a = parse_output(run(base + " --repeat 3"));
  const json& timing = a.at("timing_ms");
  EXPECT_EQ(timing.at("repeats"), 3);
  EXPECT_LE(timing.at("p50").get<double>(), timing.at("max").get<double>());
  EXPECT_LE(timing.at("p99").get<double>(), timing.at("max").get<double>());
  EXPECT_GT(timing.at("mean").get<double>(), 0.0);

  // The same seed gives the same trajectory, whatever the thread count.
  const json b = parse_output(run(base + " --threads 2"));
  EXPECT_EQ(b.at("threads"), 2);
  EXPECT_EQ(a.at("plan").at("trajectory"), b.at("plan").at("trajectory"));
  const json c = parse_output(run(base + " --seed 99"));
  EXPECT_EQ(c.at("seed"), 99);
}

TEST(CliPlan, OutWritesTheSameJson) {
  const TempDir dir;
  const std::string out = dir.path("plan.json");
  const Result r = run("plan " + data("free_road.json") + kQuick + " --out " + quote(out));
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(out);
  const std::string written((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(written, r.out);
}

TEST(CliPlan, SwarmsHoldEveryParticle) {
  const json j = parse_output(run("plan " + data("free_road.json") + kQuick + " --swarms"));
  const json& plan = j.at("plan");
  ASSERT_TRUE(plan.contains("initial_swarm"));
  ASSERT_TRUE(plan.contains("final_swarm"));
  EXPECT_EQ(plan.at("initial_swarm").size(), 12U);
  EXPECT_EQ(plan.at("final_swarm").size(), 12U);
  EXPECT_EQ(plan.at("final_swarm")[0].size(), 25U);
  EXPECT_EQ(plan.at("final_swarm")[0][0].size(), 3U);
}

TEST(CliPlan, KeysFromCommandLineAndConfig) {
  const TempDir dir;
  const std::string ini =
      dir.write("s.ini",
                "[sim]\nduration = 5\n[planner]\nparticles = 12\niterations = 4\n"
                "min_valid_initial = 2\n[planner.weight]\nvelocity = 2.5\n");
  const json cfg = parse_output(run("plan " + data("free_road.json") + " --config " + quote(ini)));
  EXPECT_EQ(cfg.at("plan").at("iterations"), 4);
  const json& plan = cfg.at("plan");
  EXPECT_NEAR(plan.at("weighted_costs").at("velocity").get<double>(),
              2.5 * plan.at("costs").at("velocity").get<double>(), 1e-9);
  // The command line wins over the file; a negative number is a value, not an option.
  const json both = parse_output(run("plan " + data("free_road.json") + " --config " + quote(ini) +
                                     " --planner.iterations 2 --planner.target_fitness -5"));
  EXPECT_EQ(both.at("plan").at("iterations"), 2);
}

TEST(CliPlan, InfeasibleSnapshotGivesAFallbackAndExitZero) {
  const json j = parse_output(run("plan " + data("infeasible.json") + kQuick));
  EXPECT_EQ(j.at("plan").at("status"), "fallback");
  EXPECT_EQ(j.at("plan").at("trajectory").at("poses").size(), 25U);
}

TEST(CliPlan, EveryTestSnapshotPlans) {
  for (const auto& entry : fs::directory_iterator(SWARMDRIVE_TEST_DATA)) {
    if (entry.path().extension() != ".json") continue;
    SCOPED_TRACE(entry.path().string());
    const json j = parse_output(run("plan " + quote(entry.path().string()) + kQuick));
    EXPECT_EQ(j.at("plan").at("trajectory").at("poses").size(), 25U);
  }
}

}  // namespace
