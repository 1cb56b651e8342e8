// Child processes (child_process.hpp).
#include "swarmdrive/common/child_process.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>

#include "swarmdrive/common/exit_code.hpp"

namespace swarmdrive::process {
namespace {

/// The child's side between fork and exec: async-signal-safe calls only. Never returns.
[[noreturn]] void exec_child(char* const* args, const SpawnOptions& o, pid_t parent, int err_fd) {
  if (o.own_process_group) ::setpgid(0, 0);
  if (o.die_with_parent) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(to_int(ExitCode::kNotStarted));
  }
  if (o.default_signals) {
    for (int sig = 1; sig < NSIG; ++sig) {
      if (sig != SIGKILL && sig != SIGSTOP) ::signal(sig, SIG_DFL);
    }
  }
  if (o.signal_mask != nullptr) ::pthread_sigmask(SIG_SETMASK, o.signal_mask, nullptr);
  if (o.stdin_null) {
    const int null_fd = ::open("/dev/null", O_RDONLY);
    if (null_fd >= 0) ::dup2(null_fd, 0);
  }
  if (o.stdout_fd >= 0) ::dup2(o.stdout_fd, 1);
  if (o.stderr_fd >= 0) ::dup2(o.stderr_fd, 2);
  ::execv(args[0], args);
  const int error = errno;
  if (o.exec_failure_message != nullptr) {
    const char* why = std::strerror(error);
    [[maybe_unused]] ssize_t n =
        ::write(2, o.exec_failure_message, std::strlen(o.exec_failure_message));
    n = ::write(2, why, std::strlen(why));
    n = ::write(2, "\n", 1);
  }
  [[maybe_unused]] const ssize_t n = ::write(err_fd, &error, sizeof error);
  ::_exit(to_int(ExitCode::kNotStarted));
}

}  // namespace

Spawned spawn(const std::vector<std::string>& argv, const SpawnOptions& options) {
  Spawned r;
  if (argv.empty()) {
    r.error = EINVAL;
    return r;
  }
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  int err_pipe[2];
  if (::pipe2(err_pipe, O_CLOEXEC) != 0) {
    r.error = errno;
    return r;
  }
  const pid_t parent = ::getpid();
  r.pid = ::fork();
  if (r.pid == 0) {
    ::close(err_pipe[0]);
    exec_child(args.data(), options, parent, err_pipe[1]);
  }
  const int fork_errno = errno;
  ::close(err_pipe[1]);
  if (r.pid < 0) {
    ::close(err_pipe[0]);
    r.error = fork_errno;
    return r;
  }
  if (options.own_process_group) ::setpgid(r.pid, r.pid);  // also in the child
  // The pipe closes at exec (nothing read) or carries execv's errno.
  int error = 0;
  ssize_t got = 0;
  while ((got = ::read(err_pipe[0], &error, sizeof error)) < 0 && errno == EINTR) {
  }
  ::close(err_pipe[0]);
  if (got == static_cast<ssize_t>(sizeof error)) r.error = error;
  return r;
}

int wait_for(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return status;
}

int exit_code_of_status(int status) {
  return WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? -WTERMSIG(status) : -1;
}

}  // namespace swarmdrive::process
