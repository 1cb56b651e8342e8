// The evaluator's steps over the kinematics: internal constraints and kinematic cost terms.
#include <algorithm>
#include <cmath>

#include "evaluator_steps.hpp"

namespace swarmdrive::planner::detail {

using trajectory::StepKinematics;

namespace {

/// Relative slack on the internal limits, so trajectories built exactly at a limit (sampler,
/// fallback) are not rejected for rounding.
constexpr double kLimitSlack = 1e-6;
/// Steering changes per step (rad) from which the tan form of the steering-rate check is not
/// used (tan has its pole at π/2).
constexpr double kMaxSteerChange = 1.5;

double squared(double x) {
  return x * x;
}

/// Steering rate |δ_i − δ_{i−1}|/Δt <= limit, checked on tan δ (no atan per step).
class SteerRateCheck {
 public:
  SteerRateCheck(const Scene& sc, std::span<const StepKinematics> kin, double tol)
      : kin_(kin),
        prefix_tan_(trajectory::prefix_steer_tan(sc.prefix, sc.shape.wheelbase_m)),
        max_change_(sc.limits.max_steer_rate_radps * tol * sc.dt_s),
        tan_change_(std::tan(std::min(max_change_, kMaxSteerChange))) {}

  bool exceeded(int i) const {
    const double prev = i == 0 ? prefix_tan_ : kin_[static_cast<std::size_t>(i) - 1].steer_tan;
    const double cur = kin_[static_cast<std::size_t>(i)].steer_tan;
    if (max_change_ >= kMaxSteerChange) {  // a limit that tan cannot express: exact atan
      return std::abs(std::atan(cur) - std::atan(prev)) > max_change_;
    }
    return trajectory::steer_change_exceeds(prev, cur, tan_change_);
  }

 private:
  std::span<const StepKinematics> kin_;
  double prefix_tan_;
  double max_change_;
  double tan_change_;
};

/// Steering acceleration |δ_i − 2δ_{i−1} + δ_{i−2}| / Δt² <= limit (Options::
/// max_steer_accel_radps2, off at 0). δ_{−1}, δ_{−2} come from the prefix; a frozen step counts
/// as an earlier step. Three atan per checked step: it costs only when it is on.
class SteerAccelCheck {
 public:
  SteerAccelCheck(const Scene& sc, std::span<const StepKinematics> kin, double tol)
      : kin_(kin),
        wheelbase_m_(sc.shape.wheelbase_m),
        prefix_(sc.prefix),
        max_change2_(sc.options->max_steer_accel_radps2 * tol * sc.dt_s * sc.dt_s) {}

  bool exceeded(int i) const {
    if (!(max_change2_ > 0.0)) {
      return false;
    }
    return std::abs(steer(i) - 2.0 * steer(i - 1) + steer(i - 2)) > max_change2_;
  }

 private:
  /// δ_i (rad); i = −1, −2: the prefix's last and before-last steps.
  double steer(int i) const {
    if (i >= 0) {
      return std::atan(kin_[static_cast<std::size_t>(i)].steer_tan);
    }
    const trajectory::Control& c = i == -1 ? prefix_.last : prefix_.before_last;
    return std::atan(wheelbase_m_ * trajectory::arc_curvature(c));
  }

  std::span<const StepKinematics> kin_;
  double wheelbase_m_;
  trajectory::Prefix prefix_;
  double max_change2_;  ///< limit · Δt² (rad)
};

}  // namespace

void check_internal(const Scene& sc, std::span<const StepKinematics> kin, bool early_exit,
                    Evaluation& ev) {
  const Options& opt = *sc.options;
  const world::VehicleLimits& lim = sc.limits;
  const int n = static_cast<int>(kin.size());
  const int first_free = static_cast<int>(sc.frozen.size());
  const double dt = sc.dt_s;
  // A prefix already beyond the acceleration limits (e.g. hard braking before takeover) may not
  // be left within one jerk-limited step, so the first free step's jerk is not checked then.
  const double prefix_accel =
      (trajectory::arc_length(sc.prefix.last) - trajectory::arc_length(sc.prefix.before_last)) /
      (dt * dt);
  const bool prefix_beyond_limits =
      prefix_accel > lim.max_accel_mps2 || prefix_accel < -lim.max_decel_mps2;
  const double tol = 1.0 + kLimitSlack;
  const SteerRateCheck steer(sc, kin, tol);
  const SteerAccelCheck steer_accel(sc, kin, tol);
  // The limits with their slack, once (the same operands as per step, so the same bits).
  const double speed_factor = 1.0 + opt.speed_tolerance;
  const double max_accel = lim.max_accel_mps2 * tol;
  const double min_accel = -lim.max_decel_mps2 * tol;
  const double max_jerk = lim.max_jerk_mps3 * tol;
  const double max_yaw_rate = lim.max_yaw_rate_radps * tol;
  const double max_curvature = sc.max_curvature_1pm * tol;
  // The first violation in locals, stored once at the end.
  Violation found = Violation::kNone;
  int found_step = -1;
  auto record = [&](Violation v, int i) {
    if (found == Violation::kNone) {
      found = v;
      found_step = i;
    }
  };
  for (int i = first_free; i < n && (!early_exit || found == Violation::kNone); ++i) {
    const StepKinematics& k = kin[static_cast<std::size_t>(i)];
    const double envelope = sc.speed_envelope_mps[static_cast<std::size_t>(i)];
    if (!lim.allow_reverse && k.speed_mps < -1e-9) {
      record(Violation::kReverse, i);
    } else if (std::abs(k.speed_mps) > envelope * speed_factor + 1e-6) {
      record(Violation::kSpeedLimit, i);
    } else if (k.accel_mps2 > max_accel || k.accel_mps2 < min_accel) {
      record(Violation::kAcceleration, i);
    } else if (std::abs(k.jerk_mps3) > max_jerk && !(i == first_free && prefix_beyond_limits)) {
      record(Violation::kJerk, i);
    } else if (std::abs(k.yaw_rate_radps) > max_yaw_rate) {
      record(Violation::kYawRate, i);
    } else if (std::abs(k.curvature_1pm) > max_curvature) {
      record(Violation::kCurvature, i);
    } else if (steer.exceeded(i)) {
      record(Violation::kSteerRate, i);
    } else if (steer_accel.exceeded(i)) {
      record(Violation::kSteerAcceleration, i);
    }
  }
  if (found != Violation::kNone) {
    record_violation(ev, found, found_step);
  }
}

void finish_costs(const Scene& sc, std::span<const StepKinematics> kin, const PoseSums& sums,
                  Evaluation& ev) {
  const Options& opt = *sc.options;
  const CostShape& shp = opt.shape;
  const int n = static_cast<int>(kin.size());
  double accel_cost = 0.0;
  double jerk_cost = 0.0;
  double yaw_cost = 0.0;
  // Comfort scales (CostShape), not the hard limits: the optimum need not sit on a constraint.
  for (int i = 0; i < n; ++i) {
    const StepKinematics& k = kin[static_cast<std::size_t>(i)];
    const double a_scale = k.accel_mps2 >= 0.0 ? shp.accel_scale_mps2 : shp.decel_scale_mps2;
    accel_cost += squared(k.accel_mps2 / a_scale);
    jerk_cost += squared(k.jerk_mps3 / shp.jerk_scale_mps3);
    yaw_cost += squared(k.yaw_rate_radps / shp.yaw_rate_scale_radps);
  }
  const double inv_n = 1.0 / std::max(1, n);
  auto set = [&](CostTerm term, double sum) {
    ev.costs[static_cast<std::size_t>(term)] = sum * inv_n;
  };
  set(CostTerm::kVelocity, sums.velocity);
  set(CostTerm::kAcceleration, accel_cost);
  set(CostTerm::kJolt, jerk_cost);
  set(CostTerm::kDrivingArea, sums.area);
  set(CostTerm::kOrientation, sums.orientation);
  set(CostTerm::kYawRate, yaw_cost);
  set(CostTerm::kHalting, sums.halting);
  set(CostTerm::kObstacle, sums.obstacle);
  set(CostTerm::kLateralBias, sums.lateral);
  ev.total = 0.0;
  for (std::size_t k = 0; k < kNumCostTerms; ++k) {
    ev.total += opt.weights[k] * ev.costs[k];
  }
}

}  // namespace swarmdrive::planner::detail
