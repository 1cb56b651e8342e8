/// detail::SumoProcess (bridge_sumo_process.hpp): SUMO started by Boost.Process, its output in a
/// temporary file.
#include "bridge_sumo_process.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <boost/process/args.hpp>
#include <boost/process/child.hpp>
#include <boost/process/env.hpp>
#include <boost/process/environment.hpp>
#include <boost/process/extend.hpp>
#include <boost/process/io.hpp>
#include <boost/process/search_path.hpp>
#include <chrono>
#include <csignal>
#include <thread>

#include "bridge_support.hpp"
#include "swarmdrive/common/error.hpp"

namespace swarmdrive::sumo::detail {

namespace bp = boost::process;

struct SumoProcess::Child {
  bp::child child;
};

namespace {

void sleep_ms(int ms) {
  std::this_thread::sleep_for(std::chrono::milliseconds(ms));
}

}  // namespace

int SumoProcess::free_port() {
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

SumoProcess::SumoProcess(const std::vector<std::string>& cmd, int port, std::string cmdline,
                         const std::string& sumo_home)
    : cmdline_(std::move(cmdline)), log_(std::tmpfile()), port_(port) {
  if (log_ == nullptr) {
    throw SimulationError("sumo: no temporary file for SUMO's output; command line: " + cmdline_);
  }
  const auto exe = bp::search_path(cmd.front());
  if (exe.empty()) {
    throw SimulationError("sumo: " + cmd.front() + " not found in PATH; command line: " + cmdline_);
  }
  std::vector<std::string> args(cmd.begin() + 1, cmd.end());
  args.insert(args.end(), {"--remote-port", std::to_string(port_)});
  bp::environment env = boost::this_process::environment();
  if (!sumo_home.empty()) {
    env["SUMO_HOME"] = sumo_home;
  }
  std::fflush(nullptr);
  try {
    child_ = std::make_unique<Child>(Child{bp::child(
        exe, bp::args(args), env, (bp::std_out & bp::std_err) > log_, bp::std_in < bp::null,
        bp::extend::on_exec_setup([](auto&) { ::prctl(PR_SET_PDEATHSIG, SIGTERM); }))});
  } catch (const std::exception& e) {
    throw SimulationError("sumo: cannot start " + exe.string() + ": " + e.what() +
                          "; command line: " + cmdline_);
  }
}

SumoProcess::~SumoProcess() {
  // After Simulation::close SUMO exits by itself; give it a moment, then insist.
  for (int i = 0; i < 50 && running(); ++i) {
    sleep_ms(100);
  }
  if (running()) {
    std::error_code ec;
    child_->child.terminate(ec);  // SIGKILL, and reaps it
  }
  std::fclose(log_);
}

bool SumoProcess::running() {
  if (child_ == nullptr || !exit_text_.empty()) {
    return false;
  }
  std::error_code ec;
  if (child_->child.running(ec) || ec) {
    return !ec;
  }
  const int status = child_->child.native_exit_code();
  exit_text_ = WIFSIGNALED(status) ? "signal " + std::to_string(WTERMSIG(status))
                                   : "exit code " + std::to_string(WEXITSTATUS(status));
  return false;
}

bool SumoProcess::port_was_taken() {
  return !running() && output().find("Address already in use") != std::string::npos;
}

StartError SumoProcess::failure(const std::string& what) {
  for (int i = 0; i < 60 && running(); ++i) {
    sleep_ms(50);
  }
  std::string s = what;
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
  return {s, cmdline_};
}

std::string SumoProcess::output() const {
  std::string text;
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
