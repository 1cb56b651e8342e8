#pragma once
/// SUMO-free polyline geometry for the world builder: arc lengths, projection, clipping,
/// densifying, moving along a polyline at constant speed, and offsetting a lane centre line by
/// ±width/2 into a strip polygon with clean joints. Units: m, rad.
#include <limits>
#include <vector>

#include "swarmdrive/geometry/polygon.hpp"

namespace swarmdrive::sumo {

using geometry::Polygon;
using geometry::Pose2;
using geometry::Vec2;

/// A polyline with cumulative arc lengths. Consecutive points closer than kMinSpacing_m are
/// merged on construction, so every segment has a positive length.
class Polyline {
 public:
  static constexpr double kMinSpacing_m = 1e-4;

  Polyline() = default;
  explicit Polyline(const std::vector<Vec2>& points);

  /// Appends points (a joint point equal to the current last point is skipped).
  void append(const std::vector<Vec2>& points);
  void append(const Vec2& point);

  const std::vector<Vec2>& points() const { return points_; }
  /// Cumulative arc length at each point (m), s[0] = 0.
  const std::vector<double>& s() const { return s_; }
  double length() const { return s_.empty() ? 0.0 : s_.back(); }
  int segments() const { return points_.size() < 2 ? 0 : static_cast<int>(points_.size()) - 1; }
  bool valid() const { return points_.size() >= 2; }

  /// Index of the segment holding arc length s_m (clamped to the first / last segment).
  int segment_at(double s_m) const;
  /// Direction (rad) of segment i.
  double segment_yaw(int i) const;
  /// Point at arc length s_m, offset lateral_m to the left, with the tangent direction as yaw.
  /// Beyond the ends it is extrapolated along the first / last segment. Precondition: valid().
  Pose2 pose_at(double s_m, double lateral_m = 0.0) const;
  Vec2 point_at(double s_m) const { return pose_at(s_m).position(); }

  struct Projection {
    double s_m = 0.0;  ///< arc length of the foot point (may be < 0 or > length at the ends)
    double d_m = 0.0;  ///< signed lateral offset, + = left
    double distance_m = std::numeric_limits<double>::infinity();  ///< |p − foot|
    int segment = 0;
  };
  /// Nearest foot point over the segments that overlap [s_min, s_max]; the first and last
  /// segments of the whole line extend beyond its ends. Precondition: valid().
  Projection project(const Vec2& p, double s_min = -std::numeric_limits<double>::infinity(),
                     double s_max = std::numeric_limits<double>::infinity()) const;

  /// The part between arc lengths s0 and s1, clamped to [0, length] (empty if shorter than
  /// kMinSpacing_m). Interior points are kept exactly.
  std::vector<Vec2> clip(double s0, double s1) const;

 private:
  std::vector<Vec2> points_;
  std::vector<double> s_;
};

/// Inserts evenly spaced points so that no segment is longer than max_spacing_m (> 0).
std::vector<Vec2> densify(const std::vector<Vec2>& line, double max_spacing_m);

/// Poses of a point moving along `path` at constant speed_mps, laterally offset lateral_m:
/// k·dt_s for k = 0..steps, starting at arc length s0_m (extrapolated past the end).
std::vector<Pose2> move_along(const Polyline& path, double s0_m, double lateral_m, double speed_mps,
                              int steps, double dt_s);

/// The lane strip: the centre line offset by ±width_m/2, counter-clockwise, with mitred joints
/// (bevelled on the outside of turns sharper than 90°). Vertices whose joint would fold the inner
/// side back are dropped first, so the strip is simple for any centre line without global
/// self-overlap. extend_start_m / extend_end_m lengthen the line along its end tangents (to close
/// gaps to the adjoining lanes). Returns an empty polygon for lines shorter than kMinSpacing_m.
Polygon lane_strip(const std::vector<Vec2>& centre, double width_m, double extend_start_m = 0.0,
                   double extend_end_m = 0.0);

/// The same area as simple pieces (one rectangle per segment, a wedge on the outside of every
/// joint), for centre lines whose lane_strip() is not simple. Their union is the strip.
std::vector<Polygon> lane_strip_pieces(const std::vector<Vec2>& centre, double width_m,
                                       double extend_start_m = 0.0, double extend_end_m = 0.0);

/// Convex hull of the points, counter-clockwise (empty if fewer than 3 non-collinear points).
Polygon convex_hull(std::vector<Vec2> points);

/// Cleans a ring: drops a repeated closing vertex, vertices closer than tol_m to the previous one
/// and vertices within tol_m of the line through their neighbours. May return < 3 vertices.
Polygon clean_ring(const Polygon& ring, double tol_m = 1e-6);

}  // namespace swarmdrive::sumo
