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

double stop_distance(double speed_mps, double accel_mps2, double decel_mps2, double jerk_mps3,
                     double reaction_s) {
  double v = std::max(speed_mps, 0.0);
  double a = accel_mps2;
  // Reaction: the acceleration kept (a braking vehicle may stand within it).
  if (a < 0.0 && v + a * reaction_s <= 0.0) return v * v / (-2.0 * a);
  double s = v * reaction_s + 0.5 * a * reaction_s * reaction_s;
  v += a * reaction_s;
  if (v <= 0.0) return s;
  if (a <= -decel_mps2) return s + v * v / (-2.0 * a);
  // Ramp a → −decel at the jerk limit: v(t) = v + a t − j t² / 2.
  const double ramp_s = std::isinf(jerk_mps3) ? 0.0 : (a + decel_mps2) / jerk_mps3;
  if (ramp_s > 0.0) {
    const double j = jerk_mps3;
    const double t_stand = (a + std::sqrt(a * a + 2.0 * j * v)) / j;  // v(t) = 0
    const double t = std::min(ramp_s, t_stand);
    s += v * t + 0.5 * a * t * t - j * t * t * t / 6.0;
    if (t_stand <= ramp_s) return s;
    v += a * t - 0.5 * j * t * t;
  }
  return s + v * v / (2.0 * decel_mps2);
}

}  // namespace swarmdrive::road
