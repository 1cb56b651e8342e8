#pragma once
/// sumo::read_speed_restrictions: SUMO's per-vClass lane speed limits of a .net.xml, read once per
/// network from its NetFile. netconvert writes them as `<restriction vClass=".." speed=".."/>`
/// children of a `<type>` element; SUMO applies a type's restrictions to every lane of the edges
/// that name the type (`<edge type="..">`; junction-internal edges have none). Lane::getMaxSpeed
/// ignores them, Vehicle::getAllowedSpeed applies them to the vehicle's current lane only.
#include <string>
#include <unordered_map>

#include "swarmdrive/sumo/net_file.hpp"

namespace swarmdrive::sumo {

/// lane id → vClass → speed limit (m/s), for the lanes with at least one restriction.
using SpeedRestrictions = std::unordered_map<std::string, std::unordered_map<std::string, double>>;

/// The restrictions of the network `net` (plain or gzipped); empty for no network (then every
/// lane keeps its own speed).
SpeedRestrictions read_speed_restrictions(const NetFile& net);

/// The limit (m/s) of lane `lane_id` for `vclass`: its restriction for that class, else
/// `lane_speed_mps`.
double restricted_speed(const SpeedRestrictions& restrictions, const std::string& lane_id,
                        const std::string& vclass, double lane_speed_mps);

}  // namespace swarmdrive::sumo
