// planner::Plan -> JSON (include/swarmdrive/planner/plan_json.hpp).
#include "swarmdrive/planner/plan_json.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

namespace swarmdrive::planner {
namespace {

using nlohmann::json;

/// A number, or null if it is not finite (JSON has no inf/nan).
json number(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

json pose_json(const geometry::Pose2& p) {
  return json::array({number(p.x), number(p.y), number(p.yaw_rad)});
}

json poses_json(const std::vector<geometry::Pose2>& poses) {
  json a = json::array();
  for (const geometry::Pose2& p : poses) a.push_back(pose_json(p));
  return a;
}

json swarm_json(const std::vector<std::vector<geometry::Pose2>>& swarm) {
  json a = json::array();
  for (const auto& particle : swarm) a.push_back(poses_json(particle));
  return a;
}

json costs_json(const planner::CostVector& costs) {
  json o = json::object();
  for (std::size_t k = 0; k < planner::kNumCostTerms; ++k) {
    o[planner::kCostTermNames[k]] = number(costs[k]);
  }
  return o;
}

/// One array per kinematic quantity, element i for control i.
template <class Member>
json column(const std::vector<trajectory::StepKinematics>& kin, Member member) {
  json a = json::array();
  for (const trajectory::StepKinematics& k : kin) a.push_back(number(k.*member));
  return a;
}

json trajectory_json(const trajectory::Trajectory& t) {
  using K = trajectory::StepKinematics;
  json controls = json::array();
  for (const trajectory::Control& c : t.controls) {
    controls.push_back(json::array({number(c.l_m), number(c.kappa_1pm)}));
  }
  return {
      {"dt_s", number(t.dt_s)},
      {"poses", poses_json(t.poses)},
      {"controls", std::move(controls)},
      {"speed_mps", column(t.kinematics, &K::speed_mps)},
      {"accel_mps2", column(t.kinematics, &K::accel_mps2)},
      {"jerk_mps3", column(t.kinematics, &K::jerk_mps3)},
      {"yaw_rate_radps", column(t.kinematics, &K::yaw_rate_radps)},
      {"curvature_1pm", column(t.kinematics, &K::curvature_1pm)},
      {"steer_rad", column(t.kinematics, &K::steer_rad)},
      {"steer_rate_radps", column(t.kinematics, &K::steer_rate_radps)},
  };
}

}  // namespace

nlohmann::json plan_to_json(const planner::Plan& plan, bool include_swarms) {
  json j = {
      {"status", planner::to_string(plan.status)},
      {"termination", planner::to_string(plan.stop_reason)},
      {"budget_exceeded", plan.budget_exceeded},
      {"iterations", plan.iterations},
      {"evaluations", plan.evaluations},
      {"valid_initial", plan.valid_initial},
      {"valid_final", plan.valid_final},
      {"valid_personal_best", plan.valid_personal_best},
      {"sampling_rounds", plan.sampling_rounds},
      {"warm_started", plan.warm_started},
      {"wall_ms", number(plan.wall_ms)},
      {"start_time_s", number(plan.start_time_s)},
      {"time_offset_s", number(plan.time_offset_s)},
      {"frozen_controls", plan.frozen_controls},
      {"total_cost", number(plan.total_cost)},
      {"costs", costs_json(plan.costs)},
      {"weighted_costs", costs_json(plan.weighted_costs)},
      {"min_clearance_m", number(plan.min_clearance_m)},
      {"warnings", plan.warnings},
      {"trajectory", trajectory_json(plan.trajectory)},
  };
  if (include_swarms) {
    j["initial_swarm"] = swarm_json(plan.initial_swarm);
    j["final_swarm"] = swarm_json(plan.final_swarm);
  }
  return j;
}

}  // namespace swarmdrive::planner
