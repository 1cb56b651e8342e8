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
    double cell_size_m = 2.0;     ///< grid resolution; edges are bucketed per cell
    double max_distance_m = 5.0;  ///< distances beyond this are reported as this value
    double margin_m = 5.0;        ///< grid extends this far beyond the rings' bounding box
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

  /// min over points[0, count) of signed_inside_distance(points[k]), bit for bit (one call for
  /// all the ego's circles: the per-query set-up is shared). +infinity for count = 0.
  double min_signed_inside_distance(const Vec2* points, int count) const;

  bool empty() const { return cells_x_ == 0; }

 private:
  /// An edge with its endpoints ordered lo < hi by (y, x), so every predicate that involves it
  /// is evaluated with the same operands by the scanline and by query().
  struct Edge {
    double lo_x, lo_y, hi_x, hi_y;  ///< m
    double dx, dy;                  ///< hi − lo (m), the per-query differences computed once
    double inv_length2;             ///< 1 / |hi - lo|², 1/m²
  };
  /// One edge near a cell, sorted per cell by min_distance_m so a query can stop early.
  struct Entry {
    std::uint32_t edge_and_side;  ///< edge index; bit 31 set if the cell centre is left of it
    float min_distance_m;         ///< lower bound of the distance from the cell centre to the edge
  };
  static constexpr std::uint32_t kLeftBit = 0x80000000U;

  /// Cell centre (m); the one expression used for it everywhere, so results agree bit for bit.
  double centre_x(int i) const { return origin_.x() + (i + 0.5) * cell_size_m_; }
  double centre_y(int j) const { return origin_.y() + (j + 0.5) * cell_size_m_; }
  void build_cells(double reach_m, double slack_m);
  void build_centre_flags();

  Options options_{};
  Vec2 origin_{0.0, 0.0};       ///< m, lower-left corner of cell (0, 0)
  double cell_size_m_ = 1.0;    ///< m
  double inv_cell_size_ = 1.0;  ///< 1/m
  double max_distance2_ = 0.0;  ///< m²
  int cells_x_ = 0;
  int cells_y_ = 0;
  double cells_x_d_ = 0.0;  ///< cells_x_ and cells_y_ as doubles, for query()'s range test
  double cells_y_d_ = 0.0;
  std::vector<double> centre_xs_;  ///< centre_x(i) per column, centre_y(j) per row (m)
  std::vector<double> centre_ys_;
  std::vector<Edge> edges_;
  std::vector<std::uint32_t> cell_start_;    ///< CSR offsets into cell_entries_, size cells + 1
  std::vector<Entry> cell_entries_;          ///< edges within reach of each cell
  std::vector<std::uint8_t> centre_inside_;  ///< inside flag of each cell centre
};

}  // namespace swarmdrive::geometry
