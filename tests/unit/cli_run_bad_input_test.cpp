// `swarmdrive run` with bad input, run as a user would (docs/cli.md "Errors"): the exit code, a
// stderr line naming the culprit (file, key or value), and no half-written run folder.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "swarmdrive/common/text.hpp"
#include "test_support.hpp"

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

using swarmdrive::test::slurp;
using Scratch = swarmdrive::test::ScratchDir;
using Result = swarmdrive::test::CommandResult;
inline std::string sh(const std::string& s) {
  return swarmdrive::test::quote(s);
}

std::string straight_net() {
  return std::string(SWARMDRIVE_SOURCE_DIR) + "/sumo_nets/straight_test/straight_test.net.xml";
}

/// Ego on the straight test net's eastbound edge, departing at `depart`.
std::string ego_routes(const std::string& depart = "0.00") {
  return "<routes>\n"
         "  <vType id=\"ego_type\" vClass=\"passenger\" length=\"4.50\" width=\"1.80\" "
         "minGap=\"2.00\" accel=\"2.6\" decel=\"4.5\" sigma=\"0\" maxSpeed=\"13.9\"/>\n"
         "  <route id=\"r\" edges=\"east\"/>\n"
         "  <vehicle id=\"ego\" type=\"ego_type\" route=\"r\" depart=\"" +
         depart + "\" departLane=\"1\" departPos=\"10.00\" departSpeed=\"max\"/>\n</routes>\n";
}

/// A tiny, fast scenario (straight test net, no traffic, 3 s, a small swarm); `extra` is
/// appended to the [planner] section (or adds sections).
std::string tiny_ini(const std::string& net, const std::string& extra = "",
                     const std::string& sim_extra = "") {
  return "[sim]\nnet = " + net + "\nroutes = ego.rou.xml\nstep_length = 0.05\nduration = 3\n" +
         "seed = 1\n" + sim_extra +
         "\n[ego]\nid = ego\ngoal_edge = east\ndesired_speed = 13.9\n\n"
         "[traffic]\ndensity = 0\nroutes = traffic.rou.xml\n\n"
         "[planner]\nparticles = 20\niterations = 10\n" +
         extra;
}

/// A scratch folder with a good tiny scenario (scenario.ini, ego.rou.xml, traffic.rou.xml).
struct Tiny {
  Scratch dir;
  std::string ini;
  explicit Tiny(const std::string& extra = "", const std::string& sim_extra = "") {
    dir.write("ego.rou.xml", ego_routes());
    dir.write("traffic.rou.xml", "<routes/>\n");
    ini = dir.write("scenario.ini", tiny_ini(straight_net(), extra, sim_extra));
  }
  std::string out() const { return dir.path("out"); }
};

/// Runs `swarmdrive run <args>` (args already shell-quoted).
Result run(const std::string& args) {
  return swarmdrive::test::run_swarmdrive("run " + args);
}

/// Exit code `code` and exactly one stderr line "swarmdrive: error: ..." containing every part.
void expect_error(const Result& r, int code, std::initializer_list<std::string> parts) {
  // In the XML report (--gtest_output=xml): the message a user sees, for the record of cases.
  ::testing::Test::RecordProperty("stderr", r.err);
  EXPECT_EQ(r.code, code) << r.err;
  EXPECT_EQ(r.err.rfind("swarmdrive: error: ", 0), 0U) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "not one line: " << r.err;
  for (const std::string& p : parts)
    EXPECT_NE(r.err.find(p), std::string::npos) << p << " / " << r.err;
}

/// An error found while loading the scenario: nothing of the run folder exists.
void expect_no_run_folder(const std::string& out) {
  EXPECT_FALSE(fs::exists(out)) << out << " was created for an invalid input";
}

/// An error found by SUMO or the ego check once SUMO started: no cycles.csv or summary.json
/// (sumo.log may stay, it explains), so a corrected re-run needs no --overwrite.
void expect_no_run_outputs(const std::string& out) {
  for (const char* f :
       {"cycles.csv", "summary.json", "summary.json.tmp", "tripinfo.xml", "collisions.xml"}) {
    EXPECT_FALSE(fs::exists(fs::path(out) / f)) << f << " left in " << out;
  }
}

std::size_t count_lines(const fs::path& p) {
  const std::string text = slurp(p);
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

/// Fields of one CSV line (RFC 4180 quotes).
std::size_t csv_fields(const std::string& line) {
  return swarmdrive::text::parse_csv_record(line).size();
}

/// cycles.csv: every line ends with '\n' and has the header's column count; returns the rows.
std::size_t expect_complete_csv(const std::string& path) {
  const std::string text = slurp(path);
  EXPECT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n') << "last row of " << path << " is incomplete";
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  const std::size_t columns = csv_fields(line);
  EXPECT_GE(columns, 20U) << line;
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    EXPECT_EQ(csv_fields(line), columns) << "row " << rows << ": " << line;
  }
  return rows;
}

// --- Inputs the run refuses before it starts (docs/cli.md "Errors"): one table, one shape.

/// What a refused run may leave in its --out folder.
enum class Leaves {
  kNothing,   ///< found while loading the scenario: no run folder at all
  kNoOutputs  ///< found by SUMO or the ego check: no cycles.csv or summary.json (sumo.log may stay)
};

/// The unprivileged reader for the unreadable-file case: as root, chmod 000 stops nobody, so the
/// run is started without the capabilities that bypass file permissions (util-linux setpriv).
std::string without_root_read_override() {
  if (::geteuid() != 0) return "";
  return "setpriv --bounding-set=-dac_override,-dac_read_search "
         "--inh-caps=-dac_override,-dac_read_search";
}

struct RefusedCase {
  const char* name;
  /// Edits the good tiny scenario's folder; returns the scenario argument (usually t.ini).
  std::function<std::string(Tiny&)> setup;
  std::string extra_args;  ///< appended to "run SCENARIO --out OUT" (already shell-quoted)
  std::vector<std::string> parts;
  Leaves leaves;
  std::string prefix = {};  ///< runs the program (run_swarmdrive's prefix)
};

/// gtest prints a case by its name (not its bytes).
void PrintTo(const RefusedCase& c, std::ostream* os) {
  *os << c.name;
}

class CliRunRefused : public ::testing::TestWithParam<RefusedCase> {};

TEST_P(CliRunRefused, ExitsTwoWithOneLineNamingTheCulprit) {
  const RefusedCase& c = GetParam();
  Tiny t;
  const std::string scenario = c.setup(t);
  const Result r = swarmdrive::test::run_swarmdrive(
      "run " + sh(scenario) + " --out " + sh(t.out()) + c.extra_args, c.prefix);
  expect_error(r, 2, {});
  for (const std::string& p : c.parts)
    EXPECT_NE(r.err.find(p), std::string::npos) << p << " / " << r.err;
  if (c.leaves == Leaves::kNothing) {
    expect_no_run_folder(t.out());
  } else {
    expect_no_run_outputs(t.out());
  }
}

std::string good(Tiny& t) {
  return t.ini;
}

/// The scenario with the net key pointing at `net`.
std::function<std::string(Tiny&)> with_net(const std::string& net) {
  return [net](Tiny& t) {
    t.dir.write("scenario.ini", tiny_ini(net));
    return t.ini;
  };
}

/// The scenario with `file` of its folder replaced by `text`.
std::function<std::string(Tiny&)> with_file(const std::string& file, const std::string& text) {
  return [file, text](Tiny& t) {
    t.dir.write(file, text);
    return t.ini;
  };
}

/// The ego's route file with `edges="east"` replaced by `edges`.
std::function<std::string(Tiny&)> with_ego_edges(const std::string& edges) {
  return [edges](Tiny& t) {
    std::string routes = ego_routes();
    routes.replace(routes.find("edges=\"east\""), 12, "edges=\"" + edges + "\"");
    t.dir.write("ego.rou.xml", routes);
    return t.ini;
  };
}

INSTANTIATE_TEST_SUITE_P(
    ScenarioFile, CliRunRefused,
    ::testing::Values(
        RefusedCase{"MissingScenarioFile",
                    [](Tiny& tiny) { return tiny.dir.path("nope.ini"); },
                    "",
                    {"nope.ini", "cannot open file", "No such file"},
                    Leaves::kNothing},
        // Runs as root too: the program runs without root's override of file permissions.
        RefusedCase{"UnreadableScenarioFile",
                    [](Tiny& tiny) {
                      EXPECT_EQ(::chmod(tiny.ini.c_str(), 0), 0);
                      return tiny.ini;
                    },
                    "",
                    {"scenario.ini", "cannot open file", "Permission denied"},
                    Leaves::kNothing,
                    without_root_read_override()},
        RefusedCase{"ScenarioFileIsADirectory",
                    [](Tiny& tiny) {
                      fs::remove(tiny.ini);
                      fs::create_directory(tiny.ini);
                      return tiny.ini;
                    },
                    "",
                    {"scenario.ini", "is a directory, not a file"},
                    Leaves::kNothing},
        RefusedCase{"MissingSumocfgFile",
                    [](Tiny& tiny) { return tiny.dir.path("nope.sumocfg"); },
                    "",
                    {"nope.sumocfg", "cannot open file", "No such file"},
                    Leaves::kNothing},
        RefusedCase{"NetFileDoesNotExist",
                    with_net("missing.net.xml"),
                    "",
                    {"scenario.ini", "sim.net", "file not found", "missing.net.xml"},
                    Leaves::kNothing},
        RefusedCase{"RoutesFileDoesNotExist",
                    [](Tiny& tiny) {
                      fs::remove(tiny.dir.path("ego.rou.xml"));
                      return tiny.ini;
                    },
                    "",
                    {"scenario.ini", "sim.routes", "file not found", "ego.rou.xml"},
                    Leaves::kNothing},
        RefusedCase{"NetFileIsMalformedXml",
                    [](Tiny& tiny) {
                      tiny.dir.write("broken.net.xml",
                                     "<net version=\"1.9\">\n  <edge id=\"east\"\n");
                      return with_net("broken.net.xml")(tiny);
                    },
                    "",
                    {"scenario.ini", "broken.net.xml"},
                    Leaves::kNoOutputs},
        // A file that exists but SUMO rejects is invalid input (2), not a simulation failure (3).
        RefusedCase{"RoutesFileIsMalformedXml",
                    with_file("ego.rou.xml", "<routes>\n  <vehicle id=\"ego\" depart=\"0\"\n"),
                    "",
                    {"scenario.ini", "SUMO rejected", "ego.rou.xml", "line/column"},
                    Leaves::kNoOutputs},
        RefusedCase{"NetFileIsNotASumoNetwork",
                    with_net("ego.rou.xml"),  // a routes file given as the net
                    "",
                    {"scenario.ini", "sim.net", "ego.rou.xml", "not a SUMO network", "<routes>"},
                    Leaves::kNothing},
        RefusedCase{"RoutesReferenceUnknownEdge",
                    with_ego_edges("nowhere"),
                    "",
                    {"scenario.ini", "SUMO rejected", "nowhere"},
                    Leaves::kNoOutputs}),
    [](const auto& p) { return std::string(p.param.name); });

// --- Keys and values of the .ini.

/// A key or value the scenario reader refuses: `planner_extra` appended to the [planner]
/// section (or adding sections), `sim_extra` to [sim].
RefusedCase ini_case(const char* name, const std::string& planner_extra,
                     const std::string& sim_extra, std::vector<std::string> parts) {
  parts.insert(parts.begin(), "scenario.ini");
  return {name,
          [planner_extra, sim_extra](Tiny& t) {
            t.dir.write("scenario.ini", tiny_ini(straight_net(), planner_extra, sim_extra));
            return t.ini;
          },
          "", std::move(parts), Leaves::kNothing};
}

/// A value that replaces one of the good scenario (`from` becomes `to`: the file must not
/// repeat the key).
RefusedCase value_case(const char* name, const std::string& from, const std::string& to,
                       std::vector<std::string> parts) {
  parts.insert(parts.begin(), "scenario.ini");
  return {name,
          [from, to](Tiny& t) {
            std::string ini = tiny_ini(straight_net());
            EXPECT_NE(ini.find(from), std::string::npos) << from;
            if (ini.find(from) != std::string::npos) ini.replace(ini.find(from), from.size(), to);
            t.dir.write("scenario.ini", ini);
            return t.ini;
          },
          "", std::move(parts), Leaves::kNothing};
}

INSTANTIATE_TEST_SUITE_P(
    BadKeys, CliRunRefused,
    ::testing::Values(
        ini_case("UnknownPlannerKey", "particls = 30\n", "", {"planner.particls", "unknown key"}),
        ini_case("UnknownSimKey", "", "stepsize = 0.1\n", {"sim.stepsize", "unknown key"}),
        ini_case("UnknownSection", "[physics]\ngravity = 9.8\n", "",
                 {"[physics]", "unknown section"}),
        ini_case("DuplicateKey", "particles = 30\n", "", {"planner.particles", "more than once"}),
        ini_case("DuplicateSimKey", "", "seed = 2\n", {"sim.seed", "more than once"}),
        ini_case("NaNWeight", "weight.velocity = nan\n", "", {"planner.weight.velocity", "nan"}),
        ini_case("FrozenHorizonTooLong", "frozen_horizon = 100\n", "",
                 {"planner.frozen_horizon", "shorter than the trajectory", "100"}),
        // 1e300 / Δt overflowed the int conversion of the frozen steps (found by tests/fuzz).
        ini_case("FrozenHorizonHuge", "frozen_horizon = 1e300\n", "",
                 {"planner.frozen_horizon", "shorter than the trajectory", "1e+300"}),
        ini_case("InfiniteWeight", "weight.obstacle = inf\n", "",
                 {"planner.weight.obstacle", "expected a finite number", "'inf'"}),
        ini_case("ZeroDt", "dt = 0\n", "", {"planner.dt", "must be > 0", "got 0"}),
        ini_case("NegativeHorizon", "poses = -3\n", "",
                 {"planner.poses", "must be in [3, 200]", "-3"}),
        ini_case("NegativeSafetyMargin", "safety_margin = -0.5\n", "",
                 {"planner.safety_margin", "must be >= 0", "-0.5"}),
        ini_case("NegativeFallbackDecel", "fallback_decel = -3\n", "",
                 {"planner.fallback_decel", "must be > 0", "-3"})),
    [](const auto& p) { return std::string(p.param.name); });

INSTANTIATE_TEST_SUITE_P(
    BadValues, CliRunRefused,
    ::testing::Values(
        value_case("ParticlesMany", "particles = 20", "particles = many",
                   {"planner.particles", "expected an integer", "'many'"}),
        value_case("ParticlesZero", "particles = 20", "particles = 0",
                   {"planner.particles", "must be in [2, 100000]", "got 0"}),
        value_case("NegativeStepLength", "step_length = 0.05", "step_length = -0.05",
                   {"sim.step_length", "must be in (0, 1]", "-0.05"}),
        value_case("DurationNotANumber", "duration = 3", "duration = soon",
                   {"sim.duration", "expected a number", "'soon'"}),
        value_case("MissingRequiredKey", "seed = 1\n", "", {"sim.seed", "missing required key"}),
        value_case("IterationsNegative", "iterations = 10", "iterations = -1",
                   {"planner.iterations", "must be >= 0", "-1"}),
        value_case("NegativeParticles", "particles = 20", "particles = -4",
                   {"planner.particles", "must be in [2, 100000]", "got -4"}),
        value_case("ZeroDuration", "duration = 3", "duration = 0",
                   {"sim.duration", "must be > 0 s", "got 0"}),
        value_case("NegativeDesiredSpeed", "desired_speed = 13.9", "desired_speed = -1",
                   {"ego.desired_speed", "must be > 0 m/s", "-1"})),
    [](const auto& p) { return std::string(p.param.name); });

INSTANTIATE_TEST_SUITE_P(
    CommandLine, CliRunRefused,
    ::testing::Values(
        RefusedCase{
            "UnknownOption", good, " --bogus", {"--bogus", "unknown option"}, Leaves::kNothing},
        RefusedCase{"UnknownPlannerKeyOnCommandLine",
                    good,
                    " --planner.bogus 3",
                    {"command line", "planner.bogus", "unknown key"},
                    Leaves::kNothing},
        RefusedCase{"DensityNotANumber",
                    good,
                    " --density abc",
                    {"command line", "traffic.density", "expected a number", "'abc'"},
                    Leaves::kNothing},
        RefusedCase{"OverrideWithoutValue",
                    good,
                    " --planner.particles",
                    {"--planner.particles", "expected a value"},
                    Leaves::kNothing}),
    [](const auto& p) { return std::string(p.param.name); });

INSTANTIATE_TEST_SUITE_P(
    Ego, CliRunRefused,
    ::testing::Values(
        RefusedCase{"EgoIdNotInRoutes",
                    good,
                    " --ego nobody",
                    {"scenario.ini", "'nobody'", "ego.rou.xml", "no <vehicle> or <trip>"},
                    Leaves::kNoOutputs},
        RefusedCase{"EgoDepartsAfterTheEnd",
                    with_file("ego.rou.xml", ego_routes("10")),
                    "",
                    {"scenario.ini", "'ego'", "departs at 10 s", "ego.rou.xml", "sim.duration = 3"},
                    Leaves::kNoOutputs},
        RefusedCase{"EgoRouteWithNoEdges",
                    with_ego_edges(""),
                    "",
                    {"scenario.ini", "SUMO rejected", "route 'r'", "is empty"},
                    Leaves::kNoOutputs},
        // Found in the configuration's route files before the run (sim::read_ego_trip).
        RefusedCase{"SumocfgEgoNeverAppears",
                    [](Tiny&) {
                      return std::string(SWARMDRIVE_SOURCE_DIR) + "/scenarios/multilane.sumocfg";
                    },
                    " --ego ghost --duration 1",
                    {"multilane.sumocfg", "'ghost'", "no <vehicle> or <trip> with this id"},
                    Leaves::kNoOutputs}),
    [](const auto& p) { return std::string(p.param.name); });

// --- The ego and the run folder.

// A corrected re-run into the folder of a failed one needs no --overwrite.
TEST(CliRunBadInput, FailedStartLeavesNoRunBehind) {
  Tiny t;
  ASSERT_EQ(run(sh(t.ini) + " --out " + sh(t.out()) + " --ego nobody").code, 2);
  const Result r = run(sh(t.ini) + " --out " + sh(t.out()));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(fs::path(t.out()) / "summary.json"));
}

// --- The run folder.

TEST(CliRunBadInput, OutputFolderUnderARegularFile) {
  Tiny t;
  const std::string file = t.dir.write("a_file", "x");
  const std::string out = file + "/run";
  const Result r = run(sh(t.ini) + " --out " + sh(out));
  expect_error(r, 2, {out, "cannot create the run folder"});
  EXPECT_TRUE(fs::is_regular_file(file));
}

TEST(CliRunBadInput, ExistingRunFolderNeedsOverwrite) {
  Tiny t;
  const Result first = run(sh(t.ini) + " --out " + sh(t.out()));
  ASSERT_EQ(first.code, 0) << first.err;
  const std::string before = slurp(fs::path(t.out()) / "summary.json");

  const Result again = run(sh(t.ini) + " --out " + sh(t.out()));
  expect_error(again, 2, {t.out(), "run folder exists", "--overwrite"});
  EXPECT_EQ(slurp(fs::path(t.out()) / "summary.json"), before) << "refused run touched the folder";

  const Result over = run(sh(t.ini) + " --out " + sh(t.out()) + " --overwrite");
  EXPECT_EQ(over.code, 0) << over.err;
  EXPECT_TRUE(over.err.empty()) << over.err;
  EXPECT_TRUE(fs::exists(fs::path(t.out()) / "summary.json"));
}

// --- Snapshots (`swarmdrive plan`): bad ones exit 2 naming the file and field; a valid one the
// planner cannot drive out of (ego inside an obstacle or off the area) plans a fallback with a
// warning in the plan's "warnings" and exits 0.

json free_road() {
  return json::parse(slurp(std::string(SWARMDRIVE_TEST_DATA) + "/free_road.json"));
}

Result plan(const std::string& snapshot) {
  return swarmdrive::test::run_swarmdrive("plan " + sh(snapshot) +
                                          " --planner.particles 20 --planner.iterations 5");
}

struct SnapshotCase {
  const char* name;
  std::function<void(json&)> edit;
  std::vector<std::string> parts;
};

class CliPlanBadSnapshot : public ::testing::TestWithParam<SnapshotCase> {};

TEST_P(CliPlanBadSnapshot, ExitsTwoNamingFileAndField) {
  const SnapshotCase& c = GetParam();
  const Scratch d;
  json j = free_road();
  c.edit(j);
  const std::string path = d.write("snapshot.json", j.dump());
  const Result r = plan(path);
  expect_error(r, 2, {path + ": "});
  for (const std::string& p : c.parts)
    EXPECT_NE(r.err.find(p), std::string::npos) << p << " / " << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CliPlanBadSnapshot,
    ::testing::Values(
        SnapshotCase{"MissingField",
                     [](json& j) { j["ego"].erase("speed_mps"); },
                     {"/ego/speed_mps", "missing required key"}},
        SnapshotCase{"UnknownField",
                     [](json& j) { j["ego"]["sped_mps"] = 3.0; },
                     {"/ego/sped_mps", "unknown key"}},
        SnapshotCase{"WrongType",
                     [](json& j) { j["ego"]["speed_mps"] = "fast"; },
                     {"/ego/speed_mps", "expected a number, got string"}},
        SnapshotCase{"SelfIntersectingArea",
                     [](json& j) {
                       j["area"]["rings"][0] = {{-10, -2}, {120, 2}, {120, -2}, {-10, 2}};
                     },
                     {"area.rings[0]", "self-intersects"}},
        SnapshotCase{"DegenerateObstacle",
                     [](json& j) {
                       j["obstacles"][0]["shape"] = {{0, 0}, {1, 0}, {2, 0}};
                     },
                     {"obstacles[0].shape", "zero area"}},
        SnapshotCase{"ObstacleWithTwoVertices",
                     [](json& j) {
                       j["obstacles"][1]["shape"] = {{0, 0}, {1, 0}};
                     },
                     {"obstacles[1].shape", "needs >= 3 vertices, got 2"}},
        SnapshotCase{"NoPrediction",
                     [](json& j) { j["obstacles"][0]["predicted"] = json::array(); },
                     {"obstacles[0].predicted", "needs at least one pose"}},
        SnapshotCase{"NegativeLimit",
                     [](json& j) { j["ego"]["limits"]["max_decel_mps2"] = -4.0; },
                     {"ego.limits.max_decel_mps2", "must be > 0"}},
        SnapshotCase{"WrongSchema",
                     [](json& j) { j["schema"] = "swarmdrive.snapshot/9"; },
                     {"/schema", "expected \"swarmdrive.snapshot/1\""}},
        // 40 levels of arrays: the depth limit (a 100000-level one crashed, found by tests/fuzz).
        SnapshotCase{"DeeplyNested",
                     [](json& j) {
                       json deep = json::array();
                       for (int k = 0; k < 40; ++k) deep = json::array({deep});
                       j["ego"]["past_poses"] = deep;
                     },
                     {"/ego/past_poses/0/0", "nested deeper than 32 levels"}}),
    [](const auto& p) { return std::string(p.param.name); });

TEST(CliPlanBadSnapshot, NumberTooLargeForADouble) {
  const Scratch d;
  std::string text = free_road().dump();
  text.replace(text.find("\"speed_mps\":10.0"), 16, "\"speed_mps\":1e999");
  const std::string path = d.write("snapshot.json", text);
  const Result r = plan(path);
  expect_error(r, 2, {path + ": ", "malformed JSON", "number overflow"});
}

TEST(CliPlanBadSnapshot, EgoInsideAnObstacleGivesFallbackAndWarning) {
  const Scratch d;
  json j = free_road();
  j["obstacles"].push_back({{"id", "wall"},
                            {"shape", {{-6, -3}, {8, -3}, {8, 3}, {-6, 3}}},
                            {"static", true},
                            {"predicted", {{0.0, 0.0, 0.0}}}});
  const std::string path = d.write("snapshot.json", j.dump());
  const Result r = plan(path);
  ASSERT_EQ(r.code, 0) << r.err;
  const json out = json::parse(r.out);
  EXPECT_EQ(out.at("plan").at("status"), "fallback");
  const auto& w = out.at("plan").at("warnings");
  EXPECT_NE(std::find(w.begin(), w.end(), "ego starts inside obstacle wall"), w.end()) << w;
}

TEST(CliPlanBadSnapshot, EgoOutsideTheDrivingAreaGivesFallbackAndWarning) {
  const Scratch d;
  json j = free_road();
  j["ego"]["pose"] = {30.0, 20.0, 0.0};
  j["ego"]["past_poses"] = json::array();
  const std::string path = d.write("snapshot.json", j.dump());
  const Result r = plan(path);
  ASSERT_EQ(r.code, 0) << r.err;
  const json out = json::parse(r.out);
  EXPECT_EQ(out.at("plan").at("status"), "fallback");
  const auto& w = out.at("plan").at("warnings");
  EXPECT_NE(std::find(w.begin(), w.end(), "ego starts (partly) outside the driving area"), w.end())
      << w;
}

// --- Runs that get going.

TEST(CliRun, CompletedRunHasOneCompleteRowPerCycle) {
  Tiny t;
  const Result r = run(sh(t.ini) + " --out " + sh(t.out()));
  ASSERT_EQ(r.code, 0) << r.err;
  const json summary = json::parse(slurp(fs::path(t.out()) / "summary.json"));
  EXPECT_EQ(summary.at("outcome"), "completed");
  EXPECT_GT(summary.at("cycles").get<int>(), 0);
  const std::size_t rows = expect_complete_csv((fs::path(t.out()) / "cycles.csv").string());
  EXPECT_EQ(rows, summary.at("cycles").get<std::size_t>());
  EXPECT_FALSE(fs::exists(fs::path(t.out()) / "summary.json.tmp"));
}

TEST(CliRun, SigintEndsTheRunAsInterrupted) {
  const Scratch d;
  const std::string ini = std::string(SWARMDRIVE_SOURCE_DIR) + "/scenarios/suburban_main.ini";
  const std::string out = d.path("out");
  const std::string log_out = d.path("stdout");
  const std::string log_err = d.path("stderr");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int o = ::open(log_out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(log_err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o >= 0) ::dup2(o, 1);
    if (e >= 0) ::dup2(e, 2);
    ::execl(SWARMDRIVE_BINARY, SWARMDRIVE_BINARY, "run", ini.c_str(), "--out", out.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Let it get going: a few rows in cycles.csv (at most 20 s), then ~2 s of running.
  const fs::path csv = fs::path(out) / "cycles.csv";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < deadline && count_lines(csv) < 3) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::this_thread::sleep_for(std::chrono::seconds(2));
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by a signal instead of ending the run";
  EXPECT_EQ(WEXITSTATUS(status), 130) << slurp(log_err);

  const json summary = json::parse(slurp(fs::path(out) / "summary.json"));
  EXPECT_EQ(summary.at("outcome"), "interrupted");
  EXPECT_GT(summary.at("cycles").get<int>(), 0);
  const std::size_t rows = expect_complete_csv(csv.string());
  EXPECT_EQ(rows, summary.at("cycles").get<std::size_t>());
  EXPECT_FALSE(fs::exists(fs::path(out) / "summary.json.tmp"));
}

}  // namespace
