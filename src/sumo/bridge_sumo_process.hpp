#pragma once
/// detail::SumoProcess: the `sumo`/`sumo-gui` child process that the libtraci Bridge talks to.
#include <sys/types.h>

#include <cstdio>
#include <string>
#include <vector>

namespace swarmdrive::sumo::detail {

/// A `sumo`/`sumo-gui` child process serving TraCI on a free local port (--remote-port). Its
/// output goes to a temporary file, so that a failed start can quote SUMO's "Error:" lines and a
/// bad input fails as soon as SUMO exits instead of after libtraci's connection retries. The
/// child gets SIGTERM if this process dies. `sumo_home` (if not empty) is set as SUMO_HOME in the
/// child's environment only.
class SumoProcess {
 public:
  SumoProcess(const std::vector<std::string>& cmd, std::string cmdline,
              const std::string& sumo_home);
  ~SumoProcess();  ///< waits up to 5 s for SUMO to exit (it does after Simulation::close), then
                   ///< kills it
  SumoProcess(const SumoProcess&) = delete;
  SumoProcess& operator=(const SumoProcess&) = delete;

  int port() const { return port_; }

  /// "sumo: Simulation::start failed: <what>[: SUMO exited (...) (SUMO: <its errors>)]; command
  /// line: ...", after giving SUMO up to 3 s to exit.
  std::string failure(const std::string& what);

  /// Returns once SUMO listens on port() (it does after loading its inputs); throws
  /// SimulationError with SUMO's error lines if it exits first or timeout_s passes.
  void wait_until_listening(double timeout_s);

 private:
  bool running();
  bool listening() const;
  std::string output() const;

  std::string cmdline_;
  std::FILE* log_ = nullptr;
  int port_ = 0;
  pid_t pid_ = -1;
  std::string exit_text_;
};

}  // namespace swarmdrive::sumo::detail
