#include "swarmdrive/planner/scene.hpp"

#include <algorithm>
#include <cmath>

namespace swarmdrive::planner {
namespace {

ReferencePath make_reference(const world::ReferenceLine& line) {
  ReferencePath ref;
  for (const Vec2& p : line.points) {
    // Drop repeated points: zero-length segments have no direction.
    if (ref.points.empty() || (p - ref.points.back()).norm() > 1e-6) {
      ref.points.push_back(p);
    }
  }
  ref.s.assign(ref.points.size(), 0.0);
  for (std::size_t i = 1; i < ref.points.size(); ++i) {
    const Vec2 d = ref.points[i] - ref.points[i - 1];
    ref.s[i] = ref.s[i - 1] + d.norm();
    ref.yaw.push_back(std::atan2(d.y(), d.x()));
  }
  return ref;
}

/// Farthest any ego circle can get from the start within the horizon, plus the clearance range:
/// obstacles beyond it can neither collide nor cost anything and are left out of the scene.
double reach_m(const Scene& scene, const Options& options) {
  const double v_max =
      std::max(scene.speed_limit_mps, scene.start_speed_mps) * (1.0 + options.speed_tolerance);
  const double horizon_s = scene.controls * scene.dt_s;
  const double clearance =
      options.shape.clearance_base_m + options.shape.clearance_time_gap_s * v_max;
  return v_max * horizon_s + scene.shape.length_m + clearance + options.safety_margin_m + 1.0;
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
  scene.reference = make_reference(snapshot.area.reference);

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
    if (!relevant) {
      continue;
    }
    for (std::size_t k = 0; k < scene.steps.size(); ++k) {
      add_polygon(scene.steps[k], at_step[k], static_cast<int>(o));
    }
  }
  for (StepObstacles& step : scene.steps) {
    step.begin.push_back(static_cast<std::uint32_t>(step.vertices.size()));
  }
  return scene;
}

}  // namespace swarmdrive::planner
