/// The body of both sumo::detail::Backend implementations (bridge_libsumo.cpp,
/// bridge_libtraci.cpp): included once with SWARMDRIVE_BRIDGE_LIBTRACI 0 (api = libsumo, in
/// process) and once with 1 (api = libtraci, TraCI to a sumo/sumo-gui process), each in its own
/// namespace SWARMDRIVE_BRIDGE_NS. The only code of swarmdrive that includes SUMO headers. Facts
/// about SUMO 1.15 this code relies on are measured in tests/unit/sumo_bridge_test.cpp and listed
/// in docs/sumo_bridge.md.
// NOLINTBEGIN(misc-definitions-in-headers)
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "bridge_backend.hpp"
#include "swarmdrive/common/error.hpp"

#if SWARMDRIVE_BRIDGE_LIBTRACI
#include <arpa/inet.h>
#include <libsumo/libtraci.h>
#include <netinet/in.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
namespace swarmdrive::sumo::SWARMDRIVE_BRIDGE_NS {
namespace api = libtraci;
}
#else
#include <libsumo/libsumo.h>
#include <unistd.h>
namespace swarmdrive::sumo::SWARMDRIVE_BRIDGE_NS {
namespace api = libsumo;
}
#endif

namespace swarmdrive::sumo::SWARMDRIVE_BRIDGE_NS {

using sumo::sumo_angle_from_yaw;
using sumo::yaw_from_sumo_angle;

namespace tc = libsumo;  // TraCI constants and result types (shared by libsumo and libtraci)

namespace {

/// Rethrows the exception in flight as SimulationError "sumo: <call>(<id>): <SUMO message>".
/// swarmdrive's own errors pass unchanged. SUMO throws libsumo::TraCIException for bad requests
/// and ProcessError/FatalError (std::runtime_error) or libsumo::FatalTraCIError for failures.
[[noreturn]] void rethrow_as_simulation_error(std::string_view call, std::string_view id) {
  const auto context = [&] {
    std::string s = "sumo: ";
    s.append(call).append("(").append(id).append(")");
    return s;
  };
  try {
    throw;
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw SimulationError(context() + ": " + e.what());
  } catch (...) {
    throw SimulationError(context() + ": unknown exception");
  }
}

/// Runs f(), translating every SUMO exception (see rethrow_as_simulation_error).
template <class F>
decltype(auto) guarded(std::string_view call, std::string_view id, F&& f) {
  try {
    return f();
  } catch (...) {
    rethrow_as_simulation_error(call, id);
  }
}

template <class T>
const T* result_as(const tc::TraCIResults& vars, int var) {
  const auto it = vars.find(var);
  return it == vars.end() ? nullptr : dynamic_cast<const T*>(it->second.get());
}

double result_double(const tc::TraCIResults& vars, int var, double fallback) {
  const auto* r = result_as<tc::TraCIDouble>(vars, var);
  return r != nullptr && r->value != tc::INVALID_DOUBLE_VALUE ? r->value : fallback;
}

int result_int(const tc::TraCIResults& vars, int var, int fallback) {
  const auto* r = result_as<tc::TraCIInt>(vars, var);
  return r != nullptr && r->value != tc::INVALID_INT_VALUE ? r->value : fallback;
}

std::string result_string(const tc::TraCIResults& vars, int var) {
  const auto* r = result_as<tc::TraCIString>(vars, var);
  return r != nullptr ? r->value : std::string();
}

/// SUMO reports INVALID_DOUBLE_VALUE (-2^30) for lane quantities of vehicles off the lanes.
double valid_or(double v, double fallback) {
  return v == tc::INVALID_DOUBLE_VALUE ? fallback : v;
}

std::string join_command_line(const std::vector<std::string>& cmd) {
  std::string s;
  for (const auto& a : cmd) {
    if (!s.empty()) {
      s += ' ';
    }
    s += a.find(' ') == std::string::npos ? a : "'" + a + "'";
  }
  return s;
}

/// InputError for every file named after -c/-n/-r/-a (or their long forms) that does not exist.
/// Paths are checked as given, i.e. relative to the current directory, as SUMO resolves them.
void check_input_files(const std::vector<std::string>& args, const std::string& cmdline) {
  struct FileOption {
    std::string_view short_name, long_name, what;
    bool list;
  };
  static constexpr FileOption kOptions[] = {
      {"-c", "--configuration-file", "configuration file", false},
      {"-n", "--net-file", "net file", false},
      {"-r", "--route-files", "route file", true},
      {"-a", "--additional-files", "additional file", true},
  };
  const auto check = [&](const FileOption& o, std::string_view value) {
    std::vector<std::string> files;
    if (o.list) {
      std::size_t start = 0;
      while (start <= value.size()) {
        const std::size_t end = std::min(value.find(',', start), value.size());
        if (end > start) {
          files.emplace_back(value.substr(start, end - start));
        }
        start = end + 1;
      }
    } else {
      files.emplace_back(value);
    }
    for (const auto& f : files) {
      std::error_code ec;
      if (!std::filesystem::exists(f, ec)) {
        throw InputError("sumo: " + std::string(o.what) + " (" + std::string(o.short_name) +
                         ") does not exist: " + f + " (command line: " + cmdline + ")");
      }
    }
  };
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    for (const auto& o : kOptions) {
      if (a == o.short_name || a == o.long_name) {
        if (i + 1 >= args.size()) {
          throw InputError("sumo: option " + std::string(a) +
                           " needs a value (command line: " + cmdline + ")");
        }
        check(o, args[i + 1]);
      } else if (a.size() > o.long_name.size() && a.substr(0, o.long_name.size()) == o.long_name &&
                 a[o.long_name.size()] == '=') {
        check(o, a.substr(o.long_name.size() + 1));
      }
    }
  }
}

#if !SWARMDRIVE_BRIDGE_LIBTRACI
/// Captures what libsumo writes to stderr (fd 2) while it loads, so a failed start can quote
/// SUMO's own error ("Error: ... In file ..."), which its exception ("Process Error") lacks.
/// The captured text is written back to stderr unchanged when the capture ends.
class StderrCapture {
 public:
  StderrCapture() {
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
  ~StderrCapture() { finish(); }
  StderrCapture(const StderrCapture&) = delete;
  StderrCapture& operator=(const StderrCapture&) = delete;

  /// Restores stderr, replays the captured text to it and returns that text.
  std::string finish() {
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

 private:
  void release() {
    if (saved_fd_ >= 0) {
      ::close(saved_fd_);
    }
    saved_fd_ = -1;
    if (file_ != nullptr) {
      std::fclose(file_);
    }
    file_ = nullptr;
  }

  std::FILE* file_ = nullptr;
  int saved_fd_ = -1;
};

#endif

/// The "Error: ..." lines of SUMO's output and their indented continuations, joined by "; ".
std::string sumo_error_lines(const std::string& text) {
  std::string out;
  bool in_error = false;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) {
      end = text.size();
    }
    std::string line = text.substr(start, end - start);
    start = end + 1;
    if (line.rfind("Error:", 0) == 0) {
      in_error = true;
    } else if (!(in_error && !line.empty() && line[0] == ' ')) {
      in_error = false;
      continue;
    }
    const auto first = line.find_first_not_of(' ');
    if (first == std::string::npos) {
      continue;
    }
    if (!out.empty()) {
      out += line[0] == ' ' ? " " : "; ";
    }
    out += line.substr(first);
  }
  return out;
}

/// sumo-gui's default view.
constexpr const char* kGuiView = "View #0";

#if SWARMDRIVE_BRIDGE_LIBTRACI
/// libtraci: connection attempts (1 s apart) once SUMO listens on its port.
constexpr int kTraciConnectRetries = 3;
/// libtraci: longest wait for SUMO to load its inputs and listen (s); a big city net takes tens.
constexpr double kTraciStartTimeoutS = 600.0;

/// A `sumo`/`sumo-gui` child process serving TraCI on a free local port (--remote-port). Its
/// output goes to a temporary file, so that a failed start can quote SUMO's "Error:" lines and a
/// bad input fails as soon as SUMO exits instead of after libtraci's connection retries. The
/// child gets SIGTERM if this process dies.
class SumoProcess {
 public:
  SumoProcess(const std::vector<std::string>& cmd, std::string cmdline)
      : cmdline_(std::move(cmdline)), log_(std::tmpfile()) {
    port_ = free_port();
    std::vector<std::string> args = cmd;
    args.insert(args.end(), {"--remote-port", std::to_string(port_)});
    std::vector<char*> argv;
    for (auto& a : args) {
      argv.push_back(a.data());
    }
    argv.push_back(nullptr);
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
      ::execvp(argv[0], argv.data());
      std::fprintf(stderr, "Error: cannot execute %s\n", argv[0]);
      ::_exit(127);
    }
  }
  ~SumoProcess() {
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
  SumoProcess(const SumoProcess&) = delete;
  SumoProcess& operator=(const SumoProcess&) = delete;

  int port() const { return port_; }

  /// "sumo: Simulation::start failed: <what>[: SUMO exited (...) (SUMO: <its errors>)]; command
  /// line: ...", after giving SUMO up to 3 s to exit.
  std::string failure(const std::string& what) {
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

  /// Returns once SUMO listens on port() (it does after loading its inputs); throws
  /// SimulationError with SUMO's error lines if it exits first or timeout_s passes.
  void wait_until_listening(double timeout_s) {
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

 private:
  bool running() {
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
  bool listening() const {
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

  std::string output() const {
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

  /// A port the kernel considers free now (bound to port 0, read back, released).
  static int free_port() {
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

  std::string cmdline_;
  std::FILE* log_ = nullptr;
  int port_ = 0;
  pid_t pid_ = -1;
  std::string exit_text_;
};
#endif

}  // namespace

namespace {

struct Impl {
  std::string ego;  ///< ego of the context subscription ("" = none)
  double radius_m = 0.0;
  std::vector<std::string> last_arrived;
  std::vector<std::string> last_teleported;

  struct CachedRoute {
    std::string route_id;
    std::vector<std::string> edges;
  };
  std::unordered_map<std::string, CachedRoute> routes;  ///< per vehicle id, see neighbours()
  /// Speeds given to move_ego: pending until the next step applies the pose, then applied.
  struct EgoMove {
    double pending_speed_mps = 0.0;
    bool pending = false;
    double applied_speed_mps = 0.0;
    bool has_applied = false;
  };
  std::unordered_map<std::string, EgoMove> moves;
  struct TypeDims {
    double length_m, width_m;
    std::string vclass;
  };
  std::unordered_map<std::string, TypeDims> person_types;  ///< per vType id (persons)
  std::unordered_map<std::string, LaneInfo> lanes;         ///< static lane geometry
  /// Polygons added by draw_shape and their colours (r, g, b, a): setColor only on a change.
  std::unordered_map<std::string, std::array<int, 4>> drawn_shapes;
#if SWARMDRIVE_BRIDGE_LIBTRACI
  std::unique_ptr<SumoProcess> process;  ///< the SUMO served over TraCI
#endif
  /// Predecessor lane of every junction-internal lane (built on the first foes_approaching).
  std::unordered_map<std::string, std::string> internal_predecessor;

  const TypeDims& person_type(const std::string& type_id) {
    auto it = person_types.find(type_id);
    if (it == person_types.end()) {
      TypeDims d = guarded("VehicleType::get*", type_id, [&] {
        return TypeDims{api::VehicleType::getLength(type_id), api::VehicleType::getWidth(type_id),
                        api::VehicleType::getVehicleClass(type_id)};
      });
      it = person_types.emplace(type_id, std::move(d)).first;
    }
    return it->second;
  }

  const std::vector<std::string>& route_of(const std::string& id, const std::string& route_id) {
    auto it = routes.find(id);
    if (it == routes.end() || it->second.route_id != route_id) {
      auto edges = guarded("Vehicle::getRoute", id, [&] { return api::Vehicle::getRoute(id); });
      it = routes.insert_or_assign(id, CachedRoute{route_id, std::move(edges)}).first;
    }
    return it->second.edges;
  }
};

// Variables of the vehicle context subscription (all of VehicleInfo; VAR_ROUTE_ID only to see
// when a cached route went stale). VAR_STOPSTATE doubles as the "this entry is a vehicle" mark.
static const std::vector<int> kVehicleVars = {
    tc::VAR_POSITION,         tc::VAR_ANGLE,    tc::VAR_SPEED,        tc::VAR_ACCELERATION,
    tc::VAR_LENGTH,           tc::VAR_WIDTH,    tc::VAR_LANE_ID,      tc::VAR_LANEPOSITION,
    tc::VAR_LANEPOSITION_LAT, tc::VAR_TYPE,     tc::VAR_VEHICLECLASS, tc::VAR_ROUTE_INDEX,
    tc::VAR_ROUTE_ID,         tc::VAR_STOPSTATE};
// Persons: no type-delegated variables (length, width, vClass) — libsumo 1.15 files their results
// under the *type id* instead of the person id (measured); those come from VehicleType instead.
static const std::vector<int> kPersonVars = {tc::VAR_POSITION, tc::VAR_ANGLE,
                                             tc::VAR_SPEED,    tc::VAR_TYPE,
                                             tc::VAR_LANE_ID,  tc::VAR_LANEPOSITION};

/// The Backend over `api` (libsumo or libtraci, see the top of this file).
class ApiBackend final : public detail::Backend {
 public:
  explicit ApiBackend(const Bridge::Options& options);
  ~ApiBackend() override;
  ApiBackend(const ApiBackend&) = delete;
  ApiBackend& operator=(const ApiBackend&) = delete;

  double time_s() const override;
  double step_length_s() const override;
  void step() override;
  int min_expected_vehicles() const override;
  std::vector<std::string> vehicle_ids() const override;
  std::vector<std::string> arrived_ids() const override;
  std::vector<std::string> teleport_ids() const override;
  VehicleInfo vehicle(const std::string& id) const override;
  void subscribe_neighbours(const std::string& ego, double radius_m) override;
  std::vector<VehicleInfo> neighbours(const std::string& ego) const override;
  std::vector<CollisionInfo> collisions() const override;
  const LaneInfo& lane(const std::string& lane_id) const override;
  std::vector<std::string> edge_lanes(const std::string& edge_id) const override;
  std::vector<LinkInfo> links(const std::string& lane_id) const override;
  std::vector<std::pair<std::string, double>> foes_approaching(const std::string& internal_lane,
                                                               double range_m) const override;
  std::vector<ShapeInfo> shapes(const std::vector<std::string>& types) const override;
  std::string option(const std::string& name) const override;
  void take_over(const std::string& ego) override;
  void move_ego(const std::string& ego, const Pose2& front, double speed_mps, int keep_route,
                const std::string& edge_hint, int lane_hint) override;
  void move_ego_to_lane(const std::string& ego, const std::string& lane_id, double pos_m) override;
  void set_route(const std::string& ego, const std::vector<std::string>& edges) override;
  void draw_shape(const std::string& id, const std::vector<Vec2>& points, const Rgba& color,
                  bool fill, double line_width_m, int layer) override;
  void remove_shape(const std::string& id) override;
  void gui_track(const std::string& vehicle_id, double zoom_percent) override;
  void gui_screenshot(const std::string& file, int width_px, int height_px) override;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace

ApiBackend::ApiBackend(const Bridge::Options& options) : impl_(std::make_unique<Impl>()) {
  // Without SUMO_HOME, SUMO validates XML against schemas it tries to download (no network
  // here: "invalid document structure"); Debian installs them under /usr/share/sumo.
  if (std::getenv("SUMO_HOME") == nullptr && std::filesystem::exists("/usr/share/sumo/data/xsd")) {
    ::setenv("SUMO_HOME", "/usr/share/sumo", 0);
  }
  std::vector<std::string> cmd;
  cmd.reserve(options.args.size() + 1);
  cmd.emplace_back(options.gui ? "sumo-gui" : "sumo");
  cmd.insert(cmd.end(), options.args.begin(), options.args.end());
  const std::string cmdline = join_command_line(cmd);
  check_input_files(options.args, cmdline);
  try {
#if SWARMDRIVE_BRIDGE_LIBTRACI
    if (options.gui) {
      const char* display = std::getenv("DISPLAY");
      if (display == nullptr || *display == '\0') {
        throw InputError(
            "sumo: --gui needs a display and DISPLAY is not set (headless: run under "
            "`xvfb-run -a`); command line: " +
            cmdline);
      }
    }
    // A SUMO process that died (bad input, window closed) turns libtraci's next write into
    // SIGPIPE, which would kill this process; ignored, the write fails and libtraci throws.
    std::signal(SIGPIPE, SIG_IGN);
    std::vector<std::string> process_cmd = cmd;
    if (options.gui) {
      // sumo-gui answers TraCI only once its simulation runs (--start); --quit-on-end closes the
      // window when the Bridge closes the simulation.
      for (const char* flag : {"--start", "--quit-on-end"}) {
        if (std::find(cmd.begin(), cmd.end(), flag) == cmd.end()) {
          process_cmd.emplace_back(flag);
        }
      }
    }
    impl_->process = std::make_unique<SumoProcess>(process_cmd, cmdline);
    impl_->process->wait_until_listening(kTraciStartTimeoutS);
    try {
      // 127.0.0.1, not libtraci's default "localhost": a minimal Debian root has no
      // /etc/hosts, and the name then does not resolve (measured: every libtraci test failed).
      api::Simulation::init(impl_->process->port(), kTraciConnectRetries, "127.0.0.1");
    } catch (const std::exception& e) {
      // SUMO listens before it loads its inputs: a bad input shows as a dropped connection.
      throw SimulationError(impl_->process->failure(e.what()));
    }
#else
    StderrCapture capture;
    try {
      api::Simulation::start(cmd);
    } catch (const std::exception& e) {
      const std::string sumo_says = sumo_error_lines(capture.finish());
      throw SimulationError("sumo: Simulation::start failed: " + std::string(e.what()) +
                            (sumo_says.empty() ? "" : " (SUMO: " + sumo_says + ")") +
                            "; command line: " + cmdline);
    }
#endif
  } catch (...) {
    // A start that fails late (e.g. a bad route file after the net loaded) leaves libsumo
    // loaded (isLoaded() == true): close it so a later start works and the process exits cleanly.
    // libtraci: a failed start holds no connection, and closing it then crashes (1.15, measured).
#if !SWARMDRIVE_BRIDGE_LIBTRACI
    try {
      api::Simulation::close();
    } catch (...) {
    }
#endif
    try {
      throw;
    } catch (const Error&) {
      throw;
    } catch (const std::exception& e) {
      throw SimulationError("sumo: Simulation::start failed: " + std::string(e.what()) +
                            "; command line: " + cmdline);
    } catch (...) {
      throw SimulationError("sumo: Simulation::start failed (unknown exception); command line: " +
                            cmdline);
    }
  }
}

ApiBackend::~ApiBackend() {
  try {
    api::Simulation::close();
  } catch (...) {
    // closing a simulation that failed mid-step may throw again; nothing left to do
  }
}

/// Simulation::getVersion (libtraci: needs a connection, hence the fallback).
[[maybe_unused]] std::string api_sumo_version() {
  try {
    return api::Simulation::getVersion().second;
  } catch (...) {
    return "unknown";
  }
}

double ApiBackend::time_s() const {
  return guarded("Simulation::getTime", "", [] { return api::Simulation::getTime(); });
}

double ApiBackend::step_length_s() const {
  return guarded("Simulation::getDeltaT", "", [] { return api::Simulation::getDeltaT(); });
}

void ApiBackend::step() {
  guarded("Simulation::step", "", [] { api::Simulation::step(); });
  impl_->last_arrived = guarded("Simulation::getArrivedIDList", "",
                                [] { return api::Simulation::getArrivedIDList(); });
  impl_->last_teleported = guarded("Simulation::getStartingTeleportIDList", "",
                                   [] { return api::Simulation::getStartingTeleportIDList(); });
  for (auto& [id, m] : impl_->moves) {
    if (m.pending) {
      m.applied_speed_mps = m.pending_speed_mps;
      m.has_applied = true;
      m.pending = false;
    }
  }
  for (const auto& id : impl_->last_arrived) {
    impl_->routes.erase(id);
    impl_->moves.erase(id);
  }
}

int ApiBackend::min_expected_vehicles() const {
  return guarded("Simulation::getMinExpectedNumber", "",
                 [] { return api::Simulation::getMinExpectedNumber(); });
}

std::vector<std::string> ApiBackend::vehicle_ids() const {
  return guarded("Vehicle::getIDList", "", [] { return api::Vehicle::getIDList(); });
}

std::vector<std::string> ApiBackend::arrived_ids() const {
  return impl_->last_arrived;
}

std::vector<std::string> ApiBackend::teleport_ids() const {
  return impl_->last_teleported;
}

VehicleInfo ApiBackend::vehicle(const std::string& id) const {
  using V = api::Vehicle;
  VehicleInfo v;
  v.id = id;
  guarded("Vehicle::get*", id, [&] {
    v.type_id = V::getTypeID(id);
    v.vclass = V::getVehicleClass(id);
    const auto p = V::getPosition(id);
    v.front = {p.x, p.y, yaw_from_sumo_angle(V::getAngle(id))};
    v.speed_mps = V::getSpeed(id);
    v.accel_mps2 = V::getAcceleration(id);
    v.length_m = V::getLength(id);
    v.width_m = V::getWidth(id);
    v.lane_id = V::getLaneID(id);
    v.lane_pos_m = v.lane_id.empty() ? 0.0 : valid_or(V::getLanePosition(id), 0.0);
    v.lateral_offset_m = v.lane_id.empty() ? 0.0 : valid_or(V::getLateralLanePosition(id), 0.0);
    v.route_index = V::getRouteIndex(id);
    v.route = V::getRoute(id);
    v.stopped = (V::getStopState(id) & 1) != 0;
  });
  return v;
}

void ApiBackend::subscribe_neighbours(const std::string& ego, double radius_m) {
  if (!(radius_m > 0.0)) {
    throw InputError("sumo: subscribe_neighbours: radius must be > 0 m, got " +
                     std::to_string(radius_m));
  }
  guarded("Vehicle::subscribeContext", ego, [&] {
    if (!impl_->ego.empty()) {
      api::Vehicle::unsubscribeContext(impl_->ego, tc::CMD_GET_VEHICLE_VARIABLE, impl_->radius_m);
      api::Vehicle::unsubscribeContext(impl_->ego, tc::CMD_GET_PERSON_VARIABLE, impl_->radius_m);
      impl_->ego.clear();
    }
    api::Vehicle::subscribeContext(ego, tc::CMD_GET_VEHICLE_VARIABLE, radius_m, kVehicleVars);
    api::Vehicle::subscribeContext(ego, tc::CMD_GET_PERSON_VARIABLE, radius_m, kPersonVars);
  });
  impl_->ego = ego;
  impl_->radius_m = radius_m;
}

std::vector<VehicleInfo> ApiBackend::neighbours(const std::string& ego) const {
  if (ego != impl_->ego) {
    throw SimulationError("sumo: neighbours(" + ego + "): no context subscription on '" + ego +
                          "' (call subscribe_neighbours first)");
  }
  // Both context subscriptions (vehicles, persons) land in the ego's one result map.
  const auto results = guarded("Vehicle::getContextSubscriptionResults", ego,
                               [&] { return api::Vehicle::getContextSubscriptionResults(ego); });
  std::vector<VehicleInfo> out;
  out.reserve(results.size());
  for (const auto& [id, vars] : results) {
    if (id == ego) {
      continue;
    }
    const auto* pos = result_as<tc::TraCIPosition>(vars, tc::VAR_POSITION);
    if (pos == nullptr) {
      continue;
    }
    VehicleInfo v;
    v.id = id;
    v.type_id = result_string(vars, tc::VAR_TYPE);
    v.front = {pos->x, pos->y, yaw_from_sumo_angle(result_double(vars, tc::VAR_ANGLE, 90.0))};
    v.speed_mps = result_double(vars, tc::VAR_SPEED, 0.0);
    v.lane_id = result_string(vars, tc::VAR_LANE_ID);
    v.lane_pos_m = v.lane_id.empty() ? 0.0 : result_double(vars, tc::VAR_LANEPOSITION, 0.0);
    v.is_person = vars.find(tc::VAR_STOPSTATE) == vars.end();
    if (v.is_person) {
      const auto& dims = impl_->person_type(v.type_id);
      v.length_m = dims.length_m;
      v.width_m = dims.width_m;
      v.vclass = dims.vclass;
    } else {
      v.vclass = result_string(vars, tc::VAR_VEHICLECLASS);
      v.accel_mps2 = result_double(vars, tc::VAR_ACCELERATION, 0.0);
      v.length_m = result_double(vars, tc::VAR_LENGTH, v.length_m);
      v.width_m = result_double(vars, tc::VAR_WIDTH, v.width_m);
      v.lateral_offset_m =
          v.lane_id.empty() ? 0.0 : result_double(vars, tc::VAR_LANEPOSITION_LAT, 0.0);
      v.route_index = result_int(vars, tc::VAR_ROUTE_INDEX, -1);
      v.route = impl_->route_of(id, result_string(vars, tc::VAR_ROUTE_ID));
      v.stopped = (result_int(vars, tc::VAR_STOPSTATE, 0) & 1) != 0;
    }
    out.push_back(std::move(v));
  }
  return out;
}

std::vector<CollisionInfo> ApiBackend::collisions() const {
  const auto cs =
      guarded("Simulation::getCollisions", "", [] { return api::Simulation::getCollisions(); });
  std::vector<CollisionInfo> out;
  out.reserve(cs.size());
  for (const auto& c : cs) {
    out.push_back({c.collider, c.victim, c.type, c.lane});
  }
  return out;
}

const LaneInfo& ApiBackend::lane(const std::string& lane_id) const {
  auto it = impl_->lanes.find(lane_id);
  if (it != impl_->lanes.end()) {
    return it->second;
  }
  LaneInfo l;
  l.id = lane_id;
  guarded("Lane::get*", lane_id, [&] {
    using L = api::Lane;
    l.edge_id = L::getEdgeID(lane_id);
    for (const auto& p : L::getShape(lane_id).value) {
      l.shape.emplace_back(p.x, p.y);
    }
    l.width_m = L::getWidth(lane_id);
    l.length_m = L::getLength(lane_id);
    l.max_speed_mps = L::getMaxSpeed(lane_id);
    l.allowed = L::getAllowed(lane_id);  // libsumo: empty when every class is allowed
  });
  l.internal = !lane_id.empty() && lane_id.front() == ':';
  // Lane ids are "<edge id>_<index>" for normal and internal lanes alike.
  const auto us = lane_id.rfind('_');
  l.index = us == std::string::npos ? 0 : std::atoi(lane_id.c_str() + us + 1);
  return impl_->lanes.emplace(lane_id, std::move(l)).first->second;
}

std::vector<std::string> ApiBackend::edge_lanes(const std::string& edge_id) const {
  const int n =
      guarded("Edge::getLaneNumber", edge_id, [&] { return api::Edge::getLaneNumber(edge_id); });
  std::vector<std::string> ids;
  ids.reserve(static_cast<std::size_t>(std::max(n, 0)));
  for (int i = 0; i < n; ++i) {
    ids.push_back(edge_id + "_" + std::to_string(i));
  }
  return ids;
}

std::vector<LinkInfo> ApiBackend::links(const std::string& lane_id) const {
  const auto cs = guarded("Lane::getLinks", lane_id, [&] { return api::Lane::getLinks(lane_id); });
  std::vector<LinkInfo> out;
  out.reserve(cs.size());
  for (const auto& c : cs) {
    out.push_back({c.approachedLane, c.approachedInternal, c.state.empty() ? '?' : c.state.front(),
                   c.direction, c.length});
  }
  return out;
}

std::vector<std::pair<std::string, double>> ApiBackend::foes_approaching(
    const std::string& internal_lane, double range_m) const {
  if (internal_lane.empty() || internal_lane.front() != ':') {
    throw InputError("sumo: foes_approaching: '" + internal_lane +
                     "' is not a junction-internal lane (ids start with ':')");
  }
  auto& pred = impl_->internal_predecessor;
  if (pred.empty()) {
    // Static: every lane's links name the internal lane they pass through ("via"); for internal
    // lanes split at an internal junction, the first part's link names the second part.
    guarded("Lane::getIDList/getLinks", "", [&] {
      for (const auto& id : api::Lane::getIDList()) {
        for (const auto& c : api::Lane::getLinks(id)) {
          if (!c.approachedInternal.empty()) {
            pred.emplace(c.approachedInternal, id);
          }
        }
      }
    });
  }
  const auto incoming_of = [&](std::string l) {
    for (int hops = 0; hops < 8 && !l.empty() && l.front() == ':'; ++hops) {
      const auto it = pred.find(l);
      l = it == pred.end() ? std::string() : it->second;
    }
    return l;
  };
  const std::string own_incoming = incoming_of(internal_lane);
  const auto foes = guarded("Lane::getInternalFoes", internal_lane,
                            [&] { return api::Lane::getInternalFoes(internal_lane); });
  std::unordered_map<std::string, double> best;
  const auto add = [&](const std::string& id, double d) {
    auto [it, inserted] = best.emplace(id, d);
    if (!inserted) {
      it->second = std::min(it->second, d);
    }
  };
  guarded("Lane::getLastStepVehicleIDs", internal_lane, [&] {
    for (const auto& foe : foes) {
      // Links from the same incoming lane diverge (SUMO still lists them as internal foes): the
      // ego's own lane and the vehicles queued on it are not foes.
      if (incoming_of(foe) == own_incoming) {
        continue;
      }
      // Walk back from the foe internal lane to its incoming (normal) lane: vehicles on the
      // internal parts are in the junction (distance 0), those on the incoming lane are at
      // lane length - lane position (front bumper to the stop line).
      std::string l = foe;
      for (int hops = 0; hops < 8 && !l.empty(); ++hops) {
        const bool is_internal = l.front() == ':';
        const double len = is_internal ? 0.0 : api::Lane::getLength(l);
        for (const auto& v : api::Lane::getLastStepVehicleIDs(l)) {
          const double d = is_internal ? 0.0 : len - api::Vehicle::getLanePosition(v);
          if (d <= range_m) {
            add(v, std::max(d, 0.0));
          }
        }
        if (!is_internal) {
          break;
        }
        const auto it = pred.find(l);
        l = it == pred.end() ? std::string() : it->second;
      }
    }
  });
  std::vector<std::pair<std::string, double>> out(best.begin(), best.end());
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a.second != b.second ? a.second < b.second : a.first < b.first;
  });
  return out;
}

std::vector<ShapeInfo> ApiBackend::shapes(const std::vector<std::string>& types) const {
  std::vector<ShapeInfo> out;
  if (types.empty()) {
    return out;
  }
  const auto ids = guarded("Polygon::getIDList", "", [] { return api::Polygon::getIDList(); });
  for (const auto& id : ids) {
    guarded("Polygon::get*", id, [&] {
      std::string type = api::Polygon::getType(id);
      if (std::find(types.begin(), types.end(), type) == types.end()) {
        return;
      }
      ShapeInfo s{id, std::move(type), {}};
      for (const auto& p : api::Polygon::getShape(id).value) {
        s.outline.emplace_back(p.x, p.y);
      }
      out.push_back(std::move(s));
    });
  }
  return out;
}

std::string ApiBackend::option(const std::string& name) const {
  return guarded("Simulation::getOption", name, [&] { return api::Simulation::getOption(name); });
}

void ApiBackend::take_over(const std::string& ego) {
  guarded("Vehicle::setSpeedMode", ego, [&] { api::Vehicle::setSpeedMode(ego, 0); });
  guarded("Vehicle::setLaneChangeMode", ego, [&] { api::Vehicle::setLaneChangeMode(ego, 0); });
  guarded("Vehicle::setSpeedFactor", ego,
          [&] { api::Vehicle::setSpeedFactor(ego, Bridge::kTakeOverSpeedFactor); });
  guarded("Vehicle::setMaxSpeed", ego,
          [&] { api::Vehicle::setMaxSpeed(ego, Bridge::kTakeOverMaxSpeedMps); });
}

void ApiBackend::move_ego(const std::string& ego, const Pose2& front, double speed_mps,
                          int keep_route, const std::string& edge_hint, int lane_hint) {
  guarded("Vehicle::moveToXY", ego, [&] {
    api::Vehicle::moveToXY(ego, edge_hint, lane_hint, front.x, front.y,
                           sumo_angle_from_yaw(front.yaw_rad), keep_route);
  });
  // SUMO applies the pose at the end of the next step and derives the speed from it (|dp| / dt,
  // capped by min(lane speed x speed factor, max speed), hence take_over). Followers plan before
  // the move, seeing the pose of the last step: give them the speed commanded with *that* pose
  // (as for a SUMO car) rather than this call's speed, which would reach them one step early
  // (measured: 0.13 m gap error in a 6 m/s^2 stop) — and it overrides artefacts of the derived
  // speed (jumps, lateral moves).
  auto& m = impl_->moves[ego];
  if (m.has_applied) {
    guarded("Vehicle::setPreviousSpeed", ego,
            [&] { api::Vehicle::setPreviousSpeed(ego, std::max(m.applied_speed_mps, 0.0)); });
  }
  m.pending_speed_mps = speed_mps;
  m.pending = true;
  impl_->routes.erase(ego);
}

void ApiBackend::move_ego_to_lane(const std::string& ego, const std::string& lane_id,
                                  double pos_m) {
  guarded("Vehicle::moveTo", ego, [&] { api::Vehicle::moveTo(ego, lane_id, pos_m); });
}

void ApiBackend::set_route(const std::string& ego, const std::vector<std::string>& edges) {
  guarded("Vehicle::setRoute", ego, [&] { api::Vehicle::setRoute(ego, edges); });
  impl_->routes.erase(ego);
}

void ApiBackend::draw_shape(const std::string& id, const std::vector<Vec2>& points,
                            const Rgba& color, bool fill, double line_width_m, int layer) {
  tc::TraCIPositionVector shape;
  shape.value.reserve(points.size());
  for (const auto& p : points) {
    tc::TraCIPosition q;
    q.x = p.x();
    q.y = p.y();
    shape.value.push_back(q);
  }
  const tc::TraCIColor c(color.r, color.g, color.b, color.a);
  const std::array<int, 4> rgba{color.r, color.g, color.b, color.a};
  auto [it, added] = impl_->drawn_shapes.try_emplace(id, rgba);
  guarded("Polygon::add/setShape", id, [&] {
    if (added) {
      api::Polygon::add(id, shape, c, fill, "swarmdrive", layer, line_width_m);
      return;
    }
    api::Polygon::setShape(id, shape);
    if (it->second != rgba) {
      api::Polygon::setColor(id, c);
      it->second = rgba;
    }
  });
}

void ApiBackend::remove_shape(const std::string& id) {
  if (impl_->drawn_shapes.erase(id) > 0) {
    guarded("Polygon::remove", id, [&] { api::Polygon::remove(id); });
  }
}

void ApiBackend::gui_track(const std::string& vehicle_id, double zoom_percent) {
  guarded("GUI::trackVehicle", vehicle_id, [&] {
    api::GUI::trackVehicle(kGuiView, vehicle_id);
    if (zoom_percent > 0.0) {
      api::GUI::setZoom(kGuiView, zoom_percent);
    }
  });
}

void ApiBackend::gui_screenshot(const std::string& file, int width_px, int height_px) {
  guarded("GUI::screenshot", file,
          [&] { api::GUI::screenshot(kGuiView, file, width_px, height_px); });
}

}  // namespace swarmdrive::sumo::SWARMDRIVE_BRIDGE_NS

// NOLINTEND(misc-definitions-in-headers)
