// The child-process helper (common/child_process.hpp): exec failures reported to the parent,
// redirected streams, the process group, signal dispositions and mask set for the child.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <string>
#include <vector>

#include "swarmdrive/common/child_process.hpp"
#include "swarmdrive/common/exit_code.hpp"

namespace {

namespace process = swarmdrive::process;

/// Everything readable from `fd` until it closes.
std::string read_all(int fd) {
  std::string s;
  char buf[256];
  ssize_t n = 0;
  while ((n = ::read(fd, buf, sizeof buf)) > 0) s.append(buf, static_cast<std::size_t>(n));
  return s;
}

/// A pipe whose ends close with the object.
struct Pipe {
  int fd[2] = {-1, -1};
  Pipe() { EXPECT_EQ(::pipe2(fd, O_CLOEXEC), 0); }
  ~Pipe() {
    close_write();
    if (fd[0] >= 0) ::close(fd[0]);
  }
  void close_write() {
    if (fd[1] >= 0) ::close(fd[1]);
    fd[1] = -1;
  }
};

/// Restores a signal's disposition and its place in the mask when the test ends.
class SignalState {
 public:
  explicit SignalState(int sig) : sig_(sig) {
    ::sigaction(sig, nullptr, &old_action_);
    ::pthread_sigmask(SIG_SETMASK, nullptr, &old_mask_);
  }
  ~SignalState() {
    ::sigaction(sig_, &old_action_, nullptr);
    ::pthread_sigmask(SIG_SETMASK, &old_mask_, nullptr);
  }

 private:
  int sig_;
  struct sigaction old_action_ {};
  sigset_t old_mask_{};
};

TEST(ChildProcess, RunsTheProgramWithItsArgumentsAndReportsItsExitCode) {
  const process::Spawned c = process::spawn({"/bin/sh", "-c", "exit \"$0\"", "7"});
  ASSERT_GT(c.pid, 0);
  EXPECT_EQ(c.error, 0);
  EXPECT_EQ(process::exit_code_of_status(process::wait_for(c.pid)), 7);
}

TEST(ChildProcess, AnExecFailureReachesTheParentAndTheChildExits127WithItsMessage) {
  Pipe err;
  process::SpawnOptions o;
  o.stderr_fd = err.fd[1];
  o.exec_failure_message = "test: cannot execute: ";
  const process::Spawned c = process::spawn({"/nonexistent/program"}, o);
  err.close_write();
  ASSERT_GT(c.pid, 0);
  EXPECT_EQ(c.error, ENOENT);
  EXPECT_EQ(read_all(err.fd[0]),
            std::string("test: cannot execute: ") + std::strerror(ENOENT) + "\n");
  EXPECT_EQ(process::exit_code_of_status(process::wait_for(c.pid)),
            swarmdrive::to_int(swarmdrive::ExitCode::kNotStarted));
}

TEST(ChildProcess, StreamsGoWhereTheOptionsSayAndStdinCanBeNull) {
  Pipe out;
  Pipe err;
  process::SpawnOptions o;
  o.stdin_null = true;
  o.stdout_fd = out.fd[1];
  o.stderr_fd = err.fd[1];
  // With stdin from /dev/null, cat copies nothing; then one line to each stream.
  const process::Spawned c =
      process::spawn({"/bin/sh", "-c", "cat; echo to-out; echo to-err >&2"}, o);
  out.close_write();
  err.close_write();
  ASSERT_GT(c.pid, 0);
  EXPECT_EQ(read_all(out.fd[0]), "to-out\n");
  EXPECT_EQ(read_all(err.fd[0]), "to-err\n");
  EXPECT_EQ(process::exit_code_of_status(process::wait_for(c.pid)), 0);
}

TEST(ChildProcess, OwnProcessGroupMakesTheChildItsLeader) {
  Pipe out;
  process::SpawnOptions o;
  o.own_process_group = true;
  o.stdout_fd = out.fd[1];
  const process::Spawned c = process::spawn({"/bin/sh", "-c", "exec sleep 30"}, o);
  out.close_write();
  ASSERT_GT(c.pid, 0);
  EXPECT_EQ(::getpgid(c.pid), c.pid);
  EXPECT_NE(::getpgid(c.pid), ::getpgrp());
  ASSERT_EQ(::killpg(c.pid, SIGKILL), 0);
  EXPECT_EQ(process::exit_code_of_status(process::wait_for(c.pid)), -SIGKILL);
}

TEST(ChildProcess, DefaultSignalsUndoesAnIgnoredSignal) {
  const SignalState keep(SIGINT);
  ASSERT_NE(::signal(SIGINT, SIG_IGN), SIG_ERR);
  // A shell cannot undo an ignored signal itself: with it inherited, kill -INT $$ does nothing.
  const std::vector<std::string> argv = {"/bin/sh", "-c", "kill -INT $$; exit 0"};
  const process::Spawned inherited = process::spawn(argv);
  ASSERT_GT(inherited.pid, 0);
  EXPECT_EQ(process::exit_code_of_status(process::wait_for(inherited.pid)), 0);
  process::SpawnOptions o;
  o.default_signals = true;
  const process::Spawned reset = process::spawn(argv, o);
  ASSERT_GT(reset.pid, 0);
  EXPECT_EQ(process::exit_code_of_status(process::wait_for(reset.pid)), -SIGINT);
}

TEST(ChildProcess, TheChildGetsTheGivenSignalMask) {
  const SignalState keep(SIGUSR1);
  sigset_t usr1;
  sigemptyset(&usr1);
  sigaddset(&usr1, SIGUSR1);
  ASSERT_EQ(::pthread_sigmask(SIG_BLOCK, &usr1, nullptr), 0);
  // Blocked (inherited mask): the signal stays pending and the shell exits normally.
  const std::vector<std::string> argv = {"/bin/sh", "-c", "kill -USR1 $$; exit 0"};
  const process::Spawned inherited = process::spawn(argv);
  ASSERT_GT(inherited.pid, 0);
  EXPECT_EQ(process::exit_code_of_status(process::wait_for(inherited.pid)), 0);
  sigset_t none;
  sigemptyset(&none);
  process::SpawnOptions o;
  o.signal_mask = &none;
  const process::Spawned unblocked = process::spawn(argv, o);
  ASSERT_GT(unblocked.pid, 0);
  EXPECT_EQ(process::exit_code_of_status(process::wait_for(unblocked.pid)), -SIGUSR1);
}

TEST(ChildProcess, NoArgumentsIsRefusedWithoutAChild) {
  const process::Spawned c = process::spawn({});
  EXPECT_EQ(c.pid, -1);
  EXPECT_EQ(c.error, EINVAL);
}

}  // namespace
