#pragma once
/// planner::Planner: one object per ego, kept across cycles (it holds the warm-start memory).
/// plan(snapshot) runs warm start → sampling → PSO → continuity and returns a Plan.
#include <memory>
#include <optional>

#include "swarmdrive/planner/options.hpp"
#include "swarmdrive/planner/plan.hpp"
#include "swarmdrive/world/snapshot.hpp"

namespace swarmdrive::planner {

class Planner {
 public:
  /// Validates the options (throws swarmdrive::InputError).
  explicit Planner(const Options& options);
  ~Planner();
  Planner(Planner&&) noexcept;
  Planner& operator=(Planner&&) noexcept;

  /// Plans for the snapshot. Never throws for a valid snapshot: when no valid trajectory exists
  /// the Plan is a flagged fallback. Throws swarmdrive::InputError if validate(snapshot) fails.
  /// `keep_swarms` fills Plan::initial_swarm / final_swarm (for plots; allocates).
  Plan plan(const world::Snapshot& snapshot, bool keep_swarms = false);

  /// Forgets the previous cycle (next plan is a cold start).
  void reset();

  const Options& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarmdrive::planner
