#pragma once
/// Plain data read from SUMO, in swarmdrive's conventions (SI units, ENU yaw in rad, CCW from +x).
/// No libsumo type appears here: only src/sumo/bridge_api.inc includes SUMO headers.
#include <string>
#include <vector>

#include "swarmdrive/geometry/polygon.hpp"
#include "swarmdrive/geometry/polyline.hpp"
#include "swarmdrive/geometry/pose.hpp"

namespace swarmdrive::sumo {

using geometry::Polygon;
using geometry::Polyline;
using geometry::Pose2;
using geometry::Vec2;

/// A vehicle or person as SUMO reports it.
struct VehicleInfo {
  std::string id;
  std::string type_id;
  std::string vclass;  ///< "passenger", "bus", "pedestrian", ...
  bool is_person = false;
  Pose2 front;  ///< SUMO's position (front-bumper centre) and heading
  double speed_mps = 0.0;
  double accel_mps2 = 0.0;
  double length_m = 4.5;
  double width_m = 1.8;
  std::string lane_id;      ///< "" when off the network (e.g. parking="true")
  double lane_pos_m = 0.0;  ///< along the lane (front bumper)
  double lateral_offset_m = 0.0;
  int route_index = -1;
  std::vector<std::string> route;  ///< edge ids of the vehicle's route (empty for persons)
  bool stopped = false;            ///< halted at a stop / parked (static obstacle)
};

/// A link (connection) leaving a lane, with its current signal state.
struct LinkInfo {
  std::string to_lane;    ///< the lane the link leads to (on the next edge)
  std::string via_lane;   ///< internal junction lane ("" if none)
  char state = 'G';       ///< SUMO link state: G g r y o O s u w m M = (Lane::getLinks)
  std::string direction;  ///< "s", "r", "l", "t", "R", "L"
  double length_m = 0.0;
};

/// Static geometry of a lane.
struct LaneInfo {
  std::string id;
  std::string edge_id;
  int index = 0;            ///< 0 = rightmost
  bool internal = false;    ///< junction-internal lane (id starts with ':')
  std::vector<Vec2> shape;  ///< centre line, in driving direction
  double width_m = 3.2;
  double length_m = 0.0;
  double max_speed_mps = 13.9;
  std::vector<std::string> allowed;  ///< vClasses allowed (empty: all)
};

/// One lane of the vehicle's current edge as SUMO's lane-change model sees it along the route
/// (Vehicle::getBestLanes: libsumo::TraCIBestLanesData).
struct BestLane {
  std::string lane_id;
  double length_m = 0.0;      ///< how far one can drive from this lane along the route (m)
  double occupation_m = 0.0;  ///< summed length of the vehicles on that stretch (m)
  /// Lane changes from this lane to the nearest best lane (+: to the left, −: to the right).
  int best_lane_offset = 0;
  bool allows_continuation = true;        ///< the lane is a way on along the route
  std::vector<std::string> continuation;  ///< the lanes that follow on the route, in order
};

/// What SUMO would let the vehicle drive, read before Bridge::take_over changes it.
struct SpeedProfile {
  double max_speed_mps = 0.0;  ///< its vType's maxSpeed (m/s)
  double speed_factor = 1.0;   ///< its own speedFactor (drawn from the vType's distribution) (-)
  /// SUMO's allowed speed on its current lane for this vehicle (vClass speed restrictions
  /// included; Vehicle::getAllowedSpeed) (m/s).
  double allowed_speed_mps = 0.0;
};

/// A SUMO shape (Polygon) from an additional file, e.g. a construction site.
struct ShapeInfo {
  std::string id;
  std::string type;
  std::vector<Vec2> outline;
};

/// A colour for shapes drawn into sumo-gui (8 bits per channel; a = 255: opaque).
struct Rgba {
  int r = 0, g = 0, b = 0, a = 255;
};

/// A collision SUMO itself detected (Simulation::getCollisions).
struct CollisionInfo {
  std::string collider;
  std::string victim;
  std::string type;
  std::string lane;
};

}  // namespace swarmdrive::sumo
