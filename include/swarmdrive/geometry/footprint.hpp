#pragma once
/// The ego's collision model: a row of equal circles along its longitudinal axis that covers its
/// rectangular footprint (paper §Constraints, after Ziegler et al. 2014).
#include <array>

#include "swarmdrive/geometry/polygon.hpp"

namespace swarmdrive::geometry {

/// The ego's outline relative to its reference point, the centre of the rear axle
/// (the point the kinematic single-track model's curvature refers to).
struct VehicleShape {
  double length_m = 4.5;         ///< bumper to bumper
  double width_m = 1.8;          ///< without mirrors
  double rear_overhang_m = 1.0;  ///< rear bumper to rear axle
  double wheelbase_m = 2.7;      ///< rear axle to front axle

  /// Distance (m) from the reference point forward to the geometric centre.
  double centre_offset_m() const { return 0.5 * length_m - rear_overhang_m; }
};

/// The footprint rectangle of the ego at `pose` (the rear-axle pose), counter-clockwise.
Polygon footprint_polygon(const VehicleShape& shape, const Pose2& pose);

inline constexpr int kMaxCircles = 8;

/// `count` circles of radius `radius_m`, centres at x = offsets_m[i] on the local x axis.
/// Every point of the rectangle lies in at least one circle (the cover is conservative).
struct CircleCover {
  int count = 0;
  double radius_m = 0.0;
  std::array<double, kMaxCircles> offsets_m{};
};

/// Splits the rectangle into `count` equal slices along its length and circumscribes each:
/// r = sqrt((L / 2n)² + (W / 2)²). Throws std::invalid_argument unless 1 <= count <= kMaxCircles
/// and the shape's length and width are positive and finite.
CircleCover make_circle_cover(const VehicleShape& shape, int count);

}  // namespace swarmdrive::geometry
