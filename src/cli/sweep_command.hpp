#pragma once
/// `swarmdrive sweep`: runs a grid of scenarios × densities × seeds × drivers × key values as
/// `swarmdrive run` child processes (docs/sweeps.md).
#include <string>
#include <vector>

namespace swarmdrive::cli {

/// Runs the command with the arguments after "sweep"; returns the exit code (0 every job ran,
/// 3 some job could not run, 130 interrupted). Invalid input throws InputError (exit 2).
int sweep_command(const std::vector<std::string>& args);

/// The usage lines of `sweep`, for the top-level help.
const char* sweep_usage();

}  // namespace swarmdrive::cli
