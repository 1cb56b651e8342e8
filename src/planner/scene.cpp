#include "swarmdrive/planner/scene.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace swarmdrive::planner {
namespace {

/// A road user behind the ego in its own path, heading the same way: it has to keep its distance
/// (SUMO's car following does), and its constant-speed prediction would drive it through an ego
/// that brakes, so it must not constrain the ego. Behind = its front is behind the ego's rear
/// bumper; in the path = its centre within the ego's half width + 1 m laterally; same way =
/// heading within 45°. Vehicles behind in a neighbouring lane still count, and so do road users
/// that do not react to the ego (Obstacle::reacts_to_ego: they cannot see it).
bool is_follower(const world::EgoState& ego, const world::Obstacle& o) {
  if (o.is_static || o.predicted.empty() || !o.reacts_to_ego) {
    return false;
  }
  const geometry::Pose2 rel = geometry::between(ego.pose, o.predicted.front());
  double front_x = -1e9;
  for (const Vec2& v : o.shape.vertices) {
    front_x = std::max(front_x, geometry::to_world(rel, v).x());
  }
  return front_x < -ego.shape.rear_overhang_m && std::abs(rel.y) < 0.5 * ego.shape.width_m + 1.0 &&
         std::abs(rel.yaw_rad) < std::numbers::pi / 4.0;
}

/// See Scene::speed_envelope_mps.
std::vector<double> speed_envelope(const Scene& scene) {
  const double dt = scene.dt_s;
  const world::VehicleLimits& lim = scene.limits;
  const auto n = static_cast<std::size_t>(scene.controls);
  // State after the frozen controls (or the prefix): speed and acceleration of the last step.
  double v = trajectory::arc_length(scene.prefix.last) / dt;
  double a = (v - trajectory::arc_length(scene.prefix.before_last) / dt) / dt;
  std::vector<double> env(n, 0.0);
  std::vector<trajectory::StepKinematics> kin(scene.frozen.size());
  if (!scene.frozen.empty()) {
    trajectory::derive_kinematics(scene.prefix, scene.frozen, dt, scene.shape.wheelbase_m, kin);
    v = kin.back().speed_mps;
    a = kin.back().accel_mps2;
  }
  const double decel = 0.9 * lim.max_decel_mps2;
  const double da = 0.9 * lim.max_jerk_mps3 * dt;
  for (std::size_t i = 0; i < n; ++i) {
    if (i < scene.frozen.size()) {
      env[i] = std::max(scene.speed_limit_mps, std::abs(kin[i].speed_mps));
      continue;
    }
    a = std::max(-decel, a - da);  // from the current acceleration down, at the jerk limit
    v = std::max(0.0, v + a * dt);
    env[i] = std::max(scene.speed_limit_mps, v);
  }
  return env;
}

/// Speed (m/s) that bounds every trajectory's speed in this scene, with headroom.
double max_speed(const Scene& scene) {
  return std::max(scene.speed_limit_mps, scene.start_speed_mps) * 1.1;
}

/// Farthest an obstacle can be from the ego's centre and still matter (m): the safe distance of
/// the clearance term, or the following distance to a road user ahead, at the highest speed.
double interaction_range(const Scene& scene, const Options& options) {
  const double v = max_speed(scene);
  const CostShape& sh = options.shape;
  return std::max(sh.clearance_base_m + sh.clearance_time_gap_s * v,
                  sh.following_base_m + sh.following_time_gap_s * v + 0.5 * scene.shape.length_m);
}

/// Farthest any ego circle can get from the start within the horizon, plus the interaction
/// range: obstacles beyond it can neither collide nor cost anything and are left out.
double reach_m(const Scene& scene, const Options& options) {
  const double horizon_s = scene.controls * scene.dt_s;
  return max_speed(scene) * horizon_s + scene.shape.length_m + scene.interaction_range_m +
         options.safety_margin_m + 1.0;
}

void add_polygon(StepObstacles& step, const geometry::Polygon& world_poly, int obstacle) {
  step.begin.push_back(static_cast<std::uint32_t>(step.vertices.size()));
  Vec2 centre = Vec2::Zero();
  for (const Vec2& v : world_poly.vertices) {
    step.vertices.push_back(v);
    centre += v;
  }
  centre /= static_cast<double>(world_poly.vertices.size());
  double radius = 0.0;
  for (const Vec2& v : world_poly.vertices) {
    radius = std::max(radius, (v - centre).norm());
  }
  step.centre.push_back(centre);
  step.radius.push_back(radius);
  step.obstacle.push_back(obstacle);
  // A rectangle: 4 vertices, diagonals bisect each other, adjacent edges perpendicular.
  const auto& v = world_poly.vertices;
  Vec2 axis(1.0, 0.0);
  Vec2 half(-1.0, -1.0);
  if (v.size() == 4) {
    const Vec2 e0 = v[1] - v[0];
    const Vec2 e1 = v[2] - v[1];
    const double l0 = e0.norm();
    const double l1 = e1.norm();
    const double scale = std::max(l0, l1);
    if (l0 > 1e-9 && l1 > 1e-9 && ((v[0] + v[2]) - (v[1] + v[3])).norm() <= 1e-9 * scale &&
        std::abs(e0.dot(e1)) <= 1e-9 * l0 * l1) {
      axis = e0 / l0;
      half = Vec2(0.5 * l0, 0.5 * l1);
      step.centre.back() = 0.5 * (v[0] + v[2]);
    }
  }
  step.axis.push_back(axis);
  step.half.push_back(half);
}

/// Fills the step's culling grid over the square origin ± reach.
void build_grid(StepObstacles& step, const Vec2& origin, double reach, double cull) {
  step.grid_origin = origin - Vec2(reach, reach);
  step.grid_nx = std::max(1, static_cast<int>(std::ceil(2.0 * reach / step.grid_cell_m)));
  step.grid_ny = step.grid_nx;
  const auto cells =
      static_cast<std::size_t>(step.grid_nx) * static_cast<std::size_t>(step.grid_ny);
  std::vector<std::uint32_t> count(cells + 1, 0);
  // Two passes (count, then fill) over the cells each inflated circle's box touches.
  auto for_cells = [&](int o, auto&& fn) {
    const double r = step.radius[static_cast<std::size_t>(o)] + cull;
    const Vec2 c = step.centre[static_cast<std::size_t>(o)] - step.grid_origin;
    const int x0 = std::max(0, static_cast<int>(std::floor((c.x() - r) / step.grid_cell_m)));
    const int y0 = std::max(0, static_cast<int>(std::floor((c.y() - r) / step.grid_cell_m)));
    const int x1 =
        std::min(step.grid_nx - 1, static_cast<int>(std::floor((c.x() + r) / step.grid_cell_m)));
    const int y1 =
        std::min(step.grid_ny - 1, static_cast<int>(std::floor((c.y() + r) / step.grid_cell_m)));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        fn(static_cast<std::size_t>(y) * static_cast<std::size_t>(step.grid_nx) +
           static_cast<std::size_t>(x));
      }
    }
  };
  for (int o = 0; o < step.size(); ++o) {
    for_cells(o, [&](std::size_t c) { ++count[c + 1]; });
  }
  for (std::size_t c = 0; c < cells; ++c) {
    count[c + 1] += count[c];
  }
  step.cell_start = count;
  step.cell_items.assign(count[cells], 0);
  for (int o = 0; o < step.size(); ++o) {
    for_cells(o,
              [&](std::size_t c) { step.cell_items[count[c]++] = static_cast<std::uint32_t>(o); });
  }
}

}  // namespace

Scene build_scene(const world::Snapshot& snapshot, const Options& options,
                  const geometry::Pose2& start, const trajectory::Prefix& prefix,
                  std::span<const trajectory::Control> frozen, double time_offset_s) {
  Scene scene;
  scene.options = &options;
  scene.controls = options.controls();
  scene.dt_s = options.dt_s;
  scene.start = start;
  scene.prefix = prefix;
  scene.frozen.assign(frozen.begin(), frozen.end());
  scene.time_offset_s = time_offset_s;
  scene.shape = snapshot.ego.shape;
  scene.circles = geometry::make_circle_cover(scene.shape, options.ego_circles);
  scene.limits = snapshot.ego.limits;
  scene.max_curvature_1pm = std::tan(scene.limits.max_steer_rad) / scene.shape.wheelbase_m;
  scene.speed_limit_mps = snapshot.mode.speed_limit_mps;
  scene.desired_speed_mps = std::min(snapshot.mode.desired_speed_mps, scene.speed_limit_mps);
  scene.start_speed_mps = std::abs(snapshot.ego.speed_mps);
  scene.lateral_bias_m = snapshot.mode.lateral_bias_m;
  scene.reference = geometry::Polyline(snapshot.area.reference.points);
  scene.speed_envelope_mps = speed_envelope(scene);
  if (scene.reference.valid()) {
    scene.reference_hint =
        scene.reference.project(geometry::to_world(start, Vec2(scene.shape.centre_offset_m(), 0.0)))
            .segment;
  }

  if (snapshot.mode.stop_line) {
    scene.stop_s_m = snapshot.mode.stop_line->s_m;
    // Enforce the stop line only while the ego can still stop before it with its maximum
    // deceleration; past that point braking hard in the junction is worse than clearing it.
    const Vec2 front = geometry::to_world(
        snapshot.ego.pose, Vec2(scene.shape.length_m - scene.shape.rear_overhang_m, 0.0));
    const double s_front = scene.reference.project(front).s_m;
    const double v = scene.start_speed_mps;
    const double braking_m = v * v / (2.0 * scene.limits.max_decel_mps2);
    scene.stop_line_enforced = *scene.stop_s_m - s_front >= braking_m;
  }

  // Driving area: distances are needed up to radius + margin + comfort band.
  geometry::DistanceGrid::Options grid;
  grid.cell_size_m = 2.0;
  grid.max_distance_m =
      scene.circles.radius_m + options.area_margin_m + options.shape.area_comfort_m + 0.5;
  grid.margin_m = grid.max_distance_m + 1.0;
  if (!snapshot.area.rings.empty()) {
    scene.area = geometry::DistanceGrid(snapshot.area.rings, grid);
  }

  // Obstacles in world coordinates at every pose time, those out of reach left out.
  scene.interaction_range_m = interaction_range(scene, options);
  const double reach = reach_m(scene, options);
  const Vec2 origin = start.position();
  scene.steps.assign(static_cast<std::size_t>(scene.controls) + 1, StepObstacles{});
  std::vector<geometry::Polygon> at_step(scene.steps.size());
  for (std::size_t o = 0; o < snapshot.obstacles.size(); ++o) {
    const world::Obstacle& obstacle = snapshot.obstacles[o];
    bool relevant = false;
    for (std::size_t k = 0; k < scene.steps.size(); ++k) {
      const double t = std::max(0.0, static_cast<double>(k) * scene.dt_s - time_offset_s);
      at_step[k] = geometry::to_world(world::predicted_pose(obstacle, t), obstacle.shape);
      for (const Vec2& v : at_step[k].vertices) {
        relevant = relevant || (v - origin).norm() <= reach;
      }
    }
    if (!relevant || (options.ignore_followers && is_follower(snapshot.ego, obstacle))) {
      if (relevant) {
        scene.followers.push_back(static_cast<int>(o));
      }
      continue;
    }
    for (std::size_t k = 0; k < scene.steps.size(); ++k) {
      add_polygon(scene.steps[k], at_step[k], static_cast<int>(o));
    }
  }
  // The ego's bounding radius, with the evaluator's expression (full_reach2 must match it).
  const double ego_radius = std::hypot(0.5 * scene.shape.length_m, 0.5 * scene.shape.width_m);
  scene.cull_radius_m = ego_radius + scene.interaction_range_m + options.safety_margin_m;
  for (StepObstacles& step : scene.steps) {
    step.begin.push_back(static_cast<std::uint32_t>(step.vertices.size()));
    step.full_reach2.resize(step.radius.size());
    for (std::size_t o = 0; o < step.radius.size(); ++o) {
      const double full_reach = ego_radius + step.radius[o] + scene.interaction_range_m;
      step.full_reach2[o] = full_reach * full_reach;
    }
    build_grid(step, origin, reach, scene.cull_radius_m);
  }
  return scene;
}

}  // namespace swarmdrive::planner
