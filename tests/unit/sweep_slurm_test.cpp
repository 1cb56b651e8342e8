// The Slurm backend's pieces (docs/sweeps.md "On a cluster (Slurm)"): option checks, shell
// words, the batch script, the sacct / scontrol parsers, how task states combine with the job
// records, the task list and the slurm_state column.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/sweep/report.hpp"
#include "swarmdrive/sweep/results.hpp"
#include "swarmdrive/sweep/slurm.hpp"
#include "swarmdrive/sweep/slurm_state.hpp"
#include "swarmdrive/sweep/task_list.hpp"
#include "test_support.hpp"

namespace {

namespace sw = swarmdrive::sweep;
using swarmdrive::InputError;
using Strings = std::vector<std::string>;

TEST(SweepSlurm, TimeLimitsInSlurmsFormatsAreAcceptedOthersAreNot) {
  for (const char* ok : {"30", "30:00", "1:30:00", "2-0", "2-12", "2-12:30", "2-12:30:15",
                         "UNLIMITED", "INFINITE"}) {
    EXPECT_TRUE(sw::valid_slurm_time(ok)) << ok;
  }
  for (const char* bad : {"", "1:2:3:4", "1h", "-5", "2-", "1.5", "unlimited", "1 :00", "2-1-1"}) {
    EXPECT_FALSE(sw::valid_slurm_time(bad)) << bad;
  }
}

TEST(SweepSlurm, OptionsAreCheckedWithOneLineNamingTheOption) {
  sw::SlurmOptions o;
  sw::set_slurm_option(o, "max_parallel", "4", "f.ini: slurm.max_parallel");
  sw::set_slurm_option(o, "time", "1:00:00", "--slurm.time");
  sw::set_slurm_option(o, "partition", "short", "--slurm.partition");
  sw::set_slurm_option(o, "extra", "--mem=2G -A 'my acct'", "--slurm.extra");
  sw::set_slurm_option(o, "setup", "module load sumo", "--slurm.setup");
  sw::set_slurm_option(o, "setup", "export A=1", "--slurm.setup");
  sw::set_slurm_option(o, "poll", "0.5", "--slurm.poll");
  sw::set_slurm_option(o, "wait-timeout", "0", "--slurm.wait-timeout");
  EXPECT_EQ(o.max_parallel, 4);
  EXPECT_EQ(o.time, "1:00:00");
  EXPECT_EQ(o.partition, "short");
  EXPECT_EQ(o.extra, (Strings{"--mem=2G", "-A", "my acct"}));
  EXPECT_EQ(o.setup, (Strings{"module load sumo", "export A=1"}));
  EXPECT_DOUBLE_EQ(o.poll_s, 0.5);

  struct Case {
    const char* key;
    const char* value;
    const char* message;
  };
  for (const Case& c : {
           Case{"max-parallel", "0", "--x: expected an integer >= 1, got '0'"},
           Case{"max-parallel", "2.5", "--x: expected an integer >= 1, got '2.5'"},
           Case{"max-parallel", "two", "--x: expected an integer >= 1, got 'two'"},
           Case{"time", "1:2:3:4",
                "--x: expected a Slurm time limit (M, M:S, H:M:S, D-H, "
                "D-H:M, D-H:M:S or UNLIMITED), got '1:2:3:4'"},
           Case{"partition", "a b", "--x: expected a partition name, got 'a b'"},
           Case{"extra", "--comment='open", "--x: unclosed single quote in '--comment='open'"},
           Case{"poll", "0", "--x: expected seconds > 0, got '0'"},
           Case{"wait-timeout", "-1", "--x: expected seconds >= 0 (0: none), got '-1'"},
           Case{"nodes", "2",
                "--x: unknown Slurm option (expected partition, time, "
                "max-parallel, extra, setup, poll, wait-timeout)"},
       }) {
    sw::SlurmOptions p;
    try {
      sw::set_slurm_option(p, c.key, c.value, "--x");
      ADD_FAILURE() << c.key << " = " << c.value << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), c.message);
    }
  }
}

TEST(SweepSlurm, ShellWordsSplitLikeShWithoutExpansion) {
  EXPECT_EQ(sw::split_shell_words("  a  'b c' \"d \\\"e\\\"\" f\\ g $HOME ''", "w"),
            (Strings{"a", "b c", "d \"e\"", "f g", "$HOME", ""}));
  EXPECT_EQ(sw::split_shell_words("", "w"), Strings{});
  EXPECT_THROW(sw::split_shell_words("\"open", "w"), InputError);
}

TEST(SweepSlurm, BatchScriptIsOneArrayWhoseTasksRunTheSweepTaskOfTheSameExecutable) {
  sw::SlurmOptions o;
  o.max_parallel = 3;
  o.partition = "short";
  o.time = "10:00";
  o.setup = {"module load sumo", "source /opt/env.sh"};
  const sw::BatchScript b{"density", "/shared/out dir", "/opt/sd/bin/swarmdrive",
                          "/shared/out dir/slurm/tasks.json", 12};
  const std::string s = sw::batch_script(b, o);
  EXPECT_EQ(s.rfind("#!/bin/bash\n", 0), 0u);
  EXPECT_NE(s.find("\n#SBATCH --array=0-11%3\n"), std::string::npos) << s;
  EXPECT_NE(s.find("\n#SBATCH --job-name=swarmdrive-density\n"), std::string::npos) << s;
  EXPECT_NE(s.find("\n#SBATCH --output='/shared/out dir/logs/slurm/%A_%a.out'\n"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("\n#SBATCH --partition=short\n"), std::string::npos) << s;
  EXPECT_NE(s.find("\n#SBATCH --time=10:00\n"), std::string::npos) << s;
  const std::string exec =
      "\nexec /opt/sd/bin/swarmdrive sweep --slurm-task '/shared/out dir/slurm/tasks.json' "
      "--task-index \"$SLURM_ARRAY_TASK_ID\"\n";
  const auto at_exec = s.find(exec);
  ASSERT_NE(at_exec, std::string::npos) << s;
  EXPECT_EQ(at_exec + exec.size(), s.size());  // the last line
  // #SBATCH lines before the first command, setup lines in order before the task.
  const auto setup1 = s.find("\nmodule load sumo\n");
  const auto setup2 = s.find("\nsource /opt/env.sh\n");
  EXPECT_LT(s.rfind("#SBATCH"), setup1);
  EXPECT_LT(setup1, setup2);
  EXPECT_LT(setup2, at_exec);

  // Without options: no throttle, partition or time; extra arguments go to sbatch itself.
  const std::string plain = sw::batch_script(b, sw::SlurmOptions{});
  EXPECT_NE(plain.find("\n#SBATCH --array=0-11\n"), std::string::npos) << plain;
  EXPECT_EQ(plain.find("--partition"), std::string::npos);
  EXPECT_EQ(plain.find("--time"), std::string::npos);
  o.extra = {"--mem=2G", "-A", "my acct"};
  EXPECT_EQ(sw::sbatch_command(o, "/s/x.sbatch"),
            (Strings{"sbatch", "--parsable", "--mem=2G", "-A", "my acct", "/s/x.sbatch"}));
}

TEST(SweepSlurm, TaskIdListsExpandWithThrottleAndBrackets) {
  std::vector<std::size_t> ids;
  ASSERT_TRUE(sw::expand_task_ids("0-3,5,7-9%2", ids));
  EXPECT_EQ(ids, (std::vector<std::size_t>{0, 1, 2, 3, 5, 7, 8, 9}));
  ids.clear();
  ASSERT_TRUE(sw::expand_task_ids("[2-4%2]", ids));
  EXPECT_EQ(ids, (std::vector<std::size_t>{2, 3, 4}));
  for (const char* bad : {"", "a", "3-1", "1-", "1,,2", "%2"}) {
    std::vector<std::size_t> none;
    EXPECT_FALSE(sw::expand_task_ids(bad, none)) << bad;
  }
}

TEST(SweepSlurm, SacctLinesOfTheArrayTasksAreParsedStepsAndOtherJobsSkipped) {
  const std::string text =
      "42_0|COMPLETED|0:0\n42_0.batch|COMPLETED|0:0\n42_1|CANCELLED by 0|0:15\n"
      "42_1.batch|CANCELLED|0:15\n42_2|TIMEOUT|0:0\n42_3|FAILED|3:0\n420_4|FAILED|1:0\n"
      "42_[5-6%2]|PENDING|0:0\n7_0|COMPLETED|0:0\n";
  const sw::TaskStates s = sw::parse_sacct(text, "42");
  ASSERT_EQ(s.size(), 6u);
  EXPECT_EQ(s.at(0).state, "COMPLETED");
  EXPECT_EQ(s.at(1).state, "CANCELLED");
  EXPECT_EQ(s.at(1).exit_code, "0:15");
  EXPECT_EQ(s.at(2).state, "TIMEOUT");
  EXPECT_EQ(s.at(3).exit_code, "3:0");
  EXPECT_EQ(s.at(5).state, "PENDING");
  EXPECT_EQ(s.at(6).state, "PENDING");
  EXPECT_EQ(s.count(4), 0u);
}

TEST(SweepSlurm, ScontrolLinesGiveEachTaskAndPendingRangesTheirState) {
  // As Slurm 22.05 prints `scontrol show job -o 1` (shortened).
  const std::string text =
      "JobId=1 ArrayJobId=1 ArrayTaskId=4 ArrayTaskThrottle=2 JobName=t.sh JobState=PENDING "
      "Reason=JobArrayTaskLimit ExitCode=0:0 RunTime=00:00:00\n"
      "JobId=1 ArrayJobId=1 ArrayTaskId=5-7%2 JobState=PENDING ExitCode=0:0\n"
      "JobId=5 ArrayJobId=1 ArrayTaskId=3 JobName=t.sh JobState=RUNNING ExitCode=0:0\n"
      "JobId=4 ArrayJobId=1 ArrayTaskId=2 JobName=t.sh JobState=FAILED ExitCode=3:0\n"
      "JobId=2 ArrayJobId=1 ArrayTaskId=0 JobState=COMPLETED ExitCode=0:0\n"
      "JobId=9 ArrayJobId=8 ArrayTaskId=1 JobState=TIMEOUT ExitCode=0:15\n";
  const sw::TaskStates s = sw::parse_scontrol(text, "1");
  ASSERT_EQ(s.size(), 7u);
  EXPECT_EQ(s.at(0).state, "COMPLETED");
  EXPECT_EQ(s.count(1), 0u);  // purged or not listed: unknown
  EXPECT_EQ(s.at(2).state, "FAILED");
  EXPECT_EQ(s.at(2).exit_code, "3:0");
  EXPECT_EQ(s.at(3).state, "RUNNING");
  EXPECT_EQ(s.at(7).state, "PENDING");
  EXPECT_TRUE(sw::is_active_state("PENDING"));
  EXPECT_TRUE(sw::is_active_state("COMPLETING"));
  EXPECT_FALSE(sw::is_active_state("OUT_OF_MEMORY"));
}

TEST(SweepSlurm, TaskStatesCombineWithTheRecordedStatuses) {
  struct Case {
    sw::Status recorded;
    const char* state;  // nullptr: unknown
    sw::Status expected;
  };
  using S = sw::Status;
  for (const Case& c : {
           Case{S::ok, "FAILED", S::ok},  // the job ran; the task's own end does not matter
           Case{S::ok, "CANCELLED", S::ok},
           Case{S::pending, "TIMEOUT", S::timeout},      // killed before recording an end
           Case{S::interrupted, "TIMEOUT", S::timeout},  // SIGTERM from Slurm's time limit
           Case{S::interrupted, "CANCELLED", S::interrupted},
           Case{S::pending, "CANCELLED", S::interrupted},  // cancelled while pending
           Case{S::failed, "FAILED", S::failed},
           Case{S::crashed, "FAILED", S::crashed},
           Case{S::timeout, "FAILED", S::timeout},    // the sweep's own per-job timeout
           Case{S::pending, "COMPLETED", S::failed},  // ended without a record
           Case{S::pending, "NODE_FAIL", S::failed},
           Case{S::pending, "OUT_OF_MEMORY", S::failed},
           Case{S::pending, "RUNNING", S::pending},
           Case{S::pending, "PENDING", S::pending},
           Case{S::failed, nullptr, S::failed},
           Case{S::pending, nullptr, S::pending},
       }) {
    sw::JobResult r;
    r.status = c.recorded;
    sw::TaskState st{c.state == nullptr ? "" : c.state, "0:0"};
    sw::merge_task_state(r, c.state == nullptr ? nullptr : &st);
    EXPECT_EQ(r.status, c.expected)
        << sw::to_string(c.recorded) << " + " << (c.state ? c.state : "unknown");
    EXPECT_EQ(r.slurm_state, c.state == nullptr ? "" : c.state);
  }
}

sw::Job sample_job() {
  sw::Job j;
  j.name = "tiny/sumo/d5_s3_planner.particles-30";
  j.scenario = "tiny";
  j.scenario_file = "/abs/tiny.ini";
  j.driver = "sumo";
  j.pass_driver = true;
  j.density = "5";
  j.seed = "3";
  j.varied = {"30"};
  j.overrides = {{"planner.particles", "30"}, {"sim.duration", "2"}};
  return j;
}

TEST(SweepSlurm, TaskListRoundTripsEveryJobSoTheTaskRunsTheSameArguments) {
  const swarmdrive::test::ScratchDir s;
  sw::TaskList list;
  list.sweep_file = "/abs/sweeps/x.ini";
  list.out_dir = "/shared/out";
  list.executable = "/opt/swarmdrive";
  list.timeout_s = 12.5;
  list.kill_grace_s = 3.0;
  list.jobs = {sample_job(), sample_job()};
  list.jobs[1].name += "_fcd";
  list.jobs[1].fcd = true;  // [sweep] fcd = true
  const std::string path = s.write("tasks.json", sw::task_list_json(list));
  const sw::TaskList back = sw::read_task_list(path);
  EXPECT_EQ(back.out_dir, list.out_dir);
  EXPECT_EQ(back.executable, list.executable);
  EXPECT_DOUBLE_EQ(back.timeout_s, 12.5);
  EXPECT_DOUBLE_EQ(back.kill_grace_s, 3.0);
  ASSERT_EQ(back.jobs.size(), 2u);
  EXPECT_FALSE(back.jobs[0].fcd);
  EXPECT_TRUE(back.jobs[1].fcd);
  EXPECT_EQ(back.jobs[1].run_args("/shared/out/x"), list.jobs[1].run_args("/shared/out/x"));
  const auto args = back.jobs[1].run_args("/d");
  EXPECT_NE(std::find(args.begin(), args.end(), "--fcd"), args.end());
  EXPECT_EQ(back.jobs[0].name, list.jobs[0].name);
  EXPECT_EQ(back.jobs[0].varied, list.jobs[0].varied);
  EXPECT_EQ(back.jobs[0].run_args("/shared/out/x"), list.jobs[0].run_args("/shared/out/x"));
  EXPECT_NE(back.jobs[0].run_args("/d"), sample_job().run_args("/e"));

  EXPECT_THROW(sw::read_task_list(s.write("bad.json", "{\"tasks\": 3}")), InputError);
  EXPECT_THROW(sw::read_task_list(s.path("missing.json")), InputError);
  EXPECT_THROW(sw::run_task(back, 2, std::cerr), InputError);  // index outside the list
}

TEST(SweepSlurm, RecordedResultKeepsAnyEndedStatusOfTheSameArguments) {
  const Strings args = {"run", "a.ini"};
  const auto record = [&](const char* status) {
    return nlohmann::json{
        {"job", "j"}, {"args", args}, {"status", status}, {"exit_code", 3}, {"wall_s", 1.5}};
  };
  sw::JobResult r = sw::recorded_result(record("failed"), args, "/nonexistent");
  EXPECT_EQ(r.status, sw::Status::failed);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_DOUBLE_EQ(r.wall_s, 1.5);
  EXPECT_EQ(sw::recorded_result(record("running"), args, "/nonexistent").status,
            sw::Status::pending);
  // ok without a complete summary.json (folder removed): not ended
  EXPECT_EQ(sw::recorded_result(record("ok"), args, "/nonexistent").status, sw::Status::pending);
  EXPECT_EQ(sw::recorded_result(record("failed"), Strings{"run", "b.ini"}, "/x").status,
            sw::Status::pending);
  EXPECT_EQ(sw::recorded_result(nullptr, args, "/x").status, sw::Status::pending);
}

TEST(SweepSlurm, SlurmStateColumnFollowsExitCodeAndShowsInTheReport) {
  sw::Grid grid;
  grid.varied_keys = {"planner.particles"};
  grid.jobs = {sample_job(), sample_job()};
  grid.jobs[1].name += "x";
  std::vector<sw::JobResult> results(2);
  results[0].status = sw::Status::timeout;
  results[0].slurm_state = "TIMEOUT";
  results[1].status = sw::Status::pending;
  const Strings local = sw::jobs_csv_header(grid);
  EXPECT_EQ(std::find(local.begin(), local.end(), "slurm_state"), local.end());
  const Strings h = sw::jobs_csv_header(grid, true);
  const auto at = std::find(h.begin(), h.end(), "slurm_state");
  ASSERT_NE(at, h.end());
  EXPECT_EQ(*(at - 1), "exit_code");
  EXPECT_EQ(*(at - 3), "planner.particles");  // the varied keys stay between seed and status
  const sw::Table t = sw::parse_table(sw::jobs_csv(grid, results, {"a", "b"}, true));
  const int c = t.column("slurm_state");
  ASSERT_GE(c, 0);
  EXPECT_EQ(t.rows[0][c], "TIMEOUT");
  EXPECT_EQ(t.rows[1][c], "");
  const std::string md = sw::report_markdown(t, {"x.ini", "/o", "now", "m", "v", ""});
  EXPECT_NE(md.find("| timeout (Slurm TIMEOUT) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| pending |"), std::string::npos) << md;
}

}  // namespace
