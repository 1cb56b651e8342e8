// sim::load_scenario and Scenario::sumo_args: the shipped scenarios, every error rule of
// docs/scenarios.md ("Loading a scenario") and a real `sumo` started with the arguments.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/sim/options_binding.hpp"
#include "swarmdrive/sim/scenario.hpp"
#include "test_support.hpp"

namespace {

using swarmdrive::InputError;
using swarmdrive::sim::load_scenario;
using swarmdrive::sim::Scenario;
namespace fs = std::filesystem;
using Overrides = std::vector<std::pair<std::string, std::string>>;

const fs::path kSource = SWARMDRIVE_SOURCE_DIR;
const fs::path kScenarios = kSource / "scenarios";
const std::vector<std::string> kShipped = {"suburban_main", "side_street_junction", "multilane",
                                           "urban_grid"};

using TempDir = swarmdrive::test::ScratchDir;

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

/// suburban_main.ini with absolute paths, so that a copy works from any directory.
std::string suburban_ini() {
  std::string ini = read_file(kScenarios / "suburban_main.ini");
  const std::string dir = kScenarios.string() + "/";
  ini = std::regex_replace(ini, std::regex(R"(net = \.\./)"), "net = " + dir + "../");
  ini = std::regex_replace(ini, std::regex(R"(routes = )"), "routes = " + dir);
  return ini;
}

/// `ini` with the first line "key = ..." replaced by `line` ("" deletes it).
std::string with_line(const std::string& ini, const std::string& key, const std::string& line) {
  return std::regex_replace(ini, std::regex("(^|\n)" + key + " = [^\n]*"), "$1" + line,
                            std::regex_constants::format_first_only);
}

/// The InputError message of load_scenario (fails the test if it does not throw one).
std::string error_of(const std::string& path, const Overrides& overrides = {}) {
  try {
    load_scenario(path, overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for " << path;
  return {};
}

std::string error_of_ini(const TempDir& dir, const std::string& ini,
                         const Overrides& overrides = {}) {
  return error_of(dir.write("bad.ini", ini), overrides);
}

#define EXPECT_CONTAINS(text, part) EXPECT_NE((text).find(part), std::string::npos) << (text)

/// Runs `sumo args...` and returns its exit code; stdout + stderr go to `output_file`.
int run_sumo(const std::vector<std::string>& args, const std::string& output_file) {
  setenv("SUMO_HOME", "/usr/share/sumo", /*overwrite=*/0);  // schema validation needs it
  const pid_t pid = fork();
  if (pid == 0) {
    std::FILE* out = std::freopen(output_file.c_str(), "w", stdout);
    if (out == nullptr || dup2(fileno(stdout), STDERR_FILENO) < 0) _exit(126);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>("sumo"));
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execvp("sumo", argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Shortest text of v, as the SUMO arguments write it.
std::string format(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

/// The value after `option` in args ("" if absent).
std::string arg_value(const std::vector<std::string>& args, const std::string& option) {
  const auto it = std::find(args.begin(), args.end(), option);
  return it != args.end() && it + 1 != args.end() ? *(it + 1) : std::string();
}

/// args with the value of --end replaced (SUMO rejects an option given twice).
std::vector<std::string> with_end(std::vector<std::string> args, const std::string& end) {
  const auto it = std::find(args.begin(), args.end(), "--end");
  EXPECT_TRUE(it != args.end() && it + 1 != args.end());
  if (it != args.end() && it + 1 != args.end()) *(it + 1) = end;
  return args;
}

// --- The shipped scenarios ---------------------------------------------------------------

TEST(Scenario, LoadsEveryShippedScenario) {
  for (const std::string& name : kShipped) {
    SCOPED_TRACE(name);
    const Scenario s = load_scenario((kScenarios / (name + ".ini")).string());
    EXPECT_EQ(s.name, name);
    EXPECT_TRUE(s.sumocfg.empty());
    EXPECT_TRUE(fs::path(s.net).is_absolute());
    EXPECT_TRUE(fs::is_regular_file(s.net)) << s.net;
    EXPECT_EQ(fs::path(s.net).filename(), name + ".net.xml");
    ASSERT_EQ(s.routes.size(), 2u);
    EXPECT_EQ(fs::path(s.routes[0]), (kScenarios / (name + ".rou.xml")).lexically_normal());
    EXPECT_TRUE(s.additional.empty());
    EXPECT_EQ(s.step_length_s, 0.05);
    EXPECT_EQ(s.seed, 1);
    EXPECT_EQ(s.ego_id, "ego");
    EXPECT_FALSE(s.goal_edge.empty());
    ASSERT_TRUE(s.desired_speed_mps.has_value());  // every shipped .ini sets it
    EXPECT_GT(*s.desired_speed_mps, 0.0);
    EXPECT_EQ(s.planning_period_s, 0.05);
    EXPECT_EQ(s.steps_per_plan(), 1);
    EXPECT_EQ(s.begin_s, 0.0);
    EXPECT_TRUE(s.notices.empty());
    EXPECT_GT(s.density, 0.0);
    EXPECT_NE(s.traffic_routes.find("{density}"), std::string::npos);
    // The density is formatted like the file names: 600, not 600.000000.
    std::ostringstream file;
    file << name << '.' << s.density << ".rou.xml";
    EXPECT_EQ(fs::path(s.routes[1]).filename(), file.str());
    EXPECT_EQ(s.lateral_resolution_m, name == "side_street_junction" ? 0.0 : 0.8);
    EXPECT_EQ(s.planner.particles, swarmdrive::planner::Options{}.particles);
  }
  const Scenario s = load_scenario((kScenarios / "suburban_main.ini").string());
  EXPECT_EQ(s.duration_s, 70.0);
  EXPECT_EQ(s.goal_edge, "eb3");
  EXPECT_EQ(s.desired_speed_mps, 13.9);
  EXPECT_EQ(s.density, 600.0);
}

TEST(Scenario, SumoArgsOfEveryShippedScenarioStartSumo) {
  for (const std::string& name : kShipped) {
    SCOPED_TRACE(name);
    TempDir out;
    const Scenario s = load_scenario((kScenarios / (name + ".ini")).string());
    const std::vector<std::string> args = s.sumo_args(out.path());
    const std::string console = out.path("console.txt");
    ASSERT_EQ(run_sumo(with_end(args, "1"), console), 0) << read_file(console);
    EXPECT_TRUE(fs::exists(out.path("collisions.xml")));
    EXPECT_TRUE(fs::exists(out.path("tripinfo.xml")));
    const std::string log = read_file(out.path("sumo.log"));
    EXPECT_CONTAINS(log, "Simulation ended at time: 1");
    EXPECT_EQ(log.find("Error"), std::string::npos) << log;
  }
}

TEST(Scenario, SumoArgsOfTheShippedSumocfgStartSumo) {
  TempDir out;
  const Scenario s =
      load_scenario((kScenarios / "multilane.sumocfg").string(), {{"sim.duration", "1"}});
  const std::string console = out.path("console.txt");
  // SUMO's default time-to-teleport (300 s): the ego's no-teleport vType is loaded as well.
  ASSERT_TRUE(s.sumo_teleports());
  s.write_sumo_files(out.path());
  EXPECT_CONTAINS(read_file(out.path("ego_no_teleport.add.xml")), "timeToTeleport=\"-1\"");
  ASSERT_EQ(run_sumo(s.sumo_args(out.path()), console), 0) << read_file(console);
  EXPECT_CONTAINS(read_file(out.path("sumo.log")), "Simulation ended at time: 1");
}

TEST(Scenario, SumocfgThatTeleportsLoadsTheEgosNoTeleportTypeAfterItsOwnAdditionalFiles) {
  TempDir dir;
  const std::string net = (kSource / "sumo_nets/straight_test/straight_test.net.xml").string();
  dir.write("r.rou.xml", "<routes/>");
  dir.write("own.add.xml", "<additional/>");
  const auto cfg = [&](const std::string& extra) {
    return load_scenario(dir.write("c.sumocfg", "<configuration><input><net-file value=\"" + net +
                                                    "\"/><route-files value=\"r.rou.xml\"/>" +
                                                    extra + "</input></configuration>"));
  };
  const Scenario own = cfg("<additional-files value=\"own.add.xml\"/>");
  EXPECT_EQ(arg_value(own.sumo_args("/tmp/run"), "--additional-files"),
            dir.path("own.add.xml") + ",/tmp/run/ego_no_teleport.add.xml");
  const Scenario none = cfg("");
  EXPECT_EQ(arg_value(none.sumo_args("/tmp/run"), "--additional-files"),
            "/tmp/run/ego_no_teleport.add.xml");
  // No teleports in the configuration: nothing to protect the ego from, nothing added or written.
  const Scenario off =
      cfg("</input><processing><time-to-teleport value=\"-1\"/></processing><input>");
  EXPECT_FALSE(off.sumo_teleports());
  const std::vector<std::string> a = off.sumo_args("/tmp/run");
  EXPECT_EQ(std::find(a.begin(), a.end(), "--additional-files"), a.end());
  off.write_sumo_files(dir.path("out_off"));
  EXPECT_FALSE(fs::exists(dir.path("out_off/ego_no_teleport.add.xml")));
  // An .ini never teleports (--time-to-teleport -1).
  const Scenario ini = load_scenario((kScenarios / "suburban_main.ini").string());
  EXPECT_FALSE(ini.sumo_teleports());
}

TEST(Scenario, SumoArgsContent) {
  const Scenario s = load_scenario((kScenarios / "suburban_main.ini").string());
  const std::vector<std::string> a = s.sumo_args("/tmp/run");
  EXPECT_EQ(arg_value(a, "-n"), s.net);
  EXPECT_EQ(arg_value(a, "-r"), s.routes[0] + "," + s.routes[1]);
  EXPECT_EQ(std::find(a.begin(), a.end(), "-a"), a.end());
  EXPECT_EQ(std::find(a.begin(), a.end(), "-c"), a.end());
  EXPECT_EQ(arg_value(a, "--step-length"), "0.05");
  EXPECT_EQ(arg_value(a, "--seed"), "1");
  EXPECT_EQ(arg_value(a, "--begin"), "0");
  EXPECT_EQ(arg_value(a, "--end"), "70");
  EXPECT_EQ(arg_value(a, "--lateral-resolution"), "0.8");
  EXPECT_EQ(arg_value(a, "--collision.check-junctions"), "true");
  EXPECT_EQ(arg_value(a, "--collision.action"), "warn");
  EXPECT_EQ(arg_value(a, "--collision-output"), "/tmp/run/collisions.xml");
  EXPECT_EQ(arg_value(a, "--tripinfo-output"), "/tmp/run/tripinfo.xml");
  EXPECT_EQ(arg_value(a, "--time-to-teleport"), "-1");
  EXPECT_EQ(arg_value(a, "--no-step-log"), "true");
  EXPECT_EQ(arg_value(a, "--duration-log.disable"), "true");
  EXPECT_EQ(arg_value(a, "--log"), "/tmp/run/sumo.log");
  EXPECT_EQ(std::find(a.begin(), a.end(), "--no-warnings"), a.end());

  // No sublanes: the option is left out.
  const Scenario j = load_scenario((kScenarios / "side_street_junction.ini").string());
  const std::vector<std::string> b = j.sumo_args("/tmp/run");
  EXPECT_EQ(std::find(b.begin(), b.end(), "--lateral-resolution"), b.end());
  EXPECT_EQ(arg_value(b, "--end"), "60");
}

TEST(Scenario, AdditionalFilesArePassed) {
  TempDir dir;
  dir.write("extra.add.xml", "<additional/>");
  dir.write("two.add.xml", "<additional/>");
  const std::string ini = with_line(suburban_ini(), "routes",
                                    "routes = " + (kScenarios / "suburban_main.rou.xml").string() +
                                        "\nadditional = extra.add.xml, two.add.xml");
  const Scenario s = load_scenario(dir.write("a.ini", ini));
  ASSERT_EQ(s.additional.size(), 2u);
  EXPECT_EQ(s.additional[0], dir.path("extra.add.xml"));
  const std::vector<std::string> a = s.sumo_args("/tmp/run");
  EXPECT_EQ(arg_value(a, "-a"), dir.path("extra.add.xml") + "," + dir.path("two.add.xml"));
}

// --- Overrides ----------------------------------------------------------------------------

TEST(Scenario, DensityOverrideSelectsTheTrafficFile) {
  const std::string ini = (kScenarios / "suburban_main.ini").string();
  const Scenario s = load_scenario(ini, {{"traffic.density", "300"}});
  EXPECT_EQ(s.density, 300.0);
  EXPECT_EQ(fs::path(s.routes.back()).filename(), "suburban_main.300.rou.xml");
  EXPECT_EQ(fs::path(load_scenario(ini, {{"traffic.density", "0"}}).routes.back()).filename(),
            "suburban_main.0.rou.xml");
  // 900.0 is formatted as 900.
  EXPECT_EQ(fs::path(load_scenario(ini, {{"traffic.density", "900.0"}}).routes.back()).filename(),
            "suburban_main.900.rou.xml");
  // A density without a generated file: names the key, the resolved path and the density.
  const std::string e = error_of(ini, {{"traffic.density", "650"}});
  EXPECT_CONTAINS(e, "traffic.routes");
  EXPECT_CONTAINS(e, (kScenarios / "traffic" / "suburban_main.650.rou.xml").string());
  EXPECT_CONTAINS(e, "traffic.density = 650");
}

TEST(Scenario, OverridesTakePrecedenceAndAreChecked) {
  TempDir dir;
  const std::string ini = dir.write("a.ini", suburban_ini() + "particles = 30\niterations = 20\n");
  const Scenario base = load_scenario(ini);
  EXPECT_EQ(base.planner.particles, 30);
  EXPECT_EQ(base.planner.pso.max_iterations, 20);

  const Scenario s = load_scenario(ini, {{"planner.particles", "80"},
                                         {"sim.duration", "12.5"},
                                         {"sim.seed", "7"},
                                         {"ego.desired_speed", "10"},
                                         {"planner.weight.obstacle", "3"}});
  EXPECT_EQ(s.planner.particles, 80);
  EXPECT_EQ(s.planner.pso.max_iterations, 20);  // from the file
  EXPECT_EQ(s.duration_s, 12.5);
  EXPECT_EQ(s.seed, 7);
  EXPECT_EQ(s.desired_speed_mps, 10.0);
  EXPECT_EQ(s.planner.weights[static_cast<std::size_t>(swarmdrive::planner::CostTerm::kObstacle)],
            3.0);

  std::string e = error_of(ini, {{"planner.particles", "many"}});
  EXPECT_EQ(e, "command line: planner.particles: expected an integer, got 'many'");
  e = error_of(ini, {{"sim.nett", "x"}});
  EXPECT_EQ(e, "command line: unknown key 'sim.nett'");
  e = error_of(ini, {{"sim.duration", "-1"}});
  EXPECT_EQ(e, "command line: sim.duration: must be > 0 s, got -1");
  e = error_of(ini, {{"planner.particles", "1"}});
  EXPECT_EQ(e, "command line: planner.particles: must be in [2, 100000], got 1");
  e = error_of(ini, {{"sim.seed", "1"}, {"sim.seed", "2"}});
  EXPECT_CONTAINS(e, "sim.seed");
  EXPECT_CONTAINS(e, "more than once");
}

TEST(Scenario, OverriddenPathsAreRelativeToTheWorkingDirectory) {
  TempDir dir;
  const std::string ini = dir.write("sub/a.ini", suburban_ini());
  const fs::path cwd = fs::current_path();
  fs::current_path(kScenarios);
  const Scenario s = load_scenario(ini, {{"sim.routes", "suburban_main.rou.xml"}});
  fs::current_path(cwd);
  EXPECT_EQ(s.routes.front(), (kScenarios / "suburban_main.rou.xml").string());
}

// --- Paths -------------------------------------------------------------------------------

TEST(Scenario, PathsAreRelativeToTheIniFile) {
  TempDir dir;
  dir.write("nets/x.net.xml", "<net/>");
  dir.write("s/x.rou.xml", "<routes/>");
  dir.write("s/traffic/x.25.rou.xml", "<routes/>");
  const std::string ini =
      dir.write("s/x.ini",
                "[sim]\nnet = ../nets/x.net.xml\nroutes = x.rou.xml\n"
                "step_length = 0.1\nduration = 10\nseed = 3\n"
                "[ego]\nid = me\ngoal_edge = e\ndesired_speed = 5\n"
                "[traffic]\ndensity = 25\nroutes = traffic/x.{density}.rou.xml\n");
  const fs::path cwd = fs::current_path();
  fs::current_path(fs::temp_directory_path());
  const Scenario s = load_scenario(fs::relative(ini).string());
  fs::current_path(cwd);
  EXPECT_EQ(s.name, "x");
  EXPECT_EQ(s.file, ini);
  EXPECT_EQ(s.net, dir.path("nets/x.net.xml"));
  ASSERT_EQ(s.routes.size(), 2u);
  EXPECT_EQ(s.routes[0], dir.path("s/x.rou.xml"));
  EXPECT_EQ(s.routes[1], dir.path("s/traffic/x.25.rou.xml"));
  EXPECT_EQ(s.traffic_routes, dir.path("s/traffic/x.{density}.rou.xml"));
  EXPECT_EQ(s.lateral_resolution_m, 0.0);  // optional, default 0
  EXPECT_EQ(s.ego_id, "me");
  EXPECT_EQ(s.step_length_s, 0.1);
}

TEST(Scenario, MissingFilesNameTheKeyAndTheResolvedPath) {
  TempDir dir;
  std::string e = error_of_ini(dir, with_line(suburban_ini(), "net", "net = nope/x.net.xml"));
  EXPECT_EQ(e, dir.path("bad.ini") + ": sim.net: file not found: " + dir.path("nope/x.net.xml"));
  e = error_of_ini(dir, with_line(suburban_ini(), "routes",
                                  "routes = " + (kScenarios / "suburban_main.rou.xml").string() +
                                      ",missing.rou.xml"));
  EXPECT_EQ(e,
            dir.path("bad.ini") + ": sim.routes: file not found: " + dir.path("missing.rou.xml"));
  e = error_of_ini(dir, suburban_ini() + "[sim]\nadditional = gone.add.xml\n");
  EXPECT_CONTAINS(e, "sim.additional: file not found: " + dir.path("gone.add.xml"));
  e = error_of((kScenarios / "nope.ini").string());
  EXPECT_CONTAINS(e, "nope.ini: cannot open file");
}

// --- File errors ---------------------------------------------------------------------------

TEST(Scenario, UnknownKeysAndSections) {
  TempDir dir;
  const std::string bad = dir.path("bad.ini");
  EXPECT_EQ(error_of_ini(dir, with_line(suburban_ini(), "net", "nett = x")),
            bad + ": unknown key 'sim.nett'");
  EXPECT_EQ(error_of_ini(dir, suburban_ini() + "particls = 3\n"),
            bad + ": unknown key 'planner.particls'");
  EXPECT_EQ(error_of_ini(dir, suburban_ini() + "[extra]\nfoo = 1\n"),
            bad + ": unknown section '[extra]'");
  EXPECT_EQ(error_of_ini(dir, suburban_ini() + "[simm]\n"), bad + ": unknown section '[simm]'");
  EXPECT_EQ(error_of_ini(dir, "top = 1\n" + suburban_ini()), bad + ": unknown key 'top'");
  // Sub-sections of the planner keys are fine.
  const Scenario s = load_scenario(
      dir.write("ok.ini", suburban_ini() + "[planner.shape]\nclearance_time_gap = 0.5\n"));
  EXPECT_EQ(s.planner.shape.clearance_time_gap_s, 0.5);
}

TEST(Scenario, DuplicateAndMissingKeys) {
  TempDir dir;
  const std::string bad = dir.path("bad.ini");
  EXPECT_EQ(error_of_ini(dir, suburban_ini() + "[sim]\nseed = 2\n"),
            bad + ": key 'sim.seed' given more than once");
  EXPECT_EQ(error_of_ini(dir, suburban_ini() + "particles = 3\nparticles = 4\n"),
            bad + ": key 'planner.particles' given more than once");
  // Also when the key is overridden (the file itself is wrong).
  EXPECT_EQ(error_of_ini(dir, suburban_ini() + "[sim]\nseed = 2\n", {{"sim.seed", "5"}}),
            bad + ": key 'sim.seed' given more than once");
  for (const std::string key : {"net", "step_length", "duration", "seed", "id", "density"}) {
    SCOPED_TRACE(key);
    EXPECT_CONTAINS(error_of_ini(dir, with_line(suburban_ini(), key, "")),
                    ": missing required key '");
  }
  EXPECT_EQ(error_of_ini(dir, with_line(suburban_ini(), "seed", "")),
            bad + ": missing required key 'sim.seed'");
  // A required key may come from the command line instead.
  EXPECT_EQ(
      load_scenario(dir.write("a.ini", with_line(suburban_ini(), "seed", "")), {{"sim.seed", "4"}})
          .seed,
      4);
  // Optional keys: lateral_resolution (0) and additional (none).
  const Scenario s =
      load_scenario(dir.write("b.ini", with_line(suburban_ini(), "lateral_resolution", "")));
  EXPECT_EQ(s.lateral_resolution_m, 0.0);
  // ego.desired_speed is optional: unset, the world builder applies SUMO's rule.
  const Scenario d =
      load_scenario(dir.write("c.ini", with_line(suburban_ini(), "desired_speed", "")));
  EXPECT_FALSE(d.desired_speed_mps.has_value());
  // sim.begin (optional, default 0) moves the whole run: end = begin + duration.
  const Scenario b = load_scenario(dir.write("d.ini", suburban_ini()), {{"sim.begin", "30"}});
  EXPECT_EQ(b.begin_s, 30.0);
  EXPECT_EQ(b.end_s(), 100.0);
  EXPECT_EQ(arg_value(b.sumo_args("/tmp/run"), "--begin"), "30");
  EXPECT_EQ(arg_value(b.sumo_args("/tmp/run"), "--end"), "100");
  EXPECT_CONTAINS(error_of(dir.path("d.ini"), {{"sim.begin", "-1"}}),
                  "command line: sim.begin: must be >= 0 s, got -1");
}

TEST(Scenario, WrongTypesNameFileKeyAndValue) {
  TempDir dir;
  const std::string bad = dir.path("bad.ini");
  EXPECT_EQ(error_of_ini(dir, suburban_ini() + "particles = many\n"),
            bad + ": planner.particles: expected an integer, got 'many'");
  EXPECT_EQ(error_of_ini(dir, with_line(suburban_ini(), "step_length", "step_length = fast")),
            bad + ": sim.step_length: expected a number, got 'fast'");
  EXPECT_EQ(error_of_ini(dir, with_line(suburban_ini(), "seed", "seed = 1.5")),
            bad + ": sim.seed: expected an integer, got '1.5'");
  EXPECT_EQ(error_of_ini(dir, with_line(suburban_ini(), "density", "density = lots")),
            bad + ": traffic.density: expected a number, got 'lots'");
  EXPECT_EQ(error_of_ini(dir, with_line(suburban_ini(), "duration", "duration = nan")),
            bad + ": sim.duration: expected a number, got 'nan'");
  EXPECT_EQ(error_of_ini(dir, with_line(suburban_ini(), "duration", "duration = inf")),
            bad + ": sim.duration: expected a finite number, got 'inf'");
  EXPECT_CONTAINS(error_of_ini(dir, suburban_ini() + "this is not a key\n"), bad + ": ");
}

TEST(Scenario, OutOfRangeValues) {
  TempDir dir;
  const std::string bad = dir.path("bad.ini");
  const auto e = [&](const std::string& key, const std::string& line) {
    return error_of_ini(dir, with_line(suburban_ini(), key, line));
  };
  EXPECT_EQ(e("step_length", "step_length = 0"),
            bad + ": sim.step_length: must be in (0, 1] s, got 0");
  EXPECT_EQ(e("step_length", "step_length = 1.5"),
            bad + ": sim.step_length: must be in (0, 1] s, got 1.5");
  EXPECT_NO_THROW(load_scenario(
      dir.write("ok.ini", with_line(suburban_ini(), "step_length", "step_length = 1"))));
  EXPECT_EQ(e("duration", "duration = 0"), bad + ": sim.duration: must be > 0 s, got 0");
  EXPECT_EQ(e("density", "density = -1"),
            bad + ": traffic.density: must be >= 0 veh/h/lane, got -1");
  EXPECT_EQ(e("seed", "seed = -3"), bad + ": sim.seed: must be >= 0, got -3");
  EXPECT_CONTAINS(e("lateral_resolution", "lateral_resolution = -0.8"),
                  bad + ": sim.lateral_resolution: must be >= 0 m");
  EXPECT_EQ(e("desired_speed", "desired_speed = 0"),
            bad + ": ego.desired_speed: must be > 0 m/s, got 0");
  EXPECT_EQ(e("id", "id = "), bad + ": ego.id: must not be empty");
  // Planner options are validated: planner::Options::validate().
  EXPECT_EQ(error_of_ini(dir, suburban_ini() + "particles = 1\n"),
            bad + ": planner.particles: must be in [2, 100000], got 1");
  EXPECT_CONTAINS(error_of_ini(dir, suburban_ini() + "iterations = -1\n"),
                  bad + ": planner.iterations:");
}

// --- The run's ending rules (sim.until_end, sim.stuck_*, sim.arrival_tolerance) -------------

/// suburban_ini() with `lines` added to its [sim] section.
std::string with_sim_lines(const std::string& lines) {
  return with_line(suburban_ini(), "seed", "seed = 1\n" + lines);
}

TEST(Scenario, EndingKeysAreReadFromTheFileAndOverridable) {
  TempDir dir;
  const Scenario none = load_scenario(dir.write("none.ini", suburban_ini()));
  EXPECT_FALSE(none.until_end.has_value()) << "unset keys leave RunOptions' defaults";
  EXPECT_FALSE(none.stuck_after_s.has_value());
  EXPECT_FALSE(none.stuck_progress_m.has_value());
  EXPECT_FALSE(none.arrival_tolerance_m.has_value());

  const std::string ini = dir.write(
      "a.ini", with_sim_lines("until_end = true\nstuck_after = 12.5\nstuck_progress = 0.5\n"
                              "arrival_tolerance = 0\n"));
  const Scenario s = load_scenario(ini);
  EXPECT_EQ(s.until_end, true);
  EXPECT_EQ(s.stuck_after_s, 12.5);
  EXPECT_EQ(s.stuck_progress_m, 0.5);
  EXPECT_EQ(s.arrival_tolerance_m, 0.0);

  const Scenario o = load_scenario(ini, {{"sim.until_end", "off"},
                                         {"sim.stuck_after", "0"},
                                         {"sim.stuck_progress", "2"},
                                         {"sim.arrival_tolerance", "4"}});
  EXPECT_EQ(o.until_end, false);
  EXPECT_EQ(o.stuck_after_s, 0.0);
  EXPECT_EQ(o.stuck_progress_m, 2.0);
  EXPECT_EQ(o.arrival_tolerance_m, 4.0);

  // A .sumocfg takes them as overrides.
  const Scenario c = load_scenario((kScenarios / "suburban_main.sumocfg").string(),
                                   {{"sim.stuck_after", "30"}, {"sim.until_end", "1"}});
  EXPECT_EQ(c.stuck_after_s, 30.0);
  EXPECT_EQ(c.until_end, true);
}

TEST(Scenario, BadEndingValuesNameFileKeyValueAndWhatWasExpected) {
  TempDir dir;
  const std::string bad = dir.path("bad.ini");
  struct Case {
    std::string line, error;
  };
  const std::vector<Case> cases = {
      {"until_end = maybe", "sim.until_end: expected true or false, got 'maybe'"},
      {"until_end = ", "sim.until_end: expected true or false, got ''"},
      {"stuck_after = -1", "sim.stuck_after: expected a number >= 0 s, got '-1'"},
      {"stuck_after = soon", "sim.stuck_after: expected a number, got 'soon'"},
      {"stuck_after = inf", "sim.stuck_after: expected a finite number, got 'inf'"},
      {"stuck_progress = -0.5", "sim.stuck_progress: expected a number >= 0 m, got '-0.5'"},
      {"stuck_progress = nan", "sim.stuck_progress: expected a number, got 'nan'"},
      {"arrival_tolerance = -3", "sim.arrival_tolerance: expected a number >= 0 m, got '-3'"},
      {"arrival_tolerance = 3m", "sim.arrival_tolerance: expected a number, got '3m'"},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(error_of_ini(dir, with_sim_lines(c.line + "\n")), bad + ": " + c.error) << c.line;
    // The same value as an override names the command line.
    const std::string key = "sim." + c.line.substr(0, c.line.find(' '));
    const std::string value = c.line.substr(c.line.find('=') + 1);
    EXPECT_EQ(error_of(dir.write("ok.ini", suburban_ini()), {{key, value.substr(1)}}),
              "command line: " + c.error)
        << c.line;
  }
  EXPECT_EQ(error_of_ini(dir, with_sim_lines("stuck_after = 1\nstuck_after = 2\n")),
            bad + ": key 'sim.stuck_after' given more than once");
  EXPECT_EQ(error_of_ini(dir, suburban_ini() + "[sim]\nuntil_ends = true\n"),
            bad + ": unknown key 'sim.until_ends'");
}

// --- .sumocfg ----------------------------------------------------------------------------

TEST(Scenario, Sumocfg) {
  const std::string cfg = (kScenarios / "suburban_main.sumocfg").string();
  const Scenario s = load_scenario(cfg);
  EXPECT_EQ(s.name, "suburban_main");
  EXPECT_EQ(s.sumocfg, cfg);
  EXPECT_TRUE(s.net.empty());
  EXPECT_TRUE(s.routes.empty());
  EXPECT_EQ(s.ego_id, "ego");
  EXPECT_EQ(s.duration_s, 70.0);  // <time><end value="70"/>
  EXPECT_EQ(s.step_length_s, 0.05);
  EXPECT_EQ(s.lateral_resolution_m, 0.8);
  const std::vector<std::string> a = s.sumo_args("/tmp/run");
  ASSERT_GE(a.size(), 2u);
  EXPECT_EQ(a[0], "-c");
  EXPECT_EQ(a[1], cfg);
  EXPECT_EQ(std::find(a.begin(), a.end(), "-n"), a.end());
  // The configuration's own end, step, seed and sublanes: not repeated, not overridden.
  for (const char* own : {"--end", "--begin", "--step-length", "--seed", "--lateral-resolution",
                          "--time-to-teleport"}) {
    EXPECT_EQ(std::find(a.begin(), a.end(), own), a.end()) << own;
  }

  const Scenario o = load_scenario(cfg, {{"ego.id", "car"},
                                         {"sim.duration", "5"},
                                         {"ego.goal_edge", "eb3"},
                                         {"planner.particles", "20"}});
  EXPECT_EQ(o.ego_id, "car");
  EXPECT_EQ(o.duration_s, 5.0);
  EXPECT_EQ(o.goal_edge, "eb3");
  EXPECT_EQ(o.planner.particles, 20);
  EXPECT_CONTAINS(error_of(cfg, {{"traffic.density", "300"}}),
                  "traffic.density: not applicable to a .sumocfg scenario");
  EXPECT_CONTAINS(error_of(cfg, {{"sim.net", "x.net.xml"}}), "sim.net: not applicable");

  TempDir dir;
  const Scenario d = load_scenario(dir.write("plain.sumocfg",
                                             "<configuration><input>"
                                             "<net-file value=\"x.net.xml\"/>"
                                             "</input></configuration>"));
  EXPECT_EQ(d.duration_s, 3600.0);  // no <end>
  EXPECT_EQ(d.name, "plain");
  EXPECT_CONTAINS(error_of(dir.write("bad.sumocfg",
                                     "<configuration><time><end value=\"soon\"/>"
                                     "</time></configuration>")),
                  "bad.sumocfg: <end value>: expected a number, got 'soon'");
  EXPECT_CONTAINS(error_of(dir.path("missing.sumocfg")), "missing.sumocfg: cannot open file");
}

/// A .sumocfg in `dir` on straight_test with the given <time>/<processing> body.
std::string write_cfg(const TempDir& dir, const std::string& name, const std::string& body) {
  dir.write("ego.rou.xml",
            "<routes><vehicle id=\"ego\" depart=\"14400\"><route edges=\"east\"/></vehicle>"
            "</routes>");
  return dir.write(name, "<configuration>\n  <input>\n    <net-file value=\"" +
                             (kSource / "sumo_nets/straight_test/straight_test.net.xml").string() +
                             "\"/>\n    <route-files value=\"ego.rou.xml\"/>\n  </input>\n" + body +
                             "</configuration>\n");
}

// Issue 12 item 5: begin, end, step-length, time-to-teleport and seed of a configuration are its
// own; SUMO is given only what the co-simulation needs differently.
TEST(Scenario, SumocfgKeepsItsOwnSettings) {
  TempDir dir;
  const std::string cfg = write_cfg(dir, "city.sumocfg",
                                    "  <!-- <begin value=\"1\"/> a comment is no setting -->\n"
                                    "  <time><begin value=\"14400\"/><end "
                                    "value=\"14460\"/><step-length value=\"0.025\"/></time>\n"
                                    "  <processing><time-to-teleport value=\"120\"/></processing>\n"
                                    "  <random_number><seed v=\"42\"/></random_number>\n");
  const Scenario s = load_scenario(cfg);
  EXPECT_EQ(s.begin_s, 14400.0);
  EXPECT_EQ(s.duration_s, 60.0);
  EXPECT_EQ(s.end_s(), 14460.0);
  EXPECT_EQ(s.step_length_s, 0.025);  // divides the planning period: kept
  EXPECT_EQ(s.planning_period_s, 0.05);
  EXPECT_EQ(s.steps_per_plan(), 2);
  EXPECT_EQ(s.seed, 42);
  EXPECT_TRUE(s.notices.empty());
  EXPECT_EQ(s.sumocfg_settings.time_to_teleport_s, 120.0);
  ASSERT_EQ(s.sumocfg_settings.route_files.size(), 1u);
  EXPECT_EQ(s.sumocfg_settings.route_files[0], dir.path("ego.rou.xml"));
  const std::vector<std::string> a = s.sumo_args(dir.path());
  EXPECT_EQ(std::vector<std::string>(a.begin(), a.begin() + 2),
            (std::vector<std::string>{"-c", cfg}));
  for (const char* own : {"--begin", "--end", "--step-length", "--seed", "--time-to-teleport"}) {
    EXPECT_EQ(std::find(a.begin(), a.end(), own), a.end()) << own;
  }
  // A real SUMO runs it from its begin to its end (with the ego's no-teleport vType, its
  // time-to-teleport being 120 s).
  s.write_sumo_files(dir.path());
  const std::string console = dir.path("console.txt");
  ASSERT_EQ(run_sumo(a, console), 0) << read_file(console);
  EXPECT_CONTAINS(read_file(dir.path("sumo.log")), "Simulation ended at time: 14460");

  // A duration measures from the configuration's begin; a begin keeps the configuration's end.
  const Scenario d = load_scenario(cfg, {{"sim.duration", "5"}});
  EXPECT_EQ(d.end_s(), 14405.0);
  const std::vector<std::string> da = d.sumo_args("/tmp/run");
  EXPECT_EQ(arg_value(da, "--end"), "14405");
  EXPECT_EQ(std::find(da.begin(), da.end(), "--begin"), da.end());
  const Scenario b = load_scenario(cfg, {{"sim.begin", "14430"}});
  EXPECT_EQ(b.end_s(), 14460.0);
  const std::vector<std::string> ba = b.sumo_args("/tmp/run");
  EXPECT_EQ(arg_value(ba, "--begin"), "14430");
  EXPECT_EQ(std::find(ba.begin(), ba.end(), "--end"), ba.end());
  const Scenario o = load_scenario(cfg, {{"sim.seed", "3"}});
  EXPECT_EQ(arg_value(o.sumo_args("/tmp/run"), "--seed"), "3");
}

// SUMO's synonyms, `v` attributes and element text, in any section; SUMO's "H:M:S" times.
TEST(Scenario, SumocfgIsReadWithSumosRules) {
  TempDir dir;
  dir.write("sub/a.rou.xml", "<routes/>");
  const Scenario s = load_scenario(dir.write(
      "sub/syn.sumocfg",
      "<configuration><files><n value=\"x.net.xml\"/><r value=\"a.rou.xml, ../b.rou.xml\"/>"
      "<additional v=\"add.xml\"/></files><b>4:00:00</b><e value=\"4:01:00\"/>"
      "<other><lateral-resolution value=\"0.8\"/></other></configuration>"));
  EXPECT_EQ(s.sumocfg_settings.net_file, dir.path("sub/x.net.xml"));
  EXPECT_EQ(s.sumocfg_settings.route_files,
            (std::vector<std::string>{dir.path("sub/a.rou.xml"), dir.path("b.rou.xml")}));
  EXPECT_EQ(s.sumocfg_settings.additional_files,
            (std::vector<std::string>{dir.path("sub/add.xml")}));
  EXPECT_EQ(s.begin_s, 14400.0);
  EXPECT_EQ(s.duration_s, 60.0);
  EXPECT_EQ(s.lateral_resolution_m, 0.8);
  EXPECT_EQ(s.seed, 23423);  // SUMO's default: not replaced by ours
  const std::vector<std::string> a = s.sumo_args("/tmp/run");
  EXPECT_EQ(std::find(a.begin(), a.end(), "--seed"), a.end());
}

// Issue 12, "Step lengths": SUMO keeps the configuration's step when it divides the planning
// period in whole milliseconds, else steps at the planning period with a one-line notice.
TEST(Scenario, SumocfgStepLengthDividesThePlanningPeriodOrANoticeSaysWhy) {
  TempDir dir;
  struct Case {
    std::string step;    // the configuration's <step-length> ("" = none)
    std::string period;  // sim.step_length override ("" = default 0.05)
    double sumo_step;
    int steps;
  };
  const std::vector<Case> cases = {
      {"0.05", "", 0.05, 1},    {"0.025", "", 0.025, 2},  {"0.01", "", 0.01, 5},
      {"0.001", "", 0.001, 50}, {"1", "", 0.05, 1},       {"", "", 0.05, 1},
      {"0.03", "", 0.05, 1},    {"0.1", "", 0.05, 1},     {"0.0125", "", 0.05, 1},
      {"0.1", "0.2", 0.1, 2},   {"0.05", "0.1", 0.05, 2}, {"0.04", "0.1", 0.1, 1},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.step + " / " + c.period);
    const std::string time = "<time><end value=\"60\"/>" +
                             (c.step.empty() ? "" : "<step-length value=\"" + c.step + "\"/>") +
                             "</time>";
    const std::string cfg = write_cfg(dir, "s.sumocfg", time);
    Overrides o;
    if (!c.period.empty()) o.emplace_back("sim.step_length", c.period);
    const Scenario s = load_scenario(cfg, o);
    EXPECT_EQ(s.step_length_s, c.sumo_step);
    EXPECT_EQ(s.steps_per_plan(), c.steps);
    EXPECT_NEAR(s.step_length_s * s.steps_per_plan(), s.planning_period_s, 1e-12);
    const bool kept = !c.step.empty() && std::stod(c.step) == c.sumo_step;
    ASSERT_EQ(s.notices.size(), kept ? 0u : 1u) << (s.notices.empty() ? "" : s.notices[0]);
    if (!kept) {
      EXPECT_EQ(s.notices[0].find('\n'), std::string::npos);
      EXPECT_CONTAINS(s.notices[0], "does not divide the planning period");
      EXPECT_CONTAINS(s.notices[0], c.step.empty() ? "SUMO's default step-length 1 s" : c.step);
      EXPECT_EQ(arg_value(s.sumo_args("/tmp/run"), "--step-length"), format(c.sumo_step));
    } else {
      const auto a = s.sumo_args("/tmp/run");
      EXPECT_EQ(std::find(a.begin(), a.end(), "--step-length"), a.end());
    }
  }
}

// What cannot run at all: one line naming the file and the setting (CLI exit 2).
TEST(Scenario, SumocfgThatCannotRunIsAnInputError) {
  TempDir dir;
  const auto cfg = [&](const std::string& body) { return write_cfg(dir, "x.sumocfg", body); };
  EXPECT_CONTAINS(error_of(cfg("<time><begin value=\"100\"/><end value=\"50\"/></time>")),
                  "x.sumocfg: <end value>: 50 s is not after <begin value> 100 s");
  EXPECT_CONTAINS(error_of(cfg("<time><step-length value=\"0\"/></time>")),
                  "x.sumocfg: <step-length value>: must be > 0 s, got 0");
  EXPECT_CONTAINS(error_of(cfg("<time><step-length value=\"fast\"/></time>")),
                  "x.sumocfg: <step-length value>: expected a number, got 'fast'");
  EXPECT_CONTAINS(error_of(cfg("<time><begin value=\"4:xx:00\"/></time>")),
                  "x.sumocfg: <begin value>: expected a number, got '4:xx:00'");
  EXPECT_CONTAINS(
      error_of(cfg("<time><end value=\"60\"/></time>"), {{"sim.step_length", "0.0125"}}),
      "command line: sim.step_length: must be a whole number of milliseconds");
  const std::string broken = error_of(dir.write("broken.sumocfg",
                                                "<configuration>\n<time>\n"
                                                "<end value=\"5/>\n</time>"));
  EXPECT_CONTAINS(broken, "broken.sumocfg: not well-formed XML (line ");
  EXPECT_EQ(broken.find('\n'), std::string::npos);
  // No end: the default duration, said in a notice.
  const Scenario s = load_scenario(cfg("<time><begin value=\"10\"/></time>"));
  EXPECT_EQ(s.end_s(), 3610.0);
  ASSERT_EQ(s.notices.size(), 2u);  // + the step (SUMO's default 1 s)
  EXPECT_EQ(std::count_if(s.notices.begin(), s.notices.end(),
                          [](const std::string& n) {
                            return n.rfind("the configuration sets no end", 0) == 0;
                          }),
            1);
  EXPECT_EQ(arg_value(s.sumo_args("/tmp/run"), "--end"), "3610");
}

TEST(Scenario, WorldKeysSetTheWorldOptionsFromFileAndCommandLine) {
  TempDir dir;
  const std::string ini =
      dir.write("a.ini", suburban_ini() +
                             "\n[world]\narea_quantum_m = 5\nallow_passing = false\n"
                             "static_shape_types = building, fence\n"
                             "[world.lane_choice]\nhold_s = 1.5\n");
  const Scenario s = load_scenario(ini, {{"world.stop_gap_s", "2.5"}});
  EXPECT_EQ(s.world.area_quantum_m, 5.0);
  EXPECT_FALSE(s.world.allow_passing);
  EXPECT_EQ(s.world.static_shape_types, (std::vector<std::string>{"building", "fence"}));
  EXPECT_EQ(s.world.lane_choice.hold_s, 1.5);
  EXPECT_EQ(s.world.stop_gap_s, 2.5) << "from the command line";
  EXPECT_EQ(load_scenario(ini, {{"world.area_quantum_m", "20"}}).world.area_quantum_m, 20.0)
      << "the command line wins";

  // Without world keys every field keeps WorldOptions' default, bit for bit.
  const Scenario plain = load_scenario((kScenarios / "suburban_main.ini").string());
  const auto defaults = swarmdrive::sim::world_option_table();
  const auto loaded = swarmdrive::sim::world_option_table(plain.world);
  ASSERT_EQ(loaded.size(), defaults.size());
  for (std::size_t i = 0; i < defaults.size(); ++i) {
    EXPECT_EQ(loaded[i].default_text, defaults[i].default_text) << defaults[i].key;
  }
  EXPECT_EQ(plain.world.area_quantum_m, swarmdrive::sumo::WorldOptions{}.area_quantum_m);
}

TEST(Scenario, ABadWorldValueNamesSourceKeyAndExpectation) {
  TempDir dir;
  const std::string ini = dir.write("a.ini", suburban_ini() + "\n[world]\narea_quantum_m = 0\n");
  EXPECT_EQ(error_of(ini), ini + ": world.area_quantum_m: expected > 0, got 0");
  const std::string ok = dir.write("b.ini", suburban_ini());
  EXPECT_EQ(error_of(ok, {{"world.max_chain_pieces", "many"}}),
            "command line: world.max_chain_pieces: expected an integer, got 'many'");
  EXPECT_EQ(error_of(ok, {{"world.follow_aligned_cos", "2"}}),
            "command line: world.follow_aligned_cos: expected in [-1, 1], got 2");
  EXPECT_EQ(error_of(ok, {{"world.lane_choice.change_time_s", "-1"}}),
            "command line: world.lane_choice.change_time_s: expected >= 0, got -1");
  EXPECT_EQ(error_of(ok, {{"world.prediction_steps", "3"}}),
            "command line: unknown key 'world.prediction_steps'")
      << "set by the co-simulation from the planner, not a key";
  const std::string typo = dir.write("c.ini", suburban_ini() + "\n[world]\narea_quantum = 5\n");
  EXPECT_EQ(error_of(typo), typo + ": unknown key 'world.area_quantum'");
}

TEST(Scenario, WorldKeyTableMatchesTheDocs) {
  const std::string doc = read_file(kSource / "docs" / "scenarios.md");
  const auto table = swarmdrive::sim::world_option_table();
  ASSERT_GT(table.size(), 60u);
  for (const auto& k : table) {
    const std::string shown = k.default_text.empty() ? "none" : k.default_text;
    EXPECT_CONTAINS(doc, "| `" + k.key + "` | " + shown + " |");
  }
}

TEST(Scenario, KeyTableMatchesTheDocs) {
  const std::string doc = read_file(kSource / "docs" / "scenarios.md");
  ASSERT_EQ(swarmdrive::sim::scenario_keys().size(), 17u);
  for (const auto& k : swarmdrive::sim::scenario_keys()) {
    EXPECT_CONTAINS(doc, "| `" + k.key + "` |");
  }
}

}  // namespace
