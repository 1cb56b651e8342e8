#pragma once
/// sumo::StartError: SUMO did not start with the inputs it was given (a malformed or inconsistent
/// network, route or configuration file, an option it does not know, ...). The co-simulation
/// reports it as invalid input naming the scenario (exit code 2); every other failure of the
/// Bridge stays a SimulationError (exit code 3). Decided by the type, never by message text.
#include <string>

#include "swarmdrive/common/error.hpp"

namespace swarmdrive::sumo {

class StartError : public SimulationError {
 public:
  /// what(): "sumo: Simulation::start failed: <reason>; command line: <command_line>".
  StartError(std::string reason, std::string command_line)
      : SimulationError("sumo: Simulation::start failed: " + reason +
                        "; command line: " + command_line),
        reason_(std::move(reason)),
        command_line_(std::move(command_line)) {}

  /// Why SUMO did not start: the client library's message and SUMO's own "Error:" lines (may
  /// span lines).
  const std::string& reason() const noexcept { return reason_; }
  /// SUMO's command line, quoted for a shell.
  const std::string& command_line() const noexcept { return command_line_; }

 private:
  std::string reason_;
  std::string command_line_;
};

}  // namespace swarmdrive::sumo
