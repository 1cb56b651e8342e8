#pragma once
/// planner::Scene: one cycle's snapshot prepared for fast evaluation (built once per cycle,
/// read concurrently by every worker): obstacle polygons in world coordinates for every pose time,
/// the driving area as a DistanceGrid, the reference line with arc lengths, the start, prefix and
/// frozen controls.
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "swarmdrive/geometry/distance_grid.hpp"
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
  int size() const { return static_cast<int>(centre.size()); }
};

/// Reference line with arc lengths, for projections (s along, d lateral, lane yaw).
struct ReferencePath {
  std::vector<Vec2> points;
  std::vector<double> s;    ///< cumulative arc length at each point
  std::vector<double> yaw;  ///< direction of segment i (size points − 1)
  struct Projection {
    double s_m = 0.0;      ///< arc length of the foot point
    double d_m = 0.0;      ///< signed lateral offset, + = left of the line
    double yaw_rad = 0.0;  ///< lane direction at the foot point
    int segment = 0;
  };
  /// Projects p; `hint` is a segment index to search around (a windowed search of ±window
  /// segments, or all segments when hint < 0).
  Projection project(const Vec2& p, int hint = -1, int window = 4) const;
  double length() const { return s.empty() ? 0.0 : s.back(); }
};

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
  double lateral_bias_m = 0.0;
  std::optional<double> stop_s_m;   ///< active stop line (arc length on the reference path)
  bool stop_line_enforced = false;  ///< the ego can still stop before it: hard constraint
  /// Snapshot time − time of pose 0 (s, in [0, Δt)): pose i is at i·Δt − time_offset_s
  /// relative to the snapshot, and obstacles are predicted for that time.
  double time_offset_s = 0.0;
  std::vector<StepObstacles> steps;  ///< controls + 1 entries: obstacles at pose i's time
  geometry::DistanceGrid area;
  ReferencePath reference;
  const Options* options = nullptr;
};

/// Builds the scene. `start`/`prefix`/`frozen`/`time_offset_s` come from the planner's
/// continuity logic (pose 0 is `time_offset_s` before the snapshot time).
Scene build_scene(const world::Snapshot& snapshot, const Options& options,
                  const geometry::Pose2& start, const trajectory::Prefix& prefix,
                  std::span<const trajectory::Control> frozen, double time_offset_s = 0.0);

}  // namespace swarmdrive::planner
