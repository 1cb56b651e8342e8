#pragma once
/// Runs an external program (the Slurm client commands) and captures what it prints: argv[0]
/// looked up on PATH, stdin from /dev/null, default signal handling and mask in the child, a
/// wall-clock limit after which it is killed.
#include <string>
#include <vector>

namespace swarmdrive::sweep {

struct CommandOutput {
  bool started = false;    ///< false: the program was not found on PATH or could not be spawned
  int exit_code = -1;      ///< its exit code; -N if killed by signal N (-9 after the time limit)
  bool timed_out = false;  ///< killed after `timeout_s`
  std::string out;         ///< stdout
  std::string err;         ///< stderr
};

/// The absolute path of `name` on PATH (or `name` itself if it holds a '/' and is executable);
/// "" if there is none.
std::string find_program(const std::string& name);

/// Runs `argv` (argv[0] found with find_program) and waits for it, at most `timeout_s` seconds
/// (SIGKILL after that). Never throws for the program's own failures. An ignored SIGCHLD
/// (SIG_IGN, inherited) is set back to its default first, so that waitpid sees the child.
CommandOutput run_command(const std::vector<std::string>& argv, double timeout_s = 60.0);

/// "sbatch: error: ..." — the command's first stderr line (or why it did not start), for messages.
std::string describe_failure(const std::vector<std::string>& argv, const CommandOutput& r);

}  // namespace swarmdrive::sweep
