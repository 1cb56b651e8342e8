/// detail::StderrCapture (bridge_stderr_capture.hpp): fd 2 redirected to a temporary file.
#include "bridge_stderr_capture.hpp"

#include <unistd.h>

#include <iostream>

namespace swarmdrive::sumo::detail {

StderrCapture::StderrCapture() {
  std::fflush(stderr);
  file_ = std::tmpfile();
  if (file_ == nullptr) {
    return;
  }
  saved_fd_ = ::dup(2);
  if (saved_fd_ < 0 || ::dup2(::fileno(file_), 2) < 0) {
    release();
  }
}

std::string StderrCapture::finish() {
  if (file_ == nullptr) {
    return {};
  }
  std::cerr.flush();
  std::fflush(stderr);
  ::dup2(saved_fd_, 2);
  std::string text;
  std::rewind(file_);
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, file_)) > 0) {
    text.append(buf, n);
  }
  release();
  if (!text.empty()) {
    std::fwrite(text.data(), 1, text.size(), stderr);
    std::fflush(stderr);
  }
  return text;
}

void StderrCapture::release() {
  if (saved_fd_ >= 0) {
    ::close(saved_fd_);
  }
  saved_fd_ = -1;
  if (file_ != nullptr) {
    std::fclose(file_);
  }
  file_ = nullptr;
}

}  // namespace swarmdrive::sumo::detail
