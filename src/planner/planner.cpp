#include "swarmdrive/planner/planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/common/random.hpp"
#include "swarmdrive/common/thread_pool.hpp"
#include "swarmdrive/geometry/footprint.hpp"
#include "swarmdrive/planner/evaluator.hpp"
#include "swarmdrive/planner/fallback.hpp"
#include "swarmdrive/planner/sampler.hpp"
#include "swarmdrive/planner/scene.hpp"
#include "swarmdrive/planner/termination.hpp"

namespace swarmdrive::planner {

using geometry::Pose2;
using trajectory::Control;
using Clock = std::chrono::steady_clock;

const char* to_string(PlanStatus s) {
  return s == PlanStatus::kOptimised ? "optimised" : "fallback";
}

namespace {

/// Warm start is refused when the ego is farther than this from where the previous plan said
/// it would be (m, rad): the previous swarm no longer describes the situation.
constexpr double kMaxStartDeviationM = 1.0;
constexpr double kMaxStartDeviationRad = 0.25;
/// The sampling rounds have no cost to report to their termination.
constexpr double kNoCost = std::numeric_limits<double>::infinity();

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

trajectory::Prefix make_prefix(const world::EgoState& ego, double dt) {
  const std::size_t n = ego.past_poses.size();
  if (n >= 2 && std::abs(ego.past_dt_s - dt) < 1e-9) {
    return trajectory::prefix_from_poses(ego.past_poses[n - 2], ego.past_poses[n - 1], ego.pose);
  }
  const double v = ego.speed_mps;
  const double curvature = std::abs(v) > 0.1 ? ego.yaw_rate_radps / v : 0.0;
  return trajectory::prefix_from_state(v, ego.accel_mps2, curvature, dt);
}

/// Warnings about a start the planner cannot fix: the ego's exact footprint already overlaps an
/// obstacle or sticks out of the driving area (the plan will usually be the fallback).
void check_start(const world::Snapshot& snapshot, const Scene& scene,
                 std::vector<std::string>& warnings) {
  const geometry::Polygon ego = geometry::footprint_polygon(scene.shape, snapshot.ego.pose);
  const StepObstacles& now = scene.steps.front();
  geometry::Polygon poly;  // reused: one allocation, not one per obstacle
  for (int o = 0; o < now.size(); ++o) {
    poly.vertices.assign(now.vertices.begin() + now.begin[static_cast<std::size_t>(o)],
                         now.vertices.begin() + now.begin[static_cast<std::size_t>(o) + 1]);
    if (geometry::intersects(ego, poly)) {
      warnings.push_back(
          "ego starts inside obstacle " +
          snapshot.obstacles[static_cast<std::size_t>(now.obstacle[static_cast<std::size_t>(o)])]
              .id);
    }
  }
  if (!scene.area.empty()) {
    for (const Vec2& v : ego.vertices) {
      if (!scene.area.query(v).inside) {
        warnings.emplace_back("ego starts (partly) outside the driving area");
        break;
      }
    }
  }
}

/// When the resampling rounds stop: enough valid particles, the round limit, or the cycle's
/// time budget (planner.time_budget_ms > 0), in that order.
Termination sampling_termination(const Options& o) {
  Termination t = Termination::enough_valid(o.min_valid_initial) ||
                  Termination::iterations(o.max_sampling_rounds);
  if (o.pso.time_budget_ms > 0.0) {
    t = t || Termination::time_budget(o.pso.time_budget_ms);
  }
  return t;
}

std::vector<Pose2> rollout_poses(const Pose2& start, std::span<const Control> controls) {
  std::vector<Pose2> poses(controls.size() + 1);
  trajectory::rollout(start, controls, poses);
  return poses;
}

/// Continuity with the previous plan: where the new plan starts, on which time grid, and which
/// controls it must keep.
struct Continuation {
  bool warm = false;
  int steps = 0;              ///< whole Δt steps since the previous plan's pose 0
  double start_time_s = 0.0;  ///< time of the new pose 0
  Pose2 start;
  trajectory::Prefix prefix;
  std::span<Control> shifted;  ///< previous controls advanced by `steps` (last one repeated)
  int frozen = 0;
};

/// Controls of `c` advanced by k whole steps, the last control repeated at the end.
void advance(std::span<const Control> c, int k, std::span<Control> out) {
  const auto n = static_cast<int>(c.size());
  for (int i = 0; i < static_cast<int>(out.size()); ++i) {
    out[static_cast<std::size_t>(i)] = c[static_cast<std::size_t>(std::min(i + k, n - 1))];
  }
}

}  // namespace

struct Planner::Impl {
  Options options;
  ThreadPool pool;
  std::uint64_t cycle = 0;

  // Memory of the previous cycle (paper §Adaptations: warm start, frozen horizon).
  bool has_previous = false;
  double previous_start_time_s = 0.0;  ///< time of the previous plan's pose 0
  Pose2 previous_start;
  /// The previous plan's prefix and controls in one sequence: [c_{-2}, c_{-1}, c_0, c_1, ...].
  std::vector<Control> previous_history;
  std::vector<std::vector<Control>> previous_swarm;  ///< final positions as full controls

  /// Storage reused from cycle to cycle, so that a steady state of plan() allocates only what the
  /// Plan, the Scene and the engine own. Sizes: n = options.controls(), d = dimension (varies
  /// with the frozen count), N = options.particles, W = pool.size().
  struct Buffers {
    std::vector<Control> shifted;                       ///< n, previous controls advanced
    std::vector<Control> controls;                      ///< n, scratch of the calling thread
    std::vector<Control> best;                          ///< n, the chosen controls
    std::vector<std::vector<Control>> worker_controls;  ///< W × n, scratch per pool worker
    std::vector<std::vector<double>> worker_decision;   ///< W × d, scratch per pool worker
    Eigen::MatrixXd positions;                          ///< d × N, the initial swarm
    std::vector<std::uint8_t> survived;                 ///< per previous particle: still valid
    std::vector<std::size_t> survivors;                 ///< indices of the survivors
    std::vector<Rng> sample_rngs;                       ///< N, one stream per slot
    std::vector<std::uint8_t> valid;                    ///< N, slot is valid
    Workspace final_ws;                                 ///< the full evaluation of the best
    Buffers(int n, int workers)
        : shifted(static_cast<std::size_t>(n)),
          controls(static_cast<std::size_t>(n)),
          best(static_cast<std::size_t>(n)),
          worker_controls(static_cast<std::size_t>(workers),
                          std::vector<Control>(static_cast<std::size_t>(n))),
          worker_decision(static_cast<std::size_t>(workers)),
          final_ws(n) {}
  };
  Buffers buf;
  /// Built once (no allocation per cycle); their time budgets count from each plan()'s start.
  Termination sampling_stop;  ///< the resampling rounds (sampling_termination())
  Termination pso_stop;       ///< the PSO (make_termination(options.pso))

  explicit Impl(const Options& o)
      : options(o),
        pool(o.threads),
        buf(o.controls(), pool.size()),
        sampling_stop(sampling_termination(o)),
        pso_stop(make_termination(o.pso)) {}

  /// One planning cycle: the named steps below, in this order.
  Plan plan(const world::Snapshot& snapshot, bool keep_swarms);

 private:
  struct Cycle;
  Continuation continue_previous(const world::Snapshot& snapshot, Plan& plan);
  int seed_from_memory(const Cycle& cy, Plan& plan);
  void sample(const Cycle& cy, Plan& plan);
  PsoResult optimise(const Cycle& cy, SwarmEngine& engine, Plan& plan);
  void finish(const Cycle& cy, const PsoResult& result, Plan& plan);
  void remember(const Cycle& cy, const Swarm& swarm, bool keep_swarms, Plan& plan);
};

/// What one plan() call shares between its steps.
struct Planner::Impl::Cycle {
  Clock::time_point t0;             ///< start of plan(): the time budgets count from here
  std::uint64_t seed = 0;           ///< this cycle's seed (sampling streams, engine)
  const Continuation& cont;         ///< continuity with the previous plan
  std::span<const Control> frozen;  ///< the frozen controls (a prefix of cont.shifted)
  const Scene& scene;
  TrajectoryProblem& problem;
  int d = 0;             ///< dimension of the decision vector
  int memory_count = 0;  ///< leading slots of the initial swarm taken from the memory
};

Plan Planner::Impl::plan(const world::Snapshot& snapshot, bool keep_swarms) {
  const Clock::time_point t0 = Clock::now();
  const std::uint64_t cycle_seed = splitmix64(options.pso.seed + 0x5EEDULL * (cycle + 1));
  ++cycle;
  Plan plan;
  const Continuation cont = continue_previous(snapshot, plan);
  const std::span<const Control> frozen(cont.shifted.data(), static_cast<std::size_t>(cont.frozen));
  plan.start_time_s = cont.start_time_s;
  plan.time_offset_s = snapshot.time_s - cont.start_time_s;
  plan.frozen_controls = cont.frozen;
  const Scene scene =
      build_scene(snapshot, options, cont.start, cont.prefix, frozen, plan.time_offset_s);
  check_start(snapshot, scene, plan.warnings);
  TrajectoryProblem problem(scene, pool.size());
  Cycle cy{t0, cycle_seed, cont, frozen, scene, problem, problem.dimension(), 0};

  cy.memory_count = seed_from_memory(cy, plan);
  sample(cy, plan);
  PsoOptions pso = options.pso;
  pso.seed = cycle_seed;
  if (cont.warm) {
    pso.initial_velocity_fraction = options.warm_initial_velocity_fraction;
  }
  SwarmEngine engine(problem, pso, pool);
  const PsoResult result = optimise(cy, engine, plan);
  finish(cy, result, plan);
  remember(cy, engine.swarm(), keep_swarms, plan);
  plan.wall_ms = ms_since(t0);
  return plan;
}

/// Continuity: stay on the previous plan's time grid, keep its controls up to the frozen horizon
/// unchanged (exactly: the same controls, not a resampling), start from its pose. A cold start
/// (no previous plan, or the ego too far off it) starts from the snapshot.
Continuation Planner::Impl::continue_previous(const world::Snapshot& snapshot, Plan& plan) {
  const Options& opt = options;
  const int n = opt.controls();
  const double dt = opt.dt_s;
  Continuation cont;
  cont.shifted = buf.shifted;
  std::fill(cont.shifted.begin(), cont.shifted.end(), Control{});
  cont.start_time_s = snapshot.time_s;
  cont.start = snapshot.ego.pose;
  cont.prefix = make_prefix(snapshot.ego, dt);
  if (!has_previous) {
    return cont;
  }
  const double elapsed = snapshot.time_s - previous_start_time_s;
  const int k = static_cast<int>(std::floor(elapsed / dt + 1e-9));
  const double offset = elapsed - k * dt;
  const int frozen = opt.frozen_controls() == 0
                         ? 0
                         : static_cast<int>(std::ceil((offset + opt.frozen_horizon_s) / dt - 1e-9));
  if (elapsed < 0.0 || k + frozen >= n) {
    return cont;
  }
  std::span<const Control> prev(previous_history.data() + 2, static_cast<std::size_t>(n));
  const Pose2 expected = trajectory::pose_at(previous_start, prev, dt, elapsed);
  const double dev = (expected.position() - snapshot.ego.pose.position()).norm();
  const double dyaw = std::abs(geometry::wrap_angle(expected.yaw_rad - snapshot.ego.pose.yaw_rad));
  if (dev > kMaxStartDeviationM || dyaw > kMaxStartDeviationRad) {
    plan.warnings.push_back("ego is " + std::to_string(dev) + " m / " + std::to_string(dyaw) +
                            " rad off the previous plan: cold start");
    return cont;
  }
  cont.warm = true;
  cont.steps = k;
  cont.start_time_s = previous_start_time_s + k * dt;
  cont.start = trajectory::pose_at(previous_start, prev, dt, k * dt);
  cont.prefix = {previous_history[static_cast<std::size_t>(k)],
                 previous_history[static_cast<std::size_t>(k) + 1]};
  advance(prev, k, cont.shifted);
  cont.frozen = frozen;
  return cont;
}

/// Seeding from memory (warm start only): the previous best advanced to the new grid, then the
/// previous particles still valid there, less a random share (drop_fraction). Writes the leading
/// columns of buf.positions (sized d × particles here) and returns how many it wrote.
int Planner::Impl::seed_from_memory(const Cycle& cy, Plan& plan) {
  const int d = cy.d;
  Eigen::MatrixXd& positions = buf.positions;
  positions.resize(d, options.particles);
  for (std::vector<double>& x : buf.worker_decision) {
    x.resize(static_cast<std::size_t>(d));
  }
  int filled = 0;
  const auto put = [&](std::span<const Control> c) {
    cy.problem.to_decision(
        c, std::span<double>(positions.col(filled).data(), static_cast<std::size_t>(d)));
    ++filled;
  };
  Rng rng = make_stream(cy.seed, 1'000'003ULL);
  if (!cy.cont.warm) {
    return filled;
  }
  plan.warm_started = true;
  put(cy.cont.shifted);
  // Which previous particles are still valid, advanced to the new time grid (in parallel: a
  // whole swarm's worth of evaluations; each only reads its own particle).
  buf.survived.assign(previous_swarm.size(), 0);
  const auto check_previous = [&](std::size_t k, int worker) {
    std::vector<Control>& c = buf.worker_controls[static_cast<std::size_t>(worker)];
    std::vector<double>& x = buf.worker_decision[static_cast<std::size_t>(worker)];
    advance(previous_swarm[k], cy.cont.steps, c);
    // Only the free part is taken over; the frozen part is the same for every particle.
    std::copy(cy.frozen.begin(), cy.frozen.end(), c.begin());
    cy.problem.to_decision(c, x);
    double f = 0.0;
    buf.survived[k] = cy.problem.evaluate(x, worker, &f) ? 1 : 0;
  };
  pool.parallel_for(previous_swarm.size(), std::cref(check_previous));
  std::vector<std::size_t>& survivors = buf.survivors;
  survivors.clear();
  for (std::size_t k = 0; k < previous_swarm.size(); ++k) {
    if (buf.survived[k] != 0) {
      survivors.push_back(k);
    }
  }
  // Drop a share of the surviving particles at random (exploration, responsiveness).
  for (std::size_t k = survivors.size(); k > 1; --k) {
    std::swap(survivors[k - 1], survivors[static_cast<std::size_t>(rng() % k)]);
  }
  const auto keep = static_cast<std::size_t>(
      std::floor(static_cast<double>(survivors.size()) * (1.0 - options.drop_fraction) + 1e-9));
  survivors.resize(std::min<std::size_t>(keep, static_cast<std::size_t>(options.particles - 1)));
  std::sort(survivors.begin(), survivors.end());
  for (const std::size_t k : survivors) {
    advance(previous_swarm[k], cy.cont.steps, buf.controls);
    std::copy(cy.frozen.begin(), cy.frozen.end(), buf.controls.begin());
    put(buf.controls);
  }
  return filled;
}

/// Sampling: the slots after the memory get heuristic samples (on a cold start the first one is
/// the nominal sample), and the invalid ones are resampled in rounds until sampling_stop holds.
void Planner::Impl::sample(const Cycle& cy, Plan& plan) {
  const int d = cy.d;
  const int particles = options.particles;
  const int memory_count = cy.memory_count;
  const bool warm = cy.cont.warm;
  const Sampler sampler(cy.scene);
  Eigen::MatrixXd& positions = buf.positions;
  std::vector<Rng>& sample_rngs = buf.sample_rngs;
  sample_rngs.clear();
  for (int k = 0; k < particles; ++k) {
    sample_rngs.push_back(make_stream(cy.seed, static_cast<std::uint64_t>(k)));
  }
  std::vector<std::uint8_t>& valid = buf.valid;
  valid.assign(static_cast<std::size_t>(particles), 0);
  // Slot k (>= memory_count) gets a fresh sample from its own stream; slot memory_count is the
  // nominal sample on a cold start's first round.
  const auto sample_slot = [&](std::size_t k, int worker, bool first_round) {
    Rng& r = sample_rngs[k];
    const SampleSpec spec = (first_round && static_cast<int>(k) == memory_count && !warm)
                                ? sampler.nominal()
                                : sampler.draw(r);
    std::vector<Control>& c = buf.worker_controls[static_cast<std::size_t>(worker)];
    sampler.generate(spec, r, c);
    cy.problem.to_decision(c, std::span<double>(positions.col(static_cast<Eigen::Index>(k)).data(),
                                                static_cast<std::size_t>(d)));
  };
  const auto check_slot = [&](std::size_t k, int worker) {
    double f = 0.0;
    valid[k] = cy.problem.evaluate(
                   std::span<const double>(positions.col(static_cast<Eigen::Index>(k)).data(),
                                           static_cast<std::size_t>(d)),
                   worker, &f)
                   ? 1
                   : 0;
  };
  // The jobs are passed by reference (std::cref): a std::function holding a lambda with this
  // many captures would allocate on every call.
  const auto first_round = [&](std::size_t k, int worker) {
    if (static_cast<int>(k) >= memory_count) {
      sample_slot(k, worker, true);
    }
    check_slot(k, worker);
  };
  pool.parallel_for(static_cast<std::size_t>(particles), std::cref(first_round));
  const auto resample = [&](std::size_t k, int worker) {
    if (static_cast<int>(k) >= memory_count && valid[k] == 0) {
      sample_slot(k, worker, false);
      check_slot(k, worker);
    }
  };
  sampling_stop.reset();
  sampling_stop.restart_clock(cy.t0);
  int rounds = 1;
  StopReason reason = StopReason::kNone;
  while ((reason = sampling_stop.check(
              {rounds, kNoCost, static_cast<int>(std::count(valid.begin(), valid.end(), 1))})) ==
         StopReason::kNone) {
    pool.parallel_for(static_cast<std::size_t>(particles), std::cref(resample));
    ++rounds;
  }
  plan.sampling_rounds = rounds;
  // Anytime: the budget ran out while resampling; optimise what was sampled so far.
  plan.budget_exceeded = reason == StopReason::kTimeBudget;
}

/// Optimising: the PSO from the initial swarm, under the same time budget (counted from the
/// start of plan()).
PsoResult Planner::Impl::optimise(const Cycle& cy, SwarmEngine& engine, Plan& plan) {
  engine.initialise(buf.positions);
  pso_stop.restart_clock(cy.t0);
  PsoResult result = engine.run(pso_stop);
  plan.valid_initial = result.valid_initial;
  plan.valid_final = result.valid_final;
  plan.valid_personal_best = result.valid_personal_best;
  plan.iterations = result.iterations;
  plan.evaluations = result.evaluations;
  plan.stop_reason = result.stop_reason;
  plan.budget_exceeded = plan.budget_exceeded || result.stop_reason == StopReason::kTimeBudget;
  return result;
}

/// Finishing: the chosen controls (the swarm's best, or the fallback when none is valid), their
/// full evaluation (costs, clearance, the violation of a fallback) and the trajectory.
void Planner::Impl::finish(const Cycle& cy, const PsoResult& result, Plan& plan) {
  const Options& opt = options;
  std::vector<Control>& best = buf.best;
  if (result.found) {
    plan.status = PlanStatus::kOptimised;
    cy.problem.to_controls(
        std::span<const double>(result.best_position.data(), static_cast<std::size_t>(cy.d)), best);
  } else {
    plan.status = PlanStatus::kFallback;
    fallback_controls(
        cy.scene,
        cy.cont.warm ? std::span<const Control>(cy.cont.shifted) : std::span<const Control>(),
        best);
  }
  const Evaluation ev = cy.problem.evaluator().evaluate(best, buf.final_ws, false);
  if (plan.status == PlanStatus::kFallback) {
    plan.warnings.push_back(std::string("no valid trajectory: fallback braking") +
                            (ev.violation != Violation::kNone
                                 ? std::string(" (it violates ") + to_string(ev.violation) +
                                       " at step " + std::to_string(ev.violation_step) + ")"
                                 : std::string()));
  }
  plan.costs = ev.costs;
  plan.total_cost = 0.0;
  for (std::size_t k = 0; k < kNumCostTerms; ++k) {
    plan.weighted_costs[k] = opt.weights[k] * ev.costs[k];
    plan.total_cost += plan.weighted_costs[k];
  }
  plan.min_clearance_m = ev.min_clearance_m;
  plan.trajectory = trajectory::make_trajectory(cy.scene.start, best, opt.dt_s, cy.cont.prefix,
                                                cy.scene.shape.wheelbase_m);
}

/// Remembering: the swarm (personal bests or final positions, remember_personal_bests), the
/// chosen plan and its time grid for the next cycle; the swarms for plots if asked.
void Planner::Impl::remember(const Cycle& cy, const Swarm& swarm, bool keep_swarms, Plan& plan) {
  const int n = options.controls();
  const int particles = options.particles;
  const auto d = static_cast<std::size_t>(cy.d);
  previous_swarm.resize(static_cast<std::size_t>(particles));  // no allocation once sized
  for (std::vector<Control>& c : previous_swarm) {
    c.resize(static_cast<std::size_t>(n));
  }
  for (int k = 0; k < particles; ++k) {
    // The memory is the particle's personal best where it has a valid one (paper: the swarm's
    // knowledge, not where it happened to fly last), else its final position.
    const Eigen::MatrixXd& source =
        options.remember_personal_bests && std::isfinite(swarm.best_fitness[k])
            ? swarm.best_position
            : swarm.position;
    cy.problem.to_controls(std::span<const double>(source.col(k).data(), d),
                           previous_swarm[static_cast<std::size_t>(k)]);
  }
  if (keep_swarms) {
    for (int k = 0; k < particles; ++k) {
      cy.problem.to_controls(std::span<const double>(buf.positions.col(k).data(), d), buf.controls);
      plan.initial_swarm.push_back(rollout_poses(cy.scene.start, buf.controls));
      // The final positions, not the memory: with remember_personal_bests the memory is the
      // personal bests, which converge onto the chosen trajectory and hide under it.
      cy.problem.to_controls(std::span<const double>(swarm.position.col(k).data(), d),
                             buf.controls);
      plan.final_swarm.push_back(rollout_poses(cy.scene.start, buf.controls));
    }
  }
  has_previous = true;
  previous_start_time_s = cy.cont.start_time_s;
  previous_start = cy.scene.start;
  previous_history.assign({cy.cont.prefix.before_last, cy.cont.prefix.last});
  previous_history.insert(previous_history.end(), buf.best.begin(), buf.best.end());
}

Planner::Planner(const Options& options) {
  options.validate();
  impl_ = std::make_unique<Impl>(options);
}
Planner::~Planner() = default;
Planner::Planner(Planner&&) noexcept = default;
Planner& Planner::operator=(Planner&&) noexcept = default;

Plan Planner::plan(const world::Snapshot& snapshot, bool keep_swarms) {
  if (const std::string err = world::validate(snapshot); !err.empty()) {
    throw InputError("snapshot: " + err);
  }
  return impl_->plan(snapshot, keep_swarms);
}

void Planner::reset() {
  impl_->has_previous = false;
  impl_->previous_history.clear();
  impl_->previous_swarm.clear();
  impl_->cycle = 0;
}

const Options& Planner::options() const {
  return impl_->options;
}

}  // namespace swarmdrive::planner
