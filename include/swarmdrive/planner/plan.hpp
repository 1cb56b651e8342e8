#pragma once
/// planner::Plan: what one planning cycle returns.
#include <string>
#include <vector>

#include "swarmdrive/planner/cost_terms.hpp"
#include "swarmdrive/planner/swarm_engine.hpp"
#include "swarmdrive/trajectory/rollout.hpp"

namespace swarmdrive::planner {

enum class PlanStatus {
  kOptimised,  ///< a valid trajectory from the swarm
  kFallback,   ///< no valid particle: braking trajectory along the previous path (see docs)
};
const char* to_string(PlanStatus s);

struct Plan {
  PlanStatus status = PlanStatus::kFallback;
  trajectory::Trajectory trajectory;  ///< the chosen (best) trajectory
  /// Simulation time (s) of the trajectory's pose 0. Plans stay on the time grid of the plan they
  /// continue (start_time = previous start + k·Δt), so pose 0 may lie up to one Δt in the past;
  /// the pose at time t is trajectory::pose_at(start, controls, Δt, t − start_time_s).
  double start_time_s = 0.0;
  /// snapshot time − start_time_s, in [0, Δt).
  double time_offset_s = 0.0;
  int frozen_controls = 0;      ///< leading controls taken unchanged from the previous plan
  CostVector costs{};           ///< unweighted C_k of the chosen trajectory
  CostVector weighted_costs{};  ///< w_k·C_k
  double total_cost = 0.0;      ///< Σ w_k·C_k
  int valid_initial = 0;        ///< valid particles after initialisation
  int valid_final = 0;          ///< valid particles after optimisation
  int valid_personal_best = 0;  ///< particles whose personal best is valid after optimisation
  int iterations = 0;           ///< PSO iterations run after initialisation
  int evaluations = 0;
  int sampling_rounds = 0;  ///< resampling rounds used to reach min_valid_initial
  /// Which condition of the PSO's termination stopped it (make_termination(Options::pso)).
  StopReason stop_reason = StopReason::kMaxIterations;
  /// planner.time_budget_ms > 0 and it ran out: resampling or the PSO iterations were cut short
  /// and the anytime result (best valid particle so far, else the fallback) is the plan. Not
  /// interruptible: the scene build and the first sampling round, the PSO's initial evaluation
  /// and first iteration, one iteration in flight, the final evaluation and rollout. Measured on
  /// tests/data/parked_cars.json at the paper's settings, one thread on a loaded 2-core machine:
  /// budget 0.001 ms → p50 1.2 ms, budget 2 ms → p50 2.4 ms (margin ≈ 0.4–1.2 ms).
  bool budget_exceeded = false;
  double wall_ms = 0.0;       ///< wall time of plan()
  bool warm_started = false;  ///< previous cycle's swarm was used
  /// Minimum over the trajectory of the ego-circle distance to any obstacle (m), capped at 50.
  double min_clearance_m = 0.0;
  std::vector<std::string> warnings;  ///< e.g. "ego starts inside obstacle car_3"
  /// Optional (Planner::Options-independent switch `keep_swarms`): poses of every particle.
  std::vector<std::vector<geometry::Pose2>> initial_swarm;  ///< before the PSO
  std::vector<std::vector<geometry::Pose2>> final_swarm;    ///< final positions after the PSO
};

}  // namespace swarmdrive::planner
