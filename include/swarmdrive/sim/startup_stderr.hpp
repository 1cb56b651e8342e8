#pragma once
/// sim::StartupStderr: SUMO's start-up messages captured, so a start that fails is reported in
/// one line and SUMO's own lines go to the run's sumo.log.
#include <cstdio>
#include <string>

namespace swarmdrive::sim {

/// Sends fd 2 to a temporary file while SUMO starts: a start that fails is reported in one
/// line (the exception) and SUMO's own lines go to sumo.log; after a good start the captured
/// text (warnings) is written to stderr as usual.
class StartupStderr {
 public:
  StartupStderr();
  ~StartupStderr() { finish(""); }
  StartupStderr(const StartupStderr&) = delete;
  StartupStderr& operator=(const StartupStderr&) = delete;
  /// Restores stderr and writes the captured text to `log` (appended) or, if empty, stderr.
  void finish(const std::string& log);

 private:
  void restore();
  std::FILE* file_ = nullptr;
  int saved_ = -1;
};

/// SUMO's start-up error (sumo::StartError::reason()) as one line: line breaks and runs of
/// blanks folded into one space.
std::string one_line(const std::string& what);

}  // namespace swarmdrive::sim
