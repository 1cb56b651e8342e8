#pragma once
// Small helpers of the integration tests, which drive the swarmdrive binary and SUMO's tools
// through the shell and read what they wrote.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace swarmdrive::integration {

/// Runs `cmd` with /bin/sh; its exit code, -1 if it did not exit (killed by a signal).
inline int shell(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// The whole file as text ("" if it cannot be read).
inline std::string text_of(const std::filesystem::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace swarmdrive::integration
