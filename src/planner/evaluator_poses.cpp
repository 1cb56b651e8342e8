// The evaluator's per-pose step: driving area, obstacles (clearance and following distance) and
// the reference-line terms (orientation, lateral bias, halting, velocity) of every pose.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "evaluator_distance.hpp"
#include "evaluator_steps.hpp"

namespace swarmdrive::planner::detail {

using geometry::Pose2;
using trajectory::StepKinematics;

namespace {

/// Slack (m) on the exact culling bounds of the obstacle loop, far above the rounding of the
/// distances involved (1e-12 m at 1 km), so a culled obstacle provably changes no cost.
constexpr double kCullSlackM = 1e-6;

double squared(double x) {
  return x * x;
}

/// Speed (m/s) of the halting profile at the front-bumper arc length s: a comfortable stop at the
/// line, v = sqrt(2·a·max(0, s_stop − s)).
double halting_speed(double stop_s, double s_front, double decel) {
  return std::sqrt(2.0 * decel * std::max(0.0, stop_s - s_front));
}

/// The ego's dimensions as the per-pose terms use them (m).
struct EgoGeometry {
  double r = 0.0;           ///< circle radius
  double front_m = 0.0;     ///< rear axle to front bumper
  double centre_m = 0.0;    ///< rear axle to the footprint's centre
  double half_width = 0.0;  ///< half the width
  double ego_radius = 0.0;  ///< bounding radius of the footprint around its centre
  /// Farthest reach of the circle cover from the ego centre: |offset − centre| + r.
  double cover_reach = 0.0;
};

EgoGeometry ego_geometry(const Scene& sc) {
  const geometry::CircleCover& cc = sc.circles;
  EgoGeometry g;
  g.r = cc.radius_m;
  g.front_m = sc.shape.length_m - sc.shape.rear_overhang_m;
  g.centre_m = sc.shape.centre_offset_m();
  g.half_width = 0.5 * sc.shape.width_m;
  g.ego_radius = std::hypot(0.5 * sc.shape.length_m, 0.5 * sc.shape.width_m);
  for (int j = 0; j < cc.count; ++j) {
    g.cover_reach = std::max(
        g.cover_reach, std::abs(cc.offsets_m[static_cast<std::size_t>(j)] - g.centre_m) + g.r);
  }
  return g;
}

/// One pose as the terms see it.
struct PoseFrame {
  const Pose2* pose = nullptr;
  double c = 1.0;                                   ///< cos of the heading
  double s = 0.0;                                   ///< sin of the heading
  double v = 0.0;                                   ///< |speed| of the step that ends here (m/s)
  Vec2 centre;                                      ///< the footprint's centre (m)
  std::array<Vec2, geometry::kMaxCircles> circles;  ///< circle centres (m)
};

/// Smallest circle gap to any obstacle (step_gap) and following gap to a road user ahead (m).
struct ObstacleGaps {
  double step = kFarClearance;
  double follow = kFarClearance;
};

/// Lowers gaps.step to the exact smallest circle gap to obstacle oi where that can beat it.
void exact_obstacle_gap(const StepObstacles& obs, std::size_t oi, const PoseFrame& f, int count,
                        const EgoGeometry& g, ObstacleGaps& gaps) {
  if (obs.half[oi].x() >= 0.0) {
    // Rectangle: the bound of the caller with the exact distance from the ego centre to the box.
    const double lower =
        box_signed_distance(obs.centre[oi], obs.axis[oi], obs.half[oi], f.centre) - g.cover_reach;
    if (lower >= gaps.step) {
      return;
    }
    gaps.step = std::min(gaps.step, box_min_distance(obs.centre[oi], obs.axis[oi], obs.half[oi],
                                                     f.circles.data(), count) -
                                        g.r);
  } else {
    const std::uint32_t b = obs.begin[oi];
    const std::uint32_t e = obs.begin[oi + 1];
    for (int j = 0; j < count; ++j) {
      gaps.step = std::min(
          gaps.step,
          polygon_signed_distance(obs.vertices, b, e, f.circles[static_cast<std::size_t>(j)]) -
              g.r);
    }
  }
}

/// Obstacles at this pose's time: culling (grid, then bounding circles), then exact distances.
ObstacleGaps obstacle_gaps(const Scene& sc, const EgoGeometry& g, const PoseFrame& f, int p,
                           double safe, double follow, bool early_exit) {
  const Options& opt = *sc.options;
  const StepObstacles& obs = sc.steps[static_cast<std::size_t>(p)];
  // Exact culling (see kCullSlackM): an obstacle whose centre is farther than
  // clear_reach + its radius ro from the ego centre has a gap >= safety margin + safe, so it
  // adds nothing to the clearance term nor to the constraint; only min_clearance_m can differ,
  // which the check mode does not report. leader_gap is kFarClearance (beside or behind) or at
  // least `follow` (following term 0) for a centre more than across_reach + ro to the side,
  // more than along_reach + ro ahead, or with its centre (along + centre_m from the rear axle,
  // an upper bound of its nearest point) at most front_m − 0.5 ("behind the bumper").
  const double clear_reach = g.cover_reach + opt.safety_margin_m + safe + kCullSlackM;
  const double along_reach = follow + (g.front_m - g.centre_m) + kCullSlackM;
  const double across_reach = g.half_width + 0.3 + kCullSlackM;
  ObstacleGaps gaps;
  for (const std::uint32_t o : obs.near(f.centre)) {
    const auto oi = static_cast<std::size_t>(o);
    const double d2 = (obs.centre[oi] - f.centre).squaredNorm();
    // Beyond the full reach (the bound of `reach` below, squared in the scene with the same
    // operands): the test below would cull it too; this one costs a single comparison.
    if (d2 > obs.full_reach2[oi]) {
      continue;
    }
    const double ro = obs.radius[oi];
    // In the check mode only what can change a cost or the constraint is needed: the
    // clearance reach, or the leader corridor (|along| + |across| bounds its centre distance).
    const double full_reach = g.ego_radius + ro + sc.interaction_range_m;
    const double reach =
        early_exit ? std::min(full_reach,
                              std::max(clear_reach + ro, along_reach + across_reach + 2.0 * ro))
                   : full_reach;
    if (d2 > reach * reach) {
      continue;
    }
    // The obstacle's centre in the ego frame (origin: ego centre): its extent is within ±ro.
    const Vec2 rel = obs.centre[oi] - f.centre;
    const double along = rel.x() * f.c + rel.y() * f.s;
    const double across = rel.y() * f.c - rel.x() * f.s;
    if (std::abs(across) <= across_reach + ro && along <= along_reach + ro &&
        along + g.centre_m > g.front_m - 0.5 - kCullSlackM) {
      gaps.follow =
          std::min(gaps.follow, leader_gap(obs, oi, *f.pose, f.c, f.s, g.front_m, g.half_width));
    }
    if (early_exit && d2 > squared(clear_reach + ro)) {
      continue;
    }
    // Only the smallest gap matters: skip the obstacle when even the most favourable circle
    // cannot beat the best. Bounding-circle bound first (one square root): every ego circle
    // centre is within cover_reach − r of the ego centre and the obstacle within ro of its
    // centre, so each circle's gap is at least √d2 − ro − cover_reach (the slack covers the
    // rounding of the obstacle's radius and of these few operations).
    if (std::sqrt(d2) - ro - g.cover_reach - kCullSlackM >= gaps.step) {
      continue;
    }
    exact_obstacle_gap(obs, oi, f, sc.circles.count, g, gaps);
    if (early_exit && gaps.step < opt.safety_margin_m) {
      break;  // a collision: the evaluation stops, the rest cannot change that
    }
  }
  return gaps;
}

/// Reference line: orientation, lateral bias, halting and velocity terms of one pose. Returns
/// false when the check must stop (an enforced stop line passed, with early_exit).
bool reference_terms(const Scene& sc, const EgoGeometry& g, const PoseFrame& f, int p,
                     bool early_exit, int& hint, PoseSums& sums, Evaluation& ev) {
  const CostShape& shp = sc.options->shape;
  double v_target = sc.desired_speed_mps;
  if (sc.reference.valid()) {
    const ReferencePath::Projection pr = sc.reference.project_near(
        Vec2(f.pose->x + f.c * g.centre_m, f.pose->y + f.s * g.centre_m), hint);
    hint = pr.segment;
    // 1 − cos(θ − θ_ref) from the unit vectors, without cancellation: with d = h·u and
    // x = h × u, 1 − cos = x²/(1 + d) for d > 0 (relative error a few 1e-16).
    const Vec2& u = sc.reference.direction(pr.segment);
    const double dot = f.c * u.x() + f.s * u.y();
    const double crs = f.c * u.y() - f.s * u.x();
    sums.orientation += dot > 0.0 ? crs * crs / (1.0 + dot) : 1.0 - dot;
    sums.lateral += squared((pr.d_m - sc.lateral_bias_m) / shp.lateral_scale_m);
    if (sc.stop_s_m) {
      const double s_front = pr.s_m + (g.front_m - g.centre_m);
      if (sc.stop_line_enforced && s_front > *sc.stop_s_m) {
        record_violation(ev, Violation::kStopLine, p);
        if (early_exit) {
          return false;
        }
      }
      const double v_stop = halting_speed(*sc.stop_s_m, s_front, shp.halting_decel_mps2);
      sums.halting += squared(std::max(0.0, f.v - v_stop) / shp.halting_speed_scale_mps);
      v_target = std::min(v_target, v_stop);
    }
  }
  sums.velocity += squared((f.v - v_target) / shp.speed_scale_mps);
  return true;
}

/// The pose's frame: heading, speed, centre and circle centres.
void make_frame(const Scene& sc, const EgoGeometry& g, const Pose2& pose, const Vec2& heading,
                double speed_mps, PoseFrame& f) {
  const geometry::CircleCover& cc = sc.circles;
  f.pose = &pose;
  f.c = heading.x();
  f.s = heading.y();
  for (int j = 0; j < cc.count; ++j) {
    const double off = cc.offsets_m[static_cast<std::size_t>(j)];
    f.circles[static_cast<std::size_t>(j)] = Vec2(pose.x + f.c * off, pose.y + f.s * off);
  }
  f.v = std::abs(speed_mps);
  f.centre = Vec2(pose.x + f.c * g.centre_m, pose.y + f.s * g.centre_m);
}

}  // namespace

PoseSums evaluate_poses(const Scene& sc, std::span<const Pose2> poses,
                        std::span<const Vec2> headings, std::span<const StepKinematics> kin,
                        bool early_exit, Evaluation& ev) {
  const Options& opt = *sc.options;
  const CostShape& shp = opt.shape;
  const EgoGeometry g = ego_geometry(sc);
  const int n = static_cast<int>(kin.size());
  int hint = sc.reference_hint;
  PoseSums sums;
  double min_gap = kFarClearance;
  PoseFrame f;
  for (int p = 1; p <= n; ++p) {
    const auto pi = static_cast<std::size_t>(p);
    make_frame(sc, g, poses[pi], headings[pi], kin[pi - 1].speed_mps, f);

    // Driving area: every circle inside, cost from the closest one's gap to the edge.
    if (!sc.area.empty()) {
      // min_j (d_j − r) = (min_j d_j) − r exactly: x ↦ fl(x − r) is monotone, so it maps the
      // smallest distance to the smallest gap.
      const double area_gap =
          sc.area.min_signed_inside_distance(f.circles.data(), sc.circles.count) - g.r;
      if (area_gap < opt.area_margin_m) {
        record_violation(ev, Violation::kDrivingArea, p);
        if (early_exit) {
          break;
        }
      }
      sums.area +=
          squared(std::max(0.0, 1.0 - (area_gap - opt.area_margin_m) / shp.area_comfort_m));
    }

    // Obstacles: clearance (safe distance grows with speed) and, for a road user ahead in the
    // ego's path, the following distance (time headway); the larger penalty counts.
    const double safe = shp.clearance_base_m + shp.clearance_time_gap_s * f.v;
    const double follow = shp.following_base_m + shp.following_time_gap_s * f.v;
    const ObstacleGaps gaps = obstacle_gaps(sc, g, f, p, safe, follow, early_exit);
    if (gaps.step < opt.safety_margin_m) {
      record_violation(ev, Violation::kCollision, p);
      if (early_exit) {
        break;
      }
    }
    min_gap = std::min(min_gap, gaps.step);
    sums.obstacle +=
        std::max(squared(std::max(0.0, 1.0 - (gaps.step - opt.safety_margin_m) / safe)),
                 squared(std::max(0.0, 1.0 - gaps.follow / follow)));

    if (!reference_terms(sc, g, f, p, early_exit, hint, sums, ev)) {
      break;
    }
  }
  ev.min_clearance_m = min_gap;
  return sums;
}

}  // namespace swarmdrive::planner::detail
