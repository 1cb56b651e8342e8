// How `swarmdrive run` ends, with real SUMO on the straight test net (docs/outputs.md "outcome",
// docs/cli.md "Exit codes"): completed at the route's end (exit 0), stuck behind a blocker
// (exit 4), goal_not_reached when the run ends first (exit 5), SUMO's driver arriving itself.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "test_support.hpp"

namespace {

using nlohmann::json;
namespace fs = std::filesystem;
using swarmdrive::test::quote;
using swarmdrive::test::slurp;
using Scratch = swarmdrive::test::ScratchDir;
using Result = swarmdrive::test::CommandResult;

/// The ego on the straight net's 400 m eastbound edge (lane 1, from `depart_pos` m at 13.9 m/s,
/// `arrival` its extra attributes), and `others` (more <vehicle>s).
std::string routes(const std::string& depart_pos, const std::string& arrival = "",
                   const std::string& others = "") {
  return "<routes>\n"
         "  <vType id=\"ego_type\" vClass=\"passenger\" length=\"4.50\" width=\"1.80\" "
         "minGap=\"2.00\" accel=\"2.6\" decel=\"4.5\" sigma=\"0\" maxSpeed=\"13.9\"/>\n"
         "  <vType id=\"car\" vClass=\"passenger\" length=\"4.50\" width=\"1.80\" sigma=\"0\"/>\n"
         "  <route id=\"r\" edges=\"east\"/>\n"
         "  <vehicle id=\"ego\" type=\"ego_type\" route=\"r\" depart=\"0.00\" departLane=\"1\" "
         "departPos=\"" +
         depart_pos + "\" departSpeed=\"max\" " + arrival + "/>\n" + others + "</routes>\n";
}

/// A car standing on lane `lane` of east with its front at `pos` m for the whole run.
std::string blocker(const std::string& id, int lane, double pos) {
  const std::string l = std::to_string(lane);
  const std::string p = std::to_string(pos);
  const std::string start = std::to_string(pos - 4.5);
  return "  <vehicle id=\"" + id + "\" type=\"car\" route=\"r\" depart=\"0.00\" departLane=\"" + l +
         "\" departPos=\"" + p + "\" departSpeed=\"0\">\n    <stop lane=\"east_" + l +
         "\" startPos=\"" + start + "\" endPos=\"" + p + "\" duration=\"100000\"/>\n  </vehicle>\n";
}

/// A scenario without ego.goal_edge: the destination is the end of the ego's route.
struct TripRun {
  Scratch dir;
  Result result;
  json summary;
  /// `sim_lines`: more [sim] keys ("stuck_after = 8\n").
  TripRun(const std::string& routes_xml, double duration_s, const std::string& options = "",
          const std::string& sim_lines = "") {
    dir.write("ego.rou.xml", routes_xml);
    dir.write("traffic.rou.xml", "<routes/>\n");
    const std::string ini = dir.write(
        "scenario.ini", "[sim]\nnet = " + std::string(SWARMDRIVE_SOURCE_DIR) +
                            "/sumo_nets/straight_test/straight_test.net.xml\nroutes = ego.rou.xml\n"
                            "step_length = 0.05\nduration = " +
                            std::to_string(duration_s) + "\nseed = 1\n" + sim_lines +
                            "\n[ego]\nid = ego\ndesired_speed = 13.9\n\n"
                            "[traffic]\ndensity = 0\nroutes = traffic.rou.xml\n\n"
                            "[planner]\nparticles = 20\niterations = 10\n");
    result = swarmdrive::test::run_swarmdrive("run " + quote(ini) + " --out " + quote(out()) + " " +
                                              options);
    const fs::path file = fs::path(out()) / "summary.json";
    summary = fs::exists(file) ? json::parse(slurp(file)) : json::object();
    // Exit 2 (bad input) ends before any run.
    if (result.code != 2) {
      EXPECT_TRUE(fs::exists(file)) << "no summary.json: " << result.err;
    }
  }
  std::string out() const { return dir.path("out"); }
  std::string file(const std::string& name) const { return slurp(fs::path(out()) / name); }
};

/// The ego's rear-axle x (m) in the last row of cycles.csv.
double last_x(const TripRun& r) {
  std::istringstream in(r.file("cycles.csv"));
  std::string line, last;
  while (std::getline(in, line)) last = line;
  const auto a = last.find(',');
  return std::stod(last.substr(a + 1, last.find(',', a + 1) - a - 1));
}

TEST(CliRunOutcome, EgoThatReachesItsRouteEndCompletesAndLeaves) {
  const TripRun r(routes("330"), 40.0);
  ASSERT_EQ(r.result.code, 0) << r.result.out << r.result.err;
  const json& s = r.summary;
  EXPECT_EQ(s.at("outcome"), "completed");
  EXPECT_TRUE(s.at("goal_reached").get<bool>());
  ASSERT_TRUE(s.at("travel_time_s").is_number());
  // 70 m to the route's end at <= 13.9 m/s, less the arrival tolerance (3 m): the ego now drives
  // through its destination at speed (the lead-out) instead of braking before it.
  EXPECT_GT(s.at("travel_time_s").get<double>(), (70.0 - 3.0) / 13.9);
  EXPECT_LT(s.at("sim_time_s").get<double>(), 30.0) << "the run ends when the ego arrives";
  EXPECT_EQ(s.at("destination").at("rule"), "route_end");
  EXPECT_EQ(s.at("destination").at("edge"), "east");
  EXPECT_DOUBLE_EQ(s.at("destination").at("arrival_pos_m").get<double>(), 400.0);
  EXPECT_TRUE(s.at("stuck").is_null());
  // Its front bumper (3.51 m ahead of the rear axle) within the tolerance of the edge's end.
  EXPECT_GE(last_x(r) + 3.51, 400.0 - s.at("destination").at("tolerance_m").get<double>());
  // It left the simulation as an arrival: SUMO wrote its tripinfo.
  EXPECT_NE(r.file("tripinfo.xml").find("<tripinfo id=\"ego\""), std::string::npos);
}

TEST(CliRunOutcome, UntilEndKeepsTheTrafficRunningAfterTheArrival) {
  const TripRun first(routes("330"), 40.0);
  const TripRun r(routes("330"), 40.0, "--until-end");
  ASSERT_EQ(r.result.code, 0) << r.result.err;
  EXPECT_EQ(r.summary.at("outcome"), "completed");
  EXPECT_NEAR(r.summary.at("sim_time_s").get<double>(), 40.0, 1e-6);
  EXPECT_EQ(r.summary.at("travel_time_s"), first.summary.at("travel_time_s"));
  EXPECT_EQ(r.summary.at("cycles"), first.summary.at("cycles")) << "no cycles without the ego";
}

TEST(CliRunOutcome, BlockedEgoIsStuckWithWhereSinceWhenAndWhy) {
  // The same trip as the completed one, but two cars stand across both lanes at 360 m.
  const TripRun r(routes("300", "", blocker("block0", 0, 360.0) + blocker("block1", 1, 360.0)),
                  60.0, "--stuck-after 8");
  ASSERT_EQ(r.result.code, 4) << r.result.out << r.result.err;
  const json& s = r.summary;
  EXPECT_EQ(s.at("outcome"), "stuck");
  EXPECT_FALSE(s.at("goal_reached").get<bool>());
  EXPECT_TRUE(s.at("travel_time_s").is_null());
  EXPECT_EQ(s.at("collisions").get<int>(), 0);
  const json& st = s.at("stuck");
  ASSERT_TRUE(st.is_object()) << s.dump(2);
  EXPECT_EQ(st.at("cause"), "blocked_by_vehicle") << st.dump();
  EXPECT_TRUE(st.at("vehicle") == "block0" || st.at("vehicle") == "block1") << st.dump();
  EXPECT_EQ(st.at("edge"), "east");
  EXPECT_NEAR(st.at("time_s").get<double>() - st.at("since_s").get<double>(), 8.0, 1e-6);
  EXPECT_LT(st.at("x_m").get<double>(), 360.0 - 4.5);
  EXPECT_GT(st.at("x_m").get<double>(), 300.0);
  EXPECT_LT(s.at("sim_time_s").get<double>(), 60.0) << "ended when stuck, not at the end";
  EXPECT_NE(s.at("message").get<std::string>().find("blocked_by_vehicle"), std::string::npos);
  EXPECT_NE(r.result.out.find("no progress for 8 s"), std::string::npos) << r.result.out;
}

TEST(CliRunOutcome, EndingRulesComeFromTheScenarioFileAndTheFlagsOverrideThem) {
  const std::string blocked =
      routes("300", "", blocker("block0", 0, 360.0) + blocker("block1", 1, 360.0));
  const TripRun file(blocked, 60.0, "", "stuck_after = 6\n");
  ASSERT_EQ(file.result.code, 4) << file.result.out << file.result.err;
  const json& st = file.summary.at("stuck");
  EXPECT_NEAR(st.at("time_s").get<double>() - st.at("since_s").get<double>(), 6.0, 1e-6);
  EXPECT_NE(file.result.out.find("no progress for 6 s"), std::string::npos) << file.result.out;

  const TripRun flag(blocked, 60.0, "--stuck-after 4", "stuck_after = 6\n");
  ASSERT_EQ(flag.result.code, 4) << flag.result.err;
  const json& sf = flag.summary.at("stuck");
  EXPECT_NEAR(sf.at("time_s").get<double>() - sf.at("since_s").get<double>(), 4.0, 1e-6);

  const TripRun until(routes("330"), 40.0, "", "until_end = true\n");
  ASSERT_EQ(until.result.code, 0) << until.result.err;
  EXPECT_NEAR(until.summary.at("sim_time_s").get<double>(), 40.0, 1e-6);

  const TripRun tolerance(routes("330"), 40.0, "", "arrival_tolerance = 7.5\n");
  ASSERT_EQ(tolerance.result.code, 0) << tolerance.result.err;
  EXPECT_DOUBLE_EQ(tolerance.summary.at("destination").at("tolerance_m").get<double>(), 7.5);
  const TripRun tolerance_flag(routes("330"), 40.0, "--arrival-tolerance 2",
                               "arrival_tolerance = 7.5\n");
  EXPECT_DOUBLE_EQ(tolerance_flag.summary.at("destination").at("tolerance_m").get<double>(), 2.0);

  const TripRun bad(routes("330"), 40.0, "", "stuck_progress = -1\n");
  EXPECT_EQ(bad.result.code, 2);
  EXPECT_NE(bad.result.err.find("scenario.ini: sim.stuck_progress: expected a number >= 0 m, got "
                                "'-1'"),
            std::string::npos)
      << bad.result.err;
}

TEST(CliRunOutcome, EgoArrivesAtItsArrivalSpeed) {
  // 200 m to the route's end at 13.9 m/s; arrivalSpeed 5 m/s: the speed ramps down to it (at a
  // quarter of the max deceleration) so that the ego enters the arrival window at 5 m/s
  // (measured 4.96 m/s).
  const TripRun slow(routes("200", "arrivalSpeed=\"5\""), 40.0);
  ASSERT_EQ(slow.result.code, 0) << slow.result.out << slow.result.err;
  EXPECT_DOUBLE_EQ(slow.summary.at("destination").at("arrival_speed_mps").get<double>(), 5.0);
  const double v = slow.summary.at("arrival_speed_mps").get<double>();
  EXPECT_NEAR(v, 5.0, 0.5) << "the ego's speed when it arrived";

  // Without arrivalSpeed nothing changes: it drives through at the desired speed.
  const TripRun free(routes("200"), 40.0);
  ASSERT_EQ(free.result.code, 0) << free.result.err;
  EXPECT_TRUE(free.summary.at("destination").at("arrival_speed_mps").is_null());
  EXPECT_GT(free.summary.at("arrival_speed_mps").get<double>(), 13.0);
  EXPECT_LT(free.summary.at("travel_time_s").get<double>(),
            slow.summary.at("travel_time_s").get<double>());

  // arrivalSpeed 0: crawls into the window (WorldOptions::arrival_creep_mps 1 m/s; measured
  // 0.82 m/s), does not stop short of it.
  const TripRun stop(routes("200", "arrivalSpeed=\"0\""), 60.0);
  ASSERT_EQ(stop.result.code, 0) << stop.result.out << stop.result.err;
  EXPECT_LT(stop.summary.at("arrival_speed_mps").get<double>(), 1.5);
  EXPECT_LT(slow.summary.at("travel_time_s").get<double>(),
            stop.summary.at("travel_time_s").get<double>());
  std::cout << "arrival speeds (m/s): arrivalSpeed 5: " << v
            << ", none: " << free.summary.at("arrival_speed_mps")
            << ", arrivalSpeed 0: " << stop.summary.at("arrival_speed_mps") << '\n';
}

TEST(CliRunOutcome, RunThatEndsFirstIsGoalNotReached) {
  const TripRun r(routes("10"), 3.0);
  ASSERT_EQ(r.result.code, 5) << r.result.err;
  EXPECT_EQ(r.summary.at("outcome"), "goal_not_reached");
  EXPECT_FALSE(r.summary.at("goal_reached").get<bool>());
  EXPECT_TRUE(r.summary.at("travel_time_s").is_null());
  EXPECT_GT(r.summary.at("distance_m").get<double>(), 20.0) << "it drove, just not far enough";
  EXPECT_NE(r.summary.at("message").get<std::string>().find("before the ego reached its "
                                                            "destination (edge 'east'"),
            std::string::npos)
      << r.summary.at("message");
}

TEST(CliRunOutcome, SumosDriverArrivingItselfIsCompleted) {
  const TripRun r(routes("330"), 40.0, "--driver sumo");
  ASSERT_EQ(r.result.code, 0) << r.result.err;
  EXPECT_EQ(r.summary.at("outcome"), "completed");
  EXPECT_TRUE(r.summary.at("goal_reached").get<bool>());
  // SUMO's driver does not brake for the route's end: 70 m at 13.9 m/s, less the tolerance.
  EXPECT_NEAR(r.summary.at("travel_time_s").get<double>(), (70.0 - 3.0) / 13.9, 0.2);
  EXPECT_NE(r.file("tripinfo.xml").find("<tripinfo id=\"ego\""), std::string::npos);
}

TEST(CliRunOutcome, ArrivalPosOfTheTripIsTheDestination) {
  // arrivalPos -100: 100 m before the edge's end, as SUMO reads it.
  const TripRun r(routes("150", "arrivalPos=\"-100\""), 40.0);
  ASSERT_EQ(r.result.code, 0) << r.result.err;
  EXPECT_EQ(r.summary.at("outcome"), "completed");
  EXPECT_DOUBLE_EQ(r.summary.at("destination").at("arrival_pos_m").get<double>(), 300.0);
  const double front = last_x(r) + 3.51;
  EXPECT_GE(front, 300.0 - 3.0);
  EXPECT_LT(front, 305.0) << "arrived at arrivalPos, not at the edge's end";
}

}  // namespace
