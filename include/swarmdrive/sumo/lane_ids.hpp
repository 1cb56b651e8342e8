#pragma once
/// SUMO's naming of network elements, read from ids: a junction-internal lane is
/// ":<junction>_<link>_<lane>".
#include <string>

namespace swarmdrive::sumo {

/// The junction id of a junction-internal lane id (":J1_6_0" → "J1"); "" for other ids.
std::string junction_of_internal_lane(const std::string& lane_id);

}  // namespace swarmdrive::sumo
