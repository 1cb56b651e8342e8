#pragma once
/// sumo::detail::Backend: what sumo::Bridge forwards to. Two implementations, compiled from one
/// source (bridge_api.inc) against libsumo (in process, headless) and libtraci (TraCI to a
/// `sumo` or `sumo-gui` process); both link into every swarmdrive binary, chosen per run.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "swarmdrive/sumo/bridge.hpp"

namespace swarmdrive::sumo::detail {

/// Mirrors the public Bridge API (see bridge.hpp for the contract of each call).
class Backend {
 public:
  virtual ~Backend() = default;

  virtual double time_s() const = 0;
  virtual double step_length_s() const = 0;
  virtual void step() = 0;
  virtual int min_expected_vehicles() const = 0;

  virtual std::vector<std::string> vehicle_ids() const = 0;
  virtual std::vector<std::string> arrived_ids() const = 0;
  virtual std::vector<std::string> teleport_ids() const = 0;
  virtual VehicleInfo vehicle(const std::string& id) const = 0;
  virtual void subscribe_neighbours(const std::string& ego, double radius_m) = 0;
  virtual std::vector<VehicleInfo> neighbours(const std::string& ego) const = 0;
  virtual std::vector<CollisionInfo> collisions() const = 0;

  virtual const LaneInfo& lane(const std::string& lane_id) const = 0;
  virtual std::vector<std::string> edge_lanes(const std::string& edge_id) const = 0;
  virtual std::vector<LinkInfo> links(const std::string& lane_id) const = 0;
  virtual std::vector<std::pair<std::string, double>> foes_approaching(
      const std::string& internal_lane, double range_m) const = 0;
  virtual std::vector<ShapeInfo> shapes(const std::vector<std::string>& types) const = 0;
  virtual std::string option(const std::string& name) const = 0;

  virtual void take_over(const std::string& ego) = 0;
  virtual void move_ego(const std::string& ego, const Pose2& front, double speed_mps,
                        int keep_route, const std::string& edge_hint, int lane_hint) = 0;
  virtual void move_ego_to_lane(const std::string& ego, const std::string& lane_id,
                                double pos_m) = 0;
  virtual void set_route(const std::string& ego, const std::vector<std::string>& edges) = 0;

  virtual void draw_shape(const std::string& id, const std::vector<Vec2>& points, const Rgba& color,
                          bool fill, double line_width_m, int layer) = 0;
  virtual void remove_shape(const std::string& id) = 0;
  virtual void gui_track(const std::string& vehicle_id, double zoom_percent) = 0;
  virtual void gui_screenshot(const std::string& file, int width_px, int height_px) = 0;
};

/// Start SUMO (throws as Bridge::Bridge documents). The caller holds the one-per-process guard.
std::unique_ptr<Backend> make_libsumo_backend(const Bridge::Options& options);
std::unique_ptr<Backend> make_libtraci_backend(const Bridge::Options& options);
/// SUMO's version string as libsumo reports it (needs no running simulation).
std::string libsumo_version();

}  // namespace swarmdrive::sumo::detail
