#include "swarmdrive/planner/termination.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace swarmdrive::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

[[noreturn]] void bad(const char* what, double value) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "Termination::%s, got %.10g", what, value);
  throw std::invalid_argument(buf);
}

}  // namespace

const char* to_string(StopReason r) {
  switch (r) {
    case StopReason::kNone:
      return "none";
    case StopReason::kMaxIterations:
      return "max_iterations";
    case StopReason::kTargetFitness:
      return "target_fitness";
    case StopReason::kTimeBudget:
      return "time_budget";
    case StopReason::kStagnation:
      return "stagnation";
    case StopReason::kLostDiversity:
      return "lost_diversity";
    case StopReason::kEnoughValid:
      return "enough_valid";
  }
  return "unknown";
}

Termination Termination::single(Condition c) {
  Termination t;
  t.conditions_[0] = std::move(c);
  t.count_ = 1;
  return t;
}

Termination Termination::iterations(int n) {
  if (n < 0) bad("iterations: must be >= 0", n);
  return single({Kind::kIterations, n, 0.0, {}, {}});
}

Termination Termination::target_cost(double target) {
  if (std::isnan(target)) bad("target_cost: must be a number", target);
  return single({Kind::kTargetCost, 0, target, {}, {}});
}

Termination Termination::enough_valid(int n) {
  if (n < 0) bad("enough_valid: must be >= 0", n);
  return single({Kind::kEnoughValid, n, 0.0, {}, {}});
}

Termination Termination::time_budget(double budget_ms, Clock::time_point start) {
  if (!(budget_ms > 0.0) || !std::isfinite(budget_ms)) {
    bad("time_budget: must be finite and > 0 ms", budget_ms);
  }
  return single({Kind::kTimeBudget, 0, budget_ms, start, {}});
}

Termination Termination::stagnation(int k, double relative_tolerance, bool after_recovery) {
  if (k < 1 || k > 1000000) bad("stagnation: k must be in [1, 1000000]", k);
  if (!(relative_tolerance >= 0.0) || !std::isfinite(relative_tolerance)) {
    bad("stagnation: the tolerance must be finite and >= 0", relative_tolerance);
  }
  return single({Kind::kStagnation,
                 k,
                 relative_tolerance,
                 {},
                 std::vector<double>(static_cast<std::size_t>(k) + 1, kInf),
                 after_recovery,
                 0});
}

Termination Termination::lost_diversity(double min_diversity) {
  if (!(min_diversity > 0.0) || !std::isfinite(min_diversity)) {
    bad("lost_diversity: must be finite and > 0", min_diversity);
  }
  return single({Kind::kDiversity, 0, min_diversity, {}, {}});
}

Termination operator||(Termination a, const Termination& b) {
  if (a.count_ + b.count_ > Termination::kMaxConditions) {
    bad("operator||: at most 8 conditions", static_cast<double>(a.count_ + b.count_));
  }
  for (std::size_t i = 0; i < b.count_; ++i) {
    a.conditions_[a.count_++] = b.conditions_[i];
  }
  return a;
}

bool Termination::holds(Condition& c, const Progress& p) {
  switch (c.kind) {
    case Kind::kIterations:
      return p.iteration >= c.count;
    case Kind::kTargetCost:
      return p.best_cost < kInf && p.best_cost <= c.value;
    case Kind::kEnoughValid:
      return p.valid >= c.count;
    case Kind::kTimeBudget: {
      if (p.iteration < 1) {
        return false;  // anytime, but at least one step
      }
      const std::chrono::duration<double, std::milli> elapsed = Clock::now() - c.start;
      return elapsed.count() >= c.value;
    }
    case Kind::kStagnation: {
      if (p.iteration < c.count) {
        return false;
      }
      const std::size_t ring = c.history.size();
      const double before = c.history[static_cast<std::size_t>(p.iteration - c.count) % ring];
      const double now = c.history[static_cast<std::size_t>(p.iteration) % ring];
      if (!std::isfinite(before)) {
        return false;  // nothing valid k steps ago: keep searching
      }
      if (c.after_recovery && p.valid < c.start_valid) {
        return false;  // still re-forming: fewer valid members than at step 0
      }
      const double scale = std::max(std::abs(before), std::numeric_limits<double>::min());
      return (before - now) / scale < c.value;
    }
    case Kind::kDiversity:
      return p.iteration >= 1 && p.diversity < c.value;
  }
  return false;
}

StopReason Termination::check(const Progress& p) {
  for (std::size_t i = 0; i < count_; ++i) {  // record first: every rule sees this step
    Condition& c = conditions_[i];
    if (c.kind == Kind::kStagnation && p.iteration >= 0) {
      c.history[static_cast<std::size_t>(p.iteration) % c.history.size()] = p.best_cost;
      if (p.iteration == 0) {
        c.start_valid = p.valid;
      }
    }
  }
  for (std::size_t i = 0; i < count_; ++i) {
    Condition& c = conditions_[i];
    if (holds(c, p)) {
      switch (c.kind) {
        case Kind::kIterations:
          return StopReason::kMaxIterations;
        case Kind::kTargetCost:
          return StopReason::kTargetFitness;
        case Kind::kEnoughValid:
          return StopReason::kEnoughValid;
        case Kind::kTimeBudget:
          return StopReason::kTimeBudget;
        case Kind::kStagnation:
          return StopReason::kStagnation;
        case Kind::kDiversity:
          return StopReason::kLostDiversity;
      }
    }
  }
  return StopReason::kNone;
}

void Termination::reset() {
  for (std::size_t i = 0; i < count_; ++i) {
    std::fill(conditions_[i].history.begin(), conditions_[i].history.end(), kInf);
  }
}

void Termination::restart_clock(Clock::time_point start) {
  for (std::size_t i = 0; i < count_; ++i) {
    conditions_[i].start = start;
  }
}

bool Termination::needs_diversity() const {
  for (std::size_t i = 0; i < count_; ++i) {
    if (conditions_[i].kind == Kind::kDiversity) return true;
  }
  return false;
}

}  // namespace swarmdrive::planner
