// Running the Slurm client commands and capturing their output (command.hpp).
#include "swarmdrive/sweep/command.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "swarmdrive/common/child_process.hpp"
#include "swarmdrive/common/text.hpp"

namespace swarmdrive::sweep {
namespace fs = std::filesystem;

std::string find_program(const std::string& name) {
  if (name.empty()) return {};
  if (name.find('/') != std::string::npos) return ::access(name.c_str(), X_OK) == 0 ? name : "";
  const char* path = std::getenv("PATH");
  for (const std::string& dir : text::split(path != nullptr ? path : "/usr/bin:/bin", ':')) {
    if (dir.empty()) continue;
    const std::string candidate = (fs::path(dir) / name).string();
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec) && ::access(candidate.c_str(), X_OK) == 0) {
      return candidate;
    }
  }
  return {};
}

namespace {

using Clock = std::chrono::steady_clock;

/// Reads `out_fd` and `err_fd` into r.out and r.err until both close; kills `pid` (SIGKILL) at
/// `deadline`. Closes both descriptors.
void drain(pid_t pid, int out_fd, int err_fd, Clock::time_point deadline, CommandOutput& r) {
  std::array<pollfd, 2> fds{{{out_fd, POLLIN, 0}, {err_fd, POLLIN, 0}}};
  std::array<std::string*, 2> sinks{&r.out, &r.err};
  int open_fds = 2;
  std::array<char, 4096> buf{};
  while (open_fds > 0) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) {
      ::kill(pid, SIGKILL);
      r.timed_out = true;
      break;
    }
    const int n = ::poll(fds.data(), fds.size(), static_cast<int>(std::min<long>(left, 200)));
    if (n < 0 && errno != EINTR) break;
    for (std::size_t i = 0; i < fds.size(); ++i) {
      if (fds[i].fd < 0 || (fds[i].revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
      const ssize_t got = ::read(fds[i].fd, buf.data(), buf.size());
      if (got > 0) {
        sinks[i]->append(buf.data(), static_cast<std::size_t>(got));
      } else if (got == 0 || errno != EINTR) {
        ::close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
      }
    }
  }
  for (const pollfd& p : fds) {
    if (p.fd >= 0) ::close(p.fd);
  }
}

}  // namespace

CommandOutput run_command(const std::vector<std::string>& argv, double timeout_s) {
  CommandOutput r;
  if (argv.empty()) return r;
  const std::string program = find_program(argv[0]);
  if (program.empty()) {
    r.err = "not found on PATH";
    return r;
  }
  int out_pipe[2];
  int err_pipe[2];
  if (::pipe2(out_pipe, O_CLOEXEC) != 0) return r;
  if (::pipe2(err_pipe, O_CLOEXEC) != 0) {
    ::close(out_pipe[0]);
    ::close(out_pipe[1]);
    return r;
  }
  // SIGCHLD ignored (inherited, e.g. from a launcher that set SIG_IGN) makes the kernel reap the
  // child itself, and waitpid fails: a submitted array would read as a failed sbatch. The
  // default disposition also ignores SIGCHLD but leaves the child for waitpid.
  struct sigaction chld {};
  if (::sigaction(SIGCHLD, nullptr, &chld) == 0 && chld.sa_handler == SIG_IGN) {
    ::signal(SIGCHLD, SIG_DFL);
  }
  std::vector<std::string> args = argv;
  args[0] = program;
  sigset_t none;
  sigemptyset(&none);
  process::SpawnOptions o;
  o.stdin_null = true;
  o.stdout_fd = out_pipe[1];
  o.stderr_fd = err_pipe[1];
  o.default_signals = true;
  o.signal_mask = &none;
  const process::Spawned child = process::spawn(args, o);
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  if (child.error != 0) {
    ::close(out_pipe[0]);
    ::close(err_pipe[0]);
    if (child.pid > 0) process::wait_for(child.pid);  // exec failed: the child exits 127
    r.err = std::strerror(child.error);
    return r;
  }
  r.started = true;
  const Clock::time_point deadline =
      Clock::now() + std::chrono::milliseconds(static_cast<long>(timeout_s * 1000.0));
  drain(child.pid, out_pipe[0], err_pipe[0], deadline, r);
  r.exit_code = process::exit_code_of_status(process::wait_for(child.pid));
  return r;
}

std::string describe_failure(const std::vector<std::string>& argv, const CommandOutput& r) {
  const std::string name = argv.empty() ? std::string("command") : argv[0];
  if (!r.started) return name + ": cannot run it (" + r.err + ")";
  if (r.timed_out) return name + ": no answer (killed after its time limit)";
  std::string line(text::trim(std::string_view(r.err).substr(0, r.err.find('\n'))));
  if (line.empty()) line = text::trim(std::string_view(r.out).substr(0, r.out.find('\n')));
  return name + ": exit code " + std::to_string(r.exit_code) + (line.empty() ? "" : ": " + line);
}

}  // namespace swarmdrive::sweep
