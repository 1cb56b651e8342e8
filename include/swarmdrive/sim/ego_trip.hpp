#pragma once
/// sim::read_ego_trip: where and how the ego's trip is defined in the scenario's route files
/// (read with pugixml): its depart time and the arrival attributes SUMO honours at its
/// destination (docs/scenarios.md, "The ego's trip").
#include <optional>
#include <string>

#include "swarmdrive/sim/scenario.hpp"

namespace swarmdrive::sim {

// The struct as agreed with the co-simulation's owner, kept as written:
// clang-format off
struct EgoTrip {
  std::string file;                         ///< the route file that defines the ego
  std::optional<double> depart_s;           ///< depart (s), if numeric
  std::optional<double> arrival_pos_m;      ///< arrivalPos (m; negative: from the edge's end), if numeric
  std::optional<int> arrival_lane;          ///< arrivalLane, if a lane index
  std::optional<double> arrival_speed_mps;  ///< arrivalSpeed (m/s), if numeric
};
// clang-format on

/// Finds the ego (scenario.ego_id) in the scenario's route files: for an .ini `routes` (sim.routes
/// + traffic) and `additional`; for a .sumocfg its route-files and additional-files. The ego is a
/// <vehicle> or <trip> with that id, or the n-th vehicle "<flowid>.<n>" of a <flow> (its depart is
/// the flow's schedule for it, counted from the run's begin as SUMO does). Values SUMO chooses at
/// run time ("random", "max", "current", "first", "triggered", a Poisson period) are nullopt;
/// SUMO 1.15's <route> carries no arrival attributes, so a route reference adds none.
/// Gzipped files are not scanned: if the ego is not in the others, the result has an empty
/// `file` and no values. Throws InputError naming the scenario and the files if the ego is not
/// defined, and if it departs before the begin (SUMO skips it) or not before the end of the run
/// ("FILE: ego.id 'ego' departs at 70 s in R, not before the end of the run (sim.duration = 60
/// s)"). A route file that cannot be read or is not well-formed XML is an InputError naming it.
EgoTrip read_ego_trip(const Scenario& scenario);

}  // namespace swarmdrive::sim
