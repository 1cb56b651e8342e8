#pragma once
/// The named steps of TrajectoryEvaluator::evaluate (private to src/planner): internal
/// constraints on the kinematics, the per-pose terms (driving area, obstacles, reference line)
/// and the kinematic cost terms. Each step records the first violation in the Evaluation with
/// record_violation, so the steps run in the order evaluate() calls them give the same first
/// violation as one loop would.
#include <span>

#include "swarmdrive/planner/evaluator.hpp"

namespace swarmdrive::planner::detail {

/// Clearance reported when no obstacle is within reach (m).
inline constexpr double kFarClearance = 50.0;

/// Records v at step unless an earlier violation is recorded already.
inline void record_violation(Evaluation& ev, Violation v, int step) {
  if (ev.violation == Violation::kNone) {
    ev.violation = v;
    ev.violation_step = step;
  }
}

/// Internal constraints (paper §Constraints) on the steps the planner may still change
/// (the non-frozen ones): reverse, speed envelope, acceleration, jerk, yaw rate, curvature,
/// steering rate. With early_exit it stops at the first violation.
void check_internal(const Scene& scene, std::span<const trajectory::StepKinematics> kin,
                    bool early_exit, Evaluation& ev);

/// Sums of the per-pose cost terms (unweighted, not yet divided by the pose count).
struct PoseSums {
  double area = 0.0;
  double obstacle = 0.0;
  double orientation = 0.0;
  double lateral = 0.0;
  double halting = 0.0;
  double velocity = 0.0;
};

/// External constraints and the geometric cost terms, pose by pose (pose 0 is where the ego
/// already is and cannot be changed, so it is not checked); sets ev.min_clearance_m. With
/// early_exit it stops at the first violation.
PoseSums evaluate_poses(const Scene& scene, std::span<const geometry::Pose2> poses,
                        std::span<const Vec2> headings,
                        std::span<const trajectory::StepKinematics> kin, bool early_exit,
                        Evaluation& ev);

/// The kinematic cost terms over all steps and the weighted total: fills ev.costs and ev.total.
void finish_costs(const Scene& scene, std::span<const trajectory::StepKinematics> kin,
                  const PoseSums& sums, Evaluation& ev);

}  // namespace swarmdrive::planner::detail
