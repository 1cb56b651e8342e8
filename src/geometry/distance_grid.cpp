#include "swarmdrive/geometry/distance_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

// Inside test. Every inside decision is the exact even-odd answer for the point shifted by an
// infinitesimal (δ, ε) with 0 < ε ≪ δ (vertices on the point's row count as below it, a point on a
// non-horizontal edge counts as right of it; polygon.cpp's contains() uses the same rule). The
// scanline evaluates that rule at each cell centre c. A query at p flips the centre's flag once
// per edge that the shifted segment c→p crosses properly; the shift turns every degenerate case
// (p or c on an edge, the segment through a vertex or along an edge) into a definite answer, so
// grids over axis-aligned data whose vertices coincide with cell centres are still exact.

namespace swarmdrive::geometry {
namespace {

constexpr std::int64_t kMaxCells = std::int64_t{1} << 25;

void require_positive(const char* name, double value) {
  if (std::isfinite(value) && value > 0.0) return;
  std::ostringstream msg;
  msg << "DistanceGrid: options." << name << " = " << value << " must be positive and finite";
  throw std::invalid_argument(msg.str());
}

/// Largest float <= x.
float float_below(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) > x) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}

/// Clamps a cell coordinate estimate to [lo, hi] before converting it to int.
int clamp_index(double v, int lo, int hi) {
  if (!(v > lo)) return lo;  // also NaN
  if (v >= hi) return hi;
  return static_cast<int>(v);
}

/// The two side predicates, written once and shared by construction and query() so that both
/// evaluate them with identical operations.
struct Side {
  /// Is (x, y) left of the edge lo → hi, after the (δ, ε) shift?
  template <class E>
  static bool of_edge(const E& e, double x, double y) {
    const double o = (e.hi_x - e.lo_x) * (y - e.lo_y) - (e.hi_y - e.lo_y) * (x - e.lo_x);
    return o > 0.0 || (o == 0.0 && e.hi_y == e.lo_y);
  }
  /// Is a vertex with cross((dx, dy), v - c) = o left of the shifted line c → c + (dx, dy)?
  static bool of_query_line(double o, double dx, double dy) {
    return o > 0.0 || (o == 0.0 && (dy > 0.0 || (dy == 0.0 && dx < 0.0)));
  }
};

}  // namespace

DistanceGrid::DistanceGrid(const std::vector<Polygon>& rings, const Options& options)
    : options_(options) {
  if (rings.empty()) throw std::invalid_argument("DistanceGrid: rings is empty");
  require_positive("cell_size_m", options.cell_size_m);
  require_positive("max_distance_m", options.max_distance_m);
  require_positive("margin_m", options.margin_m);

  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity());
  Vec2 hi = -lo;
  for (std::size_t r = 0; r < rings.size(); ++r) {
    const auto& v = rings[r].vertices;
    if (v.size() < 3) {
      throw std::invalid_argument("DistanceGrid: ring " + std::to_string(r) + " has " +
                                  std::to_string(v.size()) + " vertices, need at least 3");
    }
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!v[i].allFinite()) {
        std::ostringstream msg;
        msg << "DistanceGrid: ring " << r << " vertex " << i << " = (" << v[i].x() << ", "
            << v[i].y() << ") is not finite";
        throw std::invalid_argument(msg.str());
      }
      lo = lo.cwiseMin(v[i]);
      hi = hi.cwiseMax(v[i]);
    }
    for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
      const Vec2& a = v[j];
      const Vec2& b = v[i];
      if (a == b) continue;  // zero-length edges neither cross nor add distance information
      const bool a_low = a.y() < b.y() || (a.y() == b.y() && a.x() < b.x());
      const Vec2& l = a_low ? a : b;
      const Vec2& h = a_low ? b : a;
      edges_.push_back(
          {l.x(), l.y(), h.x(), h.y(), h.x() - l.x(), h.y() - l.y(), 1.0 / (h - l).squaredNorm()});
    }
  }
  if (edges_.size() >= kLeftBit) {
    throw std::invalid_argument("DistanceGrid: " + std::to_string(edges_.size()) +
                                " edges, at most 2^31 - 1 supported");
  }

  cell_size_m_ = options.cell_size_m;
  inv_cell_size_ = 1.0 / cell_size_m_;
  max_distance2_ = options.max_distance_m * options.max_distance_m;
  origin_ = lo - Vec2::Constant(options.margin_m);
  // Cells cover the closed box [lo - margin, hi + margin]: the far corner, located exactly as
  // query() locates points, must fall in the last cell.
  const Vec2 far_corner = ((hi + Vec2::Constant(options.margin_m)) - origin_) * inv_cell_size_;
  const double nx = std::floor(far_corner.x()) + 1.0;
  const double ny = std::floor(far_corner.y()) + 1.0;
  if (!(nx * ny <= static_cast<double>(kMaxCells))) {
    std::ostringstream msg;
    msg << "DistanceGrid: " << nx << " x " << ny
        << " cells of options.cell_size_m = " << cell_size_m_ << " exceed the limit of "
        << kMaxCells << " cells";
    throw std::invalid_argument(msg.str());
  }
  cells_x_ = static_cast<int>(nx);
  cells_y_ = static_cast<int>(ny);
  cells_x_d_ = cells_x_;
  cells_y_d_ = cells_y_;
  centre_xs_.resize(static_cast<std::size_t>(cells_x_));
  centre_ys_.resize(static_cast<std::size_t>(cells_y_));
  for (int i = 0; i < cells_x_; ++i) centre_xs_[static_cast<std::size_t>(i)] = centre_x(i);
  for (int j = 0; j < cells_y_; ++j) centre_ys_[static_cast<std::size_t>(j)] = centre_y(j);

  // Tolerances, far above the rounding error of the coordinates involved.
  const double scale =
      std::max({lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff(), 1.0}) + options.margin_m;
  const double slack_m = 1e-9 * scale;
  const double half_diagonal_m = cell_size_m_ * std::sqrt(0.5);
  const double reach_m = (options.max_distance_m + half_diagonal_m) * (1.0 + 1e-9) + slack_m;
  build_cells(reach_m, slack_m);
  build_centre_flags();
}

void DistanceGrid::build_cells(double reach_m, double slack_m) {
  struct Item {
    std::uint32_t cell;
    Entry entry;
  };
  std::vector<Item> items;
  const double offset = 0.5;  // centre of cell i is at origin + (i + offset) * size
  for (std::size_t k = 0; k < edges_.size(); ++k) {
    const Edge& e = edges_[k];
    const double ex = e.hi_x - e.lo_x;
    const double ey = e.hi_y - e.lo_y;
    const Vec2 a(e.lo_x, e.lo_y);
    const Vec2 b(e.hi_x, e.hi_y);
    const int j_begin =
        clamp_index((e.lo_y - reach_m - origin_.y()) * inv_cell_size_ - offset - 1.0, 0, cells_y_);
    const int j_end =
        clamp_index((e.hi_y + reach_m - origin_.y()) * inv_cell_size_ - offset + 2.0, 0, cells_y_);
    for (int j = j_begin; j < j_end; ++j) {
      const double yc = centre_y(j);
      if (e.hi_y < yc - reach_m || e.lo_y > yc + reach_m) continue;
      // Points within reach of the edge on this row lie within reach (in x) of the part of the
      // edge inside the slab |y - yc| <= reach.
      double x0 = e.lo_x;
      double x1 = e.hi_x;
      if (ey > 0.0) {
        const double t0 = std::max(0.0, (yc - reach_m - e.lo_y) / ey);
        const double t1 = std::min(1.0, (yc + reach_m - e.lo_y) / ey);
        x0 = e.lo_x + t0 * ex;
        x1 = e.lo_x + t1 * ex;
      }
      if (x0 > x1) std::swap(x0, x1);
      const int i_begin =
          clamp_index((x0 - reach_m - origin_.x()) * inv_cell_size_ - offset - 1.0, 0, cells_x_);
      const int i_end =
          clamp_index((x1 + reach_m - origin_.x()) * inv_cell_size_ - offset + 2.0, 0, cells_x_);
      for (int i = i_begin; i < i_end; ++i) {
        const double xc = centre_x(i);
        const double d = segment_distance(a, b, Vec2(xc, yc));
        if (d > reach_m) continue;
        const std::uint32_t side = Side::of_edge(e, xc, yc) ? kLeftBit : 0U;
        items.push_back({static_cast<std::uint32_t>(j * cells_x_ + i),
                         {static_cast<std::uint32_t>(k) | side, float_below(d - slack_m)}});
      }
    }
  }
  if (items.size() > std::numeric_limits<std::uint32_t>::max()) {
    throw std::invalid_argument("DistanceGrid: " + std::to_string(items.size()) +
                                " cell entries exceed 2^32; use a larger options.cell_size_m");
  }

  // Counting sort by cell into CSR, then order each cell's edges by distance from its centre.
  const std::size_t cells = static_cast<std::size_t>(cells_x_) * cells_y_;
  cell_start_.assign(cells + 1, 0U);
  for (const Item& it : items) ++cell_start_[it.cell + 1];
  for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_entries_.resize(items.size());
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (const Item& it : items) cell_entries_[fill[it.cell]++] = it.entry;
  for (std::size_t c = 0; c < cells; ++c) {
    std::sort(cell_entries_.begin() + cell_start_[c], cell_entries_.begin() + cell_start_[c + 1],
              [](const Entry& l, const Entry& r) {
                return l.min_distance_m < r.min_distance_m ||
                       (l.min_distance_m == r.min_distance_m && l.edge_and_side < r.edge_and_side);
              });
  }
}

void DistanceGrid::build_centre_flags() {
  // Scanline: on row j, edge e crosses the ray from centre (i, j) iff lo.y <= yc < hi.y and the
  // centre is left of e. Along the row that holds for i < split, so toggle at split and take the
  // parity of the toggles to the right of each centre.
  const int nx = cells_x_;
  std::vector<std::uint8_t> toggles(static_cast<std::size_t>(cells_y_) * (nx + 1), 0U);
  auto first_row_at_or_above = [&](double y) {
    int j = clamp_index(std::ceil((y - origin_.y()) * inv_cell_size_ - 0.5), 0, cells_y_);
    while (j > 0 && centre_y(j - 1) >= y) --j;
    while (j < cells_y_ && centre_y(j) < y) ++j;
    return j;
  };
  for (const Edge& e : edges_) {
    if (!(e.hi_y > e.lo_y)) continue;  // horizontal edges never straddle a row
    const double slope = (e.hi_x - e.lo_x) / (e.hi_y - e.lo_y);
    const int j_end = first_row_at_or_above(e.hi_y);
    for (int j = first_row_at_or_above(e.lo_y); j < j_end; ++j) {
      const double yc = centre_y(j);
      const double x_cross = e.lo_x + (yc - e.lo_y) * slope;
      int split = clamp_index(std::ceil((x_cross - origin_.x()) * inv_cell_size_ - 0.5), 0, nx);
      while (split > 0 && !Side::of_edge(e, centre_x(split - 1), yc)) --split;
      while (split < nx && Side::of_edge(e, centre_x(split), yc)) ++split;
      toggles[static_cast<std::size_t>(j) * (nx + 1) + split] ^= 1U;
    }
  }
  centre_inside_.assign(static_cast<std::size_t>(cells_y_) * nx, 0U);
  for (int j = 0; j < cells_y_; ++j) {
    const std::uint8_t* t = &toggles[static_cast<std::size_t>(j) * (nx + 1)];
    std::uint8_t parity = t[nx];
    for (int i = nx - 1; i >= 0; --i) {
      centre_inside_[static_cast<std::size_t>(j) * nx + i] = parity;
      parity ^= t[i];
    }
  }
}

DistanceGrid::Query DistanceGrid::query(const Vec2& p) const {
  const double px = p.x();
  const double py = p.y();
  const double fx = (px - origin_.x()) * inv_cell_size_;
  const double fy = (py - origin_.y()) * inv_cell_size_;
  if (!(fx >= 0.0 && fx < cells_x_d_ && fy >= 0.0 && fy < cells_y_d_)) {
    return {false, options_.max_distance_m};  // also NaN
  }
  const int i = static_cast<int>(fx);
  const int j = static_cast<int>(fy);
  const std::size_t cell = static_cast<std::size_t>(j) * cells_x_ + i;
  bool inside = centre_inside_[cell] != 0U;
  const Entry* it = cell_entries_.data() + cell_start_[cell];
  const Entry* const end = cell_entries_.data() + cell_start_[cell + 1];
  if (it == end) return {inside, options_.max_distance_m};

  const double cx = centre_xs_[static_cast<std::size_t>(i)];
  const double cy = centre_ys_[static_cast<std::size_t>(j)];
  const double dx = px - cx;
  const double dy = py - cy;
  const double r = std::sqrt(dx * dx + dy * dy);
  double best2 = max_distance2_;
  // Entries are sorted by their lower bound: those that come within r of the centre c (gap <= 0)
  // first, the only ones that can cross c→p; then the others, until one cannot beat the best.
  for (; it != end; ++it) {
    const double gap = static_cast<double>(it->min_distance_m) - r;
    const Edge& e = edges_[it->edge_and_side & ~kLeftBit];
    if (gap > 0.0) {
      // The edge is farther from c than p is, so it cannot cross c→p; entries are sorted, so
      // once one cannot beat the best distance, none of the rest can.
      if (gap * gap >= best2) break;
    } else {
      // Crossing test (for p == c both ends get the same side, so it never flips).
      const double oa = dx * (e.lo_y - cy) - dy * (e.lo_x - cx);
      const double ob = dx * (e.hi_y - cy) - dy * (e.hi_x - cx);
      if (Side::of_query_line(oa, dx, dy) != Side::of_query_line(ob, dx, dy)) {
        const bool c_left = (it->edge_and_side & kLeftBit) != 0U;
        if (c_left != Side::of_edge(e, px, py)) inside = !inside;
      }
    }
    const double wx = px - e.lo_x;
    const double wy = py - e.lo_y;
    const double t = std::clamp((wx * e.dx + wy * e.dy) * e.inv_length2, 0.0, 1.0);
    const double qx = wx - t * e.dx;
    const double qy = wy - t * e.dy;
    best2 = std::min(best2, qx * qx + qy * qy);
  }
  return {inside, best2 >= max_distance2_ ? options_.max_distance_m : std::sqrt(best2)};
}

double DistanceGrid::min_signed_inside_distance(const Vec2* points, int count) const {
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < count; ++k) {
    const Query q = query(points[k]);
    best = std::min(best, q.inside ? q.distance_m : -q.distance_m);
  }
  return best;
}

}  // namespace swarmdrive::geometry
