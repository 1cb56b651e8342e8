// jobs.csv cells, job statuses and the resume rule (docs/sweeps.md), without processes.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <csignal>
#include <nlohmann/json.hpp>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/sweep/files.hpp"
#include "swarmdrive/sweep/results.hpp"
#include "test_support.hpp"

namespace {

using namespace swarmdrive::sweep;
using nlohmann::json;
using Scratch = swarmdrive::test::ScratchDir;

/// waitpid statuses, built by real processes (no assumption about their encoding).
int exited_with(int code) {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(code);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}
int killed_by(int sig) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::signal(sig, SIG_DFL);
    ::raise(sig);
    ::_exit(99);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

TEST(SweepResults, ClassifyFollowsTheDocumentedTable) {
  const json done = {{"outcome", "completed"}};
  const json stopped = {{"outcome", "interrupted"}};
  EXPECT_EQ(classify(exited_with(0), false, false, done), Status::ok);
  EXPECT_EQ(classify(exited_with(1), false, false, {{"outcome", "collision"}}), Status::ok);
  // stuck (4) and goal_not_reached (5) ran to an outcome too: counted in the report's success.
  EXPECT_EQ(classify(exited_with(4), false, false, {{"outcome", "stuck"}}), Status::ok);
  EXPECT_EQ(classify(exited_with(5), false, false, {{"outcome", "goal_not_reached"}}), Status::ok);
  EXPECT_EQ(classify(exited_with(4), false, false, nullptr), Status::failed);  // no summary
  EXPECT_EQ(classify(exited_with(0), false, false, nullptr), Status::failed);  // no summary
  EXPECT_EQ(classify(exited_with(3), false, false, done), Status::failed);
  EXPECT_EQ(classify(exited_with(2), false, false, nullptr), Status::failed);
  EXPECT_EQ(classify(killed_by(SIGSEGV), false, false, nullptr), Status::crashed);
  EXPECT_EQ(classify(killed_by(SIGTERM), true, false, nullptr), Status::timeout);
  EXPECT_EQ(classify(exited_with(130), true, false, stopped), Status::timeout);
  EXPECT_EQ(classify(killed_by(SIGTERM), false, true, nullptr), Status::interrupted);
  EXPECT_EQ(classify(exited_with(130), false, false, stopped), Status::interrupted);
  // A job that finished just as the sweep was interrupted counts as ran.
  EXPECT_EQ(classify(exited_with(0), false, true, done), Status::ok);
  EXPECT_EQ(exit_code_of(exited_with(3)), 3);
  EXPECT_EQ(exit_code_of(killed_by(SIGKILL)), -SIGKILL);
}

TEST(SweepResults, JobsCsvCellsAndRoundTrip) {
  Grid grid;
  grid.varied_keys = {"ego.id"};
  Job job;
  job.name = "s/swarmdrive/d0_s1_ego.id-a_b";
  job.scenario = "s";
  job.density = "0";
  job.seed = "1";
  job.varied = {"a,\"b\""};
  grid.jobs = {job, job};
  std::vector<JobResult> results(2);
  results[0].status = Status::ok;
  results[0].exit_code = 0;
  results[0].wall_s = 12.5;
  results[0].summary = {
      {"outcome", "completed"}, {"goal_reached", true},
      {"collisions", 0},        {"travel_time_s", nullptr},
      {"mean_speed_mps", 0.1},  {"plan_ms", {{"count", 0}, {"p50", 0.0}, {"p99", 0.0}}}};
  results[1].summary = {{"outcome", "ego_lost"}, {"plan_ms", {{"count", 9}, {"p50", 4.25}}}};
  const Table t = parse_table(jobs_csv(grid, results, {"d1", "d2"}));
  ASSERT_EQ(t.header, jobs_csv_header(grid));
  ASSERT_EQ(t.rows.size(), 2u);
  const auto at = [&](std::size_t r, const char* c) { return t.rows[r][t.column(c)]; };
  EXPECT_EQ(at(0, "ego.id"), "a,\"b\"");  // quoted and read back
  EXPECT_EQ(at(0, "goal_reached"), "1");
  EXPECT_EQ(at(0, "collisions"), "0");
  EXPECT_EQ(at(0, "travel_time_s"), "");  // null
  EXPECT_EQ(at(0, "mean_speed_mps"), "0.1");
  EXPECT_EQ(at(0, "plan_ms_p50"), "");  // nothing planned (count 0)
  EXPECT_EQ(at(0, "wall_s"), "12.5");
  EXPECT_EQ(at(0, "dir"), "d1");
  EXPECT_EQ(at(1, "status"), "pending");
  EXPECT_EQ(at(1, "exit_code"), "");
  EXPECT_EQ(at(1, "plan_ms_p50"), "4.25");
  EXPECT_EQ(at(1, "plan_ms_p99"), "");  // missing key
  EXPECT_EQ(at(1, "distance_m"), "");
}

TEST(SweepResults, ResumeOnlyForTheSameArgumentsAndAFinishedSummary) {
  const Scratch s;
  const std::vector<std::string> args = {"run", "x.ini", "--seed", "1"};
  Job job;
  job.name = "x";
  JobResult r;
  r.exit_code = 1;
  r.wall_s = 3.0;
  const json ok = job_record(job, args, "ok", &r);
  EXPECT_FALSE(resumable_result(ok, args, s.path()));      // no summary.json
  s.write("summary.json", "{\"outcome\": \"completed\"");  // half-written
  EXPECT_FALSE(resumable_result(ok, args, s.path()));
  s.write("summary.json", "{\"outcome\": \"interrupted\"}");
  EXPECT_FALSE(resumable_result(ok, args, s.path()));
  s.write("summary.json", "{\"outcome\": \"collision\"}");
  const auto resumed = resumable_result(ok, args, s.path());
  ASSERT_TRUE(resumed);
  EXPECT_EQ(resumed->status, Status::ok);
  EXPECT_TRUE(resumed->skipped);
  EXPECT_EQ(resumed->exit_code, 1);
  EXPECT_EQ(resumed->wall_s, 3.0);
  EXPECT_FALSE(resumable_result(job_record(job, args, "running", nullptr), args, s.path()));
  EXPECT_FALSE(resumable_result(job_record(job, args, "failed", &r), args, s.path()));
  EXPECT_FALSE(resumable_result(ok, {"run", "x.ini", "--seed", "2"}, s.path()));
  EXPECT_FALSE(resumable_result(nullptr, args, s.path()));
}

TEST(SweepResults, AtomicWriteReplacesWholeFiles) {
  const Scratch s;
  const std::string p = s.path("f.csv");
  write_file_atomic(p, "one\n");
  write_file_atomic(p, "two\n");
  EXPECT_EQ(swarmdrive::test::slurp(p), "two\n");
  EXPECT_FALSE(std::filesystem::exists(p + ".tmp"));
  EXPECT_THROW(write_file_atomic(s.path("missing/dir/f"), "x"), swarmdrive::Error);
}

}  // namespace
