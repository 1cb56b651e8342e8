#pragma once
// Helpers of the sweep CLI tests (sweep_cli_test.cpp, sweep_slurm_cli_test.cpp): a tiny scenario,
// a fake `swarmdrive run` (the SWARMDRIVE_SWEEP_CHILD hook), jobs.csv cells, environment variables.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "swarmdrive/sweep/results.hpp"
#include "test_support.hpp"

namespace swarmdrive::test::sweep {

namespace fs = std::filesystem;
using swarmdrive::sweep::parse_table;
using swarmdrive::sweep::Table;
using Scratch = swarmdrive::test::ScratchDir;

/// Starts `swarmdrive ARGS...` as a child process with its stderr written to `stderr_path`
/// (discarded if empty) and the signals `ignored` set to SIG_IGN (as a launcher may leave them),
/// for tests that signal a running sweep; the caller waits for it (exit_status). Returns the
/// child's pid (< 0: fork failed).
inline pid_t spawn_swarmdrive(const std::vector<std::string>& args,
                              const std::string& stderr_path = "",
                              const std::vector<int>& ignored = {}) {
  std::vector<char*> argv{const_cast<char*>(SWARMDRIVE_BINARY)};
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const char* err = stderr_path.empty() ? "/dev/null" : stderr_path.c_str();
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(err, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) ::dup2(fd, 2);
    for (const int sig : ignored) ::signal(sig, SIG_IGN);
    ::execv(SWARMDRIVE_BINARY, argv.data());
    ::_exit(127);
  }
  return pid;
}

/// Longest a test waits (s) for a child to reach a state or to end: far more than a loaded
/// machine needs, only so that a child that never gets there fails the test instead of hanging.
/// Measured: the Slurm interrupt test took 28 s in all, the local one 30 s, at nice 15 next to
/// 4 CPU burners on 2 cores; a 60 s wait left little more than a factor 2 for a machine loaded
/// worse. Two such waits stay below ctest's 300 s TIMEOUT, so the test's own message (with the
/// child's stderr) is what reports a hang.
constexpr int kChildDeadlineS = 120;

/// Polls `reached` (every 20 ms) until it holds; false after kChildDeadlineS.
template <class P>
bool eventually(P&& reached) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(kChildDeadlineS);
  while (!reached()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

/// The child's wait status once it ended; nullopt (and the child killed and reaped) if it still
/// ran after kChildDeadlineS.
inline std::optional<int> exit_status(pid_t pid) {
  int status = 0;
  if (eventually([&] { return ::waitpid(pid, &status, WNOHANG) == pid; })) return status;
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  return std::nullopt;
}

/// Sends SIGINT to the child `pid` once `ready` holds and returns its wait status once it ended.
/// nullopt (a test failure showing the child's stderr, `err_path`; the child killed) if it never
/// got ready or still ran kChildDeadlineS after the signal.
template <class P>
std::optional<int> interrupt_when(pid_t pid, const std::string& err_path, P&& ready) {
  if (!eventually(ready)) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    ADD_FAILURE() << "the child never got ready for SIGINT; its stderr:\n" << slurp(err_path);
    return std::nullopt;
  }
  ::kill(pid, SIGINT);
  const std::optional<int> status = exit_status(pid);
  if (!status) ADD_FAILURE() << "still running after SIGINT; stderr:\n" << slurp(err_path);
  return status;
}

/// A tiny, fast scenario in `s`: the straight test net, the ego alone, 2 s, a small swarm.
inline std::string tiny_scenario(const Scratch& s) {
  s.write("ego.rou.xml",
          "<routes>\n  <vType id=\"ego_type\" vClass=\"passenger\" length=\"4.50\" "
          "width=\"1.80\" minGap=\"2.00\" accel=\"2.6\" decel=\"4.5\" sigma=\"0\" "
          "maxSpeed=\"13.9\"/>\n  <route id=\"r\" edges=\"east\"/>\n  <vehicle id=\"ego\" "
          "type=\"ego_type\" route=\"r\" depart=\"0.00\" departLane=\"1\" departPos=\"10.00\" "
          "departSpeed=\"max\"/>\n</routes>\n");
  s.write("traffic/tiny.0.rou.xml", "<routes/>\n");
  s.write("traffic/tiny.5.rou.xml", "<routes/>\n");
  return s.write("tiny.ini", "[sim]\nnet = " + std::string(SWARMDRIVE_SOURCE_DIR) +
                                 "/sumo_nets/straight_test/straight_test.net.xml\n"
                                 "routes = ego.rou.xml\nstep_length = 0.05\nduration = 2\n"
                                 "seed = 1\n\n[ego]\nid = ego\ngoal_edge = east\n"
                                 "desired_speed = 13.9\n\n[traffic]\ndensity = 0\n"
                                 "routes = traffic/tiny.{density}.rou.xml\n\n[planner]\n"
                                 "particles = 20\niterations = 10\n");
}

inline Table read_jobs(const std::string& out) {
  return parse_table(slurp(fs::path(out) / "jobs.csv"));
}

inline std::string cell(const Table& t, std::size_t row, const std::string& column) {
  const int c = t.column(column);
  return c < 0 || row >= t.rows.size() ? "<none>" : t.rows[row][c];
}

inline fs::file_time_type mtime(const std::string& p) {
  return fs::last_write_time(p);
}

/// Sets an environment variable for the lifetime of the object (then restores it).
class EnvVar {
 public:
  EnvVar(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name); old != nullptr) old_ = old;
    had_ = std::getenv(name) != nullptr;
    ::setenv(name, value.c_str(), 1);
  }
  ~EnvVar() {
    if (had_) {
      ::setenv(name_, old_.c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }
  EnvVar(const EnvVar&) = delete;
  EnvVar& operator=(const EnvVar&) = delete;

 private:
  const char* name_;
  std::string old_;
  bool had_ = false;
};

/// A fake `swarmdrive run`: behaves by its --seed (1 ok, 2 crash, 3 hang, 4 exit 3, 5 hang
/// ignoring SIGTERM, 6 collision with exit 1, 7 exit 0 without summary, 8 wait for SIGTERM and
/// end as interrupted; with FAKE_RUN_QUICK set, the hanging seeds 3, 5 and 8 behave as 1). Writes
/// summary.json like the recorder (tmp + rename).
inline std::string fake_child(const Scratch& s) {
  const std::string path = s.write(
      "fake_run.sh",
      "#!/bin/sh\nout=; seed=\nwhile [ $# -gt 0 ]; do\n  case \"$1\" in\n"
      "    --out) out=$2; shift;;\n    --seed) seed=$2; shift;;\n  esac\n  shift\ndone\n"
      "mkdir -p \"$out\"\n"
      "if [ -n \"$FAKE_RUN_QUICK\" ]; then case \"$seed\" in 3|5|8) seed=1;; esac; fi\n"
      "summary() {\n  printf '{\"outcome\": \"%s\", \"goal_reached\": true, \"collisions\": %s, "
      "\"mean_speed_mps\": 10.5, \"min_clearance_m\": 1.25, \"plan_ms\": {\"p50\": 1.5, "
      "\"p99\": 2.5}, \"sumo_version\": \"SUMO fake\"}\\n' \"$1\" \"$2\" > "
      "\"$out/summary.json.tmp\"\n"
      "  mv \"$out/summary.json.tmp\" \"$out/summary.json\"\n}\n"
      "echo \"fake run seed $seed\"\n"
      "case \"$seed\" in\n"
      "  1) summary completed 0; exit 0;;\n"
      "  2) kill -SEGV $$;;\n"
      "  3) touch \"$out/started\"; exec sleep 1000;;\n"
      "  4) echo 'error: bad' >&2; exit 3;;\n"
      "  5) trap '' TERM; touch \"$out/started\"; sleep 1000;;\n"
      "  6) summary collision 1; exit 1;;\n"
      "  7) exit 0;;\n"
      "  8) trap 'summary interrupted 0; exit 130' TERM; touch \"$out/started\"; sleep 1000 & "
      "wait;;\n"
      "esac\n");
  fs::permissions(path, fs::perms::owner_all);
  return path;
}

}  // namespace swarmdrive::test::sweep
