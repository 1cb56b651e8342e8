// Runs `swarmdrive run` on every shipped scenario, headless, to the goal, and checks what the run
// folder says happened: no collision by the independent safety monitor, the goal reached with
// progress, and each scenario's point (I: parked cars passed with clearance; II: full stop at the
// stop sign, then the turn and the blocked lane passed; III: motorway speed; IV: red lights).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "integration_support.hpp"

namespace {

namespace fs = std::filesystem;
using swarmdrive::integration::text_of;

struct RunResult {
  fs::path out_dir;
  int exit_code = -1;
  nlohmann::json summary;
  std::vector<std::map<std::string, std::string>> rows;
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

/// Runs scenarios/<name>.ini into /tmp/swarmdrive_it_<tag> (tag: the name by default; tests that
/// may run at the same time under ctest -j need distinct tags). `env`: prefix assignments.
RunResult run_scenario(const std::string& name, const std::string& extra = "",
                       const std::string& tag = "", const std::string& env = "") {
  const fs::path out = fs::temp_directory_path() / ("swarmdrive_it_" + (tag.empty() ? name : tag));
  fs::remove_all(out);
  const std::string cmd = std::string("SUMO_HOME=/usr/share/sumo ") + env + " " +
                          SWARMDRIVE_BINARY + " run " + SWARMDRIVE_SOURCE_DIR + "/scenarios/" +
                          name + ".ini --out " + out.string() + " " + extra + " > " +
                          (out.string() + ".log") + " 2> " + (out.string() + ".err");
  RunResult r;
  r.out_dir = out;
  const int status = std::system(cmd.c_str());
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream js(out / "summary.json");
  if (js) r.summary = nlohmann::json::parse(js);
  std::ifstream csv(out / "cycles.csv");
  std::string line;
  std::getline(csv, line);
  const std::vector<std::string> header = split(line);
  while (std::getline(csv, line)) {
    const std::vector<std::string> cells = split(line);
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
    r.rows.push_back(row);
  }
  return r;
}

double num(const std::map<std::string, std::string>& row, const std::string& key) {
  return std::stod(row.at(key));
}

/// summary.json's timing split: the phases are ≥ 0 and add up to wall_s.
void expect_timing_split(const nlohmann::json& summary) {
  const nlohmann::json& t = summary.at("timing_s");
  double sum = 0.0;
  for (const char* k : {"startup", "sumo", "world", "plan", "safety", "record", "other"}) {
    ASSERT_TRUE(t.contains(k)) << k;
    EXPECT_GE(t.at(k).get<double>(), 0.0) << k;
    sum += t.at(k).get<double>();
  }
  EXPECT_EQ(t.size(), 7u);
  EXPECT_NEAR(sum, summary.at("wall_s").get<double>(), 1e-6);
  EXPECT_GT(t.at("sumo").get<double>(), 0.0);
  EXPECT_GT(t.at("world").get<double>(), 0.0);
}

void expect_clean_completion(const RunResult& r) {
  ASSERT_EQ(r.exit_code, 0) << r.summary.dump(2);
  EXPECT_EQ(r.summary.at("outcome"), "completed");
  EXPECT_TRUE(r.summary.at("goal_reached").get<bool>());
  EXPECT_EQ(r.summary.at("collisions").get<int>(), 0);
  EXPECT_EQ(r.summary.at("cycles").get<int>(), static_cast<int>(r.rows.size()))
      << "every cycle has its row";
  int fallbacks = 0;
  for (const auto& row : r.rows) fallbacks += row.at("fallback") == "1" ? 1 : 0;
  EXPECT_LE(fallbacks, static_cast<int>(r.rows.size()) / 100) << "at most 1 % fallback cycles";
  EXPECT_EQ(r.summary.at("driver"), "swarmdrive");
  EXPECT_EQ(r.summary.at("off_network_cycles").get<int>(), 0);
  EXPECT_EQ(r.summary.at("budget_exceeded_cycles").get<int>(), 0) << "no budget by default";
  const double travel = r.summary.at("travel_time_s").get<double>();
  EXPECT_GT(travel, 0.0);
  EXPECT_LE(travel, r.summary.at("sim_time_s").get<double>());
  expect_timing_split(r.summary);
  EXPECT_GT(r.summary.at("timing_s").at("plan").get<double>(), 0.0);
}

TEST(ScenarioRun, SuburbanMainPassesParkedCarsWithClearance) {
  const RunResult r = run_scenario("suburban_main");
  expect_clean_completion(r);
  EXPECT_GT(r.summary.at("distance_m").get<double>(), 350.0);
  EXPECT_GT(r.summary.at("mean_speed_mps").get<double>(), 10.0) << "close to the 13.9 m/s limit";
  EXPECT_GT(r.summary.at("min_clearance_m").get<double>(), 0.3) << "parked cars on both sides";
  int near_parked = 0;
  for (const auto& row : r.rows) near_parked += num(row, "min_clearance_m") < 2.0 ? 1 : 0;
  EXPECT_GT(near_parked, 100) << "the ego drove alongside the parked cars";
}

TEST(ScenarioRun, SideStreetStopsAtTheStopSignThenTurnsAndPasses) {
  const RunResult r = run_scenario("side_street_junction");
  expect_clean_completion(r);
  bool stopped_at_sign = false;
  bool moving_after = false;
  for (const auto& row : r.rows) {
    if (row.at("stop_line") == "stop_sign" && num(row, "speed_mps") < 0.05) stopped_at_sign = true;
    if (stopped_at_sign && row.at("stop_line").empty() && num(row, "speed_mps") > 3.0) {
      moving_after = true;
    }
  }
  EXPECT_TRUE(stopped_at_sign) << "a full stop while the stop sign is active";
  EXPECT_TRUE(moving_after) << "then it goes";
  EXPECT_GT(r.summary.at("min_clearance_m").get<double>(), 0.2);
}

TEST(ScenarioRun, MultilaneKeepsMotorwaySpeed) {
  const RunResult r = run_scenario("multilane");
  expect_clean_completion(r);
  EXPECT_GT(r.summary.at("mean_speed_mps").get<double>(), 18.0);
}

TEST(ScenarioRun, UrbanGridStopsAtRedLights) {
  const RunResult r = run_scenario("urban_grid");
  expect_clean_completion(r);
  bool waited_at_red = false;
  for (const auto& row : r.rows) {
    waited_at_red = waited_at_red || (row.at("stop_line") == "red" && num(row, "speed_mps") < 0.05);
  }
  EXPECT_TRUE(waited_at_red);
}

TEST(ScenarioRun, SameSeedSameRun) {
  const RunResult a = run_scenario("suburban_main", "--duration 6", "same_seed_a");
  const RunResult b =
      run_scenario("suburban_main", "--duration 6 --planner.threads 2", "same_seed_b");
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    EXPECT_EQ(a.rows[i].at("x_m"), b.rows[i].at("x_m")) << "row " << i;
    EXPECT_EQ(a.rows[i].at("y_m"), b.rows[i].at("y_m")) << "row " << i;
    EXPECT_EQ(a.rows[i].at("total_cost"), b.rows[i].at("total_cost")) << "row " << i;
  }
}

// The baseline: SUMO's own driver model (the ego's vType: Krauss, no lane-change control taken)
// drives the ego on the same traffic; the same world builder, monitor and recorder observe it.
TEST(ScenarioRun, SumoBaselineDrivesSuburbanMainToTheGoal) {
  const RunResult r = run_scenario("suburban_main", "--driver sumo", "baseline_suburban");
  ASSERT_FALSE(r.summary.is_null()) << text_of(r.out_dir.string() + ".err");
  EXPECT_EQ(r.exit_code, 0) << r.summary.dump(2) << text_of(r.out_dir.string() + ".err");
  EXPECT_EQ(r.summary.at("driver"), "sumo");
  EXPECT_EQ(r.summary.at("outcome"), "completed");
  EXPECT_TRUE(r.summary.at("goal_reached").get<bool>());
  EXPECT_EQ(r.summary.at("collisions").get<int>(), 0);
  EXPECT_EQ(r.summary.at("off_network_cycles").get<int>(), 0);
  EXPECT_GT(r.summary.at("distance_m").get<double>(), 350.0);
  const double travel = r.summary.at("travel_time_s").get<double>();
  EXPECT_GT(travel, 20.0) << "about 570 m at up to 13.9 m/s";
  EXPECT_LE(travel, r.summary.at("sim_time_s").get<double>());
  EXPECT_GT(r.summary.at("mean_speed_mps").get<double>(), 5.0);
  EXPECT_GT(r.summary.at("min_clearance_m").get<double>(), 0.0);
  EXPECT_EQ(r.summary.at("plan_ms").at("count").get<int>(), 0) << "no planning";
  EXPECT_EQ(r.summary.at("fallback_cycles").get<int>(), 0);
  expect_timing_split(r.summary);
  EXPECT_EQ(r.summary.at("timing_s").at("plan").get<double>(), 0.0);
  ASSERT_EQ(r.summary.at("cycles").get<int>(), static_cast<int>(r.rows.size()));
  ASSERT_GT(r.rows.size(), 400u);
  double max_speed = 0.0;
  double prev_x = -1e9;
  int backwards = 0;
  for (const auto& row : r.rows) {
    EXPECT_EQ(row.at("total_cost"), "") << "plan columns empty";
    EXPECT_EQ(row.at("plan_ms"), "");
    EXPECT_EQ(row.at("fallback"), "");
    EXPECT_EQ(row.at("stop_line"), "");
    max_speed = std::max(max_speed, num(row, "speed_mps"));
    backwards += num(row, "x_m") < prev_x - 1e-9 ? 1 : 0;
    prev_x = num(row, "x_m");
    EXPECT_LT(std::abs(num(row, "accel_mps2")), 9.0) << "within the vType's emergency decel";
  }
  EXPECT_LE(max_speed, 13.9 + 1e-6) << "vType maxSpeed 13.9, speedFactor 1";
  EXPECT_GT(max_speed, 10.0);
  EXPECT_EQ(backwards, 0) << "west to east along the main street";
}

// Scenario II with SUMO's driver: it stops at the stop sign, turns, and overtakes the parked car
// through the opposite lane (SUMO's own opposite-direction overtaking; without the sublane model
// the lane change is a jump) — inside the driving area, which the world builder opens there.
TEST(ScenarioRun, SumoBaselineStopsTurnsAndOvertakesInSideStreet) {
  const RunResult r = run_scenario("side_street_junction", "--driver sumo", "baseline_side");
  ASSERT_EQ(r.exit_code, 0) << r.summary.dump(2) << text_of(r.out_dir.string() + ".err");
  EXPECT_EQ(r.summary.at("outcome"), "completed") << "no collision, no exit from the area";
  EXPECT_TRUE(r.summary.at("goal_reached").get<bool>());
  EXPECT_EQ(r.summary.at("collisions").get<int>(), 0);
  EXPECT_LE(r.summary.at("max_abs_accel_mps2").get<double>(), 4.5 + 1e-6) << "vType decel 4.5";
  double stopped_s = 0.0;
  bool moved_after_stop = false;
  bool in_opposite_lane = false;
  for (const auto& row : r.rows) {
    const double v = num(row, "speed_mps");
    if (v < 0.01 && num(row, "y_m") < -5.0) stopped_s += 0.05;  // on side_in, before the junction
    moved_after_stop = moved_after_stop || (stopped_s > 1.0 && v > 5.0);
    // eb_e1 runs east at y = −1.75; the westbound lane wb_e1 at y = +1.75. Parked car at x ≈ 30.
    const double x = num(row, "x_m");
    in_opposite_lane = in_opposite_lane || (x > 20.0 && x < 45.0 && num(row, "y_m") > 1.0);
  }
  EXPECT_GT(stopped_s, 1.0) << "a full stop at the stop sign";
  EXPECT_TRUE(moved_after_stop);
  EXPECT_TRUE(in_opposite_lane) << "past the parked car through the opposite lane";
}

TEST(ScenarioRun, SumoBaselineSameSeedSameRun) {
  const RunResult a = run_scenario("suburban_main", "--driver sumo --duration 12", "baseline_a");
  const RunResult b = run_scenario("suburban_main", "--driver sumo --duration 12", "baseline_b");
  ASSERT_GT(a.rows.size(), 200u);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (std::size_t i = 0; i < a.rows.size(); ++i) EXPECT_EQ(a.rows[i], b.rows[i]) << "row " << i;
  for (const char* k : {"distance_m", "mean_speed_mps", "min_clearance_m", "max_abs_accel_mps2",
                        "rms_jerk_mps3", "cycles", "collisions"}) {
    EXPECT_EQ(a.summary.at(k), b.summary.at(k)) << k;
  }
}

TEST(ScenarioRun, DriverAndSnapshotOptionsAreChecked) {
  RunResult r = run_scenario("suburban_main", "--driver robot --duration 1", "bad_driver");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(text_of(r.out_dir.string() + ".err"),
            "swarmdrive: error: --driver: expected swarmdrive or sumo, got 'robot'\n");
  EXPECT_FALSE(fs::exists(r.out_dir)) << "no run folder for bad input";
  r = run_scenario("suburban_main", "--driver sumo --snapshot-every 5 --duration 1", "bad_snap");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(
      text_of(r.out_dir.string() + ".err").find("--snapshot-every: needs --driver swarmdrive"),
      std::string::npos);
}

// --plots runs /usr/bin/python3 <scripts>/plot_run.py OUT_DIR; SWARMDRIVE_SCRIPTS_DIR points it
// at stand-in scripts here (the real one is tested with the scripts).
TEST(ScenarioRun, PlotsRunTheScriptAndAFailureIsOnlyAWarning) {
  const fs::path scripts = fs::temp_directory_path() / "swarmdrive_it_plot_scripts";
  fs::remove_all(scripts);
  fs::create_directories(scripts / "ok");
  fs::create_directories(scripts / "bad");
  std::ofstream(scripts / "ok" / "plot_run.py")
      << "import os, sys\nd = os.path.join(sys.argv[1], 'plots')\nos.makedirs(d, exist_ok=True)\n"
         "assert os.path.exists(os.path.join(sys.argv[1], 'summary.json'))\n"
         "open(os.path.join(d, 'speed.png'), 'wb').write(b'png')\n";
  std::ofstream(scripts / "bad" / "plot_run.py") << "import sys\nsys.exit(4)\n";

  RunResult ok = run_scenario("suburban_main", "--duration 1 --plots", "plots_ok",
                              "SWARMDRIVE_SCRIPTS_DIR=" + (scripts / "ok").string());
  // 1 s ends before the goal: exit 5 (goal_not_reached), whatever the plots do.
  EXPECT_EQ(ok.exit_code, 5) << text_of(ok.out_dir.string() + ".err");
  EXPECT_TRUE(fs::exists(ok.out_dir / "plots" / "speed.png"));
  EXPECT_EQ(text_of(ok.out_dir.string() + ".err"), "");

  RunResult bad = run_scenario("suburban_main", "--duration 1 --plots", "plots_bad",
                               "SWARMDRIVE_SCRIPTS_DIR=" + (scripts / "bad").string());
  EXPECT_EQ(bad.exit_code, 5) << "a plotting failure does not change the exit code";
  const std::string err = text_of(bad.out_dir.string() + ".err");
  EXPECT_NE(err.find("swarmdrive: warning: --plots: /usr/bin/python3 "), std::string::npos) << err;
  EXPECT_NE(err.find("exited with 4"), std::string::npos) << err;

  RunResult none = run_scenario("suburban_main", "--duration 1 --plots", "plots_none",
                                "SWARMDRIVE_SCRIPTS_DIR=" + (scripts / "nowhere").string());
  EXPECT_EQ(none.exit_code, 5);
  EXPECT_NE(text_of(none.out_dir.string() + ".err").find("plot_run.py not found"),
            std::string::npos);
  fs::remove_all(scripts);
}

TEST(ScenarioRun, TimeBudgetCutsPlanningShortAndIsCounted) {
  // 0.01 ms: every cycle runs out of budget; the anytime plan still drives without collision.
  const RunResult r =
      run_scenario("suburban_main", "--duration 4 --planner.time_budget_ms 0.01", "budget");
  ASSERT_EQ(r.exit_code, 5) << r.summary.dump(2);  // goal_not_reached: 4 s are too short
  EXPECT_EQ(r.summary.at("collisions").get<int>(), 0);
  const int cycles = r.summary.at("cycles").get<int>();
  EXPECT_GT(cycles, 40);
  EXPECT_EQ(r.summary.at("budget_exceeded_cycles").get<int>(), cycles);
  int max_iterations = 0;
  for (const auto& row : r.rows)
    max_iterations = std::max(max_iterations, std::stoi(row.at("iterations")));
  EXPECT_LE(max_iterations, 1) << "cut short after the first PSO iteration";
}

TEST(ScenarioRun, EgoThatSumoArrivesAtItsArrivalPosCompletesTheRun) {
  // SUMO's own driver (baseline) ends the ego's trip at arrivalPos 300 m, 100 m after departure:
  // an arrival (goal reached, exit 0), and every cycle up to then is in cycles.csv.
  const fs::path dir = fs::temp_directory_path() / "swarmdrive_it_sumo_arrival";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "r.rou.xml")
      << "<routes><vType id=\"t\" sigma=\"0\" speedFactor=\"1\"/><route id=\"r\" edges=\"east\"/>"
         "<vehicle id=\"ego\" type=\"t\" route=\"r\" depart=\"0\" departPos=\"200\" "
         "departSpeed=\"10\" arrivalPos=\"300\"/></routes>\n";
  std::ofstream(dir / "s.sumocfg")
      << "<configuration><input><net-file value=\"" << SWARMDRIVE_SOURCE_DIR
      << "/sumo_nets/straight_test/straight_test.net.xml\"/>"
         "<route-files value=\"r.rou.xml\"/></input></configuration>\n";
  const fs::path out = dir / "out";
  const std::string cmd = std::string("SUMO_HOME=/usr/share/sumo ") + SWARMDRIVE_BINARY +
                          " run --sumocfg " + (dir / "s.sumocfg").string() +
                          " --ego ego --driver sumo --duration 30 --out " + out.string() +
                          " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  std::ifstream js(out / "summary.json");
  ASSERT_TRUE(js);
  const nlohmann::json s = nlohmann::json::parse(js);
  EXPECT_EQ(s.at("outcome"), "completed");
  EXPECT_TRUE(s.at("goal_reached").get<bool>());
  // 100 m from 10 m/s up to the lane's 13.89 m/s, less the 3 m arrival tolerance.
  EXPECT_GT(s.at("travel_time_s").get<double>(), 6.0);
  EXPECT_LT(s.at("travel_time_s").get<double>(), 10.0);
  EXPECT_DOUBLE_EQ(s.at("destination").at("arrival_pos_m").get<double>(), 300.0);
  EXPECT_LT(s.at("sim_time_s").get<double>(), 15.0);
  std::ifstream csv(out / "cycles.csv");
  const auto lines = std::count(std::istreambuf_iterator<char>(csv), {}, '\n');
  const int rows = static_cast<int>(lines) - 1;  // less the header
  EXPECT_EQ(rows, s.at("cycles").get<int>());
  EXPECT_GT(rows, 100);
}

TEST(ScenarioRun, PlainSumocfgWithPlannerDefaults) {
  const fs::path out = fs::temp_directory_path() / "swarmdrive_it_sumocfg";
  fs::remove_all(out);
  const std::string cmd = std::string("SUMO_HOME=/usr/share/sumo ") + SWARMDRIVE_BINARY +
                          " run --sumocfg " + SWARMDRIVE_SOURCE_DIR +
                          "/scenarios/urban_grid.sumocfg --ego ego --duration 15 --out " +
                          out.string() + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 5) << "15 s end before the route's end";
  std::ifstream js(out / "summary.json");
  ASSERT_TRUE(js);
  const nlohmann::json s = nlohmann::json::parse(js);
  EXPECT_EQ(s.at("outcome"), "goal_not_reached");
  EXPECT_GT(s.at("distance_m").get<double>(), 50.0);
}

}  // namespace
