#pragma once
/// Helpers of the Bridge implementations that need no SUMO header: SUMO exceptions turned into
/// SimulationError, the command line checked and quoted, SUMO's "Error:" lines picked from its
/// output, SUMO_HOME for SUMO's XML schemas.
#include <string>
#include <string_view>
#include <vector>

#include "swarmdrive/sumo/bridge.hpp"

namespace swarmdrive::sumo::detail {

/// Rethrows the exception in flight as SimulationError "sumo: <call>(<id>): <SUMO message>".
/// swarmdrive's own errors pass unchanged. SUMO throws libsumo::TraCIException for bad requests
/// and ProcessError/FatalError (std::runtime_error) or libsumo::FatalTraCIError for failures.
[[noreturn]] void rethrow_as_simulation_error(std::string_view call, std::string_view id);

/// Runs f(), translating every SUMO exception (see rethrow_as_simulation_error).
template <class F>
decltype(auto) guarded(std::string_view call, std::string_view id, F&& f) {
  try {
    return f();
  } catch (...) {
    rethrow_as_simulation_error(call, id);
  }
}

/// The SUMO command line of a Bridge: binary ("sumo" or "sumo-gui") + Options::args.
struct StartCommand {
  std::vector<std::string> cmd;
  std::string cmdline;  ///< cmd joined for messages (arguments with spaces quoted)
};

/// The command line of `options`, after checking that every file named after -c/-n/-r/-a (or
/// their long forms) exists (InputError otherwise). Paths are checked as given, i.e. relative to
/// the current directory, as SUMO resolves them.
StartCommand start_command(const Bridge::Options& options);

/// Rethrows the exception in flight of a failed start: swarmdrive's errors unchanged, others as
/// StartError(<what>, cmdline).
[[noreturn]] void rethrow_start_failure(const std::string& cmdline);

/// Simulation::close() of the API (libsumo::Simulation or libtraci::Simulation), anything it
/// throws swallowed: closing a simulation that failed mid-step (or mid-start) may throw again,
/// and there is nothing left to do then.
template <class Simulation>
void close_quietly() noexcept {
  try {
    Simulation::close();
  } catch (...) {
  }
}

/// The "Error: ..." lines of SUMO's output and their indented continuations, joined by "; ".
std::string sumo_error_lines(const std::string& text);

/// Without SUMO_HOME, SUMO validates XML against schemas it tries to download (no network
/// here: "invalid document structure"); Debian installs them under /usr/share/sumo. The value
/// SUMO should see: the environment's SUMO_HOME if set, else Debian's, else "" (none).
std::string sumo_home_for_schemas();

}  // namespace swarmdrive::sumo::detail
