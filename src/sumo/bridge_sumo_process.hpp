#pragma once
/// detail::SumoProcess: the `sumo`/`sumo-gui` child process that the libtraci Bridge talks to,
/// started with Boost.Process.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "swarmdrive/sumo/start_error.hpp"

namespace swarmdrive::sumo::detail {

/// A `sumo`/`sumo-gui` child process serving TraCI on a local port (--remote-port). Its output
/// (stdout and stderr) goes to a temporary file, so that a failed start can quote SUMO's
/// "Error:" lines and a bad input fails as soon as SUMO exits instead of after libtraci's
/// connection retries. The child gets SIGTERM if this process dies. `sumo_home` (if not empty) is
/// set as SUMO_HOME in the child's environment only.
class SumoProcess {
 public:
  /// Starts cmd + {"--remote-port", port} (SimulationError if it cannot be executed).
  SumoProcess(const std::vector<std::string>& cmd, int port, std::string cmdline,
              const std::string& sumo_home);
  ~SumoProcess();  ///< waits up to 5 s for SUMO to exit (it does after Simulation::close), then
                   ///< kills it
  SumoProcess(const SumoProcess&) = delete;
  SumoProcess& operator=(const SumoProcess&) = delete;

  int port() const { return port_; }
  bool running();
  /// SUMO has exited and its output says its TraCI port was taken (it bound after us).
  bool port_was_taken();

  /// The failed start to throw: StartError with reason "<what>[: SUMO exited (...) (SUMO: <its
  /// errors>)]", after giving SUMO up to 3 s to exit.
  StartError failure(const std::string& what);

  /// A local TCP port the kernel considers free now (bound to port 0, read back, released):
  /// SUMO may still lose it to another process before it binds (then port_was_taken()).
  static int free_port();

 private:
  std::string output() const;

  struct Child;  ///< boost::process::child (kept out of this header)
  std::string cmdline_;
  std::FILE* log_ = nullptr;
  int port_ = 0;
  std::unique_ptr<Child> child_;
  std::string exit_text_;
};

}  // namespace swarmdrive::sumo::detail
