#include "swarmdrive/planner/swarm_engine.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>

namespace swarmdrive::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string format_value(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

using Invalid = PsoOptions::Invalid;

/// `field` is invalid: "must be <what>, got <value>".
std::optional<Invalid> bad(const char* field, const char* what, const std::string& value) {
  return Invalid{field, std::string("must be ") + what + ", got " + value};
}

std::optional<Invalid> check_nonnegative(const char* field, double v) {
  if (std::isfinite(v) && v >= 0.0) return std::nullopt;
  return bad(field, "finite and >= 0", format_value(v));
}

std::optional<Invalid> check_fraction(const char* field, double v, bool zero_ok) {
  const bool ok = (zero_ok ? v >= 0.0 : v > 0.0) && v <= 1.0;  // false for NaN
  if (ok) return std::nullopt;
  return bad(field, zero_ok ? "in [0, 1]" : "in (0, 1]", format_value(v));
}

}  // namespace

/// The per-particle steps are private and used only in this file: always inlined, so iterate()
/// pays no call and no re-derivation of the loop invariants per particle (~60 instructions per
/// particle and iteration otherwise).
#define SWARMDRIVE_PARTICLE_STEP [[gnu::always_inline]] inline

std::optional<PsoOptions::Invalid> PsoOptions::first_invalid() const {
  const std::optional<Invalid> checks[] = {
      check_nonnegative("w_v", w_v),
      check_nonnegative("w_p", w_p),
      check_nonnegative("w_g", w_g),
      check_fraction("max_velocity_fraction", max_velocity_fraction, false),
      check_fraction("initial_velocity_fraction", initial_velocity_fraction, true),
      max_iterations >= 0 ? std::nullopt
                          : bad("max_iterations", ">= 0", std::to_string(max_iterations)),
      std::isnan(target_fitness) ? bad("target_fitness", "a number", "nan") : std::nullopt,
      check_nonnegative("time_budget_ms", time_budget_ms),
      // Its history buffer has stagnation_iterations + 1 entries: bounded, so a typo cannot ask
      // for gigabytes (2e9 -> 16 GB).
      stagnation_iterations >= 0 && stagnation_iterations <= 1000000
          ? std::nullopt
          : bad("stagnation_iterations", "in [0, 1000000]", std::to_string(stagnation_iterations)),
      check_nonnegative("stagnation_tolerance", stagnation_tolerance),
      check_nonnegative("min_diversity", min_diversity),
  };
  for (const auto& invalid : checks) {
    if (invalid) {
      return invalid;
    }
  }
  return std::nullopt;
}

std::string PsoOptions::validate() const {
  const std::optional<Invalid> invalid = first_invalid();
  return invalid ? "pso." + invalid->field + ": " + invalid->message : std::string();
}

Termination make_termination(const PsoOptions& o, Termination::Clock::time_point start) {
  Termination t;
  if (o.target_fitness > -kInf) {
    t = t || Termination::target_cost(o.target_fitness);
  }
  t = t || Termination::iterations(o.max_iterations);
  if (o.time_budget_ms > 0.0) {
    t = t || Termination::time_budget(o.time_budget_ms, start);
  }
  if (o.stagnation_iterations > 0) {
    t = t || Termination::stagnation(o.stagnation_iterations, o.stagnation_tolerance,
                                     o.stagnation_after_recovery);
  }
  if (o.min_diversity > 0.0) {
    t = t || Termination::lost_diversity(o.min_diversity);
  }
  return t;
}

int Swarm::count_valid() const {
  return static_cast<int>(std::count(valid.begin(), valid.end(), std::uint8_t{1}));
}

int Swarm::count_valid_best() const {
  return static_cast<int>((best_fitness.array() < kInf).count());
}

SwarmEngine::SwarmEngine(const Problem& problem, const PsoOptions& options, ThreadPool& pool)
    : problem_(problem), options_(options), pool_(pool) {
  if (const std::string message = options_.validate(); !message.empty()) {
    throw std::invalid_argument(message);
  }
  dim_ = problem_.dimension();
  if (dim_ < 1) {
    throw std::invalid_argument("SwarmEngine: problem dimension must be >= 1, got " +
                                std::to_string(dim_));
  }
  lower_.resize(dim_);
  upper_.resize(dim_);
  problem_.bounds(std::span<double>(lower_.data(), static_cast<std::size_t>(dim_)),
                  std::span<double>(upper_.data(), static_cast<std::size_t>(dim_)));
  for (int k = 0; k < dim_; ++k) {
    if (!std::isfinite(lower_[k]) || !std::isfinite(upper_[k]) || !(lower_[k] < upper_[k])) {
      throw std::invalid_argument("SwarmEngine: bounds[" + std::to_string(k) +
                                  "] must be finite with lower < upper, got [" +
                                  format_value(lower_[k]) + ", " + format_value(upper_[k]) + "]");
    }
  }
  vmax_ = options_.max_velocity_fraction * (upper_ - lower_);
  range_norm_ = (upper_ - lower_).norm();
  centroid_.resize(dim_);
  termination_ = make_termination(options_);
  global_best_copy_.resize(dim_);
  evaluate_job_ = [this](std::size_t i, int worker) { evaluate_particle(i, worker); };
  iterate_job_ = [this](std::size_t i, int worker) { iterate_particle(i, worker); };
}

void SwarmEngine::initialise(const Eigen::MatrixXd& positions) {
  if (positions.rows() != dim_ || positions.cols() < 1) {
    throw std::invalid_argument("SwarmEngine::initialise: positions must be " +
                                std::to_string(dim_) + " x N with N >= 1, got " +
                                std::to_string(positions.rows()) + " x " +
                                std::to_string(positions.cols()));
  }
  if (!positions.allFinite()) {
    throw std::invalid_argument("SwarmEngine::initialise: positions must be finite");
  }
  const auto n = static_cast<int>(positions.cols());
  swarm_.position = positions.cwiseMax(lower_.replicate(1, n)).cwiseMin(upper_.replicate(1, n));
  swarm_.velocity.resize(dim_, n);
  swarm_.best_position = swarm_.position;
  swarm_.best_fitness.setConstant(n, kInf);
  swarm_.fitness.setConstant(n, kInf);
  swarm_.valid.assign(static_cast<std::size_t>(n), 0);
  swarm_.global_best = -1;

  rngs_.clear();
  rngs_.reserve(static_cast<std::size_t>(n));
  const double f = options_.initial_velocity_fraction;
  for (int i = 0; i < n; ++i) {
    Rng& rng = rngs_.emplace_back(make_stream(options_.seed, static_cast<std::uint64_t>(i))).rng;
    for (int k = 0; k < dim_; ++k) {
      const double a = f * (upper_[k] - lower_[k]);
      swarm_.velocity(k, i) = f > 0.0 ? uniform(rng, -a, a) : 0.0;
    }
  }

  evaluations_ = 0;
  evaluate();
  update_memory();
  valid_initial_ = swarm_.count_valid();
  result_.best_position.resize(dim_);
  initialised_ = true;
}

SWARMDRIVE_PARTICLE_STEP void SwarmEngine::update_velocity(Eigen::Index i, const double* xg,
                                                           double wg) {
  const double wv = options_.w_v;
  const double* vm = vmax_.data();
  Rng& rng = rngs_[static_cast<std::size_t>(i)].rng;
  const double wp = swarm_.best_fitness[i] < kInf ? options_.w_p : 0.0;
  const double* x = swarm_.position.col(i).data();
  const double* xp = swarm_.best_position.col(i).data();
  if (xg == nullptr) {
    xg = xp;  // no x_g (wg = 0): any finite vector gives a zero social term
  }
  double* v = swarm_.velocity.col(i).data();
  if (options_.per_particle_draws) {
    double u1 = 0.0;
    double u2 = 0.0;
    uniform01_pair(rng, &u1, &u2);  // one draw per particle and iteration
    const double cp = wp * u1;
    const double cg = wg * u2;
    if (!options_.scale_velocity) {
      for (int k = 0; k < dim_; ++k) {
        const double nv = wv * v[k] + cp * (xp[k] - x[k]) + cg * (xg[k] - x[k]);
        const double low = nv < -vm[k] ? -vm[k] : nv;
        v[k] = low > vm[k] ? vm[k] : low;
      }
      return;
    }
    // Per-particle scaling: the whole velocity is shrunk by one factor so that no coordinate
    // exceeds its limit; the velocity stays a linear combination of smooth control sequences.
    double excess = 1.0;
    for (int k = 0; k < dim_; ++k) {
      const double nv = wv * v[k] + cp * (xp[k] - x[k]) + cg * (xg[k] - x[k]);
      v[k] = nv;
      const double r = std::abs(nv) / vm[k];
      excess = r > excess ? r : excess;
    }
    if (excess > 1.0) {
      const double s = 1.0 / excess;
      for (int k = 0; k < dim_; ++k) {
        v[k] *= s;
      }
    }
    return;
  }
  for (int k = 0; k < dim_; ++k) {  // one fused scalar pass: the draws dominate the cost
    double u1 = 0.0;
    double u2 = 0.0;
    uniform01_pair(rng, &u1, &u2);  // one 64-bit draw per dimension, always
    const double nv = wv * v[k] + wp * u1 * (xp[k] - x[k]) + wg * u2 * (xg[k] - x[k]);
    const double low = nv < -vm[k] ? -vm[k] : nv;  // branch-free clamp
    v[k] = low > vm[k] ? vm[k] : low;
  }
}

void SwarmEngine::update_velocities() {
  const int g = swarm_.global_best;
  const double* xg = g >= 0 ? swarm_.best_position.col(g).data() : nullptr;
  const double wg = g >= 0 ? options_.w_g : 0.0;
  for (Eigen::Index i = 0; i < swarm_.position.cols(); ++i) {
    update_velocity(i, xg, wg);
  }
}

SWARMDRIVE_PARTICLE_STEP void SwarmEngine::update_position(Eigen::Index i) {
  const double* lo = lower_.data();
  const double* hi = upper_.data();
  double* x = swarm_.position.col(i).data();
  double* v = swarm_.velocity.col(i).data();
  const bool keep_at_wall = options_.per_particle_draws && options_.scale_velocity;
  for (int k = 0; k < dim_; ++k) {  // branch-free selects: vectorised by the compiler
    const double moved = x[k] + v[k];
    const double above = moved < lo[k] ? lo[k] : moved;
    const double clamped = above > hi[k] ? hi[k] : above;
    v[k] = clamped == moved || keep_at_wall ? v[k] : 0.0;  // absorbing wall unless scaled
    x[k] = clamped;
  }
}

void SwarmEngine::update_positions() {
  for (Eigen::Index i = 0; i < swarm_.position.cols(); ++i) {
    update_position(i);
  }
}

SWARMDRIVE_PARTICLE_STEP void SwarmEngine::evaluate_particle(std::size_t i, int worker) {
  const auto col = static_cast<Eigen::Index>(i);
  double f = kInf;
  const bool ok = problem_.evaluate(
      std::span<const double>(swarm_.position.col(col).data(), static_cast<std::size_t>(dim_)),
      worker, &f);
  const bool valid = ok && !std::isnan(f);  // a NaN fitness counts as infeasible
  swarm_.valid[i] = valid ? 1 : 0;
  swarm_.fitness[col] = valid ? f : kInf;
}

void SwarmEngine::evaluate() {
  pool_.parallel_for(static_cast<std::size_t>(swarm_.position.cols()), evaluate_job_);
  evaluations_ += static_cast<int>(swarm_.position.cols());
}

SWARMDRIVE_PARTICLE_STEP void SwarmEngine::update_personal_best(Eigen::Index i) {
  if (swarm_.valid[static_cast<std::size_t>(i)] && swarm_.fitness[i] < swarm_.best_fitness[i]) {
    swarm_.best_fitness[i] = swarm_.fitness[i];
    swarm_.best_position.col(i) = swarm_.position.col(i);
  }
}

void SwarmEngine::update_global_best() {
  int best = -1;
  for (Eigen::Index i = 0; i < swarm_.position.cols(); ++i) {
    if (swarm_.best_fitness[i] < (best >= 0 ? swarm_.best_fitness[best] : kInf)) {
      best = static_cast<int>(i);  // strict <: ties keep the lowest index
    }
  }
  swarm_.global_best = best;
}

void SwarmEngine::update_memory() {
  for (Eigen::Index i = 0; i < swarm_.position.cols(); ++i) {
    update_personal_best(i);
  }
  update_global_best();
}

void SwarmEngine::iterate_particle(std::size_t i, int worker) {
  const auto col = static_cast<Eigen::Index>(i);
  update_velocity(col, iteration_xg_, iteration_wg_);
  update_position(col);
  evaluate_particle(i, worker);
  update_personal_best(col);
}

void SwarmEngine::iterate() {
  // x_g is read by every particle's velocity update while its owner may replace its personal
  // best in the same batch: the batch reads a copy taken before it.
  const int g = swarm_.global_best;
  if (g >= 0) {
    global_best_copy_ = swarm_.best_position.col(g);
  }
  iteration_xg_ = g >= 0 ? global_best_copy_.data() : nullptr;
  iteration_wg_ = g >= 0 ? options_.w_g : 0.0;
  pool_.parallel_for(static_cast<std::size_t>(swarm_.position.cols()), iterate_job_);
  evaluations_ += static_cast<int>(swarm_.position.cols());
  update_global_best();
}

double SwarmEngine::diversity() const {
  const auto n = static_cast<double>(swarm_.position.cols());
  centroid_.noalias() = swarm_.position.rowwise().sum() / n;
  double sum = 0.0;
  for (Eigen::Index i = 0; i < swarm_.position.cols(); ++i) {
    sum += (swarm_.position.col(i) - centroid_).norm();
  }
  return sum / n / range_norm_;
}

double SwarmEngine::global_best_fitness() const {
  return swarm_.global_best >= 0 ? swarm_.best_fitness[swarm_.global_best] : kInf;
}

PsoResult SwarmEngine::run() {
  termination_.restart_clock();
  return run(termination_);
}

PsoResult SwarmEngine::run(Termination& stop) {
  if (!initialised_) {
    throw std::logic_error("SwarmEngine::run: call initialise() first");
  }
  if (stop.empty()) {
    throw std::invalid_argument("SwarmEngine::run: the termination has no condition");
  }
  stop.reset();
  const bool needs_diversity = stop.needs_diversity();
  Progress progress;
  StopReason reason = StopReason::kNone;
  for (int iteration = 0;; ++iteration) {
    progress.iteration = iteration;
    progress.best_cost = global_best_fitness();
    progress.valid = swarm_.count_valid();
    if (needs_diversity && iteration > 0) {
      progress.diversity = diversity();
    }
    reason = stop.check(progress);
    if (reason != StopReason::kNone) {
      break;
    }
    iterate();
  }

  PsoResult& r = result_;
  r.stop_reason = reason;
  r.iterations = progress.iteration;
  r.valid_initial = valid_initial_;
  r.valid_final = swarm_.count_valid();
  r.valid_personal_best = swarm_.count_valid_best();
  r.found = swarm_.global_best >= 0;
  r.best_fitness = global_best_fitness();
  r.evaluations = evaluations_;
  if (r.found) {
    r.best_position.resize(dim_);  // no-op unless a previous run() moved the buffer out
    r.best_position = swarm_.best_position.col(swarm_.global_best);
  } else {
    r.best_position.resize(0);
  }
  return std::move(result_);
}

}  // namespace swarmdrive::planner
