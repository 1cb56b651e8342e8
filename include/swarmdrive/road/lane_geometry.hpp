#pragma once
/// SUMO-free lane geometry for the world builder (on geometry::Polyline): densifying, moving
/// along a polyline at constant speed, and offsetting a lane centre line by
/// ±width/2 into a strip polygon with clean joints. Units: m, rad.
#include <limits>
#include <vector>

#include "swarmdrive/geometry/polygon.hpp"
#include "swarmdrive/geometry/polyline.hpp"

namespace swarmdrive::road {

using geometry::Polygon;
using geometry::Polyline;
using geometry::Pose2;
using geometry::Vec2;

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

/// Cleans a ring: drops a repeated closing vertex, vertices closer than tol_m to the previous one
/// and vertices within tol_m of the line through their neighbours. May return < 3 vertices.
Polygon clean_ring(const Polygon& ring, double tol_m = 1e-6);

}  // namespace swarmdrive::road
