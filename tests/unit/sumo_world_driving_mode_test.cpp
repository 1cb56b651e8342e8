// SUMO's desired-speed rule (issue 12): min(vType maxSpeed, lane limit × speedFactor), the
// scenario's desired speed overriding only when set (no SUMO).
#include <gtest/gtest.h>

#include <optional>

#include "swarmdrive/sumo/driving_mode.hpp"

namespace swarmdrive::sumo {
namespace {

SpeedProfile profile(double max_speed, double factor) {
  SpeedProfile p;
  p.max_speed_mps = max_speed;
  p.speed_factor = factor;
  p.allowed_speed_mps = 0.0;
  return p;
}

TEST(SumoWorldDrivingMode, UnsetDesiredSpeedFollowsSumosRule) {
  // A 100 km/h motorway lane (27.78 m/s), a car with maxSpeed 55.56 and speedFactor 1.1.
  EXPECT_DOUBLE_EQ(desired_speed(std::nullopt, profile(55.56, 1.1), 27.78), 27.78 * 1.1);
  // The vType's maxSpeed caps it (a truck: 25 m/s).
  EXPECT_DOUBLE_EQ(desired_speed(std::nullopt, profile(25.0, 1.1), 27.78), 25.0);
  // A slow driver (speedFactor 0.9) on a 50 km/h street.
  EXPECT_DOUBLE_EQ(desired_speed(std::nullopt, profile(55.56, 0.9), 13.89), 13.89 * 0.9);
  // Without a profile: the lane's limit.
  EXPECT_DOUBLE_EQ(desired_speed(std::nullopt, std::nullopt, 27.78), 27.78);
}

TEST(SumoWorldDrivingMode, ASetDesiredSpeedOverridesAndIsCappedByTheLimit) {
  EXPECT_DOUBLE_EQ(desired_speed(10.0, profile(55.56, 1.1), 27.78), 10.0);
  EXPECT_DOUBLE_EQ(desired_speed(30.0, profile(55.56, 1.1), 27.78), 27.78);
  EXPECT_DOUBLE_EQ(vehicle_limit(30.0, profile(55.56, 1.1), 27.78), 27.78) << "limits unscaled";
}

TEST(SumoWorldDrivingMode, LaneLimitsAreScaledLikeTheDesiredSpeed) {
  EXPECT_DOUBLE_EQ(vehicle_limit(std::nullopt, profile(55.56, 1.2), 13.89), 13.89 * 1.2);
  EXPECT_DOUBLE_EQ(vehicle_limit(std::nullopt, profile(15.0, 1.2), 13.89), 15.0);
  EXPECT_DOUBLE_EQ(vehicle_limit(std::nullopt, std::nullopt, 13.89), 13.89);
}

}  // namespace
}  // namespace swarmdrive::sumo
