#pragma once
/// Simple polygons: obstacle footprints and the driving area (paper §Constraints). Vertices are
/// stored once (the closing edge back to the first vertex is implicit), in either orientation.
#include <vector>

#include "swarmdrive/geometry/pose.hpp"

namespace swarmdrive::geometry {

struct Polygon {
  std::vector<Vec2> vertices;  ///< m, world or local frame depending on the owner
};

/// Axis-aligned bounding box.
struct Aabb {
  Vec2 min{0.0, 0.0};
  Vec2 max{0.0, 0.0};
};

/// Signed area (m²): positive for counter-clockwise vertex order.
double signed_area(const Polygon& poly);

/// Bounding box of the vertices. Precondition: at least one vertex.
Aabb bounds(const Polygon& poly);

/// True if p lies inside (even-odd rule; points exactly on the boundary may go either way).
bool contains(const Polygon& poly, const Vec2& p);

/// Euclidean distance (m) from p to the polygon's boundary (its edges).
double boundary_distance(const Polygon& poly, const Vec2& p);

/// Signed distance (m): negative inside, positive outside, |.| = boundary_distance.
double signed_distance(const Polygon& poly, const Vec2& p);

/// Distance (m) from p to the segment [a, b].
double segment_distance(const Vec2& a, const Vec2& b, const Vec2& p);

/// True if the polygon has >= 3 vertices, non-zero area, finite coordinates and no two
/// non-adjacent edges that touch or cross (O(n²); used to validate input, not in hot loops).
bool is_simple(const Polygon& poly);

/// True if the two polygons, as closed sets, share a point: edges cross or touch, or one contains
/// the other (touching boundaries count, which is the conservative answer for a collision check).
/// Exact up to floating point; used by the independent safety check, not by the planner's hot loop.
bool intersects(const Polygon& a, const Polygon& b);

/// Distance (m) between two polygons: 0 if they intersect (see intersects), else the smallest
/// distance between their boundaries.
double polygon_distance(const Polygon& a, const Polygon& b);

/// Rectangle of length (along yaw) × width centred on `centre`, counter-clockwise.
Polygon oriented_box(const Pose2& centre, double length_m, double width_m);

/// The polygon with every vertex mapped from `pose`'s local frame to the world.
Polygon to_world(const Pose2& pose, const Polygon& local);

/// The polygon in counter-clockwise order (reversed if it was clockwise).
Polygon counter_clockwise(Polygon poly);

/// Convex hull of the points, counter-clockwise, without collinear points (Andrew's monotone
/// chain). Fewer than 3 vertices when the points are fewer than 3 distinct ones (then those) or
/// all collinear (then the two ends): callers that need an area check the size.
Polygon convex_hull(std::vector<Vec2> points);

}  // namespace swarmdrive::geometry
