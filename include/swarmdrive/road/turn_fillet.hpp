#pragma once
/// Drivable centre lines for tight junction turns (SUMO-free). netconvert joins a lane's end to
/// the next lane's start with an internal lane that can turn much tighter than a car can steer
/// (a 110° right turn on 9.1 m: radius about 2.8 m at its apex). For the ego's reference line and
/// area such a lane is replaced by the widest circular arc tangent to its first and last segments
/// that fits between its ends (the rest of the way straight), i.e. the line a driver takes.
#include <vector>

#include "swarmdrive/geometry/pose.hpp"

namespace swarmdrive::road {

using geometry::Vec2;

/// The smallest turning radius of a polyline (m): over its inner vertices, the mean length of the
/// two segments at the vertex divided by the turn angle there; +infinity for a straight line or
/// fewer than 3 points.
double tightest_radius(const std::vector<Vec2>& line);

/// The widest fillet of `line` (>= 3 points): from its first point along its first segment's
/// direction, a circular arc (points at most spacing_m apart) tangent to that direction and to
/// the last segment's direction, then straight to its last point; its radius is the largest
/// whose tangent points lie between the ends. Empty if `line` does not turn tighter than
/// min_radius_m (tightest_radius), if the fillet would be no wider than the line's own tightest
/// radius, or if the end directions do not meet ahead of the first point and behind the last
/// (a turn of 170° or more, an S-curve).
std::vector<Vec2> widest_fillet(const std::vector<Vec2>& line, double min_radius_m,
                                double spacing_m = 0.5);

}  // namespace swarmdrive::road
