#include "swarmdrive/planner/evaluator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace swarmdrive::planner {

using geometry::Pose2;
using trajectory::Control;
using trajectory::StepKinematics;

const char* to_string(Violation v) {
  switch (v) {
    case Violation::kNone:
      return "none";
    case Violation::kReverse:
      return "reverse";
    case Violation::kSpeedLimit:
      return "speed_limit";
    case Violation::kAcceleration:
      return "acceleration";
    case Violation::kJerk:
      return "jerk";
    case Violation::kYawRate:
      return "yaw_rate";
    case Violation::kCurvature:
      return "curvature";
    case Violation::kSteerRate:
      return "steer_rate";
    case Violation::kStopLine:
      return "stop_line";
    case Violation::kDrivingArea:
      return "driving_area";
    case Violation::kCollision:
      return "collision";
  }
  return "unknown";
}

Workspace::Workspace(int count)
    : controls(static_cast<std::size_t>(count)),
      poses(static_cast<std::size_t>(count) + 1),
      kinematics(static_cast<std::size_t>(count)),
      headings(static_cast<std::size_t>(count) + 1),
      half_turn_sinc(static_cast<std::size_t>(count)) {}

namespace {

/// Relative slack on the internal limits, so trajectories built exactly at a limit (sampler,
/// fallback) are not rejected for rounding.
constexpr double kLimitSlack = 1e-6;
/// Steering changes per step (rad) from which the tan form of the steering-rate check is not
/// used (tan has its pole at π/2).
constexpr double kMaxSteerChange = 1.5;
/// Slack (m) on the exact culling bounds of the obstacle loop, far above the rounding of the
/// distances involved (1e-12 m at 1 km), so a culled obstacle provably changes no cost.
constexpr double kCullSlackM = 1e-6;
/// Clearance reported when no obstacle is within reach (m).
constexpr double kFarClearance = 50.0;

/// Signed distance (m, negative inside) from p to the polygon vertices[b, e) (even-odd).
double polygon_signed_distance(const std::vector<Vec2>& vertices, std::uint32_t b, std::uint32_t e,
                               const Vec2& p) {
  double best = std::numeric_limits<double>::infinity();
  bool inside = false;
  for (std::uint32_t i = b, j = e - 1; i < e; j = i++) {
    const Vec2& a = vertices[j];
    const Vec2& c = vertices[i];
    const Vec2 ac = c - a;
    const Vec2 ap = p - a;
    const double len2 = ac.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp(ap.dot(ac) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (ap - t * ac).squaredNorm());
    if ((a.y() > p.y()) != (c.y() > p.y()) && p.x() < a.x() + (p.y() - a.y()) * ac.x() / ac.y()) {
      inside = !inside;
    }
  }
  const double d = std::sqrt(best);
  return inside ? -d : d;
}

/// Signed distance (m, negative inside) from p to the rectangle with centre c, unit axis a and
/// half extents h: exact, in the rectangle's own frame.
double box_signed_distance(const Vec2& c, const Vec2& a, const Vec2& h, const Vec2& p) {
  const Vec2 d = p - c;
  const double dx = std::abs(d.x() * a.x() + d.y() * a.y()) - h.x();
  const double dy = std::abs(d.y() * a.x() - d.x() * a.y()) - h.y();
  if (dx <= 0.0 && dy <= 0.0) {
    return std::max(dx, dy);
  }
  const double ox = std::max(dx, 0.0);
  const double oy = std::max(dy, 0.0);
  return std::sqrt(ox * ox + oy * oy);
}

/// Gap (m) from the ego's front bumper to obstacle o when it lies ahead in the ego's path (its
/// extent across the ego's heading overlaps the ego's width plus 0.3 m), else kFarClearance.
/// c, s: cos and sin of the ego's heading.
double leader_gap(const StepObstacles& obs, std::size_t o, const geometry::Pose2& pose, double c,
                  double s, double front_m, double half_width) {
  const Vec2 origin(pose.x, pose.y);
  double near_along = 0.0;  // the obstacle's extent in the ego frame: along [near, ...]
  double lo_across = 0.0;   // and across [lo, hi]
  double hi_across = 0.0;
  if (obs.half[o].x() >= 0.0) {  // rectangle: centre ± its exact extents
    const Vec2 rel = obs.centre[o] - origin;
    const Vec2& a = obs.axis[o];
    const double ca = std::abs(a.x() * c + a.y() * s);
    const double sa = std::abs(-a.x() * s + a.y() * c);
    const double along = rel.x() * c + rel.y() * s;
    const double across = -rel.x() * s + rel.y() * c;
    const double ext_across = sa * obs.half[o].x() + ca * obs.half[o].y();
    near_along = along - (ca * obs.half[o].x() + sa * obs.half[o].y());
    lo_across = across - ext_across;
    hi_across = across + ext_across;
  } else {  // general polygon: project its vertices
    near_along = std::numeric_limits<double>::infinity();
    lo_across = std::numeric_limits<double>::infinity();
    hi_across = -std::numeric_limits<double>::infinity();
    for (std::uint32_t k = obs.begin[o]; k < obs.begin[o + 1]; ++k) {
      const Vec2 rel = obs.vertices[k] - origin;
      near_along = std::min(near_along, rel.x() * c + rel.y() * s);
      const double across = -rel.x() * s + rel.y() * c;
      lo_across = std::min(lo_across, across);
      hi_across = std::max(hi_across, across);
    }
  }
  const double corridor = half_width + 0.3;
  if (near_along <= front_m - 0.5 || hi_across < -corridor || lo_across > corridor) {
    return kFarClearance;  // behind the front bumper, or beside the ego's path
  }
  return near_along - front_m;
}

double squared(double x) {
  return x * x;
}

/// min over the points q[0, count) of box_signed_distance(c, a, h, q[j]), with one square root:
/// sqrt is correctly rounded and monotonic, so min_j sqrt(x_j) == sqrt(min_j x_j) bit for bit.
double box_min_distance(const Vec2& c, const Vec2& a, const Vec2& h, const Vec2* q, int count) {
  double inside = std::numeric_limits<double>::infinity();  // most negative inside distance
  double outside2 = std::numeric_limits<double>::infinity();
  for (int j = 0; j < count; ++j) {
    const Vec2 d = q[j] - c;
    const double dx = std::abs(d.x() * a.x() + d.y() * a.y()) - h.x();
    const double dy = std::abs(d.y() * a.x() - d.x() * a.y()) - h.y();
    if (dx <= 0.0 && dy <= 0.0) {
      inside = std::min(inside, std::max(dx, dy));
    } else {
      const double ox = std::max(dx, 0.0);
      const double oy = std::max(dy, 0.0);
      outside2 = std::min(outside2, ox * ox + oy * oy);
    }
  }
  return inside <= 0.0 ? inside : std::sqrt(outside2);
}

/// Speed (m/s) of the halting profile at the front-bumper arc length s: a comfortable stop at the
/// line, v = sqrt(2·a·max(0, s_stop − s)).
double halting_speed(double stop_s, double s_front, double decel) {
  return std::sqrt(2.0 * decel * std::max(0.0, stop_s - s_front));
}

}  // namespace

TrajectoryEvaluator::TrajectoryEvaluator(const Scene& scene) : scene_(scene) {}

Evaluation TrajectoryEvaluator::evaluate(std::span<const Control> controls, Workspace& ws,
                                         bool early_exit) const {
  const Scene& sc = scene_;
  const Options& opt = *sc.options;
  const world::VehicleLimits& lim = sc.limits;
  const int n = static_cast<int>(controls.size());
  const int first_free = static_cast<int>(sc.frozen.size());
  const double dt = sc.dt_s;
  Evaluation ev;
  auto violate = [&](Violation v, int step) {
    if (ev.violation == Violation::kNone) {
      ev.violation = v;
      ev.violation_step = step;
    }
  };

  std::span<Pose2> poses(ws.poses.data(), static_cast<std::size_t>(n) + 1);
  std::span<StepKinematics> kin(ws.kinematics.data(), static_cast<std::size_t>(n));
  std::span<Vec2> headings(ws.headings.data(), static_cast<std::size_t>(n) + 1);
  std::span<double> sincs(ws.half_turn_sinc.data(), static_cast<std::size_t>(n));
  trajectory::rollout(sc.start, controls, poses, headings, sincs);
  trajectory::derive_limit_kinematics(sc.prefix, controls, sincs, dt, sc.shape.wheelbase_m, kin);

  // --- Internal constraints (paper §Constraints) on the steps the planner may still change.
  // A prefix already beyond the acceleration limits (e.g. hard braking before takeover) may not
  // be left within one jerk-limited step, so the first free step's jerk is not checked then.
  const double prefix_accel =
      (trajectory::arc_length(sc.prefix.last) - trajectory::arc_length(sc.prefix.before_last)) /
      (dt * dt);
  const bool prefix_beyond_limits =
      prefix_accel > lim.max_accel_mps2 || prefix_accel < -lim.max_decel_mps2;
  const double tol = 1.0 + kLimitSlack;
  // Steering rate |δ_i − δ_{i−1}|/Δt <= limit, checked on tan δ (no atan per step).
  const double max_steer_change = lim.max_steer_rate_radps * tol * dt;
  const double tan_steer_change = std::tan(std::min(max_steer_change, kMaxSteerChange));
  auto steer_rate_exceeded = [&](int i) {
    const double prev = i == 0 ? trajectory::prefix_steer_tan(sc.prefix, sc.shape.wheelbase_m)
                               : kin[static_cast<std::size_t>(i) - 1].steer_tan;
    const double cur = kin[static_cast<std::size_t>(i)].steer_tan;
    if (max_steer_change >= kMaxSteerChange) {  // a limit that tan cannot express: exact atan
      return std::abs(std::atan(cur) - std::atan(prev)) > max_steer_change;
    }
    return trajectory::steer_change_exceeds(prev, cur, tan_steer_change);
  };
  for (int i = first_free; i < n && (!early_exit || ev.violation == Violation::kNone); ++i) {
    const StepKinematics& k = kin[static_cast<std::size_t>(i)];
    const double envelope = sc.speed_envelope_mps[static_cast<std::size_t>(i)];
    if (!lim.allow_reverse && k.speed_mps < -1e-9) {
      violate(Violation::kReverse, i);
    } else if (std::abs(k.speed_mps) > envelope * (1.0 + opt.speed_tolerance) + 1e-6) {
      violate(Violation::kSpeedLimit, i);
    } else if (k.accel_mps2 > lim.max_accel_mps2 * tol ||
               k.accel_mps2 < -lim.max_decel_mps2 * tol) {
      violate(Violation::kAcceleration, i);
    } else if (std::abs(k.jerk_mps3) > lim.max_jerk_mps3 * tol &&
               !(i == first_free && prefix_beyond_limits)) {
      violate(Violation::kJerk, i);
    } else if (std::abs(k.yaw_rate_radps) > lim.max_yaw_rate_radps * tol) {
      violate(Violation::kYawRate, i);
    } else if (std::abs(k.curvature_1pm) > sc.max_curvature_1pm * tol) {
      violate(Violation::kCurvature, i);
    } else if (steer_rate_exceeded(i)) {
      violate(Violation::kSteerRate, i);
    }
  }
  if (early_exit && ev.violation != Violation::kNone) {
    return ev;
  }

  // --- External constraints and the geometric cost terms, pose by pose (pose 0 is where the ego
  // already is and cannot be changed, so it is not checked).
  const geometry::CircleCover& cc = sc.circles;
  const double r = cc.radius_m;
  const double front_m = sc.shape.length_m - sc.shape.rear_overhang_m;
  const double centre_m = sc.shape.centre_offset_m();
  const double half_width = 0.5 * sc.shape.width_m;
  const double ego_radius = std::hypot(0.5 * sc.shape.length_m, 0.5 * sc.shape.width_m);
  // Farthest reach of the circle cover from the ego centre: |offset − centre| + r.
  double cover_reach = 0.0;
  for (int j = 0; j < cc.count; ++j) {
    cover_reach =
        std::max(cover_reach, std::abs(cc.offsets_m[static_cast<std::size_t>(j)] - centre_m) + r);
  }
  const CostShape& shp = opt.shape;
  const double clearance_range = sc.interaction_range_m;
  const bool has_area = !sc.area.empty();
  const bool has_ref = sc.reference.valid();
  int hint = sc.reference_hint;

  double area_cost = 0.0;
  double obstacle_cost = 0.0;
  double orientation_cost = 0.0;
  double lateral_cost = 0.0;
  double halting_cost = 0.0;
  double velocity_cost = 0.0;
  double min_gap = kFarClearance;
  std::array<Vec2, geometry::kMaxCircles> centres;

  for (int p = 1; p <= n; ++p) {
    const Pose2& pose = poses[static_cast<std::size_t>(p)];
    const double c = headings[static_cast<std::size_t>(p)].x();
    const double s = headings[static_cast<std::size_t>(p)].y();
    for (int j = 0; j < cc.count; ++j) {
      const double off = cc.offsets_m[static_cast<std::size_t>(j)];
      centres[static_cast<std::size_t>(j)] = Vec2(pose.x + c * off, pose.y + s * off);
    }
    const double v = std::abs(kin[static_cast<std::size_t>(p) - 1].speed_mps);

    // Driving area: every circle inside, cost from the closest one's gap to the edge.
    if (has_area) {
      // min_j (d_j − r) = (min_j d_j) − r exactly: x ↦ fl(x − r) is monotone, so it maps the
      // smallest distance to the smallest gap.
      const double area_gap = sc.area.min_signed_inside_distance(centres.data(), cc.count) - r;
      if (area_gap < opt.area_margin_m) {
        violate(Violation::kDrivingArea, p);
        if (early_exit) {
          break;
        }
      }
      area_cost +=
          squared(std::max(0.0, 1.0 - (area_gap - opt.area_margin_m) / shp.area_comfort_m));
    }

    // Obstacles at this pose's time: bounding-circle culling, then exact circle-polygon distance.
    const StepObstacles& obs = sc.steps[static_cast<std::size_t>(p)];
    const Vec2 ego_centre(pose.x + c * centre_m, pose.y + s * centre_m);
    // Clearance (safe distance grows with speed) and, for a road user ahead in the ego's path,
    // the following distance (time headway); the larger penalty counts.
    const double safe = shp.clearance_base_m + shp.clearance_time_gap_s * v;
    const double follow = shp.following_base_m + shp.following_time_gap_s * v;
    // Exact culling (see kCullSlackM): an obstacle whose centre is farther than
    // clear_reach + its radius ro from the ego centre has a gap >= safety margin + safe, so it
    // adds nothing to the clearance term nor to the constraint; only min_clearance_m can differ,
    // which the check mode does not report. leader_gap is kFarClearance (beside or behind) or at
    // least `follow` (following term 0) for a centre more than across_reach + ro to the side,
    // more than along_reach + ro ahead, or with its centre (along + centre_m from the rear axle,
    // an upper bound of its nearest point) at most front_m − 0.5 ("behind the bumper").
    const double clear_reach = cover_reach + opt.safety_margin_m + safe + kCullSlackM;
    const double along_reach = follow + (front_m - centre_m) + kCullSlackM;
    const double across_reach = half_width + 0.3 + kCullSlackM;
    double step_gap = kFarClearance;
    double follow_gap = kFarClearance;
    for (const std::uint32_t o : obs.near(ego_centre)) {
      const auto oi = static_cast<std::size_t>(o);
      const double d2 = (obs.centre[oi] - ego_centre).squaredNorm();
      // Beyond the full reach (the bound of `reach` below, squared in the scene with the same
      // operands): the test below would cull it too; this one costs a single comparison.
      if (d2 > obs.full_reach2[oi]) {
        continue;
      }
      const double ro = obs.radius[oi];
      // In the check mode only what can change a cost or the constraint is needed: the
      // clearance reach, or the leader corridor (|along| + |across| bounds its centre distance).
      const double full_reach = ego_radius + ro + clearance_range;
      const double reach =
          early_exit ? std::min(full_reach,
                                std::max(clear_reach + ro, along_reach + across_reach + 2.0 * ro))
                     : full_reach;
      if (d2 > reach * reach) {
        continue;
      }
      // The obstacle's centre in the ego frame (origin: ego centre): its extent is within ±ro.
      const Vec2 rel = obs.centre[oi] - ego_centre;
      const double along = rel.x() * c + rel.y() * s;
      const double across = rel.y() * c - rel.x() * s;
      if (std::abs(across) <= across_reach + ro && along <= along_reach + ro &&
          along + centre_m > front_m - 0.5 - kCullSlackM) {
        follow_gap = std::min(follow_gap, leader_gap(obs, oi, pose, c, s, front_m, half_width));
      }
      if (early_exit && d2 > squared(clear_reach + ro)) {
        continue;
      }
      // Only the smallest gap matters: skip the obstacle when even the most favourable circle
      // cannot beat the best. Bounding-circle bound first (one square root): every ego circle
      // centre is within cover_reach − r of the ego centre and the obstacle within ro of its
      // centre, so each circle's gap is at least √d2 − ro − cover_reach (the slack covers the
      // rounding of the obstacle's radius and of these few operations).
      if (std::sqrt(d2) - ro - cover_reach - kCullSlackM >= step_gap) {
        continue;
      }
      if (obs.half[oi].x() >= 0.0) {
        // Rectangle: the same with the exact distance from the ego centre to the box.
        const double lower =
            box_signed_distance(obs.centre[oi], obs.axis[oi], obs.half[oi], ego_centre) -
            cover_reach;
        if (lower >= step_gap) {
          continue;
        }
        step_gap = std::min(step_gap, box_min_distance(obs.centre[oi], obs.axis[oi], obs.half[oi],
                                                       centres.data(), cc.count) -
                                          r);
      } else {
        const std::uint32_t b = obs.begin[oi];
        const std::uint32_t e = obs.begin[oi + 1];
        for (int j = 0; j < cc.count; ++j) {
          step_gap = std::min(
              step_gap,
              polygon_signed_distance(obs.vertices, b, e, centres[static_cast<std::size_t>(j)]) -
                  r);
        }
      }
      if (early_exit && step_gap < opt.safety_margin_m) {
        break;  // a collision: the evaluation stops below, the rest cannot change that
      }
    }
    if (step_gap < opt.safety_margin_m) {
      violate(Violation::kCollision, p);
      if (early_exit) {
        break;
      }
    }
    min_gap = std::min(min_gap, step_gap);
    obstacle_cost += std::max(squared(std::max(0.0, 1.0 - (step_gap - opt.safety_margin_m) / safe)),
                              squared(std::max(0.0, 1.0 - follow_gap / follow)));

    // Reference line: orientation, lateral bias, halting.
    double v_target = sc.desired_speed_mps;
    if (has_ref) {
      const ReferencePath::Projection pr =
          sc.reference.project_near(Vec2(pose.x + c * centre_m, pose.y + s * centre_m), hint);
      hint = pr.segment;
      // 1 − cos(θ − θ_ref) from the unit vectors, without cancellation: with d = h·u and
      // x = h × u, 1 − cos = x²/(1 + d) for d > 0 (relative error a few 1e-16).
      const Vec2& u = sc.reference.direction(pr.segment);
      const double dot = c * u.x() + s * u.y();
      const double crs = c * u.y() - s * u.x();
      orientation_cost += dot > 0.0 ? crs * crs / (1.0 + dot) : 1.0 - dot;
      lateral_cost += squared((pr.d_m - sc.lateral_bias_m) / shp.lateral_scale_m);
      if (sc.stop_s_m) {
        const double s_front = pr.s_m + (front_m - centre_m);
        if (sc.stop_line_enforced && s_front > *sc.stop_s_m) {
          violate(Violation::kStopLine, p);
          if (early_exit) {
            break;
          }
        }
        const double v_stop = halting_speed(*sc.stop_s_m, s_front, shp.halting_decel_mps2);
        halting_cost += squared(std::max(0.0, v - v_stop) / shp.halting_speed_scale_mps);
        v_target = std::min(v_target, v_stop);
      }
    }
    velocity_cost += squared((v - v_target) / shp.speed_scale_mps);
  }
  ev.min_clearance_m = min_gap;
  if (early_exit && ev.violation != Violation::kNone) {
    return ev;
  }

  // --- Kinematic cost terms over all steps.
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
  ev.costs[static_cast<std::size_t>(CostTerm::kVelocity)] = velocity_cost * inv_n;
  ev.costs[static_cast<std::size_t>(CostTerm::kAcceleration)] = accel_cost * inv_n;
  ev.costs[static_cast<std::size_t>(CostTerm::kJolt)] = jerk_cost * inv_n;
  ev.costs[static_cast<std::size_t>(CostTerm::kDrivingArea)] = area_cost * inv_n;
  ev.costs[static_cast<std::size_t>(CostTerm::kOrientation)] = orientation_cost * inv_n;
  ev.costs[static_cast<std::size_t>(CostTerm::kYawRate)] = yaw_cost * inv_n;
  ev.costs[static_cast<std::size_t>(CostTerm::kHalting)] = halting_cost * inv_n;
  ev.costs[static_cast<std::size_t>(CostTerm::kObstacle)] = obstacle_cost * inv_n;
  ev.costs[static_cast<std::size_t>(CostTerm::kLateralBias)] = lateral_cost * inv_n;
  ev.total = 0.0;
  for (std::size_t k = 0; k < kNumCostTerms; ++k) {
    ev.total += opt.weights[k] * ev.costs[k];
  }
  return ev;
}

// ----------------------------------------------------------------------------------------------

TrajectoryProblem::TrajectoryProblem(const Scene& scene, int workers)
    : scene_(scene), evaluator_(scene) {
  workspaces_.reserve(static_cast<std::size_t>(workers));
  for (int w = 0; w < workers; ++w) {
    workspaces_.emplace_back(scene.controls);
  }
}

int TrajectoryProblem::dimension() const {
  return 2 * (scene_.controls - static_cast<int>(scene_.frozen.size()));
}

void TrajectoryProblem::bounds(std::span<double> lower, std::span<double> upper) const {
  const Options& opt = *scene_.options;
  const double v_max =
      std::max(scene_.speed_limit_mps, scene_.start_speed_mps) * (1.0 + opt.speed_tolerance) + 0.1;
  const double l_max = v_max * scene_.dt_s;
  const double l_min = scene_.limits.allow_reverse ? -l_max : 0.0;
  // Control curvature κ relates to the arc curvature by 2·sin(κl/2)/l; 10 % headroom keeps
  // every feasible arc inside the box.
  const double k_max = 1.1 * scene_.max_curvature_1pm;
  for (std::size_t i = 0; i + 1 < lower.size(); i += 2) {
    lower[i] = l_min;
    upper[i] = l_max;
    lower[i + 1] = -k_max;
    upper[i + 1] = k_max;
  }
}

void TrajectoryProblem::to_controls(std::span<const double> x,
                                    std::span<trajectory::Control> out) const {
  const std::size_t frozen = scene_.frozen.size();
  std::copy(scene_.frozen.begin(), scene_.frozen.end(), out.begin());
  for (std::size_t i = frozen; i < out.size(); ++i) {
    out[i] = {x[2 * (i - frozen)], x[2 * (i - frozen) + 1]};
  }
}

void TrajectoryProblem::to_decision(std::span<const trajectory::Control> controls,
                                    std::span<double> x) const {
  const std::size_t frozen = scene_.frozen.size();
  for (std::size_t i = frozen; i < controls.size(); ++i) {
    x[2 * (i - frozen)] = controls[i].l_m;
    x[2 * (i - frozen) + 1] = controls[i].kappa_1pm;
  }
}

bool TrajectoryProblem::evaluate(std::span<const double> x, int worker, double* fitness) const {
  Workspace& ws = workspaces_[static_cast<std::size_t>(worker)];
  std::span<trajectory::Control> controls(ws.controls.data(), ws.controls.size());
  to_controls(x, controls);
  const Evaluation ev = evaluator_.evaluate(controls, ws, true);
  if (ev.violation != Violation::kNone) {
    return false;
  }
  *fitness = ev.total;
  return true;
}

}  // namespace swarmdrive::planner
