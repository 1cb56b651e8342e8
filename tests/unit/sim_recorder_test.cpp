// sim::Recorder (cycles.csv, summary.json) and sim::percentile.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/common/text.hpp"
#include "swarmdrive/planner/cost_terms.hpp"
#include "swarmdrive/sim/recorder.hpp"
#include "test_support.hpp"

namespace {

using swarmdrive::InputError;
using swarmdrive::sim::cycle_columns;
using swarmdrive::sim::CycleRecord;
using swarmdrive::sim::Outcome;
using swarmdrive::sim::percentile;
using swarmdrive::sim::Recorder;
using swarmdrive::sim::Summary;
namespace fs = std::filesystem;
namespace planner = swarmdrive::planner;

using TempDir = swarmdrive::test::ScratchDir;

/// The records of a CSV file (common/text.hpp's reader, RFC 4180 quotes).
std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  return swarmdrive::text::parse_csv(swarmdrive::test::slurp(path));
}

/// The whole field as a double (fails the test if it is not one).
double number(const std::string& field) {
  char* end = nullptr;
  const double v = std::strtod(field.c_str(), &end);
  EXPECT_TRUE(!field.empty() && end == field.c_str() + field.size()) << "'" << field << "'";
  return v;
}

planner::Plan sample_plan() {
  planner::Plan p;
  p.status = planner::PlanStatus::kOptimised;
  for (std::size_t k = 0; k < planner::kNumCostTerms; ++k) {
    p.costs[k] = 0.1 * static_cast<double>(k + 1);
    p.weighted_costs[k] = 0.3 * static_cast<double>(k + 1) + 1e-7;
  }
  p.total_cost = 13.7;
  p.valid_initial = 42;
  p.valid_final = 58;
  p.valid_personal_best = 60;
  p.iterations = 17;
  p.stop_reason = planner::StopReason::kStagnation;
  p.wall_ms = 9.8125;
  return p;
}

CycleRecord sample_row(double t, const planner::Plan* plan) {
  CycleRecord r;
  r.time_s = t;
  r.x = 123.456789012345;
  r.y = -4.6;
  r.yaw_rad = 0.1;
  r.speed_mps = 13.9;
  r.accel_mps2 = -0.25;
  r.jerk_mps3 = 1.0 / 3.0;
  r.yaw_rate_radps = -0.01;
  r.plan = plan;
  r.min_clearance_m = 1.05;
  r.obstacles = 7;
  return r;
}

TEST(Recorder, HeaderAndRowsReadBack) {
  TempDir dir;
  const std::string out = dir.path("run/nested");  // created by the recorder
  planner::Plan plan = sample_plan();
  planner::Plan fallback = sample_plan();
  fallback.status = planner::PlanStatus::kFallback;
  fallback.total_cost = std::numeric_limits<double>::infinity();
  {
    Recorder rec(out);
    EXPECT_EQ(rec.csv_path(), (fs::path(out) / "cycles.csv").string());
    rec.record(sample_row(0.05, &plan));
    CycleRecord red = sample_row(0.1, &fallback);
    red.stop_line = "red";
    rec.record(red);
    CycleRecord odd = sample_row(0.15, nullptr);  // no plan this cycle
    odd.stop_line = "yield, \"odd\"";
    rec.record(odd);
  }
  const auto rows = read_csv((fs::path(out) / "cycles.csv").string());
  ASSERT_EQ(rows.size(), 4u);
  const std::vector<std::string> header = cycle_columns();
  EXPECT_EQ(rows[0], header);
  ASSERT_EQ(header.size(), 8 + planner::kNumCostTerms + 11);
  EXPECT_EQ(header[0], "time_s");
  EXPECT_EQ(header[8], "cost_velocity");
  EXPECT_EQ(header[8 + planner::kNumCostTerms - 1], "cost_lateral_bias");
  EXPECT_EQ(header.back(), "obstacles");
  for (std::size_t r = 1; r < rows.size(); ++r) ASSERT_EQ(rows[r].size(), header.size()) << r;

  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const auto& a = rows[1];
  // Numbers round-trip exactly.
  EXPECT_EQ(number(a[col("time_s")]), 0.05);
  EXPECT_EQ(number(a[col("x_m")]), 123.456789012345);
  EXPECT_EQ(number(a[col("jerk_mps3")]), 1.0 / 3.0);
  for (std::size_t k = 0; k < planner::kNumCostTerms; ++k) {
    EXPECT_EQ(number(a[col(std::string("cost_") + planner::kCostTermNames[k])]),
              plan.weighted_costs[k]);  // weighted, not raw
  }
  EXPECT_EQ(number(a[col("total_cost")]), 13.7);
  EXPECT_EQ(a[col("valid_initial")], "42");
  EXPECT_EQ(a[col("valid_final")], "58");
  EXPECT_EQ(a[col("valid_personal_best")], "60");
  EXPECT_EQ(a[col("iterations")], "17");
  EXPECT_EQ(a[col("stop_reason")], "stagnation");
  EXPECT_EQ(number(a[col("plan_ms")]), 9.8125);
  EXPECT_EQ(number(a[col("min_clearance_m")]), 1.05);
  EXPECT_EQ(a[col("fallback")], "0");
  EXPECT_EQ(a[col("stop_line")], "");
  EXPECT_EQ(a[col("obstacles")], "7");
  for (const std::string& f : a) {
    if (&f != &a[col("stop_line")] && &f != &a[col("stop_reason")]) {
      number(f);  // every other field is a number
    }
  }

  const auto& b = rows[2];
  EXPECT_EQ(b[col("fallback")], "1");
  EXPECT_EQ(b[col("stop_line")], "red");
  EXPECT_TRUE(std::isinf(number(b[col("total_cost")])));

  const auto& c = rows[3];
  EXPECT_EQ(c[col("stop_line")], "yield, \"odd\"");
  for (const char* empty :
       {"cost_velocity", "cost_lateral_bias", "total_cost", "valid_initial", "valid_final",
        "valid_personal_best", "iterations", "stop_reason", "plan_ms", "fallback"}) {
    EXPECT_EQ(c[col(empty)], "") << empty;
  }
  EXPECT_EQ(number(c[col("min_clearance_m")]), 1.05);
  EXPECT_EQ(c[col("obstacles")], "7");
}

TEST(Recorder, RowsSurviveACrash) {
  TempDir dir;
  const planner::Plan plan = sample_plan();
  // A child process records and dies without any destructor or summary (abort).
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    Recorder rec(dir.path());
    for (int i = 0; i < 25; ++i) rec.record(sample_row(0.05 * (i + 1), &plan));
    std::abort();
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  const auto rows = read_csv(dir.path("cycles.csv"));
  ASSERT_EQ(rows.size(), 26u);
  for (std::size_t r = 1; r < rows.size(); ++r) {
    ASSERT_EQ(rows[r].size(), cycle_columns().size());
    EXPECT_EQ(number(rows[r][0]), 0.05 * static_cast<double>(r));
  }
  EXPECT_FALSE(fs::exists(dir.path("summary.json")));

  // Destroyed without a summary in this process too: the rows are there.
  {
    auto rec = std::make_unique<Recorder>(dir.path("b"));
    rec->record(sample_row(1.0, nullptr));
    EXPECT_EQ(read_csv(dir.path("b/cycles.csv")).size(), 2u);  // flushed before destruction
  }
  EXPECT_EQ(read_csv(dir.path("b/cycles.csv")).size(), 2u);
}

TEST(Recorder, Summary) {
  TempDir dir;
  Recorder rec(dir.path());
  Summary s;
  s.scenario = "suburban_main";
  s.seed = 3;
  s.outcome = Outcome::kCompleted;
  s.goal_reached = true;
  s.sim_time_s = 42.5;
  s.distance_m = 580.25;
  s.mean_speed_mps = 13.65;
  s.collisions = 0;
  s.min_clearance_m = 0.95;
  s.max_abs_accel_mps2 = 1.9;
  s.rms_jerk_mps3 = 0.4;
  s.plan_ms = {4.0, 1.0, 3.0, 2.0};
  s.cycles = 850;
  s.fallback_cycles = 2;
  s.budget_exceeded_cycles = 5;
  s.events.push_back({12.5, Outcome::kCollision, "car_7", 0.1, 13.0, 0.25});
  s.wall_s = 17.0;
  s.swarmdrive_version = "0.1.0";
  s.sumo_version = "1.15.0";
  rec.write_summary(s);
  EXPECT_FALSE(fs::exists(dir.path("summary.json.tmp")));
  std::ifstream in(dir.path("summary.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("scenario"), "suburban_main");
  EXPECT_EQ(j.at("seed"), 3);
  EXPECT_EQ(j.at("outcome"), "completed");
  EXPECT_EQ(j.at("goal_reached"), true);
  EXPECT_EQ(j.at("sim_time_s"), 42.5);
  EXPECT_EQ(j.at("distance_m"), 580.25);
  EXPECT_EQ(j.at("mean_speed_mps"), 13.65);
  EXPECT_EQ(j.at("collisions"), 0);
  EXPECT_EQ(j.at("min_clearance_m"), 0.95);
  EXPECT_EQ(j.at("max_abs_accel_mps2"), 1.9);
  EXPECT_EQ(j.at("rms_jerk_mps3"), 0.4);
  EXPECT_EQ(j.at("cycles"), 850);
  EXPECT_EQ(j.at("fallback_cycles"), 2);
  EXPECT_EQ(j.at("budget_exceeded_cycles"), 5);
  ASSERT_EQ(j.at("events").size(), 1u);
  EXPECT_EQ(j.at("events")[0].at("kind"), "collision");
  EXPECT_EQ(j.at("events")[0].at("other"), "car_7");
  EXPECT_EQ(j.at("events")[0].at("start_s"), 12.5);
  EXPECT_EQ(j.at("events")[0].at("end_s"), 13.0);
  EXPECT_EQ(j.at("events")[0].at("max_overlap_m2"), 0.25);
  EXPECT_EQ(j.at("wall_s"), 17.0);
  EXPECT_EQ(j.at("real_time_factor"), 2.5);
  EXPECT_EQ(j.at("swarmdrive_version"), "0.1.0");
  EXPECT_EQ(j.at("sumo_version"), "1.15.0");
  EXPECT_EQ(j.at("message"), "");
  const nlohmann::json& ms = j.at("plan_ms");
  EXPECT_EQ(ms.at("mean"), 2.5);
  EXPECT_EQ(ms.at("p50"), 2.5);
  EXPECT_DOUBLE_EQ(ms.at("p95").get<double>(), 3.85);
  EXPECT_DOUBLE_EQ(ms.at("p99").get<double>(), 3.97);
  EXPECT_EQ(ms.at("max"), 4.0);
  EXPECT_EQ(ms.at("count"), 4);

  // Rewriting replaces it; an unknown real-time factor is null.
  s.wall_s = 0.0;
  s.plan_ms.clear();
  s.outcome = Outcome::kCollision;
  rec.write_summary(s);
  std::ifstream again(dir.path("summary.json"));
  const nlohmann::json k = nlohmann::json::parse(again);
  EXPECT_EQ(k.at("outcome"), "collision");
  EXPECT_TRUE(k.at("real_time_factor").is_null());
  EXPECT_EQ(k.at("plan_ms").at("max"), 0.0);
  EXPECT_EQ(k.at("plan_ms").at("count"), 0);
}

TEST(Recorder, SummaryDriverTravelTimeOffNetworkAndTimingSplit) {
  TempDir dir;
  Recorder rec(dir.path());
  Summary s;
  EXPECT_EQ(s.driver, "swarmdrive") << "the default driver";
  s.driver = "sumo";
  s.travel_time_s = 41.25;
  s.off_network_cycles = 7;
  s.wall_s = 2.0;
  s.timing_s = {0.25, 0.5, 0.125, 0.75, 0.0625, 0.03125, 0.28125};
  rec.write_summary(s);
  std::ifstream in(dir.path("summary.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("driver"), "sumo");
  EXPECT_EQ(j.at("travel_time_s"), 41.25);
  EXPECT_EQ(j.at("off_network_cycles"), 7);
  const nlohmann::json& t = j.at("timing_s");
  ASSERT_EQ(t.size(), 7u);
  EXPECT_EQ(t.at("startup"), 0.25);
  EXPECT_EQ(t.at("sumo"), 0.5);
  EXPECT_EQ(t.at("world"), 0.125);
  EXPECT_EQ(t.at("plan"), 0.75);
  EXPECT_EQ(t.at("safety"), 0.0625);
  EXPECT_EQ(t.at("record"), 0.03125);
  EXPECT_EQ(t.at("other"), 0.28125);

  // Goal not reached: travel time null.
  s.travel_time_s.reset();
  rec.write_summary(s);
  std::ifstream again(dir.path("summary.json"));
  EXPECT_TRUE(nlohmann::json::parse(again).at("travel_time_s").is_null());
}

TEST(Recorder, UnwritableDirectoryIsAnInputError) {
  TempDir dir;
  const std::string file = dir.path("plain_file");
  std::ofstream(file) << "x";
  const std::string under = file + "/run";
  try {
    Recorder rec(under);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(under), std::string::npos) << e.what();
  }
  EXPECT_THROW(Recorder{file}, InputError);  // the directory is a regular file
  if (geteuid() != 0) {                      // root ignores permissions
    fs::create_directories(dir.path("ro"));
    fs::permissions(dir.path("ro"), fs::perms::owner_read | fs::perms::owner_exec);
    EXPECT_THROW(Recorder{dir.path("ro")}, InputError);
  }
}

TEST(Percentile, LinearInterpolationExact) {
  EXPECT_EQ(percentile({}, 50.0), 0.0);
  EXPECT_EQ(percentile({7.0}, 0.0), 7.0);
  EXPECT_EQ(percentile({7.0}, 99.0), 7.0);
  const std::vector<double> v = {4.0, 1.0, 3.0, 2.0};  // unsorted on purpose
  EXPECT_EQ(percentile(v, 0.0), 1.0);
  EXPECT_EQ(percentile(v, 100.0), 4.0);
  EXPECT_EQ(percentile(v, 50.0), 2.5);
  EXPECT_EQ(percentile(v, 25.0), 1.75);
  EXPECT_EQ(percentile({1.0, 2.0, 3.0}, 50.0), 2.0);
  EXPECT_EQ(percentile({10.0, 20.0}, 75.0), 17.5);
  std::vector<double> h;
  for (int i = 1; i <= 100; ++i) h.push_back(i);
  EXPECT_DOUBLE_EQ(percentile(h, 95.0), 95.05);  // rank 0.95 · 99 = 94.05
  EXPECT_DOUBLE_EQ(percentile(h, 99.0), 99.01);
  EXPECT_EQ(percentile(h, 100.0), 100.0);
  EXPECT_EQ(percentile({1.0, std::nan(""), 3.0}, 50.0), 2.0);  // NaN ignored
  EXPECT_THROW(percentile(v, -1.0), std::invalid_argument);
  EXPECT_THROW(percentile(v, 100.5), std::invalid_argument);
  EXPECT_THROW(percentile(v, std::nan("")), std::invalid_argument);
}

}  // namespace
