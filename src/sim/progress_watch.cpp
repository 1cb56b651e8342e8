// sim::ProgressWatch: no progress for N s → stuck, and why.
#include "swarmdrive/sim/progress_watch.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "swarmdrive/geometry/polygon.hpp"

namespace swarmdrive::sim {

ProgressWatch::ProgressWatch(double stuck_after_s, double min_progress_m, double start_s,
                             double signal_after_s)
    : stuck_after_s_(stuck_after_s),
      min_progress_m_(min_progress_m),
      signal_after_s_(signal_after_s),
      since_s_(start_s),
      last_time_s_(start_s) {}

bool ProgressWatch::update(double time_s, double odometer_m, bool at_signal) {
  const double dt = std::max(0.0, time_s - last_time_s_);
  last_time_s_ = time_s;
  if (odometer_m - since_odometer_m_ >= min_progress_m_) {
    since_s_ = time_s;
    since_odometer_m_ = odometer_m;
    signal_wait_s_ = 0.0;
  }
  signal_run_s_ = at_signal ? signal_run_s_ + dt : 0.0;
  if (at_signal && signal_after_s_ > 0.0) signal_wait_s_ += dt;
  if (stuck_after_s_ <= 0.0) return false;
  // 1e-9: a whole number of steps of stuck_after_s counts despite the summed step rounding.
  if (signal_after_s_ > 0.0 && signal_run_s_ >= signal_after_s_ - 1e-9) return true;
  return time_s - since_s_ - signal_wait_s_ >= stuck_after_s_ - 1e-9;
}

std::string_view stuck_cause_name(StuckCause cause) {
  switch (cause) {
    case StuckCause::kNoValidTrajectory:
      return "no_valid_trajectory";
    case StuckCause::kBlockedByVehicle:
      return "blocked_by_vehicle";
    case StuckCause::kSignal:
      return "signal";
    case StuckCause::kRightOfWay:
      return "right_of_way";
    case StuckCause::kShortOfDestination:
      return "short_of_destination";
    case StuckCause::kUnknown:
      break;
  }
  return "unknown";
}

std::string vehicle_ahead(const geometry::Pose2& pose, double front_offset_m, double half_width_m,
                          const world::Polygon& footprint,
                          const std::vector<std::pair<std::string, world::Polygon>>& others,
                          double max_gap_m) {
  const double c = std::cos(pose.yaw_rad);
  const double s = std::sin(pose.yaw_rad);
  std::string nearest;
  double nearest_gap = std::numeric_limits<double>::infinity();
  for (const auto& [id, poly] : others) {
    if (poly.vertices.empty()) continue;
    geometry::Vec2 centre(0.0, 0.0);
    for (const geometry::Vec2& v : poly.vertices) centre += v;
    centre /= static_cast<double>(poly.vertices.size());
    const double dx = centre.x() - pose.x;
    const double dy = centre.y() - pose.y;
    const double ahead = c * dx + s * dy - front_offset_m;
    const double side = -s * dx + c * dy;
    if (ahead <= 0.0 || std::abs(side) > half_width_m + 1.5) continue;
    const double gap = geometry::polygon_distance(footprint, poly);
    if (gap <= max_gap_m && gap < nearest_gap) {
      nearest_gap = gap;
      nearest = id;
    }
  }
  return nearest;
}

StuckCause stuck_cause(bool fallback, const std::string& vehicle,
                       const std::optional<world::StopLine>& stop_line,
                       std::optional<double> metres_to_go) {
  if (fallback) return StuckCause::kNoValidTrajectory;
  if (!vehicle.empty()) return StuckCause::kBlockedByVehicle;
  if (stop_line) {
    if (stop_line->reason == "red" || stop_line->reason == "yellow") return StuckCause::kSignal;
    if (stop_line->reason == "stop_sign" || stop_line->reason == "yield") {
      return StuckCause::kRightOfWay;
    }
  }
  if (metres_to_go && *metres_to_go <= kShortOfDestination_m) {
    return StuckCause::kShortOfDestination;
  }
  return StuckCause::kUnknown;
}

}  // namespace swarmdrive::sim
