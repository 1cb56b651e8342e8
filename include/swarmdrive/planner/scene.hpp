#pragma once
/// planner::Scene: one cycle's snapshot prepared for fast evaluation (built once per cycle,
/// read concurrently by every worker): obstacle polygons in world coordinates for every pose time,
/// the driving area as a DistanceGrid, the reference line with arc lengths, the start, prefix and
/// frozen controls.
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "swarmdrive/geometry/distance_grid.hpp"
#include "swarmdrive/geometry/polyline.hpp"
#include "swarmdrive/planner/options.hpp"
#include "swarmdrive/world/snapshot.hpp"

namespace swarmdrive::planner {

using geometry::Vec2;

/// Obstacles at one pose time, flattened (structure of arrays).
struct StepObstacles {
  std::vector<Vec2> vertices;        ///< all polygons' vertices, world frame
  std::vector<std::uint32_t> begin;  ///< polygon p: vertices[begin[p] .. begin[p+1])
  std::vector<Vec2> centre;          ///< bounding-circle centre per polygon
  std::vector<double> radius;        ///< bounding-circle radius per polygon (m)
  std::vector<int> obstacle;         ///< index into Snapshot::obstacles
  /// (ego bounding radius + radius + Scene::interaction_range_m)² per polygon (m²): the square of
  /// the evaluator's full reach, with its operands in its order, so a centre distance² above it
  /// is culled by one comparison with the same result as the evaluator's own reach test.
  std::vector<double> full_reach2;
  /// Rectangles (the usual vehicle footprint) get an exact closed-form distance: unit axis
  /// (cos, sin) of their length direction and half extents (m); half.x() < 0 marks a general
  /// polygon that uses the vertex loop.
  std::vector<Vec2> axis;
  std::vector<Vec2> half;
  int size() const { return static_cast<int>(centre.size()); }

  /// Culling grid: cell c lists the obstacles whose bounding circle, inflated by the scene's
  /// cull radius, overlaps the cell, so a pose looks only at obstacles that can matter to it.
  Vec2 grid_origin{0.0, 0.0};
  double grid_cell_m = 8.0;
  int grid_nx = 0;
  int grid_ny = 0;
  std::vector<std::uint32_t> cell_start;  ///< CSR offsets, size nx·ny + 1
  std::vector<std::uint32_t> cell_items;  ///< obstacle (polygon) indices
  /// Obstacles near p (empty outside the grid).
  std::span<const std::uint32_t> near(const Vec2& p) const {
    const int cx = static_cast<int>(std::floor((p.x() - grid_origin.x()) / grid_cell_m));
    const int cy = static_cast<int>(std::floor((p.y() - grid_origin.y()) / grid_cell_m));
    if (cx < 0 || cy < 0 || cx >= grid_nx || cy >= grid_ny) {
      return {};
    }
    const auto c = static_cast<std::size_t>(cy) * static_cast<std::size_t>(grid_nx) +
                   static_cast<std::size_t>(cx);
    return {cell_items.data() + cell_start[c], cell_items.data() + cell_start[c + 1]};
  }
};

/// The reference line (the driving area's reference): arc lengths, lane yaw and projections.
using ReferencePath = geometry::Polyline;

struct Scene {
  int controls = 24;  ///< controls per trajectory
  double dt_s = 0.3;
  geometry::Pose2 start;
  trajectory::Prefix prefix;
  std::vector<trajectory::Control> frozen;  ///< leading controls fixed by the frozen horizon
  geometry::VehicleShape shape;
  geometry::CircleCover circles;
  world::VehicleLimits limits;
  double max_curvature_1pm = 0.2;  ///< tan(max_steer) / wheelbase
  double speed_limit_mps = 13.9;
  double desired_speed_mps = 13.9;
  double start_speed_mps = 0.0;
  /// Upper speed bound per control (m/s): the speed limit, or while above it the speed of braking
  /// from the state after the frozen part at 90 % of the deceleration and jerk limits — a lowered
  /// limit must be reached at least that fast, not instantly.
  std::vector<double> speed_envelope_mps;
  double lateral_bias_m = 0.0;
  std::optional<double> stop_s_m;   ///< active stop line (arc length on the reference path)
  bool stop_line_enforced = false;  ///< the ego can still stop before it: hard constraint
  /// Snapshot time − time of pose 0 (s, in [0, Δt)): pose i is at i·Δt − time_offset_s
  /// relative to the snapshot, and obstacles are predicted for that time.
  double time_offset_s = 0.0;
  std::vector<StepObstacles> steps;  ///< controls + 1 entries: obstacles at pose i's time
  /// Obstacles farther than this from the ego's centre (beyond their bounding radius) can neither
  /// collide nor cost anything: ego bounding radius + the largest safe distance d_safe (m).
  double cull_radius_m = 0.0;
  /// Obstacles left out as followers (indices into Snapshot::obstacles), see
  /// Options::ignore_followers.
  std::vector<int> followers;
  /// Largest safe or following distance at the scene's highest speed (m).
  double interaction_range_m = 0.0;
  geometry::DistanceGrid area;
  ReferencePath reference;
  /// Segment of the reference path nearest the start pose's centre (global search), the hint
  /// for projecting pose 1: successive poses then search only a window around the previous one.
  /// −1 without a reference path.
  int reference_hint = -1;
  const Options* options = nullptr;
};

/// Builds the scene. `start`/`prefix`/`frozen`/`time_offset_s` come from the planner's
/// continuity logic (pose 0 is `time_offset_s` before the snapshot time).
Scene build_scene(const world::Snapshot& snapshot, const Options& options,
                  const geometry::Pose2& start, const trajectory::Prefix& prefix,
                  std::span<const trajectory::Control> frozen, double time_offset_s = 0.0);

}  // namespace swarmdrive::planner
