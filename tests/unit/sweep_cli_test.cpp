// `swarmdrive sweep` run as a user would (docs/sweeps.md): invalid sweep files (exit 2, one line
// naming the file and key), jobs.csv and report.md of real tiny sweeps, resuming, and faults of
// jobs (crash, hang, failure) and of the sweep (SIGINT) with a fake job program
// (SWARMDRIVE_SWEEP_CHILD).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "swarmdrive/common/text.hpp"
#include "swarmdrive/sweep/results.hpp"
#include "sweep_test_support.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using swarmdrive::sweep::parse_table;
using swarmdrive::sweep::Table;
using swarmdrive::test::quote;
using swarmdrive::test::run_swarmdrive;
using swarmdrive::test::slurp;
using Scratch = swarmdrive::test::ScratchDir;

using namespace swarmdrive::test::sweep;  // NOLINT: tiny_scenario, fake_child, EnvVar, cells

std::string sweep_args(const std::string& file, const std::string& out,
                       const std::string& more = "") {
  return "sweep " + quote(file) + " --out " + quote(out) + " " + more;
}

TEST(SweepCli, InvalidSweepFilesExitTwoWithOneLineNamingFileAndKey) {
  const Scratch s;
  const std::string ini = tiny_scenario(s);
  struct Case {
    std::string body;
    std::string expect;
  };
  const std::string head = "[sweep]\nscenarios = ../tiny.ini\n";
  const std::vector<Case> cases = {
      {head + "[planner]\npartcles = 30\n", "bad.ini: unknown key 'planner.partcles'"},
      {head + "[simm]\nduration = 3\n", "bad.ini: line 3: unknown section '[simm]'"},
      // Values the scenario reader rejects, found before any job runs.
      {head + "[planner]\nparticles = 30, 0\n",
       "bad.ini: tiny: planner.particles: must be in [2, 100000], got 0"},
      {head + "[sim]\nduration = soon\n",
       "bad.ini: tiny: sim.duration: expected a number, got 'soon'"},
      {head + "density = 0, 650\n", "traffic.routes: file not found: "},
      {head + "[density]\ntiny = 7\n", "(traffic.density = 7)"},
      {"[sweep]\nscenarios = ../nope.ini\n", "bad.ini: sweep.scenarios: scenario file not found"},
  };
  for (const Case& c : cases) {
    const std::string file = s.write("sweeps/bad.ini", c.body);
    const auto r = run_swarmdrive(sweep_args(file, s.path("out")));
    EXPECT_EQ(r.code, 2) << c.body << r.err;
    EXPECT_EQ(r.err.rfind("swarmdrive: error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << "stderr: " << r.err << "body:\n"
                                                       << c.body;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(s.path("out"))) << "nothing is written for an invalid sweep";
  }
  const auto missing = run_swarmdrive(sweep_args(s.path("none.ini"), s.path("out")));
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("none.ini: cannot open file"), std::string::npos) << missing.err;
  EXPECT_EQ(run_swarmdrive("sweep " + quote(s.path("none.ini")) + " --jobs 0").code, 2);
  EXPECT_EQ(run_swarmdrive("sweep").code, 2);
}

TEST(SweepCli, DryRunListsEveryJobAndRunsNone) {
  const Scratch s;
  tiny_scenario(s);
  const std::string file =
      s.write("sweeps/dry.ini",
              "[sweep]\nscenarios = ../tiny.ini\ndensity = shipped\nseed = 1..3\n"
              "driver = swarmdrive,sumo\n");
  const auto r = run_swarmdrive(sweep_args(file, s.path("out"), "--dry-run"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(
      r.out.find("run  tiny/sumo/d5_s3  : run " + s.path("tiny.ini") + " --out " + s.path("out") +
                 "/tiny/sumo/d5_s3 --overwrite --seed 3 --density 5 "
                 "--driver sumo\n"),
      std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("12 jobs (12 to run, 0 finished earlier)"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(s.path("out")));
}

TEST(SweepCli, RealJobsFillJobsCsvAndReportAndResumeSkipsFinishedJobs) {
  const Scratch s;
  tiny_scenario(s);
  const std::string file = s.write("sweeps/tiny.ini",
                                   "[sweep]\nscenarios = ../tiny.ini\ndensity = 0\nseed = 1, 2\n"
                                   "[planner]\nparticles = 12, 16\n");
  const std::string out = s.path("out");
  const auto r = run_swarmdrive(sweep_args(file, out, "--jobs 2"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("sweep: 4/4 jobs ran"), std::string::npos) << r.err;

  const Table t = read_jobs(out);
  const std::vector<std::string> head = {"job",
                                         "scenario",
                                         "driver",
                                         "density",
                                         "seed",
                                         "planner.particles",
                                         "status",
                                         "exit_code",
                                         "outcome",
                                         "goal_reached",
                                         "sim_time_s",
                                         "travel_time_s",
                                         "distance_m",
                                         "mean_speed_mps",
                                         "collisions",
                                         "min_clearance_m",
                                         "max_abs_accel_mps2",
                                         "rms_jerk_mps3",
                                         "plan_ms_p50",
                                         "plan_ms_p99",
                                         "fallback_cycles",
                                         "real_time_factor",
                                         "swarmdrive_version",
                                         "wall_s",
                                         "dir"};
  EXPECT_EQ(t.header, head);
  ASSERT_EQ(t.rows.size(), 4u);
  const std::vector<std::string> jobs = {
      "tiny/swarmdrive/d0_s1_planner.particles-12", "tiny/swarmdrive/d0_s1_planner.particles-16",
      "tiny/swarmdrive/d0_s2_planner.particles-12", "tiny/swarmdrive/d0_s2_planner.particles-16"};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(cell(t, i, "job"), jobs[i]);
    EXPECT_EQ(cell(t, i, "dir"), jobs[i]);
    EXPECT_EQ(cell(t, i, "status"), "ok");
    EXPECT_EQ(cell(t, i, "exit_code"), "0");
    EXPECT_EQ(cell(t, i, "outcome"), "completed");
    EXPECT_EQ(cell(t, i, "collisions"), "0");
    EXPECT_EQ(cell(t, i, "planner.particles"), i % 2 == 0 ? "12" : "16");
    EXPECT_EQ(cell(t, i, "seed"), i < 2 ? "1" : "2");
    // The metrics are the job's own summary.json.
    const auto summary = nlohmann::json::parse(slurp(fs::path(out) / jobs[i] / "summary.json"));
    EXPECT_EQ(cell(t, i, "mean_speed_mps"),
              swarmdrive::text::format_number(summary["mean_speed_mps"].get<double>()));
    EXPECT_EQ(summary["seed"].get<int>(), i < 2 ? 1 : 2);
    EXPECT_EQ(cell(t, i, "sim_time_s"),
              swarmdrive::text::format_number(summary["sim_time_s"].get<double>()));
    EXPECT_EQ(cell(t, i, "goal_reached"), summary["goal_reached"].get<bool>() ? "1" : "0");
    // The log is outside the job folder, with the command line.
    const std::string log = slurp(fs::path(out) / "logs" / (jobs[i] + ".log"));
    EXPECT_NE(log.find("--planner.particles " + cell(t, i, "planner.particles")),
              std::string::npos);
    EXPECT_NE(log.find("# sweep: ok, exit code 0"), std::string::npos) << log;
  }
  const std::string report = slurp(fs::path(out) / "report.md");
  EXPECT_NE(report.find("## tiny"), std::string::npos) << report;
  EXPECT_NE(report.find("| density (veh/h/lane) | planner.particles | ran | success |"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("| 0 | 12 | 2/2 |"), std::string::npos) << report;
  EXPECT_NE(report.find("| 0 | 16 | 2/2 |"), std::string::npos) << report;
  EXPECT_NE(report.find("- jobs: 4 (4 ok)"), std::string::npos) << report;

  // Resume: nothing finished runs again; a job whose summary is gone runs again.
  const std::string keep = (fs::path(out) / jobs[0] / "summary.json").string();
  const auto before = mtime(keep);
  fs::remove(fs::path(out) / jobs[3] / "summary.json");
  const auto again = run_swarmdrive(sweep_args(file, out, "--jobs 2"));
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.err.find("3 of 4 jobs finished in an earlier run: skipped"), std::string::npos)
      << again.err;
  EXPECT_EQ(again.err.find("start " + jobs[0]), std::string::npos) << again.err;
  EXPECT_NE(again.err.find("start " + jobs[3]), std::string::npos) << again.err;
  EXPECT_EQ(mtime(keep), before);
  EXPECT_TRUE(fs::exists(fs::path(out) / jobs[3] / "summary.json"));
  EXPECT_EQ(read_jobs(out).rows.size(), 4u);

  // --report-only rebuilds report.md from jobs.csv alone.
  fs::remove(fs::path(out) / "report.md");
  const auto rep = run_swarmdrive(sweep_args(file, out, "--report-only"));
  ASSERT_EQ(rep.code, 0) << rep.err;
  EXPECT_NE(slurp(fs::path(out) / "report.md").find("| 0 | 16 | 2/2 |"), std::string::npos);
}

// version.hpp is generated from project(VERSION): `--version`, a job's summary.json, its jobs.csv
// row and report.md all name that version (the library once fell back to its own "0.1.0" and the
// sweep to "unknown").
TEST(SweepCli, VersionFlagSummaryJobsCsvAndReportNameTheCMakeProjectVersion) {
  const std::string version = SWARMDRIVE_PROJECT_VERSION;
  ASSERT_FALSE(version.empty());
  const auto v = run_swarmdrive("--version");
  ASSERT_EQ(v.code, 0) << v.err;
  EXPECT_EQ(v.out, "swarmdrive " + version + "\n");

  const Scratch s;
  tiny_scenario(s);
  const std::string file =
      s.write("sweeps/one.ini", "[sweep]\nscenarios = ../tiny.ini\ndensity = 0\nseed = 1\n");
  const std::string out = s.path("out");
  const auto r = run_swarmdrive(sweep_args(file, out));
  ASSERT_EQ(r.code, 0) << r.err;
  const Table t = read_jobs(out);
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(cell(t, 0, "swarmdrive_version"), version);
  const auto summary =
      nlohmann::json::parse(slurp(fs::path(out) / cell(t, 0, "dir") / "summary.json"));
  EXPECT_EQ(summary.at("swarmdrive_version"), version);
  const std::string report = slurp(fs::path(out) / "report.md");
  EXPECT_NE(report.find("- swarmdrive " + version + ","), std::string::npos) << report;
}

TEST(SweepCli, FailedCrashedAndHungJobsAreRecordedAndDoNotStopTheOthers) {
  const Scratch s;
  tiny_scenario(s);
  const EnvVar child("SWARMDRIVE_SWEEP_CHILD", fake_child(s));
  // timeout: the hanging seeds 3 and 5 must reach their `sleep` (5: with SIGTERM ignored) and
  // every quick seed must end before it; 1 s was missed at nice 15 beside 4 CPU burners.
  const std::string file = s.write("sweeps/faults.ini",
                                   "[sweep]\nscenarios = ../tiny.ini\nseed = 1..7\ntimeout = 10\n"
                                   "kill_grace = 1\n");
  const std::string out = s.path("out");
  const auto r = run_swarmdrive(sweep_args(file, out, "--jobs 3"));
  EXPECT_EQ(r.code, 3) << r.err;
  const Table t = read_jobs(out);
  ASSERT_EQ(t.rows.size(), 7u);
  const std::vector<std::pair<std::string, std::string>> expect = {
      {"ok", "0"},     {"crashed", "-11"}, {"timeout", "-15"},
      {"failed", "3"}, {"timeout", "-9"},  // ignores SIGTERM: killed after the grace period
      {"ok", "1"},     {"failed", "0"},    // exit 0 without summary.json
  };
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_EQ(cell(t, i, "status"), expect[i].first) << cell(t, i, "job");
    EXPECT_EQ(cell(t, i, "exit_code"), expect[i].second) << cell(t, i, "job");
  }
  EXPECT_EQ(cell(t, 0, "mean_speed_mps"), "10.5");
  EXPECT_EQ(cell(t, 0, "goal_reached"), "1");
  EXPECT_EQ(cell(t, 0, "plan_ms_p99"), "2.5");
  EXPECT_EQ(cell(t, 5, "outcome"), "collision");
  EXPECT_EQ(cell(t, 1, "outcome"), "");  // no summary: empty cells
  EXPECT_NE(slurp(fs::path(out) / "logs/tiny/swarmdrive/d0_s4.log").find("error: bad"),
            std::string::npos);
  const std::string report = slurp(fs::path(out) / "report.md");
  EXPECT_NE(report.find("| 0 | 2/7 | 50 % | 1 |"), std::string::npos) << report;
  EXPECT_NE(
      report.find("| tiny/swarmdrive/d0_s2 | crashed | -11 | `logs/tiny/swarmdrive/d0_s2.log` |"),
      std::string::npos)
      << report;

  // Resuming reruns exactly the jobs that did not run: the ok ones keep their summaries.
  const auto ok_before = mtime(s.path("out/tiny/swarmdrive/d0_s1/summary.json"));
  const auto again = run_swarmdrive(sweep_args(file, out, "--jobs 3"));
  EXPECT_EQ(again.code, 3);
  EXPECT_NE(again.err.find("2 of 7 jobs finished in an earlier run: skipped"), std::string::npos)
      << again.err;
  EXPECT_EQ(mtime(s.path("out/tiny/swarmdrive/d0_s1/summary.json")), ok_before);
}

TEST(SweepCli, SigintStopsRunningJobsRecordsThemInterruptedAndResumeRunsThemAgain) {
  const Scratch s;
  tiny_scenario(s);
  const EnvVar child("SWARMDRIVE_SWEEP_CHILD", fake_child(s));
  const std::string file =
      s.write("sweeps/int.ini", "[sweep]\nscenarios = ../tiny.ini\nseed = 8, 3, 1, 6\n");
  const std::string out = s.path("out");

  const std::string err = s.path("sweep.err");
  const pid_t pid = spawn_swarmdrive({"sweep", file, "--out", out, "--jobs", "2"}, err);
  ASSERT_GE(pid, 0);
  // Both running jobs have set up their SIGTERM handling (the fake writes `started` then); the
  // sweep blocked its signals before it started them.
  const std::optional<int> status = interrupt_when(pid, err, [&] {
    return fs::exists(out + "/tiny/swarmdrive/d0_s8/started") &&
           fs::exists(out + "/tiny/swarmdrive/d0_s3/started");
  });
  ASSERT_TRUE(status.has_value());
  ASSERT_TRUE(WIFEXITED(*status)) << slurp(err);
  EXPECT_EQ(WEXITSTATUS(*status), 130) << slurp(err);
  Table t = read_jobs(out);
  ASSERT_EQ(t.rows.size(), 4u);
  EXPECT_EQ(cell(t, 0, "status"), "interrupted");
  EXPECT_EQ(cell(t, 0, "exit_code"), "130");  // the job's own clean stop
  EXPECT_EQ(cell(t, 0, "outcome"), "interrupted");
  EXPECT_EQ(cell(t, 1, "status"), "interrupted");
  EXPECT_EQ(cell(t, 1, "exit_code"), "-15");
  EXPECT_EQ(cell(t, 2, "status"), "pending");
  EXPECT_EQ(cell(t, 3, "status"), "pending");
  EXPECT_FALSE(fs::exists(out + "/jobs.csv.tmp"));
  EXPECT_FALSE(fs::exists(out + "/report.md.tmp"));

  // Resume: the interrupted and pending jobs run again, all four. Seeds 8 and 3 would block, so
  // the fake run makes them quick (no timeout: one would make every job race a clock).
  const EnvVar quick("FAKE_RUN_QUICK", "1");
  const auto again = run_swarmdrive(sweep_args(file, out, "--jobs 2"));
  EXPECT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(again.err.find("finished in an earlier run"), std::string::npos) << again.err;
  t = read_jobs(out);
  ASSERT_EQ(t.rows.size(), 4u);
  for (std::size_t row = 0; row < 4; ++row) {
    EXPECT_EQ(cell(t, row, "status"), "ok") << "row " << row << "\n" << again.err;
    EXPECT_EQ(cell(t, row, "outcome"), row == 3 ? "collision" : "completed") << "row " << row;
  }
}

}  // namespace
