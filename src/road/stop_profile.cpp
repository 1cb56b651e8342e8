#include "swarmdrive/road/stop_profile.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace swarmdrive::road {

double stop_decel(double speed_mps, double room_m, double accel_mps2) {
  if (speed_mps <= 0.0) return 0.0;
  if (room_m <= 0.0) return std::numeric_limits<double>::infinity();
  return std::max(speed_mps * speed_mps / (2.0 * room_m), -accel_mps2);
}

double braking_s(double s0_m, double speed_mps, double decel_mps2, double t_s) {
  if (speed_mps <= 0.0 || std::isinf(decel_mps2)) return s0_m;
  const double t_stop = speed_mps / decel_mps2;
  const double t = std::min(t_s, t_stop);
  return s0_m + speed_mps * t - 0.5 * decel_mps2 * t * t;
}

}  // namespace swarmdrive::road
