#pragma once
/// The optimisation problem as the swarm engine sees it (pagmo's habit: problem and algorithm are
/// separate; the engine knows nothing of roads).
#include <span>

namespace swarmdrive::planner {

class Problem {
 public:
  virtual ~Problem() = default;
  /// Number of decision variables d.
  virtual int dimension() const = 0;
  /// Box bounds, lower[i] < upper[i]; both spans have size dimension().
  virtual void bounds(std::span<double> lower, std::span<double> upper) const = 0;
  /// Checks the hard constraints of x and, if all hold, writes its fitness (lower is better).
  /// Returns false for an infeasible x (fitness untouched). Called concurrently with distinct
  /// `worker` ids in [0, threads); must not allocate or throw.
  virtual bool evaluate(std::span<const double> x, int worker, double* fitness) const = 0;
};

}  // namespace swarmdrive::planner
