#include "swarmdrive/planner/options.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/geometry/footprint.hpp"

namespace swarmdrive::planner {
namespace {

/// The config key of an Options field path ("particles" -> "planner.particles").
std::string config_key(const std::string& field) {
  return "planner." + field;
}

/// The config key of a PsoOptions field: planner.<field>, with max_iterations exposed as
/// planner.iterations.
std::string pso_config_key(const std::string& field) {
  return config_key(field == "max_iterations" ? "iterations" : field);
}

[[noreturn]] void fail(const std::string& key, const std::string& expected, double value) {
  std::ostringstream os;
  os << expected << ", got " << value;
  throw InputError("", config_key(key), os.str());
}

void require_finite(const std::string& key, double v) {
  if (!std::isfinite(v)) {
    fail(key, "must be a finite number", v);
  }
}

void require_positive(const std::string& key, double v) {
  require_finite(key, v);
  if (v <= 0.0) {
    fail(key, "must be > 0", v);
  }
}

void require_non_negative(const std::string& key, double v) {
  require_finite(key, v);
  if (v < 0.0) {
    fail(key, "must be >= 0", v);
  }
}

}  // namespace

void Options::validate() const {
  if (poses < 3 || poses > 200) {
    fail("poses", "must be in [3, 200]", poses);
  }
  require_positive("dt", dt_s);
  require_non_negative("frozen_horizon", frozen_horizon_s);
  if (frozen_controls() >= controls()) {
    std::ostringstream os;
    os << "must be shorter than the trajectory ((poses - 2) * dt = " << (poses - 2) * dt_s
       << " s), got " << frozen_horizon_s;
    throw InputError("", config_key("frozen_horizon"), os.str());
  }
  if (particles < 2 || particles > 100000) {
    fail("particles", "must be in [2, 100000]", particles);
  }
  if (const auto invalid = pso.first_invalid()) {
    throw InputError("", pso_config_key(invalid->field), invalid->message);
  }
  require_non_negative("warm_initial_velocity_fraction", warm_initial_velocity_fraction);
  if (warm_initial_velocity_fraction > 1.0) {
    fail("warm_initial_velocity_fraction", "must be in [0, 1]", warm_initial_velocity_fraction);
  }
  if (threads < 1 || threads > 256) {
    fail("threads", "must be in [1, 256]", threads);
  }
  require_non_negative("drop_fraction", drop_fraction);
  if (drop_fraction > 1.0) {
    fail("drop_fraction", "must be in [0, 1]", drop_fraction);
  }
  if (min_valid_initial < 1 || min_valid_initial > particles) {
    fail("min_valid_initial", "must be in [1, planner.particles]", min_valid_initial);
  }
  if (max_sampling_rounds < 1) {
    fail("max_sampling_rounds", "must be >= 1", max_sampling_rounds);
  }
  if (ego_circles < 1 || ego_circles > geometry::kMaxCircles) {
    fail("ego_circles", "must be in [1, 8]", ego_circles);
  }
  require_non_negative("safety_margin", safety_margin_m);
  require_non_negative("area_margin", area_margin_m);
  require_non_negative("speed_tolerance", speed_tolerance);
  require_non_negative("max_steer_accel", max_steer_accel_radps2);
  for (std::size_t k = 0; k < kNumCostTerms; ++k) {
    require_non_negative(std::string("weight.") + kCostTermNames[k], weights[k]);
  }
  require_positive("shape.speed_scale", shape.speed_scale_mps);
  require_positive("shape.area_comfort", shape.area_comfort_m);
  require_non_negative("shape.clearance_base", shape.clearance_base_m);
  require_non_negative("shape.clearance_time_gap", shape.clearance_time_gap_s);
  require_positive("shape.following_base", shape.following_base_m);
  require_non_negative("shape.following_time_gap", shape.following_time_gap_s);
  if (shape.clearance_base_m + shape.clearance_time_gap_s <= 0.0) {
    fail("shape.clearance_base", "clearance base and time gap must not both be 0",
         shape.clearance_base_m);
  }
  require_positive("shape.lateral_scale", shape.lateral_scale_m);
  require_positive("shape.halting_decel", shape.halting_decel_mps2);
  require_positive("shape.halting_speed_scale", shape.halting_speed_scale_mps);
  require_positive("shape.accel_scale", shape.accel_scale_mps2);
  require_positive("shape.decel_scale", shape.decel_scale_mps2);
  require_positive("shape.jerk_scale", shape.jerk_scale_mps3);
  require_positive("shape.yaw_rate_scale", shape.yaw_rate_scale_radps);
  require_positive("fallback_decel", fallback_decel_mps2);
}

int Options::frozen_controls() const {
  if (!(dt_s > 0.0) || !(frozen_horizon_s > 0.0)) {
    return 0;
  }
  // Whole steps that cover the frozen horizon; a tiny epsilon keeps 0.3 / 0.3 at one step. A
  // ratio beyond int (1e300 s, dt 1e-300 s) would make the cast undefined: saturate, so that
  // validate() reports it as longer than the trajectory.
  const double steps = std::ceil(frozen_horizon_s / dt_s - 1e-9);
  return steps >= static_cast<double>(std::numeric_limits<int>::max())
             ? std::numeric_limits<int>::max()
             : static_cast<int>(steps);
}

}  // namespace swarmdrive::planner
