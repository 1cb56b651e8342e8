#include "swarmdrive/planner/evaluator.hpp"

#include <algorithm>

#include "evaluator_steps.hpp"

namespace swarmdrive::planner {

using geometry::Pose2;
using trajectory::Control;
using trajectory::StepKinematics;

const char* to_string(Violation v) {
  switch (v) {
    case Violation::kNone:
      return "none";
    case Violation::kReverse:
      return "reverse";
    case Violation::kSpeedLimit:
      return "speed_limit";
    case Violation::kAcceleration:
      return "acceleration";
    case Violation::kJerk:
      return "jerk";
    case Violation::kYawRate:
      return "yaw_rate";
    case Violation::kCurvature:
      return "curvature";
    case Violation::kSteerRate:
      return "steer_rate";
    case Violation::kSteerAcceleration:
      return "steer_acceleration";
    case Violation::kStopLine:
      return "stop_line";
    case Violation::kDrivingArea:
      return "driving_area";
    case Violation::kCollision:
      return "collision";
  }
  return "unknown";
}

Workspace::Workspace(int count)
    : controls(static_cast<std::size_t>(count)),
      poses(static_cast<std::size_t>(count) + 1),
      kinematics(static_cast<std::size_t>(count)),
      headings(static_cast<std::size_t>(count) + 1),
      half_turn_sinc(static_cast<std::size_t>(count)) {}

TrajectoryEvaluator::TrajectoryEvaluator(const Scene& scene) : scene_(scene) {}

// The steps are in evaluator_kinematics.cpp (internal constraints, kinematic costs) and
// evaluator_poses.cpp (driving area, obstacles, reference line per pose).
Evaluation TrajectoryEvaluator::evaluate(std::span<const Control> controls, Workspace& ws,
                                         bool early_exit) const {
  const Scene& sc = scene_;
  const auto n = controls.size();
  Evaluation ev;
  std::span<Pose2> poses(ws.poses.data(), n + 1);
  std::span<StepKinematics> kin(ws.kinematics.data(), n);
  std::span<Vec2> headings(ws.headings.data(), n + 1);
  std::span<double> sincs(ws.half_turn_sinc.data(), n);
  trajectory::rollout(sc.start, controls, poses, headings, sincs);
  trajectory::derive_limit_kinematics(sc.prefix, controls, sincs, sc.dt_s, sc.shape.wheelbase_m,
                                      kin);

  detail::check_internal(sc, kin, early_exit, ev);
  if (early_exit && ev.violation != Violation::kNone) {
    return ev;
  }
  const detail::PoseSums sums = detail::evaluate_poses(sc, poses, headings, kin, early_exit, ev);
  if (early_exit && ev.violation != Violation::kNone) {
    return ev;
  }
  detail::finish_costs(sc, kin, sums, ev);
  return ev;
}

// ----------------------------------------------------------------------------------------------

TrajectoryProblem::TrajectoryProblem(const Scene& scene, int workers)
    : scene_(scene), evaluator_(scene) {
  workspaces_.reserve(static_cast<std::size_t>(workers));
  for (int w = 0; w < workers; ++w) {
    workspaces_.emplace_back(scene.controls);
  }
}

int TrajectoryProblem::dimension() const {
  return 2 * (scene_.controls - static_cast<int>(scene_.frozen.size()));
}

void TrajectoryProblem::bounds(std::span<double> lower, std::span<double> upper) const {
  const Options& opt = *scene_.options;
  const double v_max =
      std::max(scene_.speed_limit_mps, scene_.start_speed_mps) * (1.0 + opt.speed_tolerance) + 0.1;
  const double l_max = v_max * scene_.dt_s;
  const double l_min = scene_.limits.allow_reverse ? -l_max : 0.0;
  // Control curvature κ relates to the arc curvature by 2·sin(κl/2)/l; 10 % headroom keeps
  // every feasible arc inside the box.
  const double k_max = 1.1 * scene_.max_curvature_1pm;
  for (std::size_t i = 0; i + 1 < lower.size(); i += 2) {
    lower[i] = l_min;
    upper[i] = l_max;
    lower[i + 1] = -k_max;
    upper[i + 1] = k_max;
  }
}

void TrajectoryProblem::to_controls(std::span<const double> x,
                                    std::span<trajectory::Control> out) const {
  const std::size_t frozen = scene_.frozen.size();
  std::copy(scene_.frozen.begin(), scene_.frozen.end(), out.begin());
  for (std::size_t i = frozen; i < out.size(); ++i) {
    out[i] = {x[2 * (i - frozen)], x[2 * (i - frozen) + 1]};
  }
}

void TrajectoryProblem::to_decision(std::span<const trajectory::Control> controls,
                                    std::span<double> x) const {
  const std::size_t frozen = scene_.frozen.size();
  for (std::size_t i = frozen; i < controls.size(); ++i) {
    x[2 * (i - frozen)] = controls[i].l_m;
    x[2 * (i - frozen) + 1] = controls[i].kappa_1pm;
  }
}

bool TrajectoryProblem::evaluate(std::span<const double> x, int worker, double* fitness) const {
  Workspace& ws = workspaces_[static_cast<std::size_t>(worker)];
  std::span<trajectory::Control> controls(ws.controls.data(), ws.controls.size());
  to_controls(x, controls);
  const Evaluation ev = evaluator_.evaluate(controls, ws, true);
  if (ev.violation != Violation::kNone) {
    return false;
  }
  *fitness = ev.total;
  return true;
}

}  // namespace swarmdrive::planner
