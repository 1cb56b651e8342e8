#pragma once
/// `swarmdrive run`: one scenario co-simulated with SUMO (docs/cli.md).
#include <string>
#include <vector>

namespace swarmdrive::cli {

/// Runs the command with the arguments after "run"; returns the exit code (0 completed, 1 safety
/// violation, 3 simulation failure, 130 interrupted). Invalid input throws InputError (exit 2).
int run_scenario_command(const std::vector<std::string>& args);

/// The usage lines of `run`, for the top-level help.
const char* run_usage();

}  // namespace swarmdrive::cli
