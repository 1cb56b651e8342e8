// Planner invariants on random snapshots (issue 6, property tests). Every plan is re-checked here
// with geometry and kinematics of its own, derived from the plan's poses only:
//   - no NaN or infinite value anywhere in the plan;
//   - an optimised plan satisfies every hard constraint of docs/cost_terms.md (speed envelope,
//     reversing, acceleration, jerk, yaw rate, curvature, steering rate; ego circles inside the
//     driving area and clear of every obstacle polygon; the footprint rectangle too);
//   - a fallback plan brakes within the limits (deceleration <= min(fallback, max decel),
//     jerk <= max jerk, no reversing) and says so in a warning;
//   - an ego that starts overlapping an obstacle gets a warning naming it.
// Scenes (fixed seeds, so the test is deterministic): straight or curved roads of 1 to 3 lanes,
// static and moving boxes and convex polygons with predictions, random ego shapes, limits and
// states within the limits, random planner options (small swarms, to stay fast).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "swarmdrive/planner/planner.hpp"
#include "swarmdrive/trajectory/control.hpp"
#include "swarmdrive/world/snapshot.hpp"

namespace swarmdrive::planner {
namespace {

using geometry::Polygon;
using geometry::Pose2;
using geometry::Vec2;

constexpr double kPi = std::numbers::pi;
/// Tolerances of the re-check: the plan's values pass through rollout and back.
constexpr double kKinEps = 1e-6;   // m/s, m/s², m/s³, rad/s, 1/m
constexpr double kGeomEps = 1e-6;  // m

// ---------------------------------------------------------------------------------------------
// Independent geometry (no swarmdrive::geometry query is used for the checks).

double cross2(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

Vec2 local_to_world(const Pose2& p, const Vec2& l) {
  const double c = std::cos(p.yaw_rad);
  const double s = std::sin(p.yaw_rad);
  return {p.x + c * l.x() - s * l.y(), p.y + s * l.x() + c * l.y()};
}

double point_segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

/// Even-odd crossing count of the horizontal ray from p over the polygon's edges.
int crossings(const std::vector<Vec2>& v, const Vec2& p) {
  int count = 0;
  for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
    if ((v[i].y() > p.y()) != (v[j].y() > p.y())) {
      const double x =
          v[j].x() + (p.y() - v[j].y()) * (v[i].x() - v[j].x()) / (v[i].y() - v[j].y());
      if (p.x() < x) ++count;
    }
  }
  return count;
}

bool inside(const std::vector<Vec2>& v, const Vec2& p) {
  return crossings(v, p) % 2 == 1;
}

double boundary_distance(const std::vector<Vec2>& v, const Vec2& p) {
  double best = 1e300;
  for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
    best = std::min(best, point_segment_distance(p, v[j], v[i]));
  }
  return best;
}

/// Distance from p to the polygon as a closed set (0 inside).
double polygon_distance(const std::vector<Vec2>& v, const Vec2& p) {
  return inside(v, p) ? 0.0 : boundary_distance(v, p);
}

/// Proper or touching intersection of two segments (orientation tests).
bool segments_meet(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = cross2(b - a, c - a);
  const double d2 = cross2(b - a, d - a);
  const double d3 = cross2(d - c, a - c);
  const double d4 = cross2(d - c, b - c);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) {
    return true;
  }
  const auto on = [](const Vec2& p, const Vec2& q, const Vec2& r, double o) {
    return o == 0.0 && std::min(p.x(), q.x()) <= r.x() && r.x() <= std::max(p.x(), q.x()) &&
           std::min(p.y(), q.y()) <= r.y() && r.y() <= std::max(p.y(), q.y());
  };
  return on(a, b, c, d1) || on(a, b, d, d2) || on(c, d, a, d3) || on(c, d, b, d4);
}

/// Closed polygons share a point: an edge pair meets or one holds a vertex of the other.
bool polygons_overlap(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  for (std::size_t i = 0, j = a.size() - 1; i < a.size(); j = i++) {
    for (std::size_t k = 0, l = b.size() - 1; k < b.size(); l = k++) {
      if (segments_meet(a[j], a[i], b[l], b[k])) return true;
    }
  }
  return inside(a, b.front()) || inside(b, a.front());
}

/// The ego rectangle at a rear-axle pose, from the shape alone.
std::vector<Vec2> ego_box(const geometry::VehicleShape& s, const Pose2& p) {
  const double r = -s.rear_overhang_m;
  const double f = s.length_m - s.rear_overhang_m;
  const double w = 0.5 * s.width_m;
  return {local_to_world(p, {r, -w}), local_to_world(p, {f, -w}), local_to_world(p, {f, w}),
          local_to_world(p, {r, w})};
}

/// The documented circle cover (docs/cost_terms.md): n equal slices along the length, each
/// circumscribed, r = sqrt((L / 2n)² + (W / 2)²). Centres in the rear-axle frame.
struct Circles {
  std::vector<double> x;
  double r = 0.0;
};
Circles circle_cover(const geometry::VehicleShape& s, int n) {
  Circles c;
  const double slice = s.length_m / n;
  c.r = std::hypot(0.5 * slice, 0.5 * s.width_m);
  for (int k = 0; k < n; ++k) c.x.push_back(-s.rear_overhang_m + (k + 0.5) * slice);
  return c;
}

/// The obstacle's world polygon at time t (s after the snapshot).
std::vector<Vec2> obstacle_at(const world::Obstacle& o, double t) {
  const Pose2 p = world::predicted_pose(o, t);
  std::vector<Vec2> out;
  for (const Vec2& v : o.shape.vertices) out.push_back(local_to_world(p, v));
  return out;
}

/// The follower rule of docs/cost_terms.md (planner.ignore_followers): a moving road user behind
/// the ego's rear bumper, in its path (centre within half the ego width + 1 m) and heading its
/// way (within 45°) does not constrain the ego — unless it does not react to the ego.
bool is_follower(const world::EgoState& ego, const world::Obstacle& o) {
  if (o.is_static || !o.reacts_to_ego) return false;
  const Pose2& p = o.predicted.front();
  const double c = std::cos(ego.pose.yaw_rad);
  const double s = std::sin(ego.pose.yaw_rad);
  const auto rel = [&](const Vec2& w) {
    const Vec2 d = w - ego.pose.position();
    return Vec2(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  };
  double front = -1e300;
  for (const Vec2& v : o.shape.vertices) front = std::max(front, rel(local_to_world(p, v)).x());
  const double dyaw = std::remainder(p.yaw_rad - ego.pose.yaw_rad, 2.0 * kPi);
  return front < -ego.shape.rear_overhang_m &&
         std::abs(rel(p.position()).y()) < 0.5 * ego.shape.width_m + 1.0 &&
         std::abs(dyaw) < kPi / 4;
}

// ---------------------------------------------------------------------------------------------
// Kinematics re-derived from the poses.

struct Step {
  double arc = 0.0;    ///< signed arc length (m)
  double v = 0.0;      ///< m/s
  double turn = 0.0;   ///< heading change (rad)
  double kappa = 0.0;  ///< exact curvature (1/m); 0 for a (near) zero-length step
  bool moving = false;
};

Step step_between(const Pose2& a, const Pose2& b, double dt) {
  Step st;
  const Vec2 d = b.position() - a.position();
  const double chord = d.norm();
  st.turn = std::remainder(b.yaw_rad - a.yaw_rad, 2.0 * kPi);
  // Forward if the chord points along the heading at half the turn (the arc's chord direction).
  const double mid = a.yaw_rad + 0.5 * st.turn;
  const double sign = d.dot(Vec2(std::cos(mid), std::sin(mid))) >= 0.0 ? 1.0 : -1.0;
  const double half = 0.5 * st.turn;
  const double factor = std::abs(half) < 1e-9 ? 1.0 : half / std::sin(half);
  st.arc = sign * chord * factor;
  st.v = st.arc / dt;
  st.moving = chord > 1e-4;
  st.kappa = st.moving ? st.turn / st.arc : 0.0;
  return st;
}

std::string describe(const Plan& plan) {
  std::ostringstream os;
  os << to_string(plan.status) << " valid " << plan.valid_initial << "->" << plan.valid_final
     << " frozen " << plan.frozen_controls << " offset " << plan.time_offset_s;
  for (const std::string& w : plan.warnings) os << " | " << w;
  return os.str();
}

bool all_finite(const Plan& plan) {
  const auto f = [](double v) { return std::isfinite(v); };
  const trajectory::Trajectory& t = plan.trajectory;
  bool ok = f(plan.start_time_s) && f(plan.time_offset_s) && f(plan.total_cost) &&
            f(plan.min_clearance_m) && f(t.dt_s) && f(t.start.x) && f(t.start.y) &&
            f(t.start.yaw_rad);
  for (std::size_t k = 0; k < kNumCostTerms; ++k) {
    ok = ok && f(plan.costs[k]) && f(plan.weighted_costs[k]);
  }
  for (const auto& c : t.controls) ok = ok && f(c.l_m) && f(c.kappa_1pm);
  for (const auto& p : t.poses) ok = ok && f(p.x) && f(p.y) && f(p.yaw_rad);
  for (const auto& k : t.kinematics) {
    ok = ok && f(k.speed_mps) && f(k.accel_mps2) && f(k.jerk_mps3) && f(k.yaw_rate_radps) &&
         f(k.curvature_1pm) && f(k.steer_rad) && f(k.steer_rate_radps);
  }
  for (const auto& c : {t.prefix.before_last, t.prefix.last}) ok = ok && f(c.l_m) && f(c.kappa_1pm);
  return ok;
}

/// Counts of what the random scenes exercised (so the test can assert it covered both kinds).
struct Tally {
  int optimised = 0;
  int fallback = 0;
  int warm = 0;
  int starts_in_obstacle = 0;
};

/// Checks one plan of `snapshot` against every invariant; failures name the scene.
void check_plan(const world::Snapshot& snap, const Options& opt, const Plan& plan,
                const std::string& scene, Tally& tally) {
  SCOPED_TRACE(scene + ": " + describe(plan));
  ASSERT_TRUE(all_finite(plan));
  const trajectory::Trajectory& traj = plan.trajectory;
  const int n = opt.controls();
  ASSERT_EQ(traj.controls.size(), static_cast<std::size_t>(n));
  ASSERT_EQ(traj.poses.size(), static_cast<std::size_t>(n + 1));
  const double dt = opt.dt_s;
  const world::VehicleLimits& lim = snap.ego.limits;
  const geometry::VehicleShape& shape = snap.ego.shape;
  const int frozen = plan.frozen_controls;
  ASSERT_GE(frozen, 0);
  ASSERT_LT(frozen, n);
  ASSERT_GE(plan.time_offset_s, -1e-9);
  ASSERT_LT(plan.time_offset_s, dt + 1e-9);

  // Pose 0 is where the ego is (cold start) or where the previous plan put it at its time.
  if (!plan.warm_started) {
    EXPECT_NEAR(traj.poses[0].x, snap.ego.pose.x, 1e-9);
    EXPECT_NEAR(traj.poses[0].y, snap.ego.pose.y, 1e-9);
    // The prefix of a cold start without past poses: speeds v − a·Δt/2 and v − 3a·Δt/2.
    if (snap.ego.past_poses.empty()) {
      EXPECT_NEAR(trajectory::arc_length(traj.prefix.last) / dt,
                  snap.ego.speed_mps - 0.5 * snap.ego.accel_mps2 * dt, 1e-9);
      EXPECT_NEAR(trajectory::arc_length(traj.prefix.before_last) / dt,
                  snap.ego.speed_mps - 1.5 * snap.ego.accel_mps2 * dt, 1e-9);
    }
  } else {
    ++tally.warm;
  }

  // Step kinematics from consecutive poses; the two prefix steps from the prefix controls.
  std::vector<Step> steps;
  for (int i = 0; i < n; ++i) {
    steps.push_back(step_between(traj.poses[static_cast<std::size_t>(i)],
                                 traj.poses[static_cast<std::size_t>(i) + 1], dt));
  }
  const double v_m1 = trajectory::arc_length(traj.prefix.last) / dt;
  const double v_m2 = trajectory::arc_length(traj.prefix.before_last) / dt;
  const double kappa_m1 = trajectory::arc_curvature(traj.prefix.last);
  std::vector<double> accel(static_cast<std::size_t>(n));
  std::vector<double> jerk(static_cast<std::size_t>(n));
  double prev_v = v_m1;
  double prev_a = (v_m1 - v_m2) / dt;
  const double a_prefix = prev_a;
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    accel[k] = (steps[k].v - prev_v) / dt;
    jerk[k] = (accel[k] - prev_a) / dt;
    prev_v = steps[k].v;
    prev_a = accel[k];
  }
  const double k_max = std::tan(lim.max_steer_rad) / shape.wheelbase_m;

  // Start overlapping an obstacle (exact footprint at t = 0, followers included): a warning.
  for (const world::Obstacle& o : snap.obstacles) {
    if (polygons_overlap(ego_box(shape, snap.ego.pose), obstacle_at(o, 0.0))) {
      ++tally.starts_in_obstacle;
      const std::string want = "ego starts inside obstacle " + o.id;
      EXPECT_TRUE(std::any_of(plan.warnings.begin(), plan.warnings.end(),
                              [&](const std::string& w) { return w == want; }))
          << "missing warning '" << want << "'";
    }
  }

  if (plan.status == PlanStatus::kFallback) {
    ++tally.fallback;
    EXPECT_TRUE(std::any_of(plan.warnings.begin(), plan.warnings.end(), [](const std::string& w) {
      return w.rfind("no valid trajectory: fallback braking", 0) == 0;
    }));
    const double decel = std::min(opt.fallback_decel_mps2, lim.max_decel_mps2);
    for (int i = frozen; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      SCOPED_TRACE("fallback step " + std::to_string(i));
      EXPECT_GE(steps[k].v, -kKinEps);
      // Braking never harder than the fallback deceleration, unless the prefix already was.
      EXPECT_GE(accel[k], std::min(-decel, a_prefix) - kKinEps);
      EXPECT_LE(std::abs(jerk[k]), lim.max_jerk_mps3 + kKinEps)
          << "a " << accel[k] << " v " << steps[k].v;
      if (steps[k].moving) {
        EXPECT_LE(std::abs(steps[k].kappa), k_max + kKinEps);
      }
    }
    return;
  }
  ++tally.optimised;

  // --- Internal constraints on the free steps.
  // Speed envelope: the limit, or braking from the state before the first free step at 90 % of
  // max decel and max jerk (a start above the limit has to come down that fast).
  double env_v = frozen > 0 ? steps[static_cast<std::size_t>(frozen) - 1].v : v_m1;
  double env_a = frozen > 0 ? accel[static_cast<std::size_t>(frozen) - 1] : a_prefix;
  const double a_before_free = env_a;
  const double limit = snap.mode.speed_limit_mps;
  for (int i = frozen; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    SCOPED_TRACE("step " + std::to_string(i));
    env_a = std::max(-0.9 * lim.max_decel_mps2, env_a - 0.9 * lim.max_jerk_mps3 * dt);
    env_v = std::max(0.0, env_v + env_a * dt);
    const Step& st = steps[k];
    if (!lim.allow_reverse) {
      EXPECT_GE(st.v, -kKinEps);
    }
    EXPECT_LE(std::abs(st.v), std::max(limit, env_v) * (1.0 + opt.speed_tolerance) + kKinEps);
    EXPECT_GE(accel[k], -lim.max_decel_mps2 - kKinEps);
    EXPECT_LE(accel[k], lim.max_accel_mps2 + kKinEps);
    const bool prefix_beyond =
        a_before_free < -lim.max_decel_mps2 - 1e-9 || a_before_free > lim.max_accel_mps2 + 1e-9;
    if (!(i == frozen && prefix_beyond)) {
      EXPECT_LE(std::abs(jerk[k]), lim.max_jerk_mps3 + kKinEps);
    }
    EXPECT_LE(std::abs(st.turn / dt), lim.max_yaw_rate_radps + kKinEps);
    if (st.moving) {
      EXPECT_LE(std::abs(st.kappa), k_max + kKinEps);
      // Steering rate where both steps have a defined curvature.
      const bool prev_defined = i == 0 ? std::abs(v_m1) * dt > 1e-4 : steps[k - 1].moving;
      if (prev_defined) {
        const double kappa_prev = i == 0 ? kappa_m1 : steps[k - 1].kappa;
        const double rate =
            (std::atan(shape.wheelbase_m * st.kappa) - std::atan(shape.wheelbase_m * kappa_prev)) /
            dt;
        EXPECT_LE(std::abs(rate), lim.max_steer_rate_radps + kKinEps);
      }
    }
  }

  // --- External constraints at every pose but pose 0 (the frozen ones were checked when planned).
  const Circles circles = circle_cover(shape, opt.ego_circles);
  std::vector<bool> counts(snap.obstacles.size(), true);
  if (opt.ignore_followers) {
    for (std::size_t o = 0; o < snap.obstacles.size(); ++o) {
      counts[o] = !is_follower(snap.ego, snap.obstacles[o]);
    }
  }
  for (int i = std::max(1, frozen + 1); i <= n; ++i) {
    const Pose2& p = traj.poses[static_cast<std::size_t>(i)];
    const double t = i * dt - plan.time_offset_s;  // since the snapshot
    SCOPED_TRACE("pose " + std::to_string(i));
    const std::vector<Vec2> box = ego_box(shape, p);
    for (const double cx : circles.x) {
      const Vec2 c = local_to_world(p, {cx, 0.0});
      // Driving area: even-odd over all rings, and clear of every ring edge by r + margin.
      int cross = 0;
      double edge = 1e300;
      for (const Polygon& ring : snap.area.rings) {
        cross += crossings(ring.vertices, c);
        edge = std::min(edge, boundary_distance(ring.vertices, c));
      }
      EXPECT_EQ(cross % 2, 1) << "circle centre outside the driving area at " << c.transpose();
      EXPECT_GE(edge, circles.r + opt.area_margin_m - kGeomEps)
          << "circle at " << c.transpose() << " too close to the area edge";
      for (std::size_t o = 0; o < snap.obstacles.size(); ++o) {
        if (!counts[o]) continue;
        const double d = polygon_distance(obstacle_at(snap.obstacles[o], t), c);
        EXPECT_GE(d - circles.r, opt.safety_margin_m - kGeomEps)
            << "circle at " << c.transpose() << " vs " << snap.obstacles[o].id;
      }
    }
    // The exact rectangle as well: inside the area (no edge crossing, corners inside) and
    // overlapping no obstacle.
    for (const Vec2& corner : box) {
      int cross = 0;
      for (const Polygon& ring : snap.area.rings) cross += crossings(ring.vertices, corner);
      EXPECT_EQ(cross % 2, 1) << "footprint corner outside the area at " << corner.transpose();
    }
    for (const Polygon& ring : snap.area.rings) {
      for (std::size_t a = 0, b = ring.vertices.size() - 1; a < ring.vertices.size(); b = a++) {
        for (std::size_t e = 0; e < 4; ++e) {
          EXPECT_FALSE(segments_meet(box[e], box[(e + 1) % 4], ring.vertices[b], ring.vertices[a]))
              << "footprint crosses the area boundary";
        }
      }
    }
    for (std::size_t o = 0; o < snap.obstacles.size(); ++o) {
      if (!counts[o]) continue;
      EXPECT_FALSE(polygons_overlap(box, obstacle_at(snap.obstacles[o], t)))
          << "footprint overlaps " << snap.obstacles[o].id;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Random scenes.

double uni(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
int uni_int(std::mt19937& rng, int lo, int hi) {
  return std::uniform_int_distribution<int>(lo, hi)(rng);
}

/// A road: centre line of the rightmost lane as a function of arc length s (straight or a
/// constant-curvature arc), `lanes` lanes of `lane_w` to its left side.
struct Road {
  Pose2 origin;
  double curvature = 0.0;  ///< 1/m, + = left
  double length = 150.0;
  int lanes = 1;
  double lane_w = 3.5;

  /// Pose at arc length s and lateral offset d (+ left) from the rightmost lane's centre.
  Pose2 at(double s, double d) const {
    Pose2 c;
    if (std::abs(curvature) < 1e-9) {
      c = {origin.x + s * std::cos(origin.yaw_rad), origin.y + s * std::sin(origin.yaw_rad),
           origin.yaw_rad};
    } else {
      const double th = s * curvature;
      const double r = 1.0 / curvature;
      const double lx = r * std::sin(th);
      const double ly = r * (1.0 - std::cos(th));
      const Vec2 w = local_to_world(origin, {lx, ly});
      c = {w.x(), w.y(), origin.yaw_rad + th};
    }
    const Vec2 w = local_to_world(c, {0.0, d});
    return {w.x(), w.y(), c.yaw_rad};
  }
};

world::Snapshot random_snapshot(std::mt19937& rng, Road& road) {
  world::Snapshot s;
  s.time_s = uni(rng, 0.0, 100.0);
  road.origin = {uni(rng, -500, 500), uni(rng, -500, 500), uni(rng, -kPi, kPi)};
  road.lanes = uni_int(rng, 1, 3);
  road.lane_w = uni(rng, 3.0, 3.8);
  const int kind = uni_int(rng, 0, 2);
  road.curvature = kind == 0 ? 0.0 : (uni_int(rng, 0, 1) ? 1.0 : -1.0) / uni(rng, 40.0, 300.0);
  road.length =
      std::abs(road.curvature) > 0 ? std::min(150.0, 1.2 * kPi / std::abs(road.curvature)) : 150.0;
  // Area: right edge forward, left edge back (a simple ring for every curvature used here).
  const double right = -0.5 * road.lane_w;
  const double left = (road.lanes - 0.5) * road.lane_w;
  Polygon ring;
  const int samples = static_cast<int>(road.length / 2.0);
  for (int k = 0; k <= samples; ++k) {
    ring.vertices.push_back(road.at(road.length * k / samples, right).position());
  }
  for (int k = samples; k >= 0; --k) {
    ring.vertices.push_back(road.at(road.length * k / samples, left).position());
  }
  s.area.rings.push_back(ring);
  for (int k = 0; k <= samples; k += 2) {
    s.area.reference.points.push_back(road.at(road.length * k / samples, 0.0).position());
  }

  // Ego: shape, limits, a state within the limits, near the road's start (sometimes off-centre).
  world::EgoState& e = s.ego;
  e.shape.length_m = uni(rng, 3.6, 5.2);
  e.shape.width_m = uni(rng, 1.6, 2.0);
  e.shape.rear_overhang_m = uni(rng, 0.7, 1.1);
  e.shape.wheelbase_m = uni(rng, 2.3, e.shape.length_m - e.shape.rear_overhang_m - 0.4);
  e.limits.max_accel_mps2 = uni(rng, 1.0, 3.0);
  e.limits.max_decel_mps2 = uni(rng, 3.0, 8.0);
  e.limits.max_jerk_mps3 = uni(rng, 2.0, 8.0);
  e.limits.max_yaw_rate_radps = uni(rng, 0.5, 1.2);
  e.limits.max_steer_rad = uni(rng, 0.4, 0.7);
  e.limits.max_steer_rate_radps = uni(rng, 0.3, 1.0);
  s.mode.speed_limit_mps = uni(rng, 8.0, 20.0);
  s.mode.desired_speed_mps = uni(rng, 0.0, s.mode.speed_limit_mps);
  s.mode.lateral_bias_m = uni_int(rng, 0, 3) == 0 ? uni(rng, -1.0, 1.0) : 0.0;
  const int lane = uni_int(rng, 0, road.lanes - 1);
  const double d =
      lane * road.lane_w + (uni_int(rng, 0, 9) == 0 ? uni(rng, -2.0, 2.0) : uni(rng, -0.3, 0.3));
  e.pose = road.at(uni(rng, 5.0, 20.0), d);
  e.pose.yaw_rad += uni(rng, -0.1, 0.1);
  // Above the limit now and then (a lowered limit must be reached through the braking envelope).
  e.speed_mps = uni_int(rng, 0, 9) == 0
                    ? uni(rng, s.mode.speed_limit_mps, 1.3 * s.mode.speed_limit_mps)
                    : uni(rng, 0.0, s.mode.speed_limit_mps);
  e.accel_mps2 = uni(rng, -0.8 * e.limits.max_decel_mps2, 0.8 * e.limits.max_accel_mps2);
  if (e.speed_mps < 1.5 * std::abs(e.accel_mps2) * 0.3) e.accel_mps2 = 0.0;  // no reversing prefix
  e.yaw_rate_radps =
      std::clamp(e.speed_mps * road.curvature + uni(rng, -0.05, 0.05),
                 -0.8 * e.limits.max_yaw_rate_radps, 0.8 * e.limits.max_yaw_rate_radps);

  // Obstacles: static boxes (parked cars), moving boxes along the lanes (either way), and
  // convex pentagons (debris); some start right next to or on the ego.
  const int count = uni_int(rng, 0, 6);
  for (int k = 0; k < count; ++k) {
    world::Obstacle o;
    o.id = "obs" + std::to_string(k);
    const int type = uni_int(rng, 0, 3);
    if (type == 3) {
      const double r = uni(rng, 0.3, 1.2);
      for (int v = 0; v < 5; ++v) {
        const double a = 2.0 * kPi * (v + uni(rng, 0.2, 0.8)) / 5.0;
        o.shape.vertices.emplace_back(r * std::cos(a), r * std::sin(a));
      }
    } else {
      const double l = uni(rng, 3.5, 5.5);
      const double w = uni(rng, 1.6, 2.1);
      o.shape.vertices = {
          {-0.5 * l, -0.5 * w}, {0.5 * l, -0.5 * w}, {0.5 * l, 0.5 * w}, {-0.5 * l, 0.5 * w}};
    }
    const double s0 = uni_int(rng, 0, 7) == 0 ? uni(rng, 5.0, 25.0) : uni(rng, 20.0, road.length);
    const double d0 = uni(rng, right, left);
    if (type == 0 || type == 3) {
      o.is_static = true;
      Pose2 p = road.at(s0, d0);
      p.yaw_rad += uni(rng, -0.3, 0.3);
      o.predicted = {p};
    } else {
      const bool oncoming = type == 2;
      const double v = uni(rng, 0.0, 15.0) * (oncoming ? -1.0 : 1.0);
      o.speed_mps = std::abs(v);
      o.reacts_to_ego = uni_int(rng, 0, 3) != 0;
      o.prediction_dt_s = uni_int(rng, 0, 1) ? 0.3 : uni(rng, 0.1, 0.5);
      const int poses = uni_int(rng, 1, 30);
      const double lane_d = uni_int(rng, 0, road.lanes - 1) * road.lane_w;
      for (int q = 0; q < poses; ++q) {
        Pose2 p = road.at(s0 + v * q * o.prediction_dt_s, lane_d + (type == 1 ? 0.0 : d0 * 0.1));
        if (oncoming) p.yaw_rad += kPi;
        o.predicted.push_back(p);
      }
    }
    s.obstacles.push_back(o);
  }
  return s;
}

Options random_options(std::mt19937& rng) {
  Options o;
  o.particles = uni_int(rng, 16, 40);
  o.pso.max_iterations = uni_int(rng, 5, 20);
  o.min_valid_initial = uni_int(rng, 1, 6);
  o.max_sampling_rounds = uni_int(rng, 1, 4);
  o.ego_circles = uni_int(rng, 1, 5);
  o.safety_margin_m = uni(rng, 0.0, 0.3);
  o.area_margin_m = uni_int(rng, 0, 1) ? 0.0 : uni(rng, 0.0, 0.2);
  o.ignore_followers = uni_int(rng, 0, 1) == 1;
  o.fallback_decel_mps2 = uni(rng, 1.5, 5.0);
  o.pso.seed = static_cast<std::uint64_t>(uni_int(rng, 0, 1 << 30));
  return o;
}

TEST(PlannerProperty, RandomScenesSatisfyEveryInvariant) {
  std::mt19937 rng(20261212);
  Tally tally;
  constexpr int kScenes = 200;
  for (int scene = 0; scene < kScenes; ++scene) {
    Road road;
    const world::Snapshot snap = random_snapshot(rng, road);
    ASSERT_EQ(world::validate(snap), "") << "scene " << scene;
    const Options opt = random_options(rng);
    Planner planner(opt);
    const Plan plan = planner.plan(snap);
    check_plan(snap, opt, plan, "scene " + std::to_string(scene), tally);
    if (::testing::Test::HasFatalFailure()) return;
  }
  // The scenes cover both outcomes and the start-inside-an-obstacle case.
  EXPECT_GT(tally.optimised, kScenes / 4);
  EXPECT_GT(tally.fallback, 0);
  EXPECT_GT(tally.starts_in_obstacle, 0);
}

/// A few cycles in a closed loop per scene: warm starts, the frozen horizon and plans whose
/// pose 0 lies before the snapshot time (time offset) are checked the same way.
TEST(PlannerProperty, ClosedLoopCyclesSatisfyEveryInvariant) {
  std::mt19937 rng(7);
  Tally tally;
  constexpr int kScenes = 40;
  constexpr double kPeriod = 0.1;
  for (int scene = 0; scene < kScenes; ++scene) {
    Road road;
    world::Snapshot snap = random_snapshot(rng, road);
    Options opt = random_options(rng);
    opt.frozen_horizon_s = uni_int(rng, 0, 1) ? 0.3 : uni(rng, 0.0, 0.7);
    Planner planner(opt);
    std::vector<Pose2> history{snap.ego.pose};
    for (int cycle = 0; cycle < 5; ++cycle) {
      const Plan plan = planner.plan(snap);
      check_plan(snap, opt, plan,
                 "loop scene " + std::to_string(scene) + " cycle " + std::to_string(cycle), tally);
      if (::testing::Test::HasFatalFailure()) return;
      // Move the ego along the plan by one period (as the co-simulation does).
      const trajectory::Trajectory& t = plan.trajectory;
      const double at = plan.time_offset_s + kPeriod;
      const Pose2 next = trajectory::pose_at(t.start, t.controls, t.dt_s, at);
      const auto k = std::min(t.kinematics.size() - 1,
                              static_cast<std::size_t>(std::floor(at / t.dt_s + 1e-9)));
      snap.ego.pose = next;
      snap.ego.speed_mps = t.kinematics[k].speed_mps;
      snap.ego.accel_mps2 = t.kinematics[k].accel_mps2;
      snap.ego.yaw_rate_radps = t.kinematics[k].yaw_rate_radps;
      snap.time_s += kPeriod;
    }
  }
  EXPECT_GT(tally.warm, kScenes);
}

}  // namespace
}  // namespace swarmdrive::planner
