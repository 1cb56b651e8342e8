#pragma once
/// The fallback trajectory, used when no particle is valid: the frozen controls (scene.frozen)
/// unchanged, then braking to a stop along the previous path (or, on a cold start, along the
/// current curvature fading to straight), ramping the deceleration up to
/// Options::fallback_decel_mps2 at the jerk limit. It is flagged in the Plan; it is never empty
/// and never contains NaN.
#include <span>

#include "swarmdrive/planner/scene.hpp"

namespace swarmdrive::planner {

/// `path` is the previous trajectory shifted to now (size scene.controls) or empty.
/// Writes scene.controls controls into out.
void fallback_controls(const Scene& scene, std::span<const trajectory::Control> path,
                       std::span<trajectory::Control> out);

}  // namespace swarmdrive::planner
