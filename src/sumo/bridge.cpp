/// sumo::Bridge: picks the backend (libsumo in process, or libtraci to a SUMO process for the GUI)
/// and forwards to it; the SUMO calls themselves are in bridge_api.inc.
#include "swarmdrive/sumo/bridge.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numbers>

#include "bridge_backend.hpp"
#include "swarmdrive/common/error.hpp"

namespace swarmdrive::sumo {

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

Bridge::Bridge(const Options& options) : gui_(options.gui) {
  if (g_bridge_open.exchange(true)) {
    throw SimulationError(
        "sumo: a Bridge is already open in this process (one SUMO simulation per process)");
  }
  try {
    impl_ = options.gui || options.libtraci ? detail::make_libtraci_backend(options)
                                            : detail::make_libsumo_backend(options);
  } catch (...) {
    g_bridge_open = false;
    throw;
  }
}

Bridge::~Bridge() {
  impl_.reset();
  g_bridge_open = false;
}

std::string Bridge::sumo_version() {
  return detail::libsumo_version();
}

double Bridge::time_s() const {
  return impl_->time_s();
}
double Bridge::step_length_s() const {
  return impl_->step_length_s();
}
void Bridge::step() {
  impl_->step();
}
int Bridge::min_expected_vehicles() const {
  return impl_->min_expected_vehicles();
}

bool Bridge::has_vehicle(const std::string& id) const {
  const auto ids = impl_->vehicle_ids();
  return std::find(ids.begin(), ids.end(), id) != ids.end();
}
std::vector<std::string> Bridge::vehicle_ids() const {
  return impl_->vehicle_ids();
}
std::vector<std::string> Bridge::arrived_ids() const {
  return impl_->arrived_ids();
}
std::vector<std::string> Bridge::teleport_ids() const {
  return impl_->teleport_ids();
}
VehicleInfo Bridge::vehicle(const std::string& id) const {
  return impl_->vehicle(id);
}
void Bridge::subscribe_neighbours(const std::string& ego, double radius_m) {
  impl_->subscribe_neighbours(ego, radius_m);
}
std::vector<VehicleInfo> Bridge::neighbours(const std::string& ego) const {
  return impl_->neighbours(ego);
}
std::vector<CollisionInfo> Bridge::collisions() const {
  return impl_->collisions();
}

const LaneInfo& Bridge::lane(const std::string& lane_id) const {
  return impl_->lane(lane_id);
}
std::vector<std::string> Bridge::edge_lanes(const std::string& edge_id) const {
  return impl_->edge_lanes(edge_id);
}
std::vector<LinkInfo> Bridge::links(const std::string& lane_id) const {
  return impl_->links(lane_id);
}
std::vector<std::pair<std::string, double>> Bridge::foes_approaching(
    const std::string& internal_lane, double range_m) const {
  return impl_->foes_approaching(internal_lane, range_m);
}
std::vector<ShapeInfo> Bridge::shapes(const std::vector<std::string>& types) const {
  return impl_->shapes(types);
}
std::string Bridge::option(const std::string& name) const {
  return impl_->option(name);
}

void Bridge::take_over(const std::string& ego) {
  impl_->take_over(ego);
}
void Bridge::move_ego(const std::string& ego, const Pose2& front, double speed_mps, int keep_route,
                      const std::string& edge_hint, int lane_hint) {
  impl_->move_ego(ego, front, speed_mps, keep_route, edge_hint, lane_hint);
}
void Bridge::move_ego_to_lane(const std::string& ego, const std::string& lane_id, double pos_m) {
  impl_->move_ego_to_lane(ego, lane_id, pos_m);
}
void Bridge::set_route(const std::string& ego, const std::vector<std::string>& edges) {
  impl_->set_route(ego, edges);
}

void Bridge::draw_shape(const std::string& id, const std::vector<Vec2>& points, const Rgba& color,
                        bool fill, double line_width_m, int layer) {
  if (points.size() < 2) {
    throw InputError("sumo: draw_shape(" + id + "): needs at least 2 points, got " +
                     std::to_string(points.size()));
  }
  impl_->draw_shape(id, points, color, fill, line_width_m, layer);
}
void Bridge::remove_shape(const std::string& id) {
  impl_->remove_shape(id);
}
void Bridge::gui_track(const std::string& vehicle_id, double zoom_percent) {
  if (!gui_) {
    throw SimulationError("sumo: gui_track(" + vehicle_id + "): SUMO runs without its GUI");
  }
  impl_->gui_track(vehicle_id, zoom_percent);
}
void Bridge::gui_screenshot(const std::string& file, int width_px, int height_px) {
  if (!gui_) {
    throw SimulationError("sumo: gui_screenshot(" + file + "): SUMO runs without its GUI");
  }
  impl_->gui_screenshot(file, width_px, height_px);
}

}  // namespace swarmdrive::sumo
