#pragma once
/// The union of lane strips (the driving area), computed exactly with CGAL's Boolean set
/// operations. CGAL is confined to src/sumo/lane_union.cpp (library swarmdrive_lane_union).
#include <vector>

#include "swarmdrive/geometry/polygon.hpp"

namespace swarmdrive::road {

struct LaneUnionOptions {
  double tolerance_m = 1e-6;       ///< vertices closer / more collinear than this are merged
  double min_hole_area_m2 = 0.05;  ///< smaller holes (slivers between lanes) are dropped
  double min_ring_area_m2 = 1e-4;  ///< smaller outer boundaries are dropped
};

/// Union of simple polygons (either orientation) as rings: each connected component's outer
/// boundary (counter-clockwise) followed by its holes (clockwise). The even-odd union of the
/// rings is the union of the strips. Throws std::invalid_argument naming the first strip that is
/// not simple (geometry::is_simple).
std::vector<geometry::Polygon> lane_union(const std::vector<geometry::Polygon>& strips,
                                          const LaneUnionOptions& options = {});

}  // namespace swarmdrive::road
