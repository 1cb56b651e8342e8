/// sumo::Bridge: the angle conversions, the one-Bridge-per-process guard and open_bridge, which
/// picks the implementation (bridge_libsumo.cpp, bridge_libtraci.cpp; both ApiBridge<Api> of
/// bridge_api.hpp).
#include "swarmdrive/sumo/bridge.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numbers>

#include "swarmdrive/common/error.hpp"

namespace swarmdrive::sumo {

namespace detail {
std::unique_ptr<Bridge> make_libsumo_bridge(const Bridge::Options& options);
std::unique_ptr<Bridge> make_libtraci_bridge(const Bridge::Options& options);
}  // namespace detail

double yaw_from_sumo_angle(double angle_deg) {
  return geometry::wrap_angle(std::numbers::pi / 2.0 - angle_deg * std::numbers::pi / 180.0);
}

double sumo_angle_from_yaw(double yaw_rad) {
  double a = std::fmod(90.0 - yaw_rad * 180.0 / std::numbers::pi, 360.0);
  if (a < 0.0) {
    a += 360.0;
  }
  return a >= 360.0 ? 0.0 : a;
}

namespace {
/// libsumo supports one simulation per process; the Bridge enforces one instance at a time
/// (for libtraci too, so that a run has one SUMO whatever its backend).
std::atomic<bool> g_bridge_open{false};
}  // namespace

Bridge::Bridge(bool gui) : gui_(gui) {
  if (g_bridge_open.exchange(true)) {
    throw SimulationError(
        "sumo: a Bridge is already open in this process (one SUMO simulation per process)");
  }
}

Bridge::~Bridge() {
  g_bridge_open = false;
}

std::string Bridge::no_teleport_type_xml() {
  // Only timeToTeleport matters: take_over sets the ego's own attributes on a copy of it.
  return std::string(
             "<!-- written by swarmdrive: the ego's vType is copied from this one at take-over,\n"
             "     so that SUMO never teleports the ego (docs/sumo_bridge.md) -->\n"
             "<additional>\n    <vType id=\"") +
         kNoTeleportType + "\" timeToTeleport=\"-1\"/>\n</additional>\n";
}

bool Bridge::has_vehicle(const std::string& id) const {
  const auto ids = vehicle_ids();
  return std::find(ids.begin(), ids.end(), id) != ids.end();
}

std::unique_ptr<Bridge> open_bridge(const Bridge::Options& options) {
  return options.gui || options.libtraci ? detail::make_libtraci_bridge(options)
                                         : detail::make_libsumo_bridge(options);
}

}  // namespace swarmdrive::sumo
