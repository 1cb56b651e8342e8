// Runs `swarmdrive run` on every shipped scenario, headless, to the goal, and checks what the run
// folder says happened: no collision by the independent safety monitor, the goal reached with
// progress, and each scenario's point (I: parked cars passed with clearance; II: full stop at the
// stop sign, then the turn and the blocked lane passed; III: motorway speed; IV: red lights).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct RunResult {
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

RunResult run_scenario(const std::string& name, const std::string& extra = "") {
  const fs::path out = fs::temp_directory_path() / ("swarmdrive_it_" + name);
  fs::remove_all(out);
  const std::string cmd = std::string("SUMO_HOME=/usr/share/sumo ") + SWARMDRIVE_BINARY + " run " +
                          SWARMDRIVE_SOURCE_DIR + "/scenarios/" + name + ".ini --out " +
                          out.string() + " " + extra + " > " + (out.string() + ".log") + " 2>&1";
  RunResult r;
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
  const RunResult a = run_scenario("suburban_main", "--duration 6");
  const RunResult b = run_scenario("suburban_main", "--duration 6 --planner.threads 2");
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    EXPECT_EQ(a.rows[i].at("x_m"), b.rows[i].at("x_m")) << "row " << i;
    EXPECT_EQ(a.rows[i].at("y_m"), b.rows[i].at("y_m")) << "row " << i;
    EXPECT_EQ(a.rows[i].at("total_cost"), b.rows[i].at("total_cost")) << "row " << i;
  }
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
  EXPECT_EQ(WEXITSTATUS(status), 0);
  std::ifstream js(out / "summary.json");
  ASSERT_TRUE(js);
  const nlohmann::json s = nlohmann::json::parse(js);
  EXPECT_EQ(s.at("outcome"), "completed");
  EXPECT_GT(s.at("distance_m").get<double>(), 50.0);
}

}  // namespace
