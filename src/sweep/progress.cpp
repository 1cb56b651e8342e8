// Progress display of a sweep (progress.hpp).
#include "swarmdrive/sweep/progress.hpp"

#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>

namespace swarmdrive::sweep {
namespace {

constexpr int kBarWidth = 24;

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

std::string describe(const JobResult& r) {
  std::string s = to_string(r.status);
  if (r.summary.is_object()) s += " (" + r.summary.value("outcome", std::string()) + ")";
  if (r.status != Status::ok && r.exit_code) {
    s += *r.exit_code < 0 ? ", signal " + std::to_string(-*r.exit_code)
                          : ", exit " + std::to_string(*r.exit_code);
  }
  if (r.wall_s >= 0.0) s += ", " + format_duration(r.wall_s);
  return s;
}

}  // namespace

std::string format_duration(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  std::ostringstream os;
  if (s >= 3600) {
    os << s / 3600 << 'h' << std::setw(2) << std::setfill('0') << (s % 3600) / 60 << 'm';
  } else if (s >= 60) {
    os << s / 60 << 'm' << std::setw(2) << std::setfill('0') << s % 60 << 's';
  } else {
    os << s << 's';
  }
  return os.str();
}

Progress::Progress(std::ostream& os, std::size_t total, std::size_t skipped, bool bar)
    : os_(os), total_(total), skipped_(skipped), bar_(bar), ok_(skipped) {
  if (skipped_ > 0) {
    note("sweep: " + std::to_string(skipped_) + " of " + std::to_string(total_) +
             " jobs finished in an earlier run: skipped",
         0);
  }
}

std::string Progress::counts(int running) const {
  std::ostringstream os;
  os << ok_ + not_ok_ << '/' << total_ << " done, " << not_ok_ << " failed, " << running
     << " running";
  return os.str();
}

std::string Progress::eta() const {
  const std::size_t left = total_ - ok_ - not_ok_;
  if (left == 0) return "0s";
  if (finished_now_ == 0) return "--";
  const double per_job = seconds_since(start_) / static_cast<double>(finished_now_);
  return format_duration(per_job * static_cast<double>(left));
}

void Progress::clear_line() {
  if (bar_ && drawn_) os_ << "\r\033[K";
  drawn_ = false;
}

void Progress::draw(int running) {
  if (!bar_) return;
  const double frac = total_ == 0 ? 1.0 : static_cast<double>(ok_ + not_ok_) / total_;
  const int filled = static_cast<int>(std::floor(frac * kBarWidth));
  os_ << "\r\033[K[" << std::string(filled, '#') << std::string(kBarWidth - filled, '.') << "] "
      << counts(running) << ", elapsed " << format_duration(seconds_since(start_)) << ", ETA "
      << eta() << std::flush;
  drawn_ = true;
}

void Progress::note(const std::string& line, int running) {
  clear_line();
  os_ << line << '\n';
  draw(running);
  os_.flush();
}

void Progress::started(const Job& job, int running) {
  if (bar_) {
    draw(running);
    return;
  }
  os_ << "[" << ok_ + not_ok_ << '/' << total_ << "] start " << job.name << '\n' << std::flush;
}

void Progress::finished(const Job& job, const JobResult& result, int running) {
  ++finished_now_;
  (result.status == Status::ok ? ok_ : not_ok_) += 1;
  std::ostringstream text;
  text << '[' << ok_ + not_ok_ << '/' << total_ << "] " << job.name << ": " << describe(result);
  const std::string line = text.str();
  if (!bar_) {
    os_ << line << "; " << counts(running) << ", ETA " << eta() << '\n' << std::flush;
  } else if (result.status != Status::ok) {
    note(line + " — see logs/" + job.name + ".log", running);  // failures stay on screen
  } else {
    draw(running);
  }
}

void Progress::tick(int running) {
  draw(running);
}

void Progress::close() {
  if (bar_ && drawn_) os_ << '\n' << std::flush;
  drawn_ = false;
}

}  // namespace swarmdrive::sweep
