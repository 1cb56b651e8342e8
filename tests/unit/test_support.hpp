#pragma once
// Shared test support: a scratch folder, shell quoting, and running the swarmdrive executable as a
// user would (exit code and both output streams).
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace swarmdrive::test {

namespace fs = std::filesystem;

/// Single-quoted for /bin/sh.
inline std::string quote(const std::string& s) {
  std::string q = "'";
  for (const char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// A scratch directory removed (permissions restored first) at the end of the test.
class ScratchDir {
 public:
  ScratchDir()
      : path_(fs::temp_directory_path() / ("swarmdrive_test_" + std::to_string(::getpid()) + "_" +
                                           std::to_string(std::random_device{}()))) {
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::permissions(path_, fs::perms::owner_all, fs::perm_options::add, ec);
    for (const auto& e : fs::recursive_directory_iterator(path_, ec)) {
      fs::permissions(e.path(), fs::perms::owner_all, fs::perm_options::add, ec);
    }
    fs::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  /// Writes `content` to `name` (sub-folders created) and returns the path.
  std::string write(const std::string& name, const std::string& content) const {
    const fs::path p = path_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << content;
    return p.string();
  }
  /// The path of `name` inside the folder, or the folder itself for "".
  std::string path(const std::string& name = "") const {
    return name.empty() ? path_.string() : (path_ / name).string();
  }

 private:
  fs::path path_;
};

struct CommandResult {
  int code = -1;
  std::string out;
  std::string err;
};

/// Runs `swarmdrive <args>` (args already shell-quoted where needed), stdin from /dev/null;
/// `prefix` (a shell command taking the program as its arguments, e.g. "setpriv ...") runs it.
inline CommandResult run_swarmdrive(const std::string& args, const std::string& prefix = "") {
  const ScratchDir tmp;
  const std::string err_path = tmp.path("stderr");
  const std::string command = (prefix.empty() ? "" : prefix + " ") + quote(SWARMDRIVE_BINARY) +
                              " " + args + " 2>" + quote(err_path) + " </dev/null";
  CommandResult r;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = slurp(err_path);
  return r;
}

}  // namespace swarmdrive::test
