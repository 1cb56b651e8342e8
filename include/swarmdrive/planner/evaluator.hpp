#pragma once
/// Hard constraints and cost terms of one trajectory (paper §Constraints, §Costs).
#include <span>
#include <vector>

#include "swarmdrive/planner/cost_terms.hpp"
#include "swarmdrive/planner/problem.hpp"
#include "swarmdrive/planner/scene.hpp"

namespace swarmdrive::planner {

/// The first hard constraint a trajectory violates.
enum class Violation {
  kNone,
  kReverse,     ///< v < 0 while reversing is not allowed
  kSpeedLimit,  ///< v above the limit (or above the braking envelope towards it)
  kAcceleration,
  kJerk,
  kYawRate,
  kCurvature,
  kSteerRate,
  kSteerAcceleration,  ///< |δ̈| above Options::max_steer_accel_radps2
  kStopLine,           ///< front bumper beyond an enforced stop line
  kDrivingArea,        ///< an ego circle leaves the driving area
  kCollision,          ///< an ego circle closer than the safety margin to an obstacle
};
const char* to_string(Violation v);

/// Per-worker scratch space, sized once: evaluation never allocates.
struct Workspace {
  std::vector<trajectory::Control> controls;
  std::vector<geometry::Pose2> poses;
  std::vector<trajectory::StepKinematics> kinematics;
  std::vector<Vec2> headings;          ///< (cos θ_i, sin θ_i) per pose, from the rollout
  std::vector<double> half_turn_sinc;  ///< sinc(κ_i·l_i/2) per control, from the rollout
  explicit Workspace(int controls = 24);
};

struct Evaluation {
  Violation violation = Violation::kNone;
  int violation_step = -1;        ///< control/pose index of the violation
  CostVector costs{};             ///< unweighted terms (only when evaluated fully)
  double total = 0.0;             ///< Σ w_k·C_k
  double min_clearance_m = 50.0;  ///< min ego-circle surface distance to any obstacle
};

class TrajectoryEvaluator {
 public:
  explicit TrajectoryEvaluator(const Scene& scene);
  /// Evaluates `controls` (all of them, the frozen ones included). With `early_exit` (the check
  /// mode the PSO runs) the check stops at the first violation (costs are then not computed) and
  /// obstacles that provably change no cost term nor the collision constraint are skipped, so
  /// violation, violation_step, costs and total equal the full evaluation's bit for bit
  /// (planner_check_mode_test) while min_clearance_m is exact only where it is below the
  /// safety margin plus the pose's safe distance (else it may read kFarClearance = 50 m).
  /// Without `early_exit` every term and the exact min_clearance_m are computed, for reporting.
  Evaluation evaluate(std::span<const trajectory::Control> controls, Workspace& ws,
                      bool early_exit = true) const;
  const Scene& scene() const { return scene_; }

 private:
  const Scene& scene_;
};

/// The evaluator as a Problem for the swarm engine. Decision vector: the free (non-frozen)
/// controls, interleaved [l_0, κ_0, l_1, κ_1, ...].
class TrajectoryProblem : public Problem {
 public:
  TrajectoryProblem(const Scene& scene, int workers);
  int dimension() const override;
  void bounds(std::span<double> lower, std::span<double> upper) const override;
  bool evaluate(std::span<const double> x, int worker, double* fitness) const override;

  /// The full control sequence (frozen + free) of a decision vector.
  void to_controls(std::span<const double> x, std::span<trajectory::Control> out) const;
  /// The decision vector of a full control sequence (frozen part dropped).
  void to_decision(std::span<const trajectory::Control> controls, std::span<double> x) const;
  const TrajectoryEvaluator& evaluator() const { return evaluator_; }

 private:
  const Scene& scene_;
  TrajectoryEvaluator evaluator_;
  mutable std::vector<Workspace> workspaces_;
};

}  // namespace swarmdrive::planner
