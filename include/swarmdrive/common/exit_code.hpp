#pragma once
/// The exit codes of every swarmdrive command, defined once (docs/cli.md "Exit codes").
/// `run` maps its sim::Outcome to one of them (sim::exit_code); `plan` and `sweep` use the
/// general ones (0, 2, 3, 130); a child the sweep or `run --plots` forks exits 127 if its program
/// cannot be executed.

namespace swarmdrive {

/// Process exit codes (the values are part of the command-line interface: never renumber).
enum class ExitCode : int {
  kOk = 0,              ///< plan: planned; run: goal reached without violation; sweep: all ran
  kViolation = 1,       ///< run: collision or ego left the driving area
  kInvalidInput = 2,    ///< usage, options, scenario/config/snapshot files, SUMO's inputs
  kFailure = 3,         ///< internal or simulation failure; sweep: a job did not run
  kStuck = 4,           ///< run: the ego made no progress for --stuck-after seconds
  kGoalNotReached = 5,  ///< run: the run's end came before the ego reached its destination
  kNotStarted = 127,    ///< a child process could not execute its program (as a shell reports it)
  kInterrupted = 130,   ///< SIGINT/SIGTERM (128 + SIGINT, as a shell reports it)
};

/// The integer the process returns.
constexpr int to_int(ExitCode code) {
  return static_cast<int>(code);
}

/// True for the exit codes of a `run` that drove to an outcome — 0 completed, 1 violation, 4 stuck,
/// 5 goal_not_reached — and so wrote a complete summary.json (a sweep counts the job as run and
/// reads its outcome; only 0 reached the destination without a violation).
constexpr bool is_driving_outcome(int code) {
  return code == to_int(ExitCode::kOk) || code == to_int(ExitCode::kViolation) ||
         code == to_int(ExitCode::kStuck) || code == to_int(ExitCode::kGoalNotReached);
}

}  // namespace swarmdrive
