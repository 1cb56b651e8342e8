// sweep::run_grid: the process pool of a sweep (runner.hpp, docs/sweeps.md).
#include "swarmdrive/sweep/runner.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <ostream>

#include "swarmdrive/common/child_process.hpp"
#include "swarmdrive/common/error.hpp"
#include "swarmdrive/common/exit_code.hpp"
#include "swarmdrive/common/text.hpp"
#include "swarmdrive/sweep/files.hpp"
#include "swarmdrive/sweep/progress.hpp"
#include "swarmdrive/sweep/slurm.hpp"  // shell_quote

namespace swarmdrive::sweep {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

constexpr long kPollNs = 200'000'000;  ///< wake-up period for timeouts and the bar (0.2 s)

/// A running job.
struct Slot {
  std::size_t index = 0;
  pid_t pid = -1;
  Clock::time_point start;
  std::optional<Clock::time_point> term_sent;  ///< SIGTERM sent (timeout or interrupt)
  bool killed = false;                         ///< SIGKILL sent
  bool timed_out = false;
  bool interrupted = false;
};

double seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

/// Signals the sweep reacts to; blocked while it runs and taken with sigtimedwait.
sigset_t sweep_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGCHLD);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
  return set;
}

/// Blocks the sweep's signals for its lifetime and restores the old mask.
class SignalBlock {
 public:
  SignalBlock() {
    // SIGCHLD ignored (inherited) would reap the jobs before waitpid sees them.
    ::signal(SIGCHLD, SIG_DFL);
    const sigset_t set = sweep_signals();
    pthread_sigmask(SIG_BLOCK, &set, &old_);
  }
  ~SignalBlock() {
    // Take what is still pending (SIGCHLD of reaped children) before unblocking.
    const sigset_t set = sweep_signals();
    timespec zero{0, 0};
    while (sigtimedwait(&set, nullptr, &zero) > 0) {
    }
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }
  SignalBlock(const SignalBlock&) = delete;
  SignalBlock& operator=(const SignalBlock&) = delete;
  const sigset_t& old_mask() const { return old_; }

 private:
  sigset_t old_{};
};

/// Starts `argv` with stdout+stderr appended to `log_fd` and stdin from /dev/null, in a process
/// group of its own, dying with the sweep (PR_SET_PDEATHSIG). -1 if fork fails (errno set); a
/// program that cannot be executed writes why to its log and exits 127 (reaped as any job).
pid_t spawn(const std::vector<std::string>& argv, int log_fd, const sigset_t& child_mask) {
  process::SpawnOptions o;
  o.stdin_null = true;
  o.stdout_fd = log_fd;
  o.stderr_fd = log_fd;
  o.own_process_group = true;
  o.die_with_parent = true;
  o.default_signals = true;
  o.signal_mask = &child_mask;
  o.exec_failure_message = "sweep: cannot execute the job's program: ";
  const process::Spawned child = process::spawn(argv, o);
  if (child.pid < 0) errno = child.error;
  return child.pid;
}

void append_line(const std::string& path, const std::string& line) {
  std::ofstream(path, std::ios::app) << line << '\n';
}

}  // namespace

std::string job_dir(const std::string& out_dir, const Job& job) {
  return (fs::path(out_dir) / job.name).string();
}
std::string log_path(const std::string& out_dir, const Job& job) {
  return (fs::path(out_dir) / "logs" / (job.name + ".log")).string();
}
std::string record_path(const std::string& out_dir, const Job& job) {
  return (fs::path(out_dir) / "logs" / (job.name + ".json")).string();
}

std::vector<JobResult> resume_state(const Grid& grid, const RunnerOptions& options) {
  std::vector<JobResult> results(grid.jobs.size());
  for (std::size_t i = 0; i < grid.jobs.size(); ++i) {
    const Job& job = grid.jobs[i];
    const std::string dir = job_dir(options.out_dir, job);
    if (auto r = resumable_result(read_json_file(record_path(options.out_dir, job)),
                                  job.run_args(dir), dir)) {
      results[i] = std::move(*r);
    }
  }
  return results;
}

namespace {

/// One run of the pool: the jobs to do, the running ones, and what they gave.
class Pool {
 public:
  Pool(const Grid& grid, const RunnerOptions& options, std::ostream& progress_os)
      : grid_(grid), options_(options) {
    outcome_.results = resume_state(grid, options);
    for (std::size_t i = 0; i < grid.jobs.size(); ++i) {
      if (outcome_.results[i].status != Status::ok) todo_.push_back(i);
    }
    update();
    progress_.emplace(progress_os, grid.jobs.size(), grid.jobs.size() - todo_.size(),
                      options.progress_bar);
  }

  RunOutcome run() {
    const SignalBlock block;
    const sigset_t signals = sweep_signals();
    while (true) {
      // Start jobs while there is room (none once interrupted).
      while (interrupts_ == 0 && next_ < todo_.size() &&
             static_cast<int>(running_.size()) < options_.jobs) {
        start(todo_[next_++], block.old_mask());
      }
      if (running_.empty() && (interrupts_ > 0 || next_ == todo_.size())) break;
      timespec wait{0, kPollNs};
      siginfo_t info{};
      const int sig = sigtimedwait(&signals, &info, &wait);
      if (sig == SIGINT || sig == SIGTERM || sig == SIGHUP) interrupt();
      reap();
      check_timeouts();
      progress_->tick(running());
    }
    progress_->close();
    update();
    return std::move(outcome_);
  }

 private:
  int running() const { return static_cast<int>(running_.size()); }
  void update() {
    if (options_.on_update) options_.on_update(outcome_.results);
  }
  std::string dir_of(const Job& job) const { return job_dir(options_.out_dir, job); }

  /// Starts job `i`: a fresh job folder, its record ("running") and its log with the command.
  void start(std::size_t i, const sigset_t& child_mask) {
    const Job& job = grid_.jobs[i];
    const std::string dir = dir_of(job);
    const std::string log = log_path(options_.out_dir, job);
    std::vector<std::string> argv = job.run_args(dir);
    const nlohmann::json record = job_record(job, argv, "running", nullptr);
    argv.insert(argv.begin(), options_.executable);
    std::error_code ec;
    fs::remove_all(dir, ec);  // a stale summary.json must never pass for this run's
    fs::create_directories(fs::path(log).parent_path(), ec);
    write_file_atomic(record_path(options_.out_dir, job), record.dump(2) + '\n');
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw Error(log + ": cannot open for writing (" + std::strerror(errno) + ")");
    std::string header = "# swarmdrive sweep job " + job.name + "\n# command:";
    for (const std::string& a : argv) {
      header += ' ';
      header += shell_quote(a);
    }
    header += "\n";
    [[maybe_unused]] const ssize_t n = ::write(fd, header.data(), header.size());
    Slot slot;
    slot.index = i;
    slot.start = Clock::now();
    slot.pid = spawn(argv, fd, child_mask);
    const int fork_errno = errno;
    ::close(fd);
    if (slot.pid < 0)
      throw Error("cannot start a job (fork: " + std::string(std::strerror(fork_errno)) + ")");
    running_.emplace(slot.pid, slot);
    progress_->started(job, running());
  }

  void terminate(Slot& s, bool timeout) {
    if (s.term_sent) return;
    ::killpg(s.pid, SIGTERM);
    s.term_sent = Clock::now();
    (timeout ? s.timed_out : s.interrupted) = true;
  }

  /// SIGINT/SIGTERM/SIGHUP: the first stops the running jobs (SIGTERM), the next kills them.
  void interrupt() {
    ++interrupts_;
    outcome_.interrupted = true;
    if (interrupts_ == 1) {
      progress_->note("sweep: interrupted: stopping " + std::to_string(running_.size()) +
                          " running job(s) (SIGTERM; again to kill them at once)",
                      running());
      for (auto& [pid, s] : running_) terminate(s, false);
    } else {
      for (auto& [pid, s] : running_) {
        ::killpg(pid, SIGKILL);
        s.killed = true;
      }
    }
  }

  /// Reaps every child that ended and records its result.
  void reap() {
    int status = 0;
    pid_t pid = 0;
    while ((pid = ::waitpid(-1, &status, WNOHANG)) > 0) {
      const auto it = running_.find(pid);
      if (it == running_.end()) continue;
      const Slot s = it->second;
      running_.erase(it);
      ::killpg(pid, SIGKILL);  // whatever the job left behind in its group
      record(s, status);
    }
  }

  /// The result of the ended job `s` (wait status `status`): its record, log line and progress.
  void record(const Slot& s, int status) {
    const Job& job = grid_.jobs[s.index];
    JobResult r;
    r.wall_s = std::round(seconds(Clock::now() - s.start) * 100.0) / 100.0;
    r.exit_code = exit_code_of(status);
    r.summary = read_summary(dir_of(job));
    r.status = classify(status, s.timed_out, s.interrupted, r.summary);
    outcome_.results[s.index] = r;
    write_file_atomic(
        record_path(options_.out_dir, job),
        job_record(job, job.run_args(dir_of(job)), to_string(r.status), &r).dump(2) + '\n');
    append_line(
        log_path(options_.out_dir, job),
        std::string("# sweep: ") + to_string(r.status) + ", exit code " +
            std::to_string(*r.exit_code) + ", " + text::format_number(r.wall_s) + " s" +
            (s.timed_out ? " (timeout after " + text::format_number(options_.timeout_s) + " s)"
                         : ""));
    progress_->finished(job, r, running());
    update();
  }

  /// Timeouts (SIGTERM) and the SIGKILL escalation after the grace period.
  void check_timeouts() {
    const Clock::time_point now = Clock::now();
    for (auto& [p, s] : running_) {
      if (options_.timeout_s > 0.0 && !s.term_sent && seconds(now - s.start) > options_.timeout_s) {
        progress_->note("sweep: " + grid_.jobs[s.index].name + ": timeout after " +
                            format_duration(options_.timeout_s) + ", terminating it",
                        running());
        terminate(s, true);
      }
      if (s.term_sent && !s.killed && seconds(now - *s.term_sent) > options_.kill_grace_s) {
        ::killpg(p, SIGKILL);
        s.killed = true;
      }
    }
  }

  const Grid& grid_;
  const RunnerOptions& options_;
  RunOutcome outcome_;
  std::vector<std::size_t> todo_;
  std::optional<Progress> progress_;
  std::map<pid_t, Slot> running_;
  std::size_t next_ = 0;
  int interrupts_ = 0;
};

}  // namespace

RunOutcome run_grid(const Grid& grid, const RunnerOptions& options, std::ostream& progress_os) {
  return Pool(grid, options, progress_os).run();
}

}  // namespace swarmdrive::sweep
