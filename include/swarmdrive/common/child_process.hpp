#pragma once
/// Starting child processes, for every command that runs another program (the sweep's jobs, the
/// Slurm client commands, `run --plots`): fork + execv with the child's standard streams, process
/// group, signal dispositions and mask set between the two; an exec failure is reported back to
/// the parent through a close-on-exec pipe. Only async-signal-safe calls run after fork, so it is
/// safe in a process with threads.
#include <signal.h>
#include <sys/types.h>

#include <string>
#include <vector>

namespace swarmdrive::process {

/// What the child gets besides its arguments. The defaults inherit everything.
struct SpawnOptions {
  bool stdin_null = false;  ///< stdin from /dev/null (false: inherited)
  int stdout_fd = -1;       ///< dup2'd onto stdout (-1: inherited)
  int stderr_fd = -1;       ///< dup2'd onto stderr (-1: inherited)
  /// A process group of its own (setpgid in child and parent, whichever runs first), so that
  /// killpg(pid, ...) reaches everything it starts.
  bool own_process_group = false;
  /// Dies with the parent (PR_SET_PDEATHSIG SIGTERM; exits at once if the parent is already gone).
  bool die_with_parent = false;
  bool default_signals = false;           ///< every signal's disposition back to SIG_DFL
  const sigset_t* signal_mask = nullptr;  ///< the child's signal mask (nullptr: inherited)
  /// If not null: on an exec failure the child writes "<this><strerror>\n" to its stderr before
  /// it exits with ExitCode::kNotStarted (127).
  const char* exec_failure_message = nullptr;
};

/// A started (or not started) child.
struct Spawned {
  pid_t pid = -1;  ///< > 0: a child exists and must be waited for (also when exec failed)
  int error = 0;   ///< errno of fork (pid -1) or of execv (pid > 0; the child exits 127); 0: ok
};

/// Runs argv[0] (a path: no PATH lookup) with `argv`; never throws.
Spawned spawn(const std::vector<std::string>& argv, const SpawnOptions& options = {});

/// waitpid(pid) until it returns (EINTR retried): the wait status, or -1 if it cannot be waited
/// for (errno set).
int wait_for(pid_t pid);

/// The exit code of a wait status: its exit code, -N if killed by signal N, -1 otherwise.
int exit_code_of_status(int status);

}  // namespace swarmdrive::process
