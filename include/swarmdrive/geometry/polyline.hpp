#pragma once
/// The one polyline of the project: a lane centre line in the world builder and the planner's
/// reference path alike. Arc lengths, per-segment operands computed once, and projections —
/// exhaustive over an arc-length range, or a local walk from a hinted segment for the planner's
/// successive poses. Units: m, rad.
#include <limits>
#include <vector>

#include "swarmdrive/geometry/pose.hpp"

namespace swarmdrive::geometry {

/// A polyline with cumulative arc lengths. Consecutive points closer than kMinSpacing_m are
/// merged on construction, so every segment has a positive length and a direction.
class Polyline {
 public:
  static constexpr double kMinSpacing_m = 1e-4;

  /// Segment i's operands, computed once on construction (projections use them per call).
  struct Segment {
    Vec2 a;          ///< start point (m)
    Vec2 delta;      ///< end − start (m)
    double length2;  ///< |delta|² (m²)
    double length;   ///< |delta| (m)
    double yaw;      ///< direction (rad)
    Vec2 direction;  ///< unit vector delta / |delta|
  };

  struct Projection {
    double s_m = 0.0;  ///< arc length of the foot point (< 0 or > length beyond the ends)
    double d_m = 0.0;  ///< signed lateral offset, + = left
    double distance_m = std::numeric_limits<double>::infinity();  ///< |p − foot|
    double yaw_rad = 0.0;  ///< direction of the foot point's segment
    int segment = 0;
  };

  Polyline() = default;
  explicit Polyline(const std::vector<Vec2>& points);

  /// Appends points (a joint point equal to the current last point is skipped).
  void append(const std::vector<Vec2>& points);
  void append(const Vec2& point);

  const std::vector<Vec2>& points() const { return points_; }
  /// Cumulative arc length at each point (m), s[0] = 0.
  const std::vector<double>& s() const { return s_; }
  double length() const { return s_.empty() ? 0.0 : s_.back(); }
  int segments() const { return static_cast<int>(segments_.size()); }
  const Segment& segment(int i) const { return segments_[static_cast<std::size_t>(i)]; }
  bool valid() const { return points_.size() >= 2; }

  /// Index of the segment holding arc length s_m (clamped to the first / last segment).
  int segment_at(double s_m) const;
  /// Direction (rad) of segment i.
  double segment_yaw(int i) const { return segment(i).yaw; }
  /// Unit direction of segment i.
  const Vec2& direction(int i) const { return segment(i).direction; }
  /// Point at arc length s_m, offset lateral_m to the left, with the tangent direction as yaw.
  /// Beyond the ends it is extrapolated along the first / last segment. Precondition: valid().
  Pose2 pose_at(double s_m, double lateral_m = 0.0) const;
  Vec2 point_at(double s_m) const { return pose_at(s_m).position(); }

  /// Nearest foot point over the segments that overlap [s_min, s_max] (the first one of equal
  /// distance); the first and last segments of the whole line extend beyond its ends.
  /// An invalid line gives the default Projection.
  Projection project(const Vec2& p, double s_min = -std::numeric_limits<double>::infinity(),
                     double s_max = std::numeric_limits<double>::infinity()) const;
  /// The same foot point found by a walk from segment `hint` while a neighbour is closer,
  /// bounded to ±window segments (successive poses move a few segments at most): the planner's
  /// per-pose projection. hint < 0 searches every segment (= project(p)).
  Projection project_near(const Vec2& p, int hint, int window = 4) const;

  /// The part between arc lengths s0 and s1, clamped to [0, length] (empty if shorter than
  /// kMinSpacing_m). Interior points are kept exactly.
  std::vector<Vec2> clip(double s0, double s1) const;

 private:
  Projection projection(int segment, double t, double d2, const Vec2& p) const;

  std::vector<Vec2> points_;
  std::vector<double> s_;
  std::vector<Segment> segments_;
};

}  // namespace swarmdrive::geometry
