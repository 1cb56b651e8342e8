// `swarmdrive sweep --backend slurm` run as a user would, with fake Slurm commands on PATH
// (sbatch runs the array's tasks one after another through the real batch script; scontrol
// prints the states it recorded; sacct has no accounting; scancel cancels): submission,
// waiting, the records the tasks write, Slurm states in jobs.csv, resume, --no-wait and
// --collect, interrupts, a missing sbatch and bad options (docs/sweeps.md).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>

#include "sweep_test_support.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using swarmdrive::test::quote;
using swarmdrive::test::run_swarmdrive;
using swarmdrive::test::slurp;
using namespace swarmdrive::test::sweep;  // NOLINT: tiny_scenario, fake_child, EnvVar, cells

/// Fake sbatch, scontrol, sacct and scancel in <s>/bin, their state in <s>/slurm (FAKE_SLURM_DIR).
/// sbatch logs its arguments to sbatch.log and, for each task of the script's --array, runs the
/// script with SLURM_ARRAY_TASK_ID (COMPLETED if it exits 0, else FAILED) — unless
/// FAKE_SLURM_STATES ("2=TIMEOUT,3=CANCELLED") forces a task's state without running it or
/// FAKE_SLURM_NORUN leaves every task PENDING. The job id is 42 + submissions so far.
std::string fake_slurm(const Scratch& s) {
  const std::string bin = s.path("bin");
  fs::create_directories(s.path("slurm"));
  const auto tool = [&](const std::string& name, const std::string& body) {
    const std::string p = s.write("bin/" + name, "#!/bin/sh\n" + body);
    fs::permissions(p, fs::perms::owner_all);
  };
  tool("sbatch",
       "d=$FAKE_SLURM_DIR\necho \"$*\" >> \"$d/sbatch.log\"\nfor script; do :; done\n"
       "n=$(sed -n 's/^#SBATCH --array=0-\\([0-9]*\\).*/\\1/p' \"$script\")\n"
       "id=$((41 + $(wc -l < \"$d/sbatch.log\")))\n: > \"$d/states.tmp\"\ni=0\n"
       "while [ \"$i\" -le \"$n\" ]; do\n"
       "  st=$(echo \",$FAKE_SLURM_STATES,\" | sed -n \"s/.*,$i=\\([A-Z_]*\\),.*/\\1/p\")\n"
       "  if [ -z \"$st\" ] && [ -n \"$FAKE_SLURM_NORUN\" ]; then st=PENDING; fi\n"
       "  if [ -z \"$st\" ]; then\n"
       "    if SLURM_ARRAY_TASK_ID=$i /bin/bash \"$script\" > \"$d/task_$i.out\" 2>&1; then "
       "st=COMPLETED; else st=FAILED; fi\n"
       "  fi\n"
       "  echo \"JobId=$((id + i + 1)) ArrayJobId=$id ArrayTaskId=$i JobName=x JobState=$st "
       "Reason=None ExitCode=0:0\" >> \"$d/states.tmp\"\n"
       "  i=$((i + 1))\ndone\nmv \"$d/states.tmp\" \"$d/states\"\necho \"$id\"\n");
  tool("scontrol",
       "if [ ! -f \"$FAKE_SLURM_DIR/states\" ]; then\n"
       "  echo 'slurm_load_jobs error: Invalid job id specified' >&2; exit 1\nfi\n"
       "cat \"$FAKE_SLURM_DIR/states\"\n");
  tool("sacct", "echo 'Slurm accounting storage is disabled' >&2\nexit 1\n");
  tool(
      "scancel",
      "echo \"$*\" >> \"$FAKE_SLURM_DIR/scancel.log\"\n"
      "sed -e 's/JobState=PENDING/JobState=CANCELLED/' -e 's/JobState=RUNNING/JobState=CANCELLED/' "
      "\"$FAKE_SLURM_DIR/states\" > \"$FAKE_SLURM_DIR/states.tmp\"\n"
      "mv \"$FAKE_SLURM_DIR/states.tmp\" \"$FAKE_SLURM_DIR/states\"\n");
  return bin;
}

/// PATH with the fake Slurm first, the fake's state folder and the fake `run` for the test.
struct FakeCluster {
  explicit FakeCluster(const Scratch& s)
      : path("PATH", fake_slurm(s) + ":" + std::string(std::getenv("PATH"))),
        dir("FAKE_SLURM_DIR", s.path("slurm")),
        child("SWARMDRIVE_SWEEP_CHILD", fake_child(s)) {}
  EnvVar path;
  EnvVar dir;
  EnvVar child;
};

std::string slurm_args(const std::string& file, const std::string& out,
                       const std::string& more = "") {
  return "sweep " + quote(file) + " --out " + quote(out) + " --backend slurm --slurm.poll 0.1 " +
         more;
}

TEST(SweepSlurmCli, ArrayTasksRunTheJobsAndJobsCsvShowsRecordsAndSlurmStates) {
  const Scratch s;
  tiny_scenario(s);
  const FakeCluster cluster(s);
  // seeds: 1 ok, 4 exit 3 (FAILED), 6 (a collision, which is ok: it ran) forced TIMEOUT
  const std::string file = s.write("sweeps/t.ini",
                                   "[sweep]\nscenarios = ../tiny.ini\nseed = 1, 4, 6\n"
                                   "[slurm]\nmax_parallel = 2\nsetup = echo set up\n");
  const std::string out = s.path("out");
  auto forced = std::make_unique<EnvVar>("FAKE_SLURM_STATES", "2=TIMEOUT");
  const auto r = run_swarmdrive(slurm_args(file, out, "--slurm.partition short"));
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("submitted Slurm job 42: 3 of 3 jobs as an array, 2 at a time"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("1/3 jobs ran, 1 failed, 1 timeout"), std::string::npos) << r.err;

  // One submission: the script, the task list, the job id; sbatch got the script.
  EXPECT_EQ(slurp(s.path("slurm/sbatch.log")), "--parsable " + out + "/slurm/sweep.sbatch\n");
  const std::string script = slurp(out + "/slurm/sweep.sbatch");
  EXPECT_NE(script.find("#SBATCH --array=0-2%2\n"), std::string::npos) << script;
  EXPECT_NE(script.find("#SBATCH --partition=short\n"), std::string::npos) << script;
  EXPECT_NE(script.find("\necho set up\n"), std::string::npos) << script;
  EXPECT_NE(script.find(std::string("exec ") + SWARMDRIVE_BINARY + " sweep --slurm-task "),
            std::string::npos)
      << script;
  EXPECT_EQ(slurp(out + "/slurm/job_id"), "42\n");
  const auto tasks = nlohmann::json::parse(slurp(out + "/slurm/tasks.json"));
  ASSERT_EQ(tasks["tasks"].size(), 3u);
  EXPECT_EQ(tasks["tasks"][2]["job"], "tiny/swarmdrive/d0_s6");

  const Table t = read_jobs(out);
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(cell(t, 0, "status"), "ok");
  EXPECT_EQ(cell(t, 0, "slurm_state"), "COMPLETED");
  EXPECT_EQ(cell(t, 0, "outcome"), "completed");
  EXPECT_EQ(cell(t, 1, "status"), "failed");
  EXPECT_EQ(cell(t, 1, "exit_code"), "3");
  EXPECT_EQ(cell(t, 1, "slurm_state"), "FAILED");
  EXPECT_EQ(cell(t, 2, "status"), "timeout");
  EXPECT_EQ(cell(t, 2, "slurm_state"), "TIMEOUT");
  EXPECT_EQ(cell(t, 2, "exit_code"), "");
  EXPECT_EQ(cell(t, 2, "outcome"), "");
  // Each task wrote the local runner's record and log.
  const auto rec = nlohmann::json::parse(slurp(out + "/logs/tiny/swarmdrive/d0_s4.json"));
  EXPECT_EQ(rec["status"], "failed");
  EXPECT_EQ(rec["exit_code"], 3);
  EXPECT_NE(slurp(out + "/logs/tiny/swarmdrive/d0_s1.log").find("# sweep: ok, exit code 0"),
            std::string::npos);
  const std::string report = slurp(out + "/report.md");
  EXPECT_NE(report.find("| tiny/swarmdrive/d0_s6 | timeout (Slurm TIMEOUT) |"), std::string::npos)
      << report;

  // Resume: only the two jobs that did not run are submitted again, as tasks 0 and 1.
  forced.reset();
  const auto again = run_swarmdrive(slurm_args(file, out));
  EXPECT_EQ(again.code, 3) << again.err;  // seed 4 fails again
  EXPECT_NE(again.err.find("submitted Slurm job 43: 2 of 3 jobs"), std::string::npos) << again.err;
  const auto tasks2 = nlohmann::json::parse(slurp(out + "/slurm/tasks.json"));
  ASSERT_EQ(tasks2["tasks"].size(), 2u);
  EXPECT_EQ(tasks2["tasks"][0]["job"], "tiny/swarmdrive/d0_s4");
  EXPECT_EQ(tasks2["tasks"][1]["job"], "tiny/swarmdrive/d0_s6");
  const Table t2 = read_jobs(out);
  EXPECT_EQ(cell(t2, 0, "status"), "ok");
  EXPECT_EQ(cell(t2, 0, "slurm_state"), "");  // ran in the earlier array: no state of job 43
  EXPECT_EQ(cell(t2, 1, "status"), "failed");
  EXPECT_EQ(cell(t2, 1, "slurm_state"), "FAILED");
  EXPECT_EQ(cell(t2, 2, "status"), "ok");  // task 1 of job 43
  EXPECT_EQ(cell(t2, 2, "outcome"), "collision");
  EXPECT_EQ(cell(t2, 2, "slurm_state"), "COMPLETED");
}

TEST(SweepSlurmCli, NoWaitPrintsTheJobIdAndCollectBuildsJobsCsvFromWhatIsThere) {
  const Scratch s;
  tiny_scenario(s);
  const FakeCluster cluster(s);
  const std::string file =
      s.write("sweeps/t.ini", "[sweep]\nscenarios = ../tiny.ini\nseed = 1, 6\n");
  const std::string out = s.path("out");
  {
    EnvVar norun("FAKE_SLURM_NORUN", "1");
    const auto r = run_swarmdrive(slurm_args(file, out, "--no-wait"));
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.out, "42\n");
  }
  EXPECT_EQ(cell(read_jobs(out), 0, "status"), "pending");

  // While the tasks are pending: --collect says so, and a second submission is refused.
  auto c = run_swarmdrive(slurm_args(file, out, "--collect"));
  EXPECT_EQ(c.code, 3) << c.err;
  EXPECT_NE(c.err.find("Slurm job 42, task states from scontrol"), std::string::npos) << c.err;
  Table t = read_jobs(out);
  EXPECT_EQ(cell(t, 1, "status"), "pending");
  EXPECT_EQ(cell(t, 1, "slurm_state"), "PENDING");
  const auto refused = run_swarmdrive(slurm_args(file, out));
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.err.find(out + ": Slurm job 42 of this output folder is still active"),
            std::string::npos)
      << refused.err;
  EXPECT_EQ(slurp(s.path("slurm/sbatch.log")).size(),
            slurp(s.path("slurm/sbatch.log")).find('\n') + 1);  // one submission only

  // The cluster runs the tasks (as the batch script would) and forgets the job: --collect reads
  // the records, and the saved states of the last collect for nothing else.
  for (const char* i : {"0", "1"}) {
    const auto task = run_swarmdrive("sweep --slurm-task " + quote(out + "/slurm/tasks.json") +
                                     " --task-index " + i);
    EXPECT_EQ(task.code, 0) << task.err;
  }
  fs::remove(s.path("slurm/states"));
  c = run_swarmdrive(slurm_args(file, out, "--collect"));
  EXPECT_EQ(c.code, 0) << c.err;
  t = read_jobs(out);
  EXPECT_EQ(cell(t, 0, "status"), "ok");
  EXPECT_EQ(cell(t, 1, "status"), "ok");
  EXPECT_EQ(cell(t, 1, "outcome"), "collision");
  EXPECT_EQ(cell(t, 1, "slurm_state"), "PENDING");  // the last state Slurm told
  EXPECT_NE(c.err.find("task states from states.json"), std::string::npos) << c.err;

  // Everything ran: nothing is submitted again.
  const auto done = run_swarmdrive(slurm_args(file, out));
  EXPECT_EQ(done.code, 0) << done.err;
  EXPECT_NE(done.err.find("nothing to submit"), std::string::npos) << done.err;
}

TEST(SweepSlurmCli, InterruptWhileWaitingCancelsTheArrayAndExits130) {
  const Scratch s;
  tiny_scenario(s);
  const FakeCluster cluster(s);
  const EnvVar norun("FAKE_SLURM_NORUN", "1");
  const std::string file =
      s.write("sweeps/t.ini", "[sweep]\nscenarios = ../tiny.ini\nseed = 1, 6\n");
  const std::string out = s.path("out");
  const std::string err = s.path("sweep.err");
  const pid_t pid = spawn_swarmdrive(
      {"sweep", file, "--out", out, "--backend", "slurm", "--slurm.poll", "0.1"}, err);
  ASSERT_GE(pid, 0);
  // Waiting: the sweep prints the array's states once its first poll is in, and it polls only
  // after blocking SIGINT to take it with sigtimedwait (wait_for_array): from this line on, an
  // interrupt is the sweep's to handle.
  const std::optional<int> status = interrupt_when(pid, err, [&] {
    return slurp(err).find("sweep: Slurm job 42: 2 pending") != std::string::npos;
  });
  ASSERT_TRUE(status.has_value());
  ASSERT_TRUE(WIFEXITED(*status)) << "killed by signal " << WTERMSIG(*status) << "; stderr:\n"
                                  << slurp(err);
  EXPECT_EQ(WEXITSTATUS(*status), 130) << slurp(err);
  // Every check names the sweep's own account and the fake cluster's state, so that a failure
  // on a machine whose log keeps only the test's output explains itself.
  const std::string why = "stderr:\n" + slurp(err) + "states:\n" + slurp(s.path("slurm/states"));
  EXPECT_EQ(slurp(s.path("slurm/scancel.log")), "42\n") << why;
  const Table t = read_jobs(out);
  EXPECT_EQ(cell(t, 0, "status"), "interrupted") << why;
  EXPECT_EQ(cell(t, 0, "slurm_state"), "CANCELLED") << why;
  EXPECT_EQ(cell(t, 1, "status"), "interrupted") << why;
}

// A sweep started with SIGCHLD ignored (SIG_IGN survives exec): the kernel would reap sbatch
// itself and waitpid fail, so a submitted array read as a failed submission (exit 3, the array
// left running). The Slurm commands are waited for as usual.
TEST(SweepSlurmCli, InheritedIgnoredSigchldStillSubmitsAndWaits) {
  const Scratch s;
  tiny_scenario(s);
  const FakeCluster cluster(s);
  const std::string file = s.write("sweeps/t.ini", "[sweep]\nscenarios = ../tiny.ini\nseed = 1\n");
  const std::string out = s.path("out");
  const std::string err = s.path("sweep.err");
  const pid_t pid = spawn_swarmdrive(
      {"sweep", file, "--out", out, "--backend", "slurm", "--slurm.poll", "0.1"}, err, {SIGCHLD});
  ASSERT_GE(pid, 0);
  const std::optional<int> status = exit_status(pid);
  ASSERT_TRUE(status.has_value()) << "still running after " << kChildDeadlineS << " s; stderr:\n"
                                  << slurp(err);
  ASSERT_TRUE(WIFEXITED(*status)) << slurp(err);
  EXPECT_EQ(WEXITSTATUS(*status), 0) << slurp(err);
  EXPECT_NE(slurp(err).find("submitted Slurm job 42"), std::string::npos) << slurp(err);
  const Table t = read_jobs(out);
  EXPECT_EQ(cell(t, 0, "status"), "ok");
  EXPECT_EQ(cell(t, 0, "slurm_state"), "COMPLETED");
}

TEST(SweepSlurmCli, WaitTimeoutStopsWaitingLeavesTheArrayAndExitsThree) {
  const Scratch s;
  tiny_scenario(s);
  const FakeCluster cluster(s);
  const EnvVar norun("FAKE_SLURM_NORUN", "1");
  const std::string file =
      s.write("sweeps/t.ini", "[sweep]\nscenarios = ../tiny.ini\nseed = 1, 6\n");
  const std::string out = s.path("out");
  const auto r = run_swarmdrive(slurm_args(file, out, "--slurm.wait-timeout 0.3"));
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("stopped waiting after 0s; Slurm job 42 goes on"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("0/2 jobs ran, 2 pending"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(s.path("slurm/scancel.log")));  // not cancelled
  const Table t = read_jobs(out);
  EXPECT_EQ(cell(t, 0, "status"), "pending");
  EXPECT_EQ(cell(t, 0, "slurm_state"), "PENDING");
}

TEST(SweepSlurmCli, DryRunPrintsTheScriptAndTasksAndWritesNothing) {
  const Scratch s;
  tiny_scenario(s);
  const FakeCluster cluster(s);
  const std::string file =
      s.write("sweeps/t.ini", "[sweep]\nscenarios = ../tiny.ini\nseed = 1..3\n");
  const std::string out = s.path("out");
  const auto r = run_swarmdrive(
      slurm_args(file, out,
                 "--dry-run --slurm.max-parallel 2 --slurm.time 5:00 "
                 "--slurm.extra '--mem=1G --qos=\"a b\"' --slurm.setup 'module load x'"));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("#SBATCH --array=0-2%2\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("#SBATCH --time=5:00\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\nmodule load x\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("# command: sbatch --parsable --mem=1G '--qos=a b' " + out +
                       "/slurm/sweep.sbatch\n"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("task 2  tiny/swarmdrive/d0_s3  : run "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("3 jobs (3 to submit as one array, 0 finished earlier)"), std::string::npos)
      << r.out;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(s.path("slurm/sbatch.log")));
}

TEST(SweepSlurmCli, MissingSbatchExitsThreeNamingIt) {
  const Scratch s;
  tiny_scenario(s);
  fs::create_directories(s.path("empty"));
  const EnvVar path("PATH", s.path("empty"));
  const std::string file = s.write("sweeps/t.ini", "[sweep]\nscenarios = ../tiny.ini\n");
  const auto r = run_swarmdrive(slurm_args(file, s.path("out")));
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("swarmdrive: error: sbatch: not found on PATH (--backend slurm needs"),
            std::string::npos)
      << r.err;
}

TEST(SweepSlurmCli, BadSlurmOptionsExitTwoWithOneLine) {
  const Scratch s;
  tiny_scenario(s);
  const FakeCluster cluster(s);
  const std::string file = s.write("sweeps/t.ini", "[sweep]\nscenarios = ../tiny.ini\n");
  const std::string out = s.path("out");
  struct Case {
    std::string args;
    std::string message;
  };
  for (const Case& c : {
           Case{"--backend pbs", "--backend: expected local or slurm, got 'pbs'"},
           Case{"--backend slurm --slurm.max-parallel 0",
                "--slurm.max-parallel: expected an integer >= 1, got '0'"},
           Case{"--backend slurm --slurm.time 1h", "--slurm.time: expected a Slurm time limit"},
           Case{"--backend slurm --slurm.extra \"'--x\"",
                "--slurm.extra: unclosed single quote in ''--x'"},
           Case{"--slurm.partition p", "--slurm.partition: only with --backend slurm"},
           Case{"--no-wait", "--no-wait: only with --backend slurm"},
           Case{"--backend slurm --jobs 2",
                "--jobs: not with --backend slurm (use --slurm.max-parallel N)"},
           Case{"--backend slurm --no-wait --collect",
                "sweep: give at most one of --dry-run, --report-only, --collect, --no-wait"},
       }) {
    const auto r = run_swarmdrive("sweep " + quote(file) + " --out " + quote(out) + " " + c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find("swarmdrive: error: " + c.message), std::string::npos) << c.args << "\n"
                                                                                << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  for (const auto& [body, message] : std::vector<std::pair<std::string, std::string>>{
           {"[slurm]\nmax_parallel = 0\n", ": slurm.max_parallel: expected an integer >= 1"},
           {"[slurm]\nnodes = 2\n", ": slurm.nodes: unknown Slurm option"},
           {"[slurm]\ntime = soon\n", ": slurm.time: expected a Slurm time limit"},
       }) {
    const std::string bad = s.write("sweeps/bad.ini", "[sweep]\nscenarios = ../tiny.ini\n" + body);
    const auto r = run_swarmdrive("sweep " + quote(bad) + " --out " + quote(out) + " --dry-run");
    EXPECT_EQ(r.code, 2) << body;
    EXPECT_NE(r.err.find(bad + message), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(s.path("slurm/sbatch.log")));
}

}  // namespace
