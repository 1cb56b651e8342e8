// sim::ObservedMotion: the SUMO-driven ego's motion by finite differences
// (include/swarmdrive/sim/observed_motion.hpp).
#include "swarmdrive/sim/observed_motion.hpp"

#include <algorithm>
#include <cmath>

#include "swarmdrive/geometry/footprint.hpp"
#include "swarmdrive/sim/ego_motion.hpp"

namespace swarmdrive::sim {

using geometry::Pose2;

namespace {

/// Rear-axle pose of a SUMO vehicle (SUMO's position is the front-bumper centre).
Pose2 rear_axle_of(const sumo::VehicleInfo& v, const geometry::VehicleShape& shape) {
  const double to_rear = shape.length_m - shape.rear_overhang_m;
  return {v.front.x - to_rear * std::cos(v.front.yaw_rad),
          v.front.y - to_rear * std::sin(v.front.yaw_rad), v.front.yaw_rad};
}

}  // namespace

ObservedMotion::ObservedMotion(const sumo::VehicleInfo& first, double dt_s, double step_s,
                               double time_s)
    : id_(first.id),
      shape_(shape_from_sumo(first.length_m, first.width_m)),
      step_s_(step_s),
      span_(static_cast<std::size_t>(std::max(1.0, std::round(dt_s / step_s)))),
      time_s_(time_s) {
  pose_ = rear_axle_of(first, shape_);
  now_ = {pose_, first.speed_mps, 0.0};
  // Straight constant-speed history before the first observation: 2Δt of it (the world builder's
  // past poses reach back 2Δt).
  for (std::size_t k = 2 * span_; k >= 1; --k) {
    const double back = first.speed_mps * step_s_ * static_cast<double>(k);
    history_.push_back({{pose_.x - back * std::cos(pose_.yaw_rad),
                         pose_.y - back * std::sin(pose_.yaw_rad), pose_.yaw_rad},
                        first.speed_mps,
                        0.0});
  }
}

ObservedMotion::Step ObservedMotion::observe(const sumo::VehicleInfo& ego, double time_s) {
  history_.push_back(now_);
  history_.pop_front();
  // history_[k] is 2·span_ − k steps back: Δt back is history_[span_].
  const Sample& back = history_[span_];
  const double span_s = static_cast<double>(span_) * step_s_;
  Sample next;
  next.pose = rear_axle_of(ego, shape_);
  next.speed_mps = ego.speed_mps;
  next.accel_mps2 = (next.speed_mps - back.speed_mps) / span_s;
  Step step;
  step.speed_mps = next.speed_mps;
  step.accel_mps2 = next.accel_mps2;
  step.jerk_mps3 = (next.accel_mps2 - back.accel_mps2) / span_s;
  step.yaw_rate_radps = geometry::wrap_angle(next.pose.yaw_rad - back.pose.yaw_rad) / span_s;
  step.distance_m = std::max(ego.speed_mps, 0.0) * (time_s - time_s_);
  now_ = next;
  pose_ = next.pose;
  yaw_rate_radps_ = step.yaw_rate_radps;
  time_s_ = time_s;
  return step;
}

sumo::EgoTrack ObservedMotion::track() const {
  sumo::EgoTrack t;
  t.id = id_;
  t.rear_axle = pose_;
  t.speed_mps = now_.speed_mps;
  t.accel_mps2 = now_.accel_mps2;
  t.yaw_rate_radps = yaw_rate_radps_;
  t.shape = shape_;
  t.past_dt_s = static_cast<double>(span_) * step_s_;
  t.past_poses = {history_.front().pose, history_[span_].pose};  // −2Δt, −Δt
  return t;
}

world::Polygon ObservedMotion::footprint() const {
  return geometry::footprint_polygon(shape_, pose_);
}

}  // namespace swarmdrive::sim
