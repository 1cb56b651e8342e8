#pragma once
/// detail::ApiBridge<Api>: sumo::Bridge over one SUMO client API, libsumo (in process) or
/// libtraci (TraCI to a sumo/sumo-gui process). `Api` is a traits struct naming that API's
/// classes (Simulation, Vehicle, VehicleType, Lane, Edge, Polygon, GUI) and a `Session`: the RAII
/// start and close of SUMO, the only code that differs between the two (bridge_libsumo.cpp,
/// bridge_libtraci.cpp, which instantiate this template). Include after <libsumo/libsumo.h> or
/// <libsumo/libtraci.h>. The longer network and drawing calls are defined in
/// bridge_api_network.hpp. Facts about SUMO 1.15 this code relies on are measured in
/// tests/unit/sumo_bridge_test.cpp and listed in docs/sumo_bridge.md.
#ifndef LIBSUMO_NAMESPACE
#error "include <libsumo/libsumo.h> or <libsumo/libtraci.h> before bridge_api.hpp"
#endif

#include <algorithm>
#include <array>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "bridge_junction_requests.hpp"
#include "bridge_results.hpp"
#include "bridge_support.hpp"
#include "swarmdrive/common/error.hpp"
#include "swarmdrive/sumo/bridge.hpp"

namespace swarmdrive::sumo::detail {

std::unique_ptr<Bridge> make_libsumo_bridge(const Bridge::Options& options);
std::unique_ptr<Bridge> make_libtraci_bridge(const Bridge::Options& options);

/// sumo-gui's default view.
inline constexpr const char* kGuiView = "View #0";

template <class Api>
class ApiBridge final : public Bridge {
  using Simulation = typename Api::Simulation;
  using Vehicle = typename Api::Vehicle;
  using VehicleType = typename Api::VehicleType;
  using Lane = typename Api::Lane;
  using Edge = typename Api::Edge;
  using Junction = typename Api::Junction;
  using Polygon = typename Api::Polygon;
  using GUI = typename Api::GUI;

 public:
  /// Starts SUMO (Api::Session) and loads its network file once; closes SUMO on destruction.
  explicit ApiBridge(const Options& options) : Bridge(options.gui), session_(options) {
    net_file_ = load_net_file(*this);
  }

  double time_s() const override {
    return guarded("Simulation::getTime", "", [] { return Simulation::getTime(); });
  }

  double step_length_s() const override {
    return guarded("Simulation::getDeltaT", "", [] { return Simulation::getDeltaT(); });
  }

  void step() override {
    guarded("Simulation::step", "", [] { Simulation::step(); });
    last_arrived_ =
        guarded("Simulation::getArrivedIDList", "", [] { return Simulation::getArrivedIDList(); });
    // arrive()'d vehicles: SUMO lists them in getArrivedIDList only until this step (measured).
    for (auto& id : arrived_by_bridge_) {
      if (std::find(last_arrived_.begin(), last_arrived_.end(), id) == last_arrived_.end()) {
        last_arrived_.insert(last_arrived_.begin(), std::move(id));
      }
    }
    arrived_by_bridge_.clear();
    last_teleported_ = guarded("Simulation::getStartingTeleportIDList", "",
                               [] { return Simulation::getStartingTeleportIDList(); });
    for (auto& [id, m] : moves_) {
      if (m.pending) {
        m.applied_speed_mps = m.pending_speed_mps;
        m.has_applied = true;
        m.pending = false;
      }
    }
    for (const auto& id : last_arrived_) {
      routes_.erase(id);
      moves_.erase(id);
    }
  }

  int min_expected_vehicles() const override {
    return guarded("Simulation::getMinExpectedNumber", "",
                   [] { return Simulation::getMinExpectedNumber(); });
  }

  std::vector<std::string> vehicle_ids() const override {
    return guarded("Vehicle::getIDList", "", [] { return Vehicle::getIDList(); });
  }
  std::vector<std::string> arrived_ids() const override { return last_arrived_; }
  std::vector<std::string> teleport_ids() const override { return last_teleported_; }

  VehicleInfo vehicle(const std::string& id) const override {
    using V = Vehicle;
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

  void subscribe_neighbours(const std::string& ego, double radius_m) override {
    if (!(radius_m > 0.0)) {
      throw InputError("sumo: subscribe_neighbours: radius must be > 0 m, got " +
                       std::to_string(radius_m));
    }
    guarded("Vehicle::subscribeContext", ego, [&] {
      if (!subscribed_ego_.empty()) {
        Vehicle::unsubscribeContext(subscribed_ego_, tc::CMD_GET_VEHICLE_VARIABLE, radius_m_);
        Vehicle::unsubscribeContext(subscribed_ego_, tc::CMD_GET_PERSON_VARIABLE, radius_m_);
        subscribed_ego_.clear();
      }
      Vehicle::subscribeContext(ego, tc::CMD_GET_VEHICLE_VARIABLE, radius_m, kVehicleVars);
      Vehicle::subscribeContext(ego, tc::CMD_GET_PERSON_VARIABLE, radius_m, kPersonVars);
    });
    subscribed_ego_ = ego;
    radius_m_ = radius_m;
  }

  std::vector<VehicleInfo> neighbours(const std::string& ego) const override {
    if (ego != subscribed_ego_) {
      throw SimulationError("sumo: neighbours(" + ego + "): no context subscription on '" + ego +
                            "' (call subscribe_neighbours first)");
    }
    // Both context subscriptions (vehicles, persons) land in the ego's one result map.
    const auto results = guarded("Vehicle::getContextSubscriptionResults", ego,
                                 [&] { return Vehicle::getContextSubscriptionResults(ego); });
    std::vector<VehicleInfo> out;
    out.reserve(results.size());
    for (const auto& [id, vars] : results) {
      if (id == ego) {
        continue;
      }
      if (const auto* pos = result_as<tc::TraCIPosition>(vars, tc::VAR_POSITION)) {
        out.push_back(neighbour(id, vars, *pos));
      }
    }
    return out;
  }

  std::vector<CollisionInfo> collisions() const override {
    const auto cs =
        guarded("Simulation::getCollisions", "", [] { return Simulation::getCollisions(); });
    std::vector<CollisionInfo> out;
    out.reserve(cs.size());
    for (const auto& c : cs) {
      out.push_back({c.collider, c.victim, c.type, c.lane});
    }
    return out;
  }

  const LaneInfo& lane(const std::string& lane_id) const override {
    auto it = lanes_.find(lane_id);
    if (it != lanes_.end()) {
      return it->second;
    }
    LaneInfo l;
    l.id = lane_id;
    guarded("Lane::get*", lane_id, [&] {
      l.edge_id = Lane::getEdgeID(lane_id);
      for (const auto& p : Lane::getShape(lane_id).value) {
        l.shape.emplace_back(p.x, p.y);
      }
      l.width_m = Lane::getWidth(lane_id);
      l.length_m = Lane::getLength(lane_id);
      l.max_speed_mps = Lane::getMaxSpeed(lane_id);
      l.allowed = Lane::getAllowed(lane_id);  // libsumo: empty when every class is allowed
    });
    l.internal = !lane_id.empty() && lane_id.front() == ':';
    // Lane ids are "<edge id>_<index>" for normal and internal lanes alike.
    const auto us = lane_id.rfind('_');
    l.index = us == std::string::npos ? 0 : std::atoi(lane_id.c_str() + us + 1);
    return lanes_.emplace(lane_id, std::move(l)).first->second;
  }

  std::vector<std::string> edge_lanes(const std::string& edge_id) const override {
    const int n =
        guarded("Edge::getLaneNumber", edge_id, [&] { return Edge::getLaneNumber(edge_id); });
    std::vector<std::string> ids;
    ids.reserve(static_cast<std::size_t>(std::max(n, 0)));
    for (int i = 0; i < n; ++i) {
      ids.push_back(edge_id + "_" + std::to_string(i));
    }
    return ids;
  }

  std::vector<LinkInfo> links(const std::string& lane_id) const override {
    const auto cs = guarded("Lane::getLinks", lane_id, [&] { return Lane::getLinks(lane_id); });
    std::vector<LinkInfo> out;
    out.reserve(cs.size());
    for (const auto& c : cs) {
      out.push_back({c.approachedLane, c.approachedInternal,
                     c.state.empty() ? '?' : c.state.front(), c.direction, c.length});
    }
    return out;
  }

  std::vector<std::pair<std::string, double>> foes_approaching(const std::string& internal_lane,
                                                               double range_m) const override;

  bool teleport_protected(const std::string& ego) const override {
    return teleport_protected_.count(ego) > 0;
  }

  std::vector<Vec2> junction_shape(const std::string& junction_id) const override {
    std::vector<Vec2> out;
    guarded("Junction::getShape", junction_id, [&] {
      for (const auto& p : Junction::getShape(junction_id).value) out.emplace_back(p.x, p.y);
    });
    return out;
  }

  std::vector<ShapeInfo> shapes(const std::vector<std::string>& types) const override {
    std::vector<ShapeInfo> out;
    if (types.empty()) {
      return out;
    }
    const auto ids = guarded("Polygon::getIDList", "", [] { return Polygon::getIDList(); });
    for (const auto& id : ids) {
      guarded("Polygon::get*", id, [&] {
        std::string type = Polygon::getType(id);
        if (std::find(types.begin(), types.end(), type) == types.end()) {
          return;
        }
        ShapeInfo s{id, std::move(type), {}};
        for (const auto& p : Polygon::getShape(id).value) {
          s.outline.emplace_back(p.x, p.y);
        }
        out.push_back(std::move(s));
      });
    }
    return out;
  }

  std::string option(const std::string& name) const override {
    return guarded("Simulation::getOption", name, [&] { return Simulation::getOption(name); });
  }

  const NetFile& net_file() const override { return net_file_; }

  std::vector<BestLane> best_lanes(const std::string& id) const override {
    const auto data =
        guarded("Vehicle::getBestLanes", id, [&] { return Vehicle::getBestLanes(id); });
    std::vector<BestLane> out;
    out.reserve(data.size());
    for (const auto& d : data) {
      out.push_back({d.laneID, d.length, d.occupation, d.bestLaneOffset, d.allowsContinuation,
                     d.continuationLanes});
    }
    return out;
  }

  SpeedProfile speed_profile(const std::string& id) const override {
    SpeedProfile p;
    guarded("Vehicle::getMaxSpeed/getSpeedFactor/getAllowedSpeed", id, [&] {
      p.allowed_speed_mps = Vehicle::getAllowedSpeed(id);
      const auto it = before_take_over_.find(id);
      if (it == before_take_over_.end()) {
        p.max_speed_mps = Vehicle::getMaxSpeed(id);
        p.speed_factor = Vehicle::getSpeedFactor(id);
        return;
      }
      p.max_speed_mps = it->second.max_speed_mps;
      p.speed_factor = it->second.speed_factor;
      p.allowed_speed_mps = allowed_before_take_over(id, p, p.allowed_speed_mps);
    });
    return p;
  }

  void take_over(const std::string& ego) override {
    guarded("Vehicle::setSpeedMode", ego, [&] { Vehicle::setSpeedMode(ego, 0); });
    guarded("Vehicle::setLaneChangeMode", ego, [&] { Vehicle::setLaneChangeMode(ego, 0); });
    // Remembered for speed_profile before the caps below change them (first take_over only).
    if (before_take_over_.find(ego) == before_take_over_.end()) {
      guarded("Vehicle::getMaxSpeed/getSpeedFactor", ego, [&] {
        before_take_over_.emplace(
            ego, SpeedProfile{Vehicle::getMaxSpeed(ego), Vehicle::getSpeedFactor(ego), 0.0});
      });
      // Before the caps: they give the vehicle a type of its own, which setType would replace.
      protect_from_teleports(ego);
    }
    guarded("Vehicle::setSpeedFactor", ego,
            [&] { Vehicle::setSpeedFactor(ego, kTakeOverSpeedFactor); });
    guarded("Vehicle::setMaxSpeed", ego, [&] { Vehicle::setMaxSpeed(ego, kTakeOverMaxSpeedMps); });
  }

  void move_ego(const std::string& ego, const Pose2& front, double speed_mps, int keep_route,
                const std::string& edge_hint, int lane_hint) override {
    guarded("Vehicle::moveToXY", ego, [&] {
      Vehicle::moveToXY(ego, edge_hint, lane_hint, front.x, front.y,
                        sumo_angle_from_yaw(front.yaw_rad), keep_route);
    });
    // SUMO applies the pose at the end of the next step and derives the speed from it (|dp| /
    // dt, capped by min(lane speed x speed factor, max speed), hence take_over). Followers plan
    // before the move, seeing the pose of the last step: give them the speed commanded with
    // *that* pose (as for a SUMO car) rather than this call's speed, which would reach them one
    // step early (measured: 0.13 m gap error in a 6 m/s^2 stop) — and it overrides artefacts of
    // the derived speed (jumps, lateral moves).
    auto& m = moves_[ego];
    if (m.has_applied) {
      guarded("Vehicle::setPreviousSpeed", ego,
              [&] { Vehicle::setPreviousSpeed(ego, std::max(m.applied_speed_mps, 0.0)); });
    }
    m.pending_speed_mps = speed_mps;
    m.pending = true;
    routes_.erase(ego);
  }

  void move_ego_to_lane(const std::string& ego, const std::string& lane_id, double pos_m) override {
    guarded("Vehicle::moveTo", ego, [&] { Vehicle::moveTo(ego, lane_id, pos_m); });
  }

  void set_route(const std::string& ego, const std::vector<std::string>& edges) override {
    guarded("Vehicle::setRoute", ego, [&] { Vehicle::setRoute(ego, edges); });
    routes_.erase(ego);
  }

  void arrive(const std::string& id) override {
    if (id == subscribed_ego_) {
      // A context subscription on a removed vehicle fails the next step ("Vehicle 'ego' is not
      // known"; libtraci: SUMO quits, measured): drop it first.
      guarded("Vehicle::unsubscribeContext", id, [&] {
        Vehicle::unsubscribeContext(id, tc::CMD_GET_VEHICLE_VARIABLE, radius_m_);
        Vehicle::unsubscribeContext(id, tc::CMD_GET_PERSON_VARIABLE, radius_m_);
      });
      subscribed_ego_.clear();
    }
    guarded("Vehicle::remove", id, [&] { Vehicle::remove(id, tc::REMOVE_ARRIVED); });
    arrived_by_bridge_.push_back(id);
    moves_.erase(id);
    routes_.erase(id);
    before_take_over_.erase(id);
  }

  void draw_shape(const std::string& id, const std::vector<Vec2>& points, const Rgba& color,
                  bool fill, double line_width_m, int layer) override;

  void remove_shape(const std::string& id) override {
    if (drawn_shapes_.erase(id) > 0) {
      guarded("Polygon::remove", id, [&] { Polygon::remove(id); });
    }
  }

  void gui_track(const std::string& vehicle_id, double zoom_percent) override {
    if (!gui()) {
      throw SimulationError("sumo: gui_track(" + vehicle_id + "): SUMO runs without its GUI");
    }
    guarded("GUI::trackVehicle", vehicle_id, [&] {
      GUI::trackVehicle(kGuiView, vehicle_id);
      if (zoom_percent > 0.0) {
        GUI::setZoom(kGuiView, zoom_percent);
      }
    });
  }

  void gui_screenshot(const std::string& file, int width_px, int height_px) override {
    if (!gui()) {
      throw SimulationError("sumo: gui_screenshot(" + file + "): SUMO runs without its GUI");
    }
    guarded("GUI::screenshot", file, [&] { GUI::screenshot(kGuiView, file, width_px, height_px); });
  }

 private:
  struct CachedRoute {
    std::string route_id;
    std::vector<std::string> edges;
  };
  /// Speeds given to move_ego: pending until the next step applies the pose, then applied.
  struct EgoMove {
    double pending_speed_mps = 0.0;
    bool pending = false;
    double applied_speed_mps = 0.0;
    bool has_applied = false;
  };
  struct TypeDims {
    double length_m, width_m;
    std::string vclass;
  };

  /// One entry of the context subscription (a vehicle, or a person: no VAR_STOPSTATE).
  VehicleInfo neighbour(const std::string& id, const tc::TraCIResults& vars,
                        const tc::TraCIPosition& pos) const {
    VehicleInfo v;
    v.id = id;
    v.type_id = result_string(vars, tc::VAR_TYPE);
    v.front = {pos.x, pos.y, yaw_from_sumo_angle(result_double(vars, tc::VAR_ANGLE, 90.0))};
    v.speed_mps = result_double(vars, tc::VAR_SPEED, 0.0);
    v.lane_id = result_string(vars, tc::VAR_LANE_ID);
    v.lane_pos_m = v.lane_id.empty() ? 0.0 : result_double(vars, tc::VAR_LANEPOSITION, 0.0);
    v.is_person = vars.find(tc::VAR_STOPSTATE) == vars.end();
    if (v.is_person) {
      const auto& dims = person_type(v.type_id);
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
      v.route = route_of(id, result_string(vars, tc::VAR_ROUTE_ID));
      v.stopped = (result_int(vars, tc::VAR_STOPSTATE, 0) & 1) != 0;
    }
    return v;
  }

  const TypeDims& person_type(const std::string& type_id) const {
    auto it = person_types_.find(type_id);
    if (it == person_types_.end()) {
      TypeDims d = guarded("VehicleType::get*", type_id, [&] {
        return TypeDims{VehicleType::getLength(type_id), VehicleType::getWidth(type_id),
                        VehicleType::getVehicleClass(type_id)};
      });
      it = person_types_.emplace(type_id, std::move(d)).first;
    }
    return it->second;
  }

  const std::vector<std::string>& route_of(const std::string& id,
                                           const std::string& route_id) const {
    auto it = routes_.find(id);
    if (it == routes_.end() || it->second.route_id != route_id) {
      auto edges = guarded("Vehicle::getRoute", id, [&] { return Vehicle::getRoute(id); });
      it = routes_.insert_or_assign(id, CachedRoute{route_id, std::move(edges)}).first;
    }
    return it->second.edges;
  }

  /// take_over: the ego gets a copy of kNoTeleportType with its own vType's attributes
  /// (bridge_api_network.hpp), when that type is loaded and SUMO teleports at all.
  void protect_from_teleports(const std::string& ego);

  /// SUMO's allowed speed for a vehicle that was taken over, as it was before take_over:
  /// Vehicle::getAllowedSpeed = min(maxSpeed, lane speed for the vClass x speedFactor)
  /// (measured), now with take_over's caps; undone with the values remembered in take_over.
  double allowed_before_take_over(const std::string& id, const SpeedProfile& before,
                                  double now) const {
    const double lane_speed = now < kTakeOverMaxSpeedMps
                                  ? now / kTakeOverSpeedFactor
                                  : Lane::getMaxSpeed(Vehicle::getLaneID(id));
    return std::min(before.max_speed_mps, lane_speed * before.speed_factor);
  }

  /// A foe link of foes_approaching as seen from its incoming lane: the edge it leads to and its
  /// signal state ("" and '?' when the incoming lane has no link entering the internal lane).
  struct FoeLink {
    std::string to_edge;
    char state = '?';
  };
  /// The link from `incoming` (a normal lane) that enters junction-internal lane `via`.
  FoeLink foe_link(const std::string& incoming, const std::string& via) const;
  /// True if `vehicle`, on the foe link's incoming lane distance_m before its stop line, is
  /// coming through that link: its route's next edge is the link's, and at a red it could not
  /// stop at its comfortable decel (SUMO's vehicles stop at a red when they can).
  bool takes_foe_link(const std::string& vehicle, const FoeLink& link, double distance_m) const;

  /// The incoming (normal) lane a junction-internal lane is reached from (foes_approaching).
  std::string incoming_of(std::string l) const {
    for (int hops = 0; hops < 8 && !l.empty() && l.front() == ':'; ++hops) {
      const auto it = internal_predecessor_.find(l);
      l = it == internal_predecessor_.end() ? std::string() : it->second;
    }
    return l;
  }

  typename Api::Session session_;  ///< first member: SUMO is closed after everything else
  std::string subscribed_ego_;     ///< ego of the context subscription ("" = none)
  double radius_m_ = 0.0;
  NetFile net_file_;  ///< SUMO's net-file, loaded once at the start
  std::vector<std::string> last_arrived_;
  std::vector<std::string> last_teleported_;
  std::vector<std::string> arrived_by_bridge_;  ///< arrive() since the last step
  std::unordered_map<std::string, EgoMove> moves_;
  mutable std::unordered_map<std::string, CachedRoute> routes_;     ///< per vehicle id (neighbours)
  mutable std::unordered_map<std::string, TypeDims> person_types_;  ///< per vType id (persons)
  mutable std::unordered_map<std::string, LaneInfo> lanes_;         ///< static lane geometry
  /// maxSpeed and speedFactor of vehicles taken over, read before take_over changed them.
  std::unordered_map<std::string, SpeedProfile> before_take_over_;
  /// Vehicles that take_over gave a copy of kNoTeleportType.
  std::unordered_map<std::string, std::string> teleport_protected_;
  /// Polygons added by draw_shape and their colours (r, g, b, a): setColor only on a change.
  std::unordered_map<std::string, std::array<int, 4>> drawn_shapes_;
  /// Predecessor lane of every junction-internal lane (built on the first foes_approaching).
  mutable std::unordered_map<std::string, std::string> internal_predecessor_;
  /// The net's junction requests by internal lane (read on the first foes_approaching).
  mutable std::optional<JunctionRequests> requests_;
  /// The request row of the link that junction-internal lane `l` belongs to (nullptr: unknown).
  const LinkRequest* request_of(std::string l) const {
    for (int hops = 0; hops < 8 && !l.empty() && l.front() == ':'; ++hops) {
      const auto r = requests_->find(l);
      if (r != requests_->end()) return &r->second;
      const auto it = internal_predecessor_.find(l);
      l = it == internal_predecessor_.end() ? std::string() : it->second;
    }
    return nullptr;
  }
};

}  // namespace swarmdrive::sumo::detail

#include "bridge_api_network.hpp"  // IWYU pragma: export
