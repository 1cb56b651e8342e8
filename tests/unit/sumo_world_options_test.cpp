// WorldOptions: the defaults are valid and every out-of-range field is named once (no SUMO).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "swarmdrive/sumo/world_options.hpp"

namespace swarmdrive::sumo {
namespace {

TEST(SumoWorldOptions, DefaultsAreValid) {
  const WorldOptions o;
  std::string error = "unset";
  EXPECT_TRUE(o.is_valid(&error));
  EXPECT_EQ(error, "");
  EXPECT_NO_THROW(require_valid(o));
}

TEST(SumoWorldOptions, AnOutOfRangeFieldIsNamedWithItsValue) {
  WorldOptions o;
  o.area_quantum_m = 0.0;
  std::string error;
  EXPECT_FALSE(o.is_valid(&error));
  EXPECT_EQ(error, "world.area_quantum_m = 0: expected > 0");
  try {
    require_valid(o);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "sumo::WorldOptions: world.area_quantum_m = 0: expected > 0");
  }
}

TEST(SumoWorldOptions, EveryKindOfRangeIsChecked) {
  const auto error_of = [](auto change) {
    WorldOptions o;
    change(o);
    return o.validate();
  };
  EXPECT_EQ(error_of([](WorldOptions& o) { o.prediction_steps = 0; }),
            "world.prediction_steps = 0: expected >= 1");
  EXPECT_EQ(error_of([](WorldOptions& o) { o.area_behind_m = -1.0; }),
            "world.area_behind_m = -1: expected >= 0");
  EXPECT_EQ(error_of([](WorldOptions& o) { o.follow_aligned_cos = 1.5; }),
            "world.follow_aligned_cos = 1.5: expected in [-1, 1]");
  EXPECT_EQ(error_of([](WorldOptions& o) { o.comfort_decel_fraction = 0.0; }),
            "world.comfort_decel_fraction = 0: expected in (0, 1]");
  EXPECT_EQ(error_of([](WorldOptions& o) {
              o.neighbour_radius_m = std::numeric_limits<double>::quiet_NaN();
            }),
            "world.neighbour_radius_m = nan: expected > 0");
  EXPECT_EQ(error_of([](WorldOptions& o) { o.desired_speed_mps = 0.0; }),
            "world.desired_speed_mps = 0: expected > 0");
  EXPECT_EQ(error_of([](WorldOptions& o) { o.desired_speed_mps.reset(); }), "")
      << "unset: SUMO's rule";
  EXPECT_EQ(error_of([](WorldOptions& o) { o.lead_in_max_m = -1.0; }),
            "world.lead_in_max_m = -1: expected >= 0");
  EXPECT_EQ(error_of([](WorldOptions& o) { o.lead_out_max_m = -1.0; }),
            "world.lead_out_max_m = -1: expected >= 0");
  // The first offending field is the one reported.
  EXPECT_EQ(error_of([](WorldOptions& o) {
              o.stop_gap_s = 0.0;
              o.max_chain_pieces = 0;
            }),
            "world.stop_gap_s = 0: expected > 0");
}

}  // namespace
}  // namespace swarmdrive::sumo
