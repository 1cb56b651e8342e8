#pragma once
/// TraCI results read by detail::ApiBridge (bridge_api.hpp): the typed values of a subscription
/// result map and the variables subscribed. TraCI types are libsumo's for both APIs. Include
/// after <libsumo/libsumo.h> or <libsumo/libtraci.h>.
#ifndef LIBSUMO_NAMESPACE
#error "include <libsumo/libsumo.h> or <libsumo/libtraci.h> before bridge_results.hpp"
#endif

#include <string>
#include <vector>

namespace swarmdrive::sumo::detail {

namespace tc = libsumo;  // TraCI constants and result types (shared by libsumo and libtraci)

template <class T>
const T* result_as(const tc::TraCIResults& vars, int var) {
  const auto it = vars.find(var);
  return it == vars.end() ? nullptr : dynamic_cast<const T*>(it->second.get());
}

inline double result_double(const tc::TraCIResults& vars, int var, double fallback) {
  const auto* r = result_as<tc::TraCIDouble>(vars, var);
  return r != nullptr && r->value != tc::INVALID_DOUBLE_VALUE ? r->value : fallback;
}

inline int result_int(const tc::TraCIResults& vars, int var, int fallback) {
  const auto* r = result_as<tc::TraCIInt>(vars, var);
  return r != nullptr && r->value != tc::INVALID_INT_VALUE ? r->value : fallback;
}

inline std::string result_string(const tc::TraCIResults& vars, int var) {
  const auto* r = result_as<tc::TraCIString>(vars, var);
  return r != nullptr ? r->value : std::string();
}

/// SUMO reports INVALID_DOUBLE_VALUE (-2^30) for lane quantities of vehicles off the lanes.
inline double valid_or(double v, double fallback) {
  return v == tc::INVALID_DOUBLE_VALUE ? fallback : v;
}

// Variables of the vehicle context subscription (all of VehicleInfo; VAR_ROUTE_ID only to see
// when a cached route went stale). VAR_STOPSTATE doubles as the "this entry is a vehicle" mark.
inline const std::vector<int> kVehicleVars = {
    tc::VAR_POSITION,         tc::VAR_ANGLE,    tc::VAR_SPEED,        tc::VAR_ACCELERATION,
    tc::VAR_LENGTH,           tc::VAR_WIDTH,    tc::VAR_LANE_ID,      tc::VAR_LANEPOSITION,
    tc::VAR_LANEPOSITION_LAT, tc::VAR_TYPE,     tc::VAR_VEHICLECLASS, tc::VAR_ROUTE_INDEX,
    tc::VAR_ROUTE_ID,         tc::VAR_STOPSTATE};
// Persons: no type-delegated variables (length, width, vClass) — libsumo 1.15 files their results
// under the *type id* instead of the person id (measured); those come from VehicleType instead.
inline const std::vector<int> kPersonVars = {tc::VAR_POSITION, tc::VAR_ANGLE,
                                             tc::VAR_SPEED,    tc::VAR_TYPE,
                                             tc::VAR_LANE_ID,  tc::VAR_LANEPOSITION};

}  // namespace swarmdrive::sumo::detail
