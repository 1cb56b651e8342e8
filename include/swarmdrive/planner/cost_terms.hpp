#pragma once
/// The nine cost terms of the paper (§Costs). Each term is a mean over the trajectory's steps of a
/// dimensionless per-step penalty (formulas and units in docs/cost_terms.md); the fitness is the
/// weighted sum f = Σ_k w_k·C_k.
#include <array>
#include <cstddef>

namespace swarmdrive::planner {

enum class CostTerm : std::size_t {
  kVelocity = 0,  ///< deviation from the desired speed
  kAcceleration,  ///< acceleration relative to its limit
  kJolt,          ///< jerk relative to its limit
  kDrivingArea,   ///< closeness to the driving-area boundary
  kOrientation,   ///< heading against the lane direction
  kYawRate,       ///< yaw rate relative to its limit
  kHalting,       ///< speed above a smooth stopping profile before an active stop line
  kObstacle,      ///< closeness to obstacles, safe distance grows with speed
  kLateralBias,   ///< lateral offset from the reference line + bias
};
inline constexpr std::size_t kNumCostTerms = 9;

/// snake_case names, as used in config keys (planner.weight.<name>) and output columns.
inline constexpr std::array<const char*, kNumCostTerms> kCostTermNames = {
    "velocity", "acceleration", "jolt",     "driving_area", "orientation",
    "yaw_rate", "halting",      "obstacle", "lateral_bias"};

/// Unweighted term values C_k (dimensionless, >= 0).
using CostVector = std::array<double, kNumCostTerms>;

}  // namespace swarmdrive::planner
