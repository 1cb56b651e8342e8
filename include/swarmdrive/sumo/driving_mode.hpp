#pragma once
/// sumo::DrivingModeBuilder: the snapshot's driving mode — the desired speed (the scenario's,
/// capped by the lane's limit, else SUMO's rule from the vehicle's maxSpeed and speedFactor), the
/// speed limit ahead (lower lane limits anticipated; both ramp down to the trip's arrivalSpeed
/// before its destination), and the stop line from the links ahead on the
/// reference chain, decided by the maneuver layer (signals in this step's state, stop signs, yield
/// links with the foes approaching them).
#include <optional>
#include <string>
#include <unordered_map>

#include "swarmdrive/road/maneuver.hpp"
#include "swarmdrive/sumo/network_cache.hpp"
#include "swarmdrive/sumo/route_tracker.hpp"
#include "swarmdrive/sumo/world_options.hpp"
#include "swarmdrive/world/snapshot.hpp"

namespace swarmdrive::sumo {

/// The ego and its place on the chain as the driving mode needs them.
struct ModeRequest {
  const Chain& chain;
  const std::string& lane;  ///< the ego's target lane
  const std::string& ego_id;
  double time_s = 0.0;
  double speed_mps = 0.0;
  double max_decel_mps2 = 4.0;
  double s_front = 0.0;  ///< the ego's front bumper on the chain (m)
  double ref_lo = 0.0;   ///< the reference line's start on the chain (m)
  double ref_hi = 0.0;   ///< ... and end
  /// Speeds of the ego's neighbours this step (m/s), by id (foes found there are not re-read).
  const std::unordered_map<std::string, double>& neighbour_speed;
  /// Route index of the route's last edge (WorldOptions::arrival_speed_mps applies on it); -1:
  /// unknown.
  int last_route_edge = -1;
  /// The ego's vClass: lane limits are its class's (SUMO's per-vClass speed restrictions).
  std::string vclass;
  double accel_mps2 = 0.0;     ///< the ego's acceleration now (m/s²)
  double max_jerk_mps3 = 4.0;  ///< its jerk limit (m/s³): the yellow-light decision
};

/// SUMO's arrival position on a lane of `length_m` (m from its start): arrivalPos, counted from
/// the end when negative, clamped to [0, length]; none given: the end (as sim::Destination).
double arrival_position_on_lane(const std::optional<double>& arrival_pos_m, double length_m);

/// The desired speed (m/s) on a lane whose limit is lane_limit_mps: the scenario's wish capped by
/// the limit when set; else SUMO's rule min(maxSpeed, limit × speedFactor) with the vehicle's
/// profile (without a profile: the limit).
double desired_speed(const std::optional<double>& wish_mps,
                     const std::optional<SpeedProfile>& vehicle, double lane_limit_mps);

/// A lane limit (m/s) as the vehicle may drive it: unchanged when the scenario sets the desired
/// speed (or there is no profile), else SUMO's min(maxSpeed, limit × speedFactor).
double vehicle_limit(const std::optional<double>& wish_mps,
                     const std::optional<SpeedProfile>& vehicle, double lane_limit_mps);

class DrivingModeBuilder {
 public:
  DrivingModeBuilder(NetworkCache& net, const WorldOptions& options)
      : net_(net),
        options_(options),
        maneuver_(road::ManeuverOptions{.stop_gap_s = options.stop_gap_s}) {}

  world::DrivingMode build(const ModeRequest& request);

  /// The ego's speed profile (SUMO's maxSpeed, speedFactor) for SUMO's desired-speed rule, used
  /// while WorldOptions::desired_speed_mps is unset.
  void set_speed_profile(const SpeedProfile& profile) { profile_ = profile; }
  const std::optional<SpeedProfile>& speed_profile() const { return profile_; }

  /// The links ahead on the chain up to ref_hi, their stop lines on the reference line and
  /// their signal states of this step.
  std::vector<road::LinkAhead> links_ahead(const ModeRequest& request);

 private:
  /// The speed (m/s) to keep now so that the ego enters the arrival window at
  /// WorldOptions::arrival_speed_mps; none without an arrival speed or the last route edge on
  /// the chain.
  std::optional<double> arrival_limit(const ModeRequest& request, double comfort_decel_mps2) const;

  NetworkCache& net_;
  const WorldOptions& options_;
  road::ManeuverLayer maneuver_;  ///< per-run memory of stop signs and yield links
  std::optional<SpeedProfile> profile_;
};

}  // namespace swarmdrive::sumo
