#pragma once
/// Progress of a sweep on stderr: on a terminal one line redrawn in place (bar, done / failed /
/// running / total, ETA); otherwise one plain line per job start and end.
#include <chrono>
#include <iosfwd>
#include <string>

#include "swarmdrive/sweep/results.hpp"

namespace swarmdrive::sweep {

class Progress {
 public:
  /// `total` jobs, of which `skipped` finished in an earlier sweep; `bar`: redraw one line.
  Progress(std::ostream& os, std::size_t total, std::size_t skipped, bool bar);

  void started(const Job& job, int running);
  void finished(const Job& job, const JobResult& result, int running);
  /// Redraws the bar (ETA and elapsed time); no-op without the bar.
  void tick(int running);
  /// A message on its own line (the bar is redrawn below it).
  void note(const std::string& line, int running);
  /// Ends the bar's line.
  void close();

  std::size_t ok() const { return ok_; }
  std::size_t not_ok() const { return not_ok_; }

 private:
  std::string counts(int running) const;
  std::string eta() const;
  void draw(int running);
  void clear_line();

  std::ostream& os_;
  std::size_t total_;
  std::size_t skipped_;
  bool bar_;
  std::size_t ok_ = 0;            ///< including the skipped ones
  std::size_t not_ok_ = 0;        ///< failed, crashed, timeout, interrupted
  std::size_t finished_now_ = 0;  ///< ended in this sweep (for the ETA)
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  bool drawn_ = false;
};

/// "1h02m", "3m20s", "45s".
std::string format_duration(double seconds);

}  // namespace swarmdrive::sweep
