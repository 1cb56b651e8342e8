// The only translation unit that includes CGAL (exact predicates and constructions: the union of
// nearly coincident lane borders needs exact intersection points).
#include "swarmdrive/road/lane_union.hpp"

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>
#include <string>

#include "swarmdrive/road/lane_geometry.hpp"

namespace swarmdrive::road {
namespace {

using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using ExactPolygon = CGAL::Polygon_2<Kernel>;
using ExactPolygonWithHoles = CGAL::Polygon_with_holes_2<Kernel>;
using ExactSet = CGAL::Polygon_set_2<Kernel>;

ExactPolygon to_exact(const geometry::Polygon& poly) {
  ExactPolygon out;
  for (const Vec2& v : poly.vertices) out.push_back(Kernel::Point_2(v.x(), v.y()));
  if (out.is_clockwise_oriented()) out.reverse_orientation();
  return out;
}

/// Splits a weakly simple ring (CGAL's output where a boundary touches itself in a vertex, e.g.
/// two lanes meeting in one corner) at its repeated vertices into simple rings; the even-odd
/// union of the parts is the ring's region.
void split_at_repeated_vertices(std::vector<Vec2> v, double min_area_m2,
                                const LaneUnionOptions& options,
                                std::vector<geometry::Polygon>& out) {
  const std::size_t n = v.size();
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return v[a].x() < v[b].x() ||
           (v[a].x() == v[b].x() && (v[a].y() < v[b].y() || (v[a].y() == v[b].y() && a < b)));
  });
  for (std::size_t k = 0; k + 1 < n; ++k) {
    if (v[order[k]] != v[order[k + 1]]) continue;
    const std::size_t i = order[k];
    const std::size_t j = order[k + 1];  // i < j
    std::vector<Vec2> first(v.begin() + static_cast<std::ptrdiff_t>(i),
                            v.begin() + static_cast<std::ptrdiff_t>(j));
    std::vector<Vec2> second(v.begin() + static_cast<std::ptrdiff_t>(j), v.end());
    second.insert(second.end(), v.begin(), v.begin() + static_cast<std::ptrdiff_t>(i));
    split_at_repeated_vertices(std::move(first), min_area_m2, options, out);
    split_at_repeated_vertices(std::move(second), min_area_m2, options, out);
    return;
  }
  geometry::Polygon ring = clean_ring(geometry::Polygon{std::move(v)}, options.tolerance_m);
  if (ring.vertices.size() >= 3 && std::abs(geometry::signed_area(ring)) >= min_area_m2) {
    out.push_back(std::move(ring));
  }
}

/// Rounds an exact ring to doubles and cleans it; empty if too small.
geometry::Polygon to_ring(const ExactPolygon& poly, bool ccw, double min_area_m2,
                          const LaneUnionOptions& options) {
  geometry::Polygon ring;
  ring.vertices.reserve(poly.size());
  for (auto it = poly.vertices_begin(); it != poly.vertices_end(); ++it) {
    ring.vertices.emplace_back(CGAL::to_double(it->x()), CGAL::to_double(it->y()));
  }
  ring = clean_ring(ring, options.tolerance_m);
  if (ring.vertices.size() < 3 || std::abs(geometry::signed_area(ring)) < min_area_m2) return {};
  const bool is_ccw = geometry::signed_area(ring) > 0.0;
  if (is_ccw != ccw) std::reverse(ring.vertices.begin(), ring.vertices.end());
  return ring;
}

}  // namespace

std::vector<geometry::Polygon> lane_union(const std::vector<geometry::Polygon>& strips,
                                          const LaneUnionOptions& options) {
  std::vector<ExactPolygon> exact;
  exact.reserve(strips.size());
  for (std::size_t i = 0; i < strips.size(); ++i) {
    if (!geometry::is_simple(strips[i])) {
      throw std::invalid_argument("lane_union: strip " + std::to_string(i) + " (" +
                                  std::to_string(strips[i].vertices.size()) +
                                  " vertices) is not a simple polygon");
    }
    exact.push_back(to_exact(strips[i]));
  }
  std::vector<geometry::Polygon> rings;
  if (exact.empty()) return rings;
  ExactSet set;
  set.join(exact.begin(), exact.end());
  std::vector<ExactPolygonWithHoles> parts;
  set.polygons_with_holes(std::back_inserter(parts));
  for (const ExactPolygonWithHoles& part : parts) {
    if (part.is_unbounded()) continue;
    geometry::Polygon outer =
        to_ring(part.outer_boundary(), true, options.min_ring_area_m2, options);
    if (outer.vertices.empty()) continue;
    split_at_repeated_vertices(std::move(outer.vertices), options.min_ring_area_m2, options, rings);
    for (auto h = part.holes_begin(); h != part.holes_end(); ++h) {
      geometry::Polygon hole = to_ring(*h, false, options.min_hole_area_m2, options);
      if (hole.vertices.empty()) continue;
      split_at_repeated_vertices(std::move(hole.vertices), options.min_hole_area_m2, options,
                                 rings);
    }
  }
  return rings;
}

}  // namespace swarmdrive::road
