/// sumo::Bridge over libtraci: TraCI to a `sumo` or `sumo-gui` process that the Bridge starts
/// (libsumo's in-process sumo-gui aborts in Simulation::close() with SUMO 1.15) with
/// Boost.Process (SumoProcess) and connects to with retries.
#include <libsumo/libtraci.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <thread>

#include "bridge_api.hpp"
#include "bridge_sumo_process.hpp"

namespace swarmdrive::sumo::detail {

namespace {

/// Longest wait for SUMO to load its inputs and accept libtraci (s); a big city net takes tens.
constexpr double kTraciStartTimeoutS = 600.0;
/// Pause between connection attempts while SUMO starts (ms).
constexpr int kConnectRetryMs = 50;
/// SUMO processes started when the free port was taken before SUMO bound it.
constexpr int kPortAttempts = 3;

/// Connects libtraci to SUMO on its port, one attempt every kConnectRetryMs while SUMO starts
/// (refused until it listens); false if SUMO exited because another process took its port;
/// StartError quoting SUMO if it exits otherwise or kTraciStartTimeoutS passes.
bool connect(SumoProcess& process) {
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(kTraciStartTimeoutS);
  for (;;) {
    try {
      // 127.0.0.1, not libtraci's default "localhost": a minimal Debian root has no
      // /etc/hosts, and the name then does not resolve (measured: every libtraci test failed).
      libtraci::Simulation::init(process.port(), 0, "127.0.0.1");
      return true;
    } catch (const std::exception& e) {
      // Refused (SUMO not listening yet) or dropped (SUMO rejected its inputs and exits).
      if (!process.running()) {
        if (process.port_was_taken()) {
          return false;
        }
        throw process.failure(e.what());
      }
      if (std::chrono::steady_clock::now() > deadline) {
        throw process.failure("SUMO did not accept a TraCI connection within " +
                              std::to_string(static_cast<int>(kTraciStartTimeoutS)) + " s (" +
                              e.what() + ")");
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(kConnectRetryMs));
  }
}

/// SIGPIPE ignored while the Bridge is open, the previous disposition restored after: a SUMO
/// process that died (bad input, window closed) turns libtraci's next write into SIGPIPE, which
/// would kill this process; ignored, the write fails and libtraci throws.
class ScopedIgnoreSigpipe {
 public:
  ScopedIgnoreSigpipe() {
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    saved_ = ::sigaction(SIGPIPE, &ignore, &previous_) == 0;
  }
  ~ScopedIgnoreSigpipe() {
    if (saved_) {
      ::sigaction(SIGPIPE, &previous_, nullptr);
    }
  }
  ScopedIgnoreSigpipe(const ScopedIgnoreSigpipe&) = delete;
  ScopedIgnoreSigpipe& operator=(const ScopedIgnoreSigpipe&) = delete;

 private:
  struct sigaction previous_ {};
  bool saved_ = false;
};

/// A SUMO process (SumoProcess) and libtraci's connection to it; closed on destruction.
class LibtraciSession {
 public:
  explicit LibtraciSession(const Bridge::Options& options) {
    const StartCommand c = start_command(options);
    try {
      if (options.gui) {
        const char* display = std::getenv("DISPLAY");
        if (display == nullptr || *display == '\0') {
          throw InputError(
              "sumo: --gui needs a display and DISPLAY is not set (headless: run under "
              "`xvfb-run -a`); command line: " +
              c.cmdline);
        }
      }
      std::vector<std::string> process_cmd = c.cmd;
      if (options.gui) {
        // sumo-gui answers TraCI only once its simulation runs (--start); --quit-on-end closes
        // the window when the Bridge closes the simulation.
        for (const char* flag : {"--start", "--quit-on-end"}) {
          if (std::find(c.cmd.begin(), c.cmd.end(), flag) == c.cmd.end()) {
            process_cmd.emplace_back(flag);
          }
        }
      }
      for (int attempt = 1;; ++attempt) {
        process_ = std::make_unique<SumoProcess>(process_cmd, SumoProcess::free_port(), c.cmdline,
                                                 sumo_home_for_schemas());
        if (connect(*process_)) {
          break;
        }
        if (attempt == kPortAttempts) {
          throw process_->failure("its TraCI port was taken " + std::to_string(attempt) + " times");
        }
      }
    } catch (...) {
      // A failed start holds no connection, and closing it then crashes (1.15, measured).
      rethrow_start_failure(c.cmdline);
    }
  }
  ~LibtraciSession() { close_quietly<libtraci::Simulation>(); }
  LibtraciSession(const LibtraciSession&) = delete;
  LibtraciSession& operator=(const LibtraciSession&) = delete;

 private:
  ScopedIgnoreSigpipe sigpipe_;           ///< restored after the process ended
  std::unique_ptr<SumoProcess> process_;  ///< the SUMO served over TraCI
};

struct Libtraci {
  using Simulation = libtraci::Simulation;
  using Vehicle = libtraci::Vehicle;
  using VehicleType = libtraci::VehicleType;
  using Lane = libtraci::Lane;
  using Edge = libtraci::Edge;
  using Junction = libtraci::Junction;
  using Polygon = libtraci::Polygon;
  using GUI = libtraci::GUI;
  using Session = LibtraciSession;
};

}  // namespace

std::unique_ptr<Bridge> make_libtraci_bridge(const Bridge::Options& options) {
  return std::make_unique<ApiBridge<Libtraci>>(options);
}

}  // namespace swarmdrive::sumo::detail
