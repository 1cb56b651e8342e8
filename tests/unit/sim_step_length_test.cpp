// Step lengths with real SUMO (issue 12, docs/outputs.md "cycles.csv"): a .sumocfg whose own
// step-length divides the planning period (50 ms) keeps it; the planner plans once per period and
// the ego follows the plan at every SUMO step in between. One cycles.csv row per SUMO step, the
// plan columns filled on the rows where a plan was made.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "swarmdrive/common/text.hpp"
#include "test_support.hpp"

namespace {

using nlohmann::json;
namespace fs = std::filesystem;
using swarmdrive::test::quote;
using swarmdrive::test::slurp;
using Scratch = swarmdrive::test::ScratchDir;
using Result = swarmdrive::test::CommandResult;

/// The ego on the straight net's 400 m eastbound edge, from 250 m at 13.9 m/s to the edge's end.
const char* const kRoutes =
    "<routes>\n"
    "  <vType id=\"ego_type\" vClass=\"passenger\" length=\"4.50\" width=\"1.80\" minGap=\"2.00\" "
    "accel=\"2.6\" decel=\"4.5\" sigma=\"0\" maxSpeed=\"13.9\"/>\n"
    "  <route id=\"r\" edges=\"east\"/>\n"
    "  <vehicle id=\"ego\" type=\"ego_type\" route=\"r\" depart=\"0.00\" departLane=\"1\" "
    "departPos=\"250\" departSpeed=\"max\"/>\n"
    "</routes>\n";

/// One cycles.csv row: its time and whether a plan was made at it.
struct Row {
  double time_s = 0.0;
  bool planned = false;
};

/// A .sumocfg run at SUMO step `step` (s) with `driver`.
struct StepRun {
  Scratch dir;
  Result result;
  json summary;
  std::vector<Row> rows;

  explicit StepRun(const std::string& step, const std::string& driver = "swarmdrive") {
    dir.write("ego.rou.xml", kRoutes);
    const std::string cfg =
        dir.write("run.sumocfg", "<configuration>\n  <input>\n    <net-file value=\"" +
                                     std::string(SWARMDRIVE_SOURCE_DIR) +
                                     "/sumo_nets/straight_test/straight_test.net.xml\"/>\n"
                                     "    <route-files value=\"ego.rou.xml\"/>\n  </input>\n"
                                     "  <time>\n    <begin value=\"0\"/>\n    <end value=\"40\"/>\n"
                                     "    <step-length value=\"" +
                                     step + "\"/>\n  </time>\n</configuration>\n");
    const std::string out = dir.path("out");
    result = swarmdrive::test::run_swarmdrive(
        "run " + quote(cfg) + " --ego ego --seed 1 --driver " + driver + " --out " + quote(out));
    const fs::path file = fs::path(out) / "summary.json";
    summary = fs::exists(file) ? json::parse(slurp(file)) : json::object();
    EXPECT_TRUE(fs::exists(file)) << "no summary.json: " << result.err;
    read_rows(slurp(fs::path(out) / "cycles.csv"));
  }

  void read_rows(const std::string& csv) {
    std::istringstream in(csv);
    std::string line;
    std::getline(in, line);
    std::vector<std::string> header = split(line);
    std::size_t plan_ms = header.size();
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == "plan_ms") plan_ms = i;
    }
    ASSERT_LT(plan_ms, header.size()) << "no plan_ms column: " << line;
    while (std::getline(in, line)) {
      const std::vector<std::string> cells = split(line);
      ASSERT_GT(cells.size(), plan_ms) << line;
      rows.push_back({std::stod(cells[0]), !cells[plan_ms].empty()});
    }
  }

  static std::vector<std::string> split(const std::string& line) {
    return swarmdrive::text::parse_csv_record(line);
  }

  int plans() const { return summary.at("plan_ms").at("count").get<int>(); }
  int cycles() const { return summary.at("cycles").get<int>(); }
};

/// The ego reaches the edge's end (about 150 m on) either way.
void expect_arrived(const StepRun& r) {
  ASSERT_EQ(r.result.code, 0) << r.result.out << r.result.err;
  EXPECT_EQ(r.summary.at("outcome"), "completed") << r.summary.dump(2);
  EXPECT_TRUE(r.summary.at("goal_reached").get<bool>());
  EXPECT_GT(r.summary.at("distance_m").get<double>(), 130.0);
  EXPECT_EQ(r.summary.at("collisions").get<int>(), 0);
  EXPECT_EQ(static_cast<int>(r.rows.size()), r.cycles()) << "one cycles.csv row per SUMO step";
}

TEST(SimStepLength, SumoStepsFiveTimesPerPlanAtStepLengthOneHundredth) {
  const StepRun fine("0.01");
  const StepRun control("0.05");
  expect_arrived(fine);
  expect_arrived(control);
  EXPECT_TRUE(fine.summary.at("notices").empty()) << "0.01 s divides 50 ms: kept";

  // 0.05: one SUMO step per plan; 0.01: five.
  EXPECT_EQ(control.plans(), control.cycles());
  EXPECT_EQ(fine.plans(), (fine.cycles() + 4) / 5);
  EXPECT_GT(fine.cycles(), 4 * control.cycles());

  // SUMO stepped at 0.01 s; the plans came every 50 ms, first at the first step after takeover.
  ASSERT_GE(fine.rows.size(), 10U);
  EXPECT_NEAR(fine.rows[1].time_s - fine.rows[0].time_s, 0.01, 1e-9);
  int planned = 0;
  for (std::size_t i = 0; i < fine.rows.size(); ++i) {
    EXPECT_EQ(fine.rows[i].planned, i % 5 == 0) << "row " << i << " t = " << fine.rows[i].time_s;
    planned += fine.rows[i].planned ? 1 : 0;
  }
  EXPECT_EQ(planned, fine.plans());

  // The same trip: the travel time within a planning period or two of the 0.05 s run's.
  EXPECT_NEAR(fine.summary.at("travel_time_s").get<double>(),
              control.summary.at("travel_time_s").get<double>(), 0.2);
  EXPECT_NEAR(fine.summary.at("distance_m").get<double>(),
              control.summary.at("distance_m").get<double>(), 3.0);
}

TEST(SimStepLength, SumosDriverStepsAtTheConfigurationsStep) {
  const StepRun r("0.01", "sumo");
  expect_arrived(r);
  EXPECT_EQ(r.plans(), 0) << "SUMO's driver makes no plan";
  ASSERT_GE(r.rows.size(), 2U);
  EXPECT_NEAR(r.rows[1].time_s - r.rows[0].time_s, 0.01, 1e-9);
}

}  // namespace
