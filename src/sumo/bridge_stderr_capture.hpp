#pragma once
/// detail::StderrCapture: what libsumo writes to stderr while it loads (bridge_libsumo.cpp).
#include <cstdio>
#include <string>

namespace swarmdrive::sumo::detail {

/// Captures what libsumo writes to stderr (fd 2) while it loads, so a failed start can quote
/// SUMO's own error ("Error: ... In file ..."), which its exception ("Process Error") lacks.
/// The captured text is written back to stderr unchanged when the capture ends.
class StderrCapture {
 public:
  StderrCapture();
  ~StderrCapture() { finish(); }
  StderrCapture(const StderrCapture&) = delete;
  StderrCapture& operator=(const StderrCapture&) = delete;

  /// Restores stderr, replays the captured text to it and returns that text.
  std::string finish();

 private:
  void release();

  std::FILE* file_ = nullptr;
  int saved_fd_ = -1;
};

}  // namespace swarmdrive::sumo::detail
