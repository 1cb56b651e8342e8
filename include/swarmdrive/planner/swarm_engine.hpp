#pragma once
/// Generational particle swarm optimisation (pagmo's pso_gen order): update every velocity, then
/// every position, then evaluate the whole swarm in one parallel batch, then update memories.
/// run() fuses the four steps per particle into one pool task (see iterate()): with x_g held
/// fixed for the batch that is the same generational update, bit for bit, with one barrier per
/// iteration and the updates shared by the workers.
/// Paper eqs. updateParticleVelocity / updateParticlePosition:
///   v_{t+1} = w_v·v_t + w_p·u₁∘(x_p − x_t) + w_g·u₂∘(x_g − x_t),   x_{t+1} = x_t + v_{t+1},
/// with u₁, u₂ ~ U(0,1) drawn per dimension (∘: element-wise) from each particle's own random
/// stream. Invalid particles keep moving but their fitness and personal best are not updated
/// (paper §Movement of the swarm, §Adaptations).
/// Details: a particle that was never valid has no x_p (that term is 0), without any valid
/// particle there is no x_g (that term is 0). |v_d| <= max_velocity_fraction·(ub_d − lb_d).
/// Absorbing wall: a coordinate that leaves [lb_d, ub_d] is set to the bound and its velocity
/// component to 0. Stream i (make_stream(seed, i)) serves only particle i, one 64-bit draw per
/// dimension and iteration (u₁, u₂ from its two halves), so results are bit-identical for any
/// thread count.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "swarmdrive/common/random.hpp"
#include "swarmdrive/common/thread_pool.hpp"
#include "swarmdrive/planner/problem.hpp"
#include "swarmdrive/planner/termination.hpp"

namespace swarmdrive::planner {

struct PsoOptions {
  /// Inertia weight w_v (Clerc & Kennedy's constriction values by default).
  double w_v = 0.7298;
  /// Cognitive weight w_p: pull towards the particle's own best.
  double w_p = 1.49618;
  /// Social weight w_g: pull towards the swarm's best.
  double w_g = 1.49618;
  /// |v_d| is clamped to this fraction of the bound range (upper_d − lower_d).
  double max_velocity_fraction = 0.25;
  /// How u₁, u₂ are drawn: false = per dimension (the classic PSO), true = once per particle and
  /// iteration, so a particle moves along the straight line combination of x_p − x and x_g − x.
  /// Per-particle draws keep the smoothness of trajectories (a linear combination of smooth
  /// control sequences is smooth), which matters for jerk and steering-rate limits.
  bool per_particle_draws = false;
  /// Only with per_particle_draws (ignored otherwise): false = each |v_d| is clamped to its limit
  /// and a particle hitting a bound stops in that coordinate (absorbing wall); true = the whole
  /// velocity is scaled by one factor so that every |v_d| <= its limit, and a particle hitting a
  /// bound keeps its velocity (the position is clamped), so a smooth control sequence stays smooth.
  bool scale_velocity = false;
  /// Initial velocities are drawn in ±this fraction of the bound range (0: start at rest).
  double initial_velocity_fraction = 0.05;
  // --- When run() stops: the fields below configure make_termination(), the one condition the
  // run loop checks (a caller may pass its own Termination to run() instead).
  /// Iteration limit (one iteration = one generation of every particle).
  int max_iterations = 50;
  /// Stop as soon as the swarm's best fitness <= this.
  double target_fitness = -std::numeric_limits<double>::infinity();
  /// Wall-clock budget (ms) for run(), checked between iterations; 0 = no budget. Anytime: the
  /// best so far is returned. The only option that can make results depend on machine speed.
  double time_budget_ms = 0.0;
  /// Stagnation: stop when the best fitness improved by less than stagnation_tolerance
  /// (relative: (f_{t−k} − f_t) / |f_{t−k}|) over k = this many iterations; 0 = off. Not before
  /// a valid particle exists at t−k.
  int stagnation_iterations = 0;
  double stagnation_tolerance = 1e-6;
  /// The stagnation rule holds only once the valid count is back to at least its value after
  /// initialisation (Termination::stagnation's after_recovery): the swarm is not stopped while it
  /// is still re-forming.
  bool stagnation_after_recovery = false;
  /// Loss of diversity: stop when the swarm's mean distance to its centroid, divided by the norm
  /// of the bound range, is below this; 0 = off.
  double min_diversity = 0.0;
  /// Seed of the per-particle random streams.
  std::uint64_t seed = 1;

  /// The first invalid field and what is wrong with it ("w_p", "must be finite and >= 0, got
  /// -0.5"), so that a caller naming the fields otherwise (the planner's config keys) renames the
  /// field, never message text.
  struct Invalid {
    std::string field;    ///< the field's name in this struct ("max_iterations")
    std::string message;  ///< what is wrong, with the value
  };
  /// The first invalid field, or nullopt if every field is valid.
  std::optional<Invalid> first_invalid() const;
  /// Empty string if valid, else "pso.<field>: <message>" (first_invalid() as one line).
  std::string validate() const;
};

/// The termination these options describe, conditions in this order (the first that holds names
/// the reason): target_fitness (if > −inf) || max_iterations || time_budget_ms counted from
/// `start` (if > 0) || stagnation (if stagnation_iterations > 0) || min_diversity (if > 0).
/// Call with validated options (else std::invalid_argument).
Termination make_termination(const PsoOptions& options,
                             Termination::Clock::time_point start = Termination::Clock::now());

/// The swarm: one column per particle.
struct Swarm {
  Eigen::MatrixXd position;         ///< d × N
  Eigen::MatrixXd velocity;         ///< d × N
  Eigen::MatrixXd best_position;    ///< d × N, personal bests x_p
  Eigen::VectorXd best_fitness;     ///< N, +inf while a particle has never been valid
  Eigen::VectorXd fitness;          ///< N, fitness at the current position (+inf if invalid)
  std::vector<std::uint8_t> valid;  ///< N, current position satisfies every constraint
  int global_best = -1;  ///< index of the particle whose personal best is x_g, −1: none
  int count_valid() const;
  /// Particles whose personal best is valid (best_fitness finite).
  int count_valid_best() const;
};

struct PsoResult {
  StopReason stop_reason = StopReason::kMaxIterations;  ///< the condition that stopped run()
  int iterations = 0;                                   ///< iterations run after initialisation
  int valid_initial = 0;                                ///< valid particles after initialisation
  int valid_final = 0;                                  ///< valid particles at the end
  int valid_personal_best = 0;  ///< particles with a valid personal best at the end
  bool found = false;           ///< a valid particle was ever seen
  double best_fitness = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_position;  ///< x_g (size d) if found
  int evaluations = 0;            ///< problem evaluations, the initial swarm's included
};

class SwarmEngine {
 public:
  /// Throws std::invalid_argument on invalid options, a dimension < 1 or bad bounds (non-finite,
  /// lower >= upper). `problem` and `pool` (may be shared) must outlive the engine.
  SwarmEngine(const Problem& problem, const PsoOptions& options, ThreadPool& pool);
  /// Not copyable: the evaluation job bound to the pool refers to this engine.
  SwarmEngine(const SwarmEngine&) = delete;
  SwarmEngine& operator=(const SwarmEngine&) = delete;

  /// Sets the initial swarm (d × N positions, clamped to the bounds) and evaluates it.
  /// N >= 1. Velocities are drawn from the per-particle streams, which are (re)started here:
  /// rngs_[i] = make_stream(seed, i). Allocates every buffer run() needs. Throws
  /// std::invalid_argument for a row count != d, no columns or a non-finite entry.
  void initialise(const Eigen::MatrixXd& positions);
  /// Iterates until the options' termination (make_termination(), its time budget counted from
  /// this call) holds. Call initialise() first (else std::logic_error). Never allocates, except
  /// a second run() without initialise() (result vector).
  PsoResult run();
  /// Iterates until `stop` holds: it is reset() and checked before the first iteration and after
  /// each (Progress: iterations done, x_g's fitness, valid count, diversity() if it needs it).
  /// Its clock is not restarted (a caller's budget may include what it did before). Throws
  /// std::invalid_argument for an empty condition (it would never stop), std::logic_error without
  /// initialise(). Does not allocate (same exception as run()).
  PsoResult run(Termination& stop);

  const Swarm& swarm() const { return swarm_; }

  // The steps of one iteration, public for tests and benchmarks. None allocates.
  /// Eq. updateParticleVelocity, |v_d| clamped to max_velocity_fraction·(ub_d − lb_d).
  void update_velocities();
  /// x += v, then the absorbing wall: a coordinate beyond a bound is set to it and its velocity
  /// component to 0.
  void update_positions();
  /// Evaluates every particle in one pool.parallel_for batch (fitness, valid); a NaN fitness
  /// counts as infeasible.
  void evaluate();
  /// Personal bests of the valid particles, then the global best (lowest best_fitness, ties to
  /// the lowest index).
  void update_memory();
  /// One whole iteration, as run() does it: the four steps above fused per particle (velocity,
  /// position, evaluation, personal best of particle i in one pool task, against x_g as it was
  /// before the batch), then the global best. The same arithmetic in the same order as the four
  /// steps called one after the other, so the swarm is bit for bit the same; one parallel batch
  /// per iteration, with the per-particle updates spread over the workers too. Needs initialise().
  void iterate();
  /// Mean Euclidean distance of the positions to their centroid, divided by ||ub − lb||.
  double diversity() const;

 private:
  /// Velocity of particle i against x_g = xg (d values; nullptr: no x_g, with wg = 0).
  void update_velocity(Eigen::Index i, const double* xg, double wg);
  void update_position(Eigen::Index i);
  void evaluate_particle(std::size_t i, int worker);
  void update_personal_best(Eigen::Index i);
  /// Lowest best_fitness, ties to the lowest index (−1: none valid yet).
  void update_global_best();
  /// The pool task of iterate() for particle i.
  void iterate_particle(std::size_t i, int worker);
  double global_best_fitness() const;

  const Problem& problem_;
  PsoOptions options_;
  ThreadPool& pool_;
  int dim_ = 0;
  Eigen::VectorXd lower_, upper_, vmax_;
  double range_norm_ = 0.0;  ///< ||ub − lb||
  Swarm swarm_;
  /// A particle's stream on a cache line of its own (64 bytes): particles updated at the same time
  /// on different workers do not write the same line.
  struct alignas(64) ParticleRng {
    Rng rng;
  };
  std::vector<ParticleRng> rngs_;
  int valid_initial_ = 0;
  int evaluations_ = 0;
  bool initialised_ = false;
  mutable Eigen::VectorXd centroid_;      ///< d scratch of diversity()
  Termination termination_;               ///< make_termination(options_), for run()
  Eigen::VectorXd global_best_copy_;      ///< d, x_g as it was before the batch of iterate()
  const double* iteration_xg_ = nullptr;  ///< x_g of the current iterate() batch, or nullptr
  double iteration_wg_ = 0.0;             ///< w_g of the current batch (0 without x_g)
  std::function<void(std::size_t, int)> evaluate_job_;  ///< built once: no allocation per batch
  std::function<void(std::size_t, int)> iterate_job_;   ///< built once: no allocation per batch
  PsoResult result_;                                    ///< preallocated, moved out by run()
};

}  // namespace swarmdrive::planner
