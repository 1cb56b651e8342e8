#pragma once
/// sumo::Bridge: the one place that talks to SUMO, as an interface; open_bridge() starts SUMO and
/// returns its implementation: libsumo in process (headless, the default) or libtraci to a
/// `sumo`/`sumo-gui` process it starts (Options::gui, Options::libtraci). Both are one class
/// template over the API (src/sumo/bridge_api.hpp). Converts SUMO's conventions (position = front
/// bumper, angle in degrees from north, clockwise) to ours and every TraCIException into
/// swarmdrive::SimulationError with context. One Bridge per process (libsumo allows one
/// simulation); closing it leaves the process as it was (environment, signal dispositions).
#include <memory>
#include <string>
#include <vector>

#include "swarmdrive/sumo/net_file.hpp"
#include "swarmdrive/sumo/types.hpp"

namespace swarmdrive::sumo {

/// SUMO angle (deg, 0 = north, clockwise) → yaw (rad, 0 = east, counter-clockwise).
double yaw_from_sumo_angle(double angle_deg);
/// yaw (rad) → SUMO angle (deg) in [0, 360).
double sumo_angle_from_yaw(double yaw_rad);

class Bridge {
 public:
  struct Options {
    /// Full SUMO command line after the binary, e.g. {"-c", "x.sumocfg"} or {"-n", net, "-r",
    /// routes, ...}. The bridge adds nothing on its own.
    std::vector<std::string> args;
    bool gui = false;       ///< start sumo-gui (through libtraci)
    bool libtraci = false;  ///< talk TraCI to a `sumo` process even without gui (tests)
  };

  virtual ~Bridge();  ///< closes SUMO
  Bridge(const Bridge&) = delete;
  Bridge& operator=(const Bridge&) = delete;

  /// SUMO's version as libsumo reports it (needs no running simulation).
  static std::string sumo_version();

  // --- Time
  virtual double time_s() const = 0;
  virtual double step_length_s() const = 0;
  virtual void step() = 0;                        ///< one SUMO step
  virtual int min_expected_vehicles() const = 0;  ///< Simulation::getMinExpectedNumber

  // --- Vehicles
  /// Listed by SUMO (Vehicle::getIDList). An ego moved off every lane stays listed, with
  /// vehicle(id).lane_id == "" (docs/sumo_bridge.md).
  bool has_vehicle(const std::string& id) const;
  /// Vehicle::getIDList: vehicles in the network (not: not yet departed, teleporting, arrived).
  virtual std::vector<std::string> vehicle_ids() const = 0;
  /// Arrived during the last step, and those ended by arrive() before it (SUMO itself lists
  /// those only until the next step).
  virtual std::vector<std::string> arrived_ids() const = 0;
  virtual std::vector<std::string> teleport_ids()
      const = 0;  ///< started teleporting in the last step
  virtual VehicleInfo vehicle(const std::string& id) const = 0;
  /// Subscribes to vehicles and persons within radius_m of `ego` (one context subscription per
  /// domain, on the ego; replaces a previous one). Call once the ego has departed.
  virtual void subscribe_neighbours(const std::string& ego, double radius_m) = 0;
  /// Results of that subscription for the current step (the ego itself excluded).
  virtual std::vector<VehicleInfo> neighbours(const std::string& ego) const = 0;
  virtual std::vector<CollisionInfo> collisions()
      const = 0;  ///< SUMO's own collision list of the step
  /// SUMO's best lanes of the vehicle's current edge (Vehicle::getBestLanes), rightmost first
  /// (SUMO's own order, measured; docs/sumo_bridge.md).
  virtual std::vector<BestLane> best_lanes(const std::string& id) const = 0;
  /// The vehicle's vType maxSpeed, its speedFactor and its allowed speed on its current lane.
  /// For a vehicle taken over: the values from before take_over (remembered there), and the
  /// allowed speed SUMO would report without take_over's caps.
  virtual SpeedProfile speed_profile(const std::string& id) const = 0;

  // --- Network (lane geometry is static: cached after the first query)
  virtual const LaneInfo& lane(const std::string& lane_id) const = 0;
  virtual std::vector<std::string> edge_lanes(
      const std::string& edge_id) const = 0;  ///< rightmost first
  /// Links leaving a lane with their current signal states.
  virtual std::vector<LinkInfo> links(const std::string& lane_id) const = 0;
  /// Vehicles approaching a junction-internal lane's foes: ids and distances of vehicles on the
  /// lanes that conflict with `internal_lane` within `range_m` (Lane::getFoes + positions).
  /// Foes = Lane::getInternalFoes(internal_lane) (every geometric conflict, with or without
  /// priority) minus links from the same incoming lane. Per foe: vehicles on the foe internal
  /// lane(s) (distance 0, in the junction) and on its incoming lane (distance = lane length −
  /// front-bumper lane position, i.e. to the stop line). Only the one incoming lane is searched,
  /// and of its vehicles only those that come through the foe link: the next edge of their
  /// route is the link's, and at a red ('r') they are too close to stop at their comfortable
  /// decel (getDecel). Sorted by distance (m); the ego included if it is there.
  virtual std::vector<std::pair<std::string, double>> foes_approaching(
      const std::string& internal_lane, double range_m) const = 0;
  /// The outline of junction `junction_id` (Junction::getShape): the paved area where its
  /// internal lanes run; empty if the network gives the junction no shape.
  virtual std::vector<Vec2> junction_shape(const std::string& junction_id) const = 0;
  /// Polygons whose type is in `types` (none when `types` is empty).
  virtual std::vector<ShapeInfo> shapes(const std::vector<std::string>& types) const = 0;
  /// The value of a SUMO option of the running simulation, e.g. option("lateral-resolution").
  virtual std::string option(const std::string& name) const = 0;
  /// SUMO's network file (option net-file, plain or gzipped), parsed once when SUMO started (a
  /// file SUMO read but pugixml cannot is an InputError then); empty if SUMO names none.
  virtual const NetFile& net_file() const = 0;

  // --- The ego
  static constexpr double kTakeOverSpeedFactor = 3.0;    ///< take_over: speed factor (-)
  static constexpr double kTakeOverMaxSpeedMps = 100.0;  ///< take_over: vehicle max speed (m/s)
  /// Takes the vehicle over: SUMO's speed and lane-change control off (speed mode 0, lane change
  /// mode 0), its speed factor raised so SUMO does not clip the speed derived from the moves.
  /// When SUMO teleports (time-to-teleport > 0) and the vType kNoTeleportType is loaded
  /// (no_teleport_type_xml() as an additional file), take_over also protects the ego from SUMO's
  /// jam teleports: it gets a copy of that type (timeToTeleport="-1", which TraCI cannot set)
  /// with its own vType's attributes (Vehicle::setType; docs/sumo_bridge.md). The other vehicles
  /// keep SUMO's teleports.
  virtual void take_over(const std::string& ego) = 0;
  /// take_over protected it from SUMO's jam teleports (see above).
  virtual bool teleport_protected(const std::string& ego) const = 0;
  /// The vType take_over copies for the ego (its id).
  static constexpr const char* kNoTeleportType = "swarmdrive_no_teleport";
  /// An additional file (XML text) that defines kNoTeleportType.
  static std::string no_teleport_type_xml();
  /// Places the ego exactly (Vehicle::moveToXY) with its front-bumper pose; keep_route as in
  /// SUMO (3: keep the route, 2: may leave it). Also sets its speed for SUMO's followers.
  /// The pose is applied by the next step(); SUMO then reports the speed |Δp|/Δt (take_over
  /// lifts its caps). speed_mps (m/s) is the speed at `front`: the next move_ego hands it to
  /// SUMO (Vehicle::setPreviousSpeed) while followers still see this pose, exactly as for a SUMO
  /// car (docs/sumo_bridge.md).
  virtual void move_ego(const std::string& ego, const Pose2& front, double speed_mps,
                        int keep_route, const std::string& edge_hint = "", int lane_hint = -1) = 0;
  /// Re-inserts the ego onto `lane_id` at `pos_m` (Vehicle::moveTo), e.g. when its footprint
  /// starts to overlap a neighbour lane so SUMO's sublane model sees it there.
  virtual void move_ego_to_lane(const std::string& ego, const std::string& lane_id,
                                double pos_m) = 0;
  virtual void set_route(const std::string& ego, const std::vector<std::string>& edges) = 0;
  /// Ends the vehicle's trip as an arrival (Vehicle::remove with REMOVE_ARRIVED): SUMO writes
  /// its tripinfo (arrival = now, on its current lane; docs/sumo_bridge.md) and lists it in
  /// arrived_ids() after the next step. Drops the vehicle's neighbour subscription.
  virtual void arrive(const std::string& id) = 0;

  // --- Drawing (sumo-gui; headless SUMO keeps the polygons too, they just are not seen)
  /// Adds polygon `id` (first call) or replaces its points and colour (Polygon::add/setShape).
  /// fill = false draws the open polyline `points` with line_width_m (m); layer: SUMO's
  /// drawing order (higher on top; roads are at 0, vehicles above ~10).
  virtual void draw_shape(const std::string& id, const std::vector<Vec2>& points, const Rgba& color,
                          bool fill = false, double line_width_m = 0.1, int layer = 20) = 0;
  virtual void remove_shape(const std::string& id) = 0;  ///< no-op for an id never drawn
  /// sumo-gui only: the view follows the vehicle; zoom_percent > 0 also sets SUMO's zoom (%).
  virtual void gui_track(const std::string& vehicle_id, double zoom_percent = 0.0) = 0;
  /// sumo-gui only: saves the view to `file` (PNG by its extension) when the next step is drawn
  /// (GUI::screenshot); width/height −1: the window's size.
  virtual void gui_screenshot(const std::string& file, int width_px = -1, int height_px = -1) = 0;
  bool gui() const { return gui_; }

 protected:
  /// Takes the one-Bridge-per-process guard (SimulationError if a Bridge is open); the
  /// destructor releases it after the implementation closed SUMO.
  explicit Bridge(bool gui);

 private:
  bool gui_ = false;
};

/// Starts SUMO: libtraci when options.gui or options.libtraci, else libsumo. Throws
/// swarmdrive::SimulationError (SUMO's message + the command line) if it fails, or
/// swarmdrive::InputError for files that do not exist.
std::unique_ptr<Bridge> open_bridge(const Bridge::Options& options);

}  // namespace swarmdrive::sumo
