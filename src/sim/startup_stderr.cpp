// sim::StartupStderr: fd 2 captured while SUMO starts.
#include "swarmdrive/sim/startup_stderr.hpp"

#include <unistd.h>

#include <array>
#include <fstream>

namespace swarmdrive::sim {

StartupStderr::StartupStderr() {
  std::fflush(stderr);
  file_ = std::tmpfile();
  if (file_ == nullptr) return;
  saved_ = ::dup(2);
  if (saved_ < 0 || ::dup2(::fileno(file_), 2) < 0) restore();
}

void StartupStderr::finish(const std::string& log) {
  if (file_ == nullptr) return;
  std::fflush(stderr);
  std::string text;
  std::rewind(file_);
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), file_)) > 0) text.append(buf.data(), n);
  restore();
  if (text.empty()) return;
  if (!log.empty()) {
    std::ofstream(log, std::ios::app | std::ios::binary) << text;
  } else {
    std::fwrite(text.data(), 1, text.size(), stderr);
    std::fflush(stderr);
  }
}

void StartupStderr::restore() {
  if (saved_ >= 0) {
    ::dup2(saved_, 2);
    ::close(saved_);
  }
  saved_ = -1;
  if (file_ != nullptr) std::fclose(file_);
  file_ = nullptr;
}

std::string one_line(const std::string& what) {
  std::string out;
  bool space = false;
  for (const char ch : what) {
    if (ch == '\n' || ch == '\r' || ch == ' ' || ch == '\t') {
      space = !out.empty();
      continue;
    }
    if (space) out += ' ';
    space = false;
    out += ch;
  }
  return out;
}

}  // namespace swarmdrive::sim
