/// detail::SumoProcess (bridge_sumo_process.hpp): fork/exec of SUMO with its output in a
/// temporary file, /proc/net/tcp to see when it listens.
#include "bridge_sumo_process.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <string_view>

#include "bridge_support.hpp"
#include "swarmdrive/common/error.hpp"

extern char** environ;  // NOLINT(readability-redundant-declaration): POSIX, for execvpe

namespace swarmdrive::sumo::detail {

namespace {

/// A port the kernel considers free now (bound to port 0, read back, released).
int free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  socklen_t len = sizeof addr;
  if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0) {
    if (fd >= 0) {
      ::close(fd);
    }
    throw SimulationError("sumo: no free local TCP port for TraCI");
  }
  const int port = ntohs(addr.sin_port);
  ::close(fd);
  return port;
}

/// This process's environment with SUMO_HOME=sumo_home (unchanged when sumo_home is empty).
std::vector<std::string> child_environment(const std::string& sumo_home) {
  std::vector<std::string> env;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    if (sumo_home.empty() || std::string_view(*e).rfind("SUMO_HOME=", 0) != 0) {
      env.emplace_back(*e);
    }
  }
  if (!sumo_home.empty()) {
    env.push_back("SUMO_HOME=" + sumo_home);
  }
  return env;
}

std::vector<char*> pointers(std::vector<std::string>& strings) {
  std::vector<char*> p;
  p.reserve(strings.size() + 1);
  for (auto& s : strings) {
    p.push_back(s.data());
  }
  p.push_back(nullptr);
  return p;
}

}  // namespace

SumoProcess::SumoProcess(const std::vector<std::string>& cmd, std::string cmdline,
                         const std::string& sumo_home)
    : cmdline_(std::move(cmdline)), log_(std::tmpfile()) {
  port_ = free_port();
  std::vector<std::string> args = cmd;
  args.insert(args.end(), {"--remote-port", std::to_string(port_)});
  std::vector<char*> argv = pointers(args);
  std::vector<std::string> env = child_environment(sumo_home);
  std::vector<char*> envp = pointers(env);
  std::fflush(nullptr);
  pid_ = ::fork();
  if (pid_ < 0) {
    throw SimulationError("sumo: fork failed; command line: " + cmdline_);
  }
  if (pid_ == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (log_ != nullptr) {
      ::dup2(::fileno(log_), 1);
      ::dup2(::fileno(log_), 2);
    }
    ::execvpe(argv[0], argv.data(), envp.data());
    std::fprintf(stderr, "Error: cannot execute %s\n", argv[0]);
    ::_exit(127);
  }
}

SumoProcess::~SumoProcess() {
  // After Simulation::close SUMO exits by itself; give it a moment, then insist.
  for (int i = 0; i < 50 && running(); ++i) {
    ::usleep(100'000);
  }
  if (running()) {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }
  if (log_ != nullptr) {
    std::fclose(log_);
  }
}

std::string SumoProcess::failure(const std::string& what) {
  for (int i = 0; i < 60 && running(); ++i) {
    ::usleep(50'000);
  }
  std::string s = "sumo: Simulation::start failed: " + what;
  if (!running()) {
    const std::string text = output();
    std::string says = sumo_error_lines(text);
    if (says.empty()) {  // e.g. sumo-gui's "FXApp::openDisplay: unable to open display"
      const auto end = text.find_last_not_of("\n ");
      if (end != std::string::npos) {
        const auto begin = text.rfind('\n', end);
        says = text.substr(begin == std::string::npos ? 0 : begin + 1,
                           end + 1 - (begin == std::string::npos ? 0 : begin + 1));
      }
    }
    s += ": SUMO exited (" + exit_text_ + ")" + (says.empty() ? "" : " (SUMO: " + says + ")");
  }
  return s + "; command line: " + cmdline_;
}

void SumoProcess::wait_until_listening(double timeout_s) {
  for (double waited = 0.0; !listening(); waited += 0.05) {
    if (!running()) {
      throw SimulationError(failure("SUMO did not start"));
    }
    if (waited > timeout_s) {
      throw SimulationError("sumo: Simulation::start failed: SUMO did not listen on port " +
                            std::to_string(port_) + " within " +
                            std::to_string(static_cast<int>(timeout_s)) +
                            " s; command line: " + cmdline_);
    }
    ::usleep(50'000);
  }
}

bool SumoProcess::running() {
  if (pid_ <= 0) {
    return false;
  }
  int status = 0;
  if (::waitpid(pid_, &status, WNOHANG) == 0) {
    return true;
  }
  exit_text_ = WIFSIGNALED(status) ? "signal " + std::to_string(WTERMSIG(status))
                                   : "exit code " + std::to_string(WEXITSTATUS(status));
  pid_ = -1;
  return false;
}

/// A TCP socket in state LISTEN on port_ (/proc/net/tcp: local address ...:PORT, state 0A).
bool SumoProcess::listening() const {
  char want[16];
  std::snprintf(want, sizeof want, ":%04X", static_cast<unsigned>(port_));
  for (const char* table : {"/proc/net/tcp", "/proc/net/tcp6"}) {
    std::FILE* f = std::fopen(table, "r");
    if (f == nullptr) {
      continue;
    }
    char line[512];
    bool found = false;
    while (!found && std::fgets(line, sizeof line, f) != nullptr) {
      char local[128], remote[128], state[8];
      if (std::sscanf(line, "%*s %127s %127s %7s", local, remote, state) == 3) {
        const std::string_view l(local);
        found = l.size() > 5 && l.substr(l.size() - 5) == want && std::string_view(state) == "0A";
      }
    }
    std::fclose(f);
    if (found) {
      return true;
    }
  }
  return false;
}

std::string SumoProcess::output() const {
  std::string text;
  if (log_ == nullptr) {
    return text;
  }
  std::fflush(log_);
  std::rewind(log_);
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, log_)) > 0) {
    text.append(buf, n);
  }
  return text;
}

}  // namespace swarmdrive::sumo::detail
