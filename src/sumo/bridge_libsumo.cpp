/// sumo::Bridge over libsumo: SUMO in this process, headless (the default).
#include <libsumo/libsumo.h>

#include <cstdlib>

#include "bridge_api.hpp"
#include "bridge_stderr_capture.hpp"
#include "swarmdrive/sumo/start_error.hpp"

namespace swarmdrive::sumo::detail {

namespace {

/// SUMO_HOME set (for SUMO's XML schemas, sumo_home_for_schemas) while libsumo runs in this
/// process — route files are read during the run, too — and unset again when it closes.
class ScopedSumoHome {
 public:
  ScopedSumoHome() {
    if (std::getenv("SUMO_HOME") == nullptr) {
      const std::string home = sumo_home_for_schemas();
      set_ = !home.empty() && ::setenv("SUMO_HOME", home.c_str(), 0) == 0;
    }
  }
  ~ScopedSumoHome() {
    if (set_) {
      ::unsetenv("SUMO_HOME");
    }
  }
  ScopedSumoHome(const ScopedSumoHome&) = delete;
  ScopedSumoHome& operator=(const ScopedSumoHome&) = delete;

 private:
  bool set_ = false;
};

/// libsumo's simulation: Simulation::start with SUMO's stderr captured to quote its errors;
/// Simulation::close on destruction.
class LibsumoSession {
 public:
  explicit LibsumoSession(const Bridge::Options& options) {
    const StartCommand c = start_command(options);
    try {
      StderrCapture capture;
      try {
        libsumo::Simulation::start(c.cmd);
      } catch (const std::exception& e) {
        const std::string sumo_says = sumo_error_lines(capture.finish());
        throw StartError(
            std::string(e.what()) + (sumo_says.empty() ? "" : " (SUMO: " + sumo_says + ")"),
            c.cmdline);
      }
    } catch (...) {
      // A start that fails late (e.g. a bad route file after the net loaded) leaves libsumo
      // loaded (isLoaded() == true): close it so a later start works and the process exits
      // cleanly.
      close_quietly<libsumo::Simulation>();
      rethrow_start_failure(c.cmdline);
    }
  }
  ~LibsumoSession() { close_quietly<libsumo::Simulation>(); }
  LibsumoSession(const LibsumoSession&) = delete;
  LibsumoSession& operator=(const LibsumoSession&) = delete;

 private:
  ScopedSumoHome sumo_home_;  ///< first member: set before the start, unset after the close
};

struct Libsumo {
  using Simulation = libsumo::Simulation;
  using Vehicle = libsumo::Vehicle;
  using VehicleType = libsumo::VehicleType;
  using Lane = libsumo::Lane;
  using Edge = libsumo::Edge;
  using Junction = libsumo::Junction;
  using Polygon = libsumo::Polygon;
  using GUI = libsumo::GUI;
  using Session = LibsumoSession;
};

}  // namespace

std::unique_ptr<Bridge> make_libsumo_bridge(const Bridge::Options& options) {
  return std::make_unique<ApiBridge<Libsumo>>(options);
}

}  // namespace swarmdrive::sumo::detail

namespace swarmdrive::sumo {

std::string Bridge::sumo_version() {
  try {
    return libsumo::Simulation::getVersion().second;
  } catch (...) {
    return "unknown";
  }
}

}  // namespace swarmdrive::sumo
