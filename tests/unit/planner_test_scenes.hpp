#pragma once
// Small road scenes built in code for the planner's behaviour tests, and a closed loop that
// moves the ego along each plan like the co-simulation does.
#include <cmath>
#include <vector>

#include "swarmdrive/geometry/polygon.hpp"
#include "swarmdrive/planner/planner.hpp"
#include "swarmdrive/world/snapshot.hpp"

namespace swarmdrive::test {

using geometry::Polygon;
using geometry::Pose2;
using geometry::Vec2;

/// A straight road along +x from x0 to x1 whose area spans y in [y_min, y_max]; the reference
/// line is y = 0 (the ego lane's centre).
inline world::Snapshot straight_road(double x0, double x1, double y_min, double y_max,
                                     double speed_mps, double desired_mps) {
  world::Snapshot s;
  s.ego.pose = {0.0, 0.0, 0.0};
  s.ego.speed_mps = speed_mps;
  s.area.rings.push_back(Polygon{{{x0, y_min}, {x1, y_min}, {x1, y_max}, {x0, y_max}}});
  for (double x = x0; x <= x1 + 1e-9; x += 10.0) {
    s.area.reference.points.emplace_back(x, 0.0);
  }
  s.mode.desired_speed_mps = desired_mps;
  s.mode.speed_limit_mps = std::max(desired_mps, 13.9);
  return s;
}

/// A static car-sized box obstacle centred at (x, y).
inline world::Obstacle parked_car(const std::string& id, double x, double y, double yaw = 0.0) {
  world::Obstacle o;
  o.id = id;
  o.is_static = true;
  o.shape = geometry::oriented_box({0.0, 0.0, 0.0}, 4.5, 1.8);
  o.predicted = {{x, y, yaw}};
  return o;
}

/// Moves the ego along each plan by `period_s` and feeds the next snapshot back, keeping the
/// ego's past poses at the planner's Δt spacing (the prefix).
class ClosedLoop {
 public:
  ClosedLoop(world::Snapshot start, const planner::Options& options, double period_s)
      : snapshot_(std::move(start)), planner_(options), period_s_(period_s) {
    history_.push_back(snapshot_.ego.pose);
  }

  const planner::Plan& step() {
    const int lag = static_cast<int>(std::lround(planner_.options().dt_s / period_s_));
    snapshot_.ego.past_dt_s = planner_.options().dt_s;
    snapshot_.ego.past_poses.clear();
    const int h = static_cast<int>(history_.size()) - 1;
    if (h >= 2 * lag) {
      snapshot_.ego.past_poses = {history_[static_cast<std::size_t>(h - 2 * lag)],
                                  history_[static_cast<std::size_t>(h - lag)]};
    }
    plan_ = planner_.plan(snapshot_);
    const auto& traj = plan_.trajectory;
    // Pose 0 of the plan may lie up to one Δt before the snapshot time (time_offset_s).
    const double t = plan_.time_offset_s + period_s_;
    const Pose2 next = trajectory::pose_at(traj.start, traj.controls, traj.dt_s, t);
    const auto step = std::min(traj.kinematics.size() - 1,
                               static_cast<std::size_t>(std::floor(t / traj.dt_s + 1e-9)));
    const auto& k0 = traj.kinematics[step];
    snapshot_.ego.pose = next;
    snapshot_.ego.speed_mps = k0.speed_mps;
    snapshot_.ego.accel_mps2 = k0.accel_mps2;
    snapshot_.ego.yaw_rate_radps = k0.yaw_rate_radps;
    snapshot_.time_s += period_s_;
    history_.push_back(next);
    return plan_;
  }

  const world::Snapshot& snapshot() const { return snapshot_; }
  world::Snapshot& snapshot() { return snapshot_; }

 private:
  world::Snapshot snapshot_;
  planner::Planner planner_;
  double period_s_;
  std::vector<Pose2> history_;
  planner::Plan plan_;
};

}  // namespace swarmdrive::test
