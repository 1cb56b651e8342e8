// Sweep files and grid expansion (docs/sweeps.md): strict parsing, 'shipped' densities,
// per-scenario lists, arbitrary keys, deterministic order and job naming.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/sweep/grid.hpp"
#include "swarmdrive/sweep/sweep_file.hpp"
#include "test_support.hpp"

namespace {

using namespace swarmdrive::sweep;
using swarmdrive::InputError;
using Scratch = swarmdrive::test::ScratchDir;
namespace fs = std::filesystem;

const std::string kScenarios = std::string(SWARMDRIVE_SOURCE_DIR) + "/scenarios";

/// The keys the CLI registers, in the part these tests need.
KeyCatalog catalog() {
  KeyCatalog c;
  c.keys = {"sim.net",
            "sim.routes",
            "sim.additional",
            "sim.step_length",
            "sim.duration",
            "sim.seed",
            "ego.id",
            "ego.desired_speed",
            "traffic.density",
            "traffic.routes",
            "planner.particles",
            "planner.iterations",
            "planner.seed",
            "planner.weight.velocity"};
  c.path_keys = {"sim.net", "traffic.routes"};
  c.path_list_keys = {"sim.routes", "sim.additional"};
  return c;
}

/// A sweep file in scratch/sweeps/ naming the shipped scenarios by absolute path.
std::string sweep_file(const Scratch& s, const std::string& body) {
  return s.write("sweeps/test.ini", body);
}

std::vector<std::string> names(const Grid& g) {
  std::vector<std::string> out;
  for (const Job& j : g.jobs) out.push_back(j.name);
  return out;
}

/// The InputError message of parsing `body`, or "" if it parsed.
std::string parse_error(const std::string& body) {
  const Scratch s;
  try {
    (void)expand_grid(parse_sweep_file(sweep_file(s, body), catalog()));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SweepGrid, ShippedExpandsToTheDensitiesEachScenarioShips) {
  EXPECT_EQ(shipped_densities(kScenarios + "/traffic/suburban_main.{density}.rou.xml", "x"),
            (std::vector<std::string>{"0", "300", "600", "900"}));
  EXPECT_EQ(shipped_densities(kScenarios + "/traffic/multilane.{density}.rou.xml", "x"),
            (std::vector<std::string>{"0", "500", "1000", "1500"}));  // numeric, not text order
  const Scratch s;
  const Grid g = expand_grid(parse_sweep_file(
      sweep_file(s, "[sweep]\nscenarios = " + kScenarios + "/suburban_main.ini, " + kScenarios +
                        "/multilane.ini\ndensity = shipped\nseed = 1\n"),
      catalog()));
  EXPECT_EQ(names(g), (std::vector<std::string>{
                          "suburban_main/swarmdrive/d0_s1", "suburban_main/swarmdrive/d300_s1",
                          "suburban_main/swarmdrive/d600_s1", "suburban_main/swarmdrive/d900_s1",
                          "multilane/swarmdrive/d0_s1", "multilane/swarmdrive/d500_s1",
                          "multilane/swarmdrive/d1000_s1", "multilane/swarmdrive/d1500_s1"}));
}

TEST(SweepGrid, ShippedNeedsAMatchingTrafficFile) {
  const Scratch s;
  s.write("traffic/x.0.rou.xml.bak", "");
  EXPECT_THROW(shipped_densities(s.path("traffic/x.{density}.rou.xml"), "x"), InputError);
  s.write("traffic/x.12.5.rou.xml", "");
  s.write("traffic/x.7.rou.xml", "");
  s.write("traffic/x.abc.rou.xml", "");
  EXPECT_EQ(shipped_densities(s.path("traffic/x.{density}.rou.xml"), "x"),
            (std::vector<std::string>{"7", "12.5"}));
  EXPECT_THROW(shipped_densities(s.path("traffic/x.rou.xml"), "x"), InputError);  // no {density}
}

TEST(SweepGrid, PerScenarioListsOverrideTheDefaultAndOrderIsDeterministic) {
  const Scratch s;
  const Grid g = expand_grid(parse_sweep_file(
      sweep_file(s, "[sweep]\nscenarios = " + kScenarios + "/suburban_main.ini, " + kScenarios +
                        "/multilane.ini, " + kScenarios +
                        "/urban_grid.ini\ndensity = 0\nseed = 2..3\ndriver = sumo, swarmdrive\n"
                        "[density]\nmultilane = 1500, 500\nurban_grid = shipped\n"),
      catalog()));
  ASSERT_EQ(g.jobs.size(), 2u * 2 * (1 + 2 + 4));
  // scenario → driver → density (list order) → seed
  EXPECT_EQ(g.jobs[0].name, "suburban_main/sumo/d0_s2");
  EXPECT_EQ(g.jobs[1].name, "suburban_main/sumo/d0_s3");
  EXPECT_EQ(g.jobs[2].name, "suburban_main/swarmdrive/d0_s2");
  EXPECT_EQ(g.jobs[4].name, "multilane/sumo/d1500_s2");
  EXPECT_EQ(g.jobs[6].name, "multilane/sumo/d500_s2");
  EXPECT_EQ(g.jobs[12].name, "urban_grid/sumo/d0_s2");
  EXPECT_EQ(g.jobs.back().name, "urban_grid/swarmdrive/d600_s3");
  EXPECT_TRUE(g.jobs[0].pass_driver);
  // The same file expands the same way again.
  EXPECT_EQ(names(g), names(expand_grid(parse_sweep_file(s.path("sweeps/test.ini"), catalog()))));
}

TEST(SweepGrid, WithoutDensityOrSeedTheScenarioOwnValuesAreUsed) {
  const Scratch s;
  const Grid g = expand_grid(parse_sweep_file(
      sweep_file(s, "[sweep]\nscenarios = " + kScenarios + "/suburban_main.ini\n"), catalog()));
  ASSERT_EQ(g.jobs.size(), 1u);
  EXPECT_EQ(g.jobs[0].name, "suburban_main/swarmdrive/d600_s1");  // traffic.density = 600
  EXPECT_FALSE(g.jobs[0].pass_driver);
  EXPECT_EQ(g.jobs[0].run_args("/o/j"),
            (std::vector<std::string>{"run", kScenarios + "/suburban_main.ini", "--out", "/o/j",
                                      "--overwrite", "--seed", "1", "--density", "600"}));
}

TEST(SweepGrid, FcdTruePassesFcdToEveryJobAndChangesNoName) {
  const Scratch s;
  const std::string sc =
      "[sweep]\nscenarios = " + kScenarios + "/suburban_main.ini\ndriver = sumo\n";
  const Grid plain = expand_grid(parse_sweep_file(sweep_file(s, sc), catalog()));
  const Grid fcd = expand_grid(parse_sweep_file(sweep_file(s, sc + "fcd = true\n"), catalog()));
  ASSERT_EQ(fcd.jobs.size(), 1u);
  EXPECT_EQ(fcd.jobs[0].name, plain.jobs[0].name);
  EXPECT_EQ(fcd.jobs[0].run_args("/o/j"),
            (std::vector<std::string>{"run", kScenarios + "/suburban_main.ini", "--out", "/o/j",
                                      "--overwrite", "--seed", "1", "--density", "600", "--driver",
                                      "sumo", "--fcd"}));
  const auto& args = plain.jobs[0].run_args("/o/j");
  EXPECT_EQ(std::count(args.begin(), args.end(), "--fcd"), 0);
  const Grid off = expand_grid(parse_sweep_file(sweep_file(s, sc + "fcd = false\n"), catalog()));
  EXPECT_EQ(off.jobs[0].run_args("/o/j"), args);
  EXPECT_NE(parse_error(sc + "fcd = yes\n").find("sweep.fcd: expected true or false, got 'yes'"),
            std::string::npos);
}

TEST(SweepGrid, AnyScenarioKeyCanBeVariedOrFixed) {
  const Scratch s;
  const Grid g = expand_grid(
      parse_sweep_file(sweep_file(s, "[sweep]\nscenarios = " + kScenarios +
                                         "/side_street_junction.ini\ndensity = 150\nseed = 4\n"
                                         "[sim]\nduration = 20\n[planner]\nparticles = 30,60,120\n"
                                         "[planner.weight]\nvelocity = 1 | 2.5\n"),
                       catalog()));
  EXPECT_EQ(g.varied_keys,
            (std::vector<std::string>{"planner.particles", "planner.weight.velocity"}));
  ASSERT_EQ(g.jobs.size(), 6u);
  EXPECT_EQ(
      g.jobs[0].name,
      "side_street_junction/swarmdrive/d150_s4_planner.particles-30_planner.weight.velocity-1");
  EXPECT_EQ(
      g.jobs[1].name,
      "side_street_junction/swarmdrive/d150_s4_planner.particles-30_planner.weight.velocity-2.5");
  EXPECT_EQ(g.jobs[5].varied, (std::vector<std::string>{"120", "2.5"}));
  // The fixed key is passed to every job but names no folder.
  const std::vector<std::string> args = g.jobs[5].run_args("/o");
  const std::vector<std::string> tail(args.end() - 6, args.end());
  EXPECT_EQ(tail, (std::vector<std::string>{"--sim.duration", "20", "--planner.particles", "120",
                                            "--planner.weight.velocity", "2.5"}));
  const auto ov = g.jobs[5].scenario_overrides();
  EXPECT_EQ(ov[0], (std::pair<std::string, std::string>{"sim.seed", "4"}));
  EXPECT_EQ(ov[1], (std::pair<std::string, std::string>{"planner.seed", "4"}));
  EXPECT_EQ(ov[2], (std::pair<std::string, std::string>{"traffic.density", "150"}));
}

TEST(SweepGrid, PathValuesAreResolvedAgainstTheSweepFileAndNamedByStem) {
  const Scratch s;
  const Grid g = expand_grid(parse_sweep_file(
      sweep_file(s, "[sweep]\nscenarios = " + kScenarios +
                        "/suburban_main.ini\ndensity = 0\n[sim]\nnet = a/one.net.xml, "
                        "b/two.net.xml\nroutes = r1.rou.xml,r2.rou.xml\n"),
      catalog()));
  ASSERT_EQ(g.jobs.size(), 2u);
  EXPECT_EQ(g.jobs[0].name, "suburban_main/swarmdrive/d0_s1_sim.net-one.net");
  const auto& ov = g.jobs[1].overrides;
  // sim.routes is one path list (alternatives would be separated by '|'), resolved per entry.
  EXPECT_EQ(ov[0].second, s.path("sweeps/r1.rou.xml") + "," + s.path("sweeps/r2.rou.xml"));
  EXPECT_EQ(ov[1].second, s.path("sweeps/b/two.net.xml"));
}

TEST(SweepGrid, NameTokensKeepFolderNamesSafe) {
  EXPECT_EQ(name_token("0.8", false), "0.8");
  EXPECT_EQ(name_token("-5e+2", false), "-5e+2");
  EXPECT_EQ(name_token("a b/c", false), "a_b_c");
  EXPECT_EQ(name_token("/x/y/net.net.xml", true), "net.net");
}

TEST(SweepGrid, StrictParsingNamesTheFileAndKey) {
  const std::string sc = "[sweep]\nscenarios = " + kScenarios + "/suburban_main.ini\n";
  struct Case {
    std::string body;
    std::string expect;  ///< part of the message after "<file>: "
  };
  const std::vector<Case> cases = {
      {sc + "[planner]\npartcles = 3\n", "unknown key 'planner.partcles'"},
      {sc + "[weird]\nx = 1\n", "unknown section '[weird]'"},
      {sc + "[weird]\n", "unknown section '[weird]'"},
      {sc + "bogus = 1\n", "unknown key 'sweep.bogus'"},
      {sc + "seed = 1\nseed = 2\n", "key 'sweep.seed' given more than once"},
      {sc + "seed = 1, x\n", "sweep.seed: expected integers >= 0 (or A..B), got 'x'"},
      {sc + "seed = 5..1\n", "sweep.seed: range '5..1' must go upwards"},
      {sc + "seed = 1,,2\n", "sweep.seed: empty entry in the list '1,,2'"},
      {sc + "seed = 1,1\n", "sweep.seed: value '1' given twice"},
      {sc + "density = -1\n", "sweep.density: expected densities >= 0"},
      {sc + "density = shipped, 0\n", "sweep.density: 'shipped' stands for every shipped"},
      {sc + "driver = human\n", "sweep.driver: expected swarmdrive or sumo, got 'human'"},
      {sc + "timeout = soon\n", "sweep.timeout: expected a number of seconds >= 0, got 'soon'"},
      {sc + "[density]\nnowhere = 0\n", "density.nowhere: no scenario named 'nowhere'"},
      {sc + "[sim]\nseed = 3\n",
       "sim.seed: not allowed in a sweep file (set seeds with [sweep] seed)"},
      {sc + "[traffic]\ndensity = 3\n", "traffic.density: not allowed in a sweep file"},
      {sc + "[planner]\nparticles =\n", "planner.particles: expected a value"},
      {"[sweep]\nseed = 1\n", "missing required key 'sweep.scenarios'"},
      {"[sweep]\nscenarios = nope.ini\n", "sweep.scenarios: scenario file not found: "},
      {sc + "garbage\n", "invalid line 'garbage'"},
      {sc + "density = 650\n", ""},  // a density without traffic is the scenario reader's
      {sc + "[density]\nsuburban_main = shipped\n[traffic]\nroutes = x.{density}.rou.xml\n",
       "suburban_main: no traffic file matches"},
  };
  for (const Case& c : cases) {
    const std::string msg = parse_error(c.body);
    if (c.expect.empty()) {
      EXPECT_EQ(msg, "") << c.body;
      continue;
    }
    EXPECT_NE(msg.find("test.ini: "), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.expect), std::string::npos) << "message: " << msg << "\nbody:\n" << c.body;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

TEST(SweepGrid, ScenariosWithTheSameNameOrFoldersThatCollideAreRejected) {
  const Scratch s;
  s.write("other/suburban_main.ini", "");
  EXPECT_NE(parse_error("[sweep]\nscenarios = " + kScenarios + "/suburban_main.ini, " +
                        s.path("other/suburban_main.ini") + "\n")
                .find("two scenarios are named 'suburban_main'"),
            std::string::npos);
  EXPECT_NE(
      parse_error("[sweep]\nscenarios = " + kScenarios +
                  "/suburban_main.ini\n[ego]\nid = a b | a/b\n")
          .find("two jobs would share the folder 'suburban_main/swarmdrive/d600_s1_ego.id-a_b'"),
      std::string::npos);
}

}  // namespace
