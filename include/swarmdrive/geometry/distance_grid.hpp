#pragma once
/// Fast exact point queries against a fixed set of polygon rings (the driving area, static
/// obstacles): a uniform grid that buckets the edges, plus each cell centre's inside flag. A query
/// looks only at edges near the point, so its cost does not grow with the polygon's size.
#include <cstdint>
#include <vector>

#include "swarmdrive/geometry/polygon.hpp"

namespace swarmdrive::geometry {

class DistanceGrid {
 public:
  struct Options {
    double cell_size_m = 2.0;      ///< grid resolution; edges are bucketed per cell
    double max_distance_m = 5.0;   ///< distances beyond this are reported as this value
    double margin_m = 5.0;         ///< grid extends this far beyond the rings' bounding box
  };

  DistanceGrid() = default;
  /// Builds the grid over `rings` (even-odd rule across all rings: a ring inside another is a
  /// hole). Throws std::invalid_argument for empty input or non-positive options.
  DistanceGrid(const std::vector<Polygon>& rings, const Options& options);

  /// Exact query: inside (even-odd over all rings) and the distance to the nearest edge, clamped
  /// to max_distance_m. Points outside the grid are outside at max_distance_m.
  struct Query {
    bool inside = false;
    double distance_m = 0.0;
  };
  Query query(const Vec2& p) const;

  /// Signed distance clamped to ±max_distance_m: positive inside (distance to the boundary),
  /// negative outside. Convenient for "circle of radius r inside the area" (signed >= r).
  double signed_inside_distance(const Vec2& p) const {
    const Query q = query(p);
    return q.inside ? q.distance_m : -q.distance_m;
  }

  bool empty() const { return cells_x_ == 0; }

 private:
  // (private layout is the implementer's choice)
  struct Edge {
    Vec2 a, b;
  };
  Options options_{};
  Vec2 origin_{0.0, 0.0};
  int cells_x_ = 0;
  int cells_y_ = 0;
  std::vector<Edge> edges_;
  std::vector<std::uint32_t> cell_start_;   ///< CSR offsets into cell_edges_, size cells + 1
  std::vector<std::uint32_t> cell_edges_;   ///< edge indices of edges within reach of each cell
  std::vector<std::uint8_t> centre_inside_; ///< inside flag of each cell centre
};

}  // namespace swarmdrive::geometry
