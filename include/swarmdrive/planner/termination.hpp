#pragma once
/// planner::Termination: when an iterative search stops, as one composable condition (OMPL's
/// PlannerTerminationCondition habit). Conditions on the iterations (or rounds) done, the best
/// cost, the valid count, the wall clock, stagnation of the best cost and the swarm's spread are
/// combined with `||`; the first that holds, in the order they were combined, names the reason.
/// Used by the PSO (SwarmEngine::run) and by the planner's sampling rounds.
///
/// Evaluated between steps: the caller passes its Progress to check() once per step, step 0
/// (before the first iteration) included. check() never allocates and reads the clock only when
/// a time budget is part of the condition; building or combining conditions may allocate (the
/// stagnation history), so build them once, outside the loop, and reset() them per search.
#include <array>
#include <chrono>
#include <cstddef>
#include <limits>
#include <vector>

namespace swarmdrive::planner {

/// Which condition stopped a search (kNone: none holds yet).
enum class StopReason {
  kNone,
  kMaxIterations,  ///< the iteration (or round) limit was reached
  kTargetFitness,  ///< the best cost reached the target
  kTimeBudget,     ///< the wall-clock budget ran out (anytime: the best so far is the result)
  kStagnation,     ///< the best cost stopped improving
  kLostDiversity,  ///< the swarm collapsed (its spread fell below the limit)
  kEnoughValid,    ///< enough valid members (the sampling rounds' goal)
};
/// "none", "max_iterations", "target_fitness", "time_budget", "stagnation", "lost_diversity",
/// "enough_valid".
const char* to_string(StopReason r);

/// What a search reports to its termination condition between steps.
struct Progress {
  int iteration = 0;  ///< steps completed (PSO iterations after initialisation, sampling rounds)
  double best_cost = std::numeric_limits<double>::infinity();  ///< best so far (+inf: none valid)
  int valid = 0;                                               ///< valid members now
  /// The swarm's spread (mean distance to the centroid / bound-range norm); read only by a
  /// lost_diversity condition: fill it when Termination::needs_diversity().
  double diversity = std::numeric_limits<double>::quiet_NaN();
};

class Termination {
 public:
  using Clock = std::chrono::steady_clock;
  /// At most this many conditions in one Termination (operator|| throws beyond).
  static constexpr std::size_t kMaxConditions = 8;

  /// No condition: never holds (a search needs at least one that will).
  Termination() = default;

  /// Holds once iteration >= n (n >= 0; also at step 0, so n = 0 runs no iteration).
  static Termination iterations(int n);
  /// Holds once a valid best exists with best_cost <= target (target may be ±inf, not NaN;
  /// +inf: any valid member; -inf: never). Checked at step 0 too.
  static Termination target_cost(double target);
  /// Holds once valid >= n (n >= 0). Checked at step 0 too.
  static Termination enough_valid(int n);
  /// Holds after at least one step once budget_ms (> 0, finite) of wall clock have passed since
  /// `start` (restart_clock() moves it). The only condition that makes results machine dependent.
  static Termination time_budget(double budget_ms, Clock::time_point start = Clock::now());
  /// Holds at step t >= k when a valid best existed at step t − k and the best cost improved by
  /// less than `relative_tolerance` since: (f_{t−k} − f_t) / max(|f_{t−k}|, DBL_MIN) < tol.
  /// k in [1, 1000000], tol >= 0 finite. Keeps the best costs of the last k + 1 steps (allocated
  /// here, reused by every search). With `after_recovery`, it holds only while the valid count is
  /// at least what it was at step 0: a swarm that is still re-forming (fewer valid members than it
  /// started with) is not stopped, however flat its best cost.
  static Termination stagnation(int k, double relative_tolerance, bool after_recovery = false);
  /// Holds after at least one step while Progress::diversity < min_diversity (> 0, finite).
  static Termination lost_diversity(double min_diversity);

  /// Either condition: the conditions of `a`, then those of `b`, checked in that order.
  /// Throws std::invalid_argument beyond kMaxConditions.
  friend Termination operator||(Termination a, const Termination& b);

  /// The first condition that holds for `p` (kNone: go on). Records p.best_cost for the
  /// stagnation rule: call once per step, with iteration 0, 1, 2, … after reset().
  StopReason check(const Progress& p);
  /// Forgets the stagnation history (a new search starts); the clock is not restarted.
  void reset();
  /// Every time budget counts from `start` from now on.
  void restart_clock(Clock::time_point start = Clock::now());
  /// A lost_diversity condition is part of this one (the caller must fill Progress::diversity).
  bool needs_diversity() const;
  /// No condition at all (check() never stops).
  bool empty() const { return count_ == 0; }
  std::size_t size() const { return count_; }

 private:
  enum class Kind { kIterations, kTargetCost, kEnoughValid, kTimeBudget, kStagnation, kDiversity };
  struct Condition {
    Kind kind = Kind::kIterations;
    int count = 0;       ///< iterations, enough_valid, stagnation k
    double value = 0.0;  ///< target, budget ms, tolerance, min diversity
    Clock::time_point start{};
    std::vector<double> history;  ///< stagnation: best cost of the last k + 1 steps (a ring)
    bool after_recovery = false;  ///< stagnation: only while valid >= start_valid
    int start_valid = 0;          ///< stagnation: the valid count at step 0
  };
  static Termination single(Condition c);
  static bool holds(Condition& c, const Progress& p);

  std::array<Condition, kMaxConditions> conditions_{};
  std::size_t count_ = 0;
};

}  // namespace swarmdrive::planner
