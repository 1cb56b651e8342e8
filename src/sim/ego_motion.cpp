#include "swarmdrive/sim/ego_motion.hpp"

#include <cmath>

#include "swarmdrive/geometry/footprint.hpp"
#include "swarmdrive/trajectory/rollout.hpp"

namespace swarmdrive::sim {

using geometry::Pose2;
using geometry::Vec2;

geometry::VehicleShape shape_from_sumo(double length_m, double width_m) {
  geometry::VehicleShape s;
  s.length_m = length_m;
  s.width_m = width_m;
  s.wheelbase_m = 0.6 * length_m;
  s.rear_overhang_m = 0.22 * length_m;
  return s;
}

world::Polygon footprint_of(const sumo::VehicleInfo& v) {
  const Pose2 centre{v.front.x - 0.5 * v.length_m * std::cos(v.front.yaw_rad),
                     v.front.y - 0.5 * v.length_m * std::sin(v.front.yaw_rad), v.front.yaw_rad};
  return geometry::oriented_box(centre, v.length_m, v.width_m);
}

EgoMotion::EgoMotion(const sumo::VehicleInfo& first, double dt_s, double step_s, double time_s)
    : id_(first.id),
      shape_(shape_from_sumo(first.length_m, first.width_m)),
      dt_s_(dt_s),
      step_s_(step_s),
      time_s_(time_s),
      speed_mps_(first.speed_mps) {
  const double to_rear = shape_.length_m - shape_.rear_overhang_m;
  pose_ = {first.front.x - to_rear * std::cos(first.front.yaw_rad),
           first.front.y - to_rear * std::sin(first.front.yaw_rad), first.front.yaw_rad};
  // Straight constant-speed history before takeover.
  const auto steps = static_cast<int>(std::ceil(2.0 * dt_s_ / step_s_ - 1e-9));
  for (int k = steps; k >= 1; --k) {
    const double back = speed_mps_ * step_s_ * k;
    history_.push_back({pose_.x - back * std::cos(pose_.yaw_rad),
                        pose_.y - back * std::sin(pose_.yaw_rad), pose_.yaw_rad});
  }
}

geometry::Pose2 EgoMotion::front() const {
  const double to_front = shape_.length_m - shape_.rear_overhang_m;
  return {pose_.x + to_front * std::cos(pose_.yaw_rad),
          pose_.y + to_front * std::sin(pose_.yaw_rad), pose_.yaw_rad};
}

world::Polygon EgoMotion::footprint() const {
  return geometry::footprint_polygon(shape_, pose_);
}

sumo::EgoTrack EgoMotion::track() const {
  sumo::EgoTrack t;
  t.id = id_;
  t.rear_axle = pose_;
  t.speed_mps = speed_mps_;
  t.accel_mps2 = accel_mps2_;
  t.yaw_rate_radps = yaw_rate_radps_;
  t.shape = shape_;
  t.past_dt_s = dt_s_;
  // Past poses at −2Δt and −Δt, interpolated between the recorded SUMO steps.
  const auto n = static_cast<double>(history_.size());
  for (const double back_s : {2.0 * dt_s_, dt_s_}) {
    const double idx = n - back_s / step_s_;  // history_[n - k] is k steps back
    const double lo = std::floor(idx + 1e-9);
    const double f = idx - lo;
    const auto i = static_cast<std::size_t>(std::max(0.0, lo));
    const Pose2& a = history_[std::min(i, history_.size() - 1)];
    const Pose2& b = i + 1 < history_.size() ? history_[i + 1] : pose_;
    t.past_poses.push_back({a.x + f * (b.x - a.x), a.y + f * (b.y - a.y),
                            a.yaw_rad + f * geometry::wrap_angle(b.yaw_rad - a.yaw_rad)});
  }
  return t;
}

EgoMotion::Step EgoMotion::advance(const planner::Plan& plan, double t_next_s) {
  const trajectory::Trajectory& traj = plan.trajectory;
  const double t = t_next_s - plan.start_time_s;
  // Follow the plan's arcs with a continuous speed (SUMO derives its speed and acceleration from
  // the moves; the plan's piecewise-constant step speeds would look like jumps to it).
  const trajectory::MotionSample m =
      trajectory::sample_motion(traj.start, traj.controls, traj.dt_s, traj.prefix, t);
  const auto idx = static_cast<std::size_t>(std::clamp(
      std::floor(t / traj.dt_s - 1e-9), 0.0, static_cast<double>(traj.kinematics.size() - 1)));
  const trajectory::StepKinematics& k = traj.kinematics[idx];
  Step step;
  step.distance_m = (m.pose.position() - pose_.position()).norm();
  // Speed as driven; acceleration and jerk as planned for the step being driven (finite
  // differences over the planner's Δt, the quantities its limits and cost terms use). The
  // interpolation between poses adds a wiggle of its own that is not part of the plan.
  step.speed_mps = m.speed_mps;
  step.accel_mps2 = k.accel_mps2;
  step.jerk_mps3 = k.jerk_mps3;
  step.yaw_rate_radps = k.yaw_rate_radps;

  history_.push_back(pose_);
  const auto keep = static_cast<std::size_t>(std::ceil(2.0 * dt_s_ / step_s_ - 1e-9)) + 1;
  while (history_.size() > keep) {
    history_.pop_front();
  }
  pose_ = m.pose;
  speed_mps_ = m.speed_mps;
  accel_mps2_ = m.accel_mps2;
  yaw_rate_radps_ = k.yaw_rate_radps;
  time_s_ = t_next_s;
  step.front = front();
  return step;
}

}  // namespace swarmdrive::sim
