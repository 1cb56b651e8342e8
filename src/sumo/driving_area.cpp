#include "swarmdrive/sumo/driving_area.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "swarmdrive/road/lane_union.hpp"
#include "swarmdrive/road/maneuver.hpp"
#include "swarmdrive/sumo/lane_ids.hpp"

namespace swarmdrive::sumo {
namespace {

constexpr double kFootprintSample_m = 0.25;  ///< footprint outline checked every this (m)

/// An obstacle's footprint in world coordinates at its first predicted pose.
Polygon world_footprint(const world::Obstacle& o) {
  return geometry::to_world(o.predicted.front(), o.shape);
}

/// Appends the lane strip of `centre` (as simple pieces where the strip is not simple).
void add_strip(std::vector<Polygon>& strips, const std::vector<Vec2>& centre, double width_m,
               double extend_start_m, double extend_end_m) {
  if (centre.size() < 2) return;
  Polygon strip = road::lane_strip(centre, width_m, extend_start_m, extend_end_m);
  if (strip.vertices.size() >= 3 && geometry::is_simple(strip)) {
    strips.push_back(std::move(strip));
  } else {
    for (Polygon& piece : road::lane_strip_pieces(centre, width_m, extend_start_m, extend_end_m))
      strips.push_back(std::move(piece));
  }
}

}  // namespace

const std::vector<Polygon>& DrivingAreaBuilder::build(const AreaRequest& r) {
  std::vector<AreaPiece> area = route_area(r.chain, r.route, r.vclass, r.lo, r.hi,
                                           ego_lanes(r.sumo_lane, r.rear_axle, r.shape));
  std::set<std::string> opened;
  if (options_.allow_passing) {
    const auto blocks = blockers(r.chain, r.obstacles, r.s_rear, r.s_front, r.rear_axle.position());
    add_passing(area, r.chain, r.vclass, blocks, r.lo, r.hi, opened);
    keep_overlapped_passing(area, r.rear_axle, r.shape, opened);
  }
  passing_lanes_ = opened;
  cached_ = area == key_ && !rings_.empty() && !patched_;
  if (!cached_) {
    rings_ = area_polygons(area);
    key_ = std::move(area);
  }
  // The ego must start inside: if SUMO put its footprint partly off the lanes, a box around it
  // joins the area (recomputed every cycle until the ego is back inside the lanes' area).
  patched_ = false;
  if (!footprint_inside(rings_, r.rear_axle, r.shape)) {
    std::vector<Polygon> strips = area_strips(key_);
    strips.push_back(ego_patch(r.rear_axle, r.shape));
    rings_ = road::lane_union(strips);
    patched_ = true;
    cached_ = false;
  }
  return rings_;
}

bool DrivingAreaBuilder::footprint_inside(const std::vector<Polygon>& rings, const Pose2& rear_axle,
                                          const geometry::VehicleShape& shape) {
  if (rings.empty()) return true;  // no lanes in reach: the caller's fallback box holds the ego
  const Polygon fp = geometry::footprint_polygon(shape, rear_axle);
  const std::size_t n = fp.vertices.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = fp.vertices[i];
    const Vec2 b = fp.vertices[(i + 1) % n];
    const int parts = std::max(1, static_cast<int>(std::ceil((b - a).norm() / kFootprintSample_m)));
    for (int k = 0; k < parts; ++k) {
      const Vec2 p = a + (b - a) * (static_cast<double>(k) / parts);
      bool in = false;
      for (const Polygon& ring : rings) in = in != geometry::contains(ring, p);
      if (!in) return false;
    }
  }
  return true;
}

Polygon DrivingAreaBuilder::ego_patch(const Pose2& rear_axle,
                                      const geometry::VehicleShape& shape) const {
  const double m = options_.ego_patch_margin_m;
  const double length = shape.length_m + 2.0 * m + options_.ego_patch_ahead_m;
  // Centre of the box from (rear bumper − m) to (front bumper + m + ahead), on the ego's axis.
  const double x = -shape.rear_overhang_m - m + 0.5 * length;
  const Vec2 c = geometry::to_world(rear_axle, Vec2(x, 0.0));
  return geometry::oriented_box({c.x(), c.y(), rear_axle.yaw_rad}, length, shape.width_m + 2.0 * m);
}

void DrivingAreaBuilder::add_area_lane(std::vector<AreaPiece>& out,
                                       std::unordered_set<std::string>& seen, const std::string& id,
                                       double start_s, double lo, double hi, bool join_start,
                                       bool join_end, double min_s, double lead_out_m) {
  if (!seen.insert(id).second) return;
  const double len = net_.polyline(id).length();
  const double a = std::max(min_s, lo - start_s);
  const double b = std::min(len + lead_out_m, hi - start_s);
  // Slivers left by the reach are dropped; short lanes inside the reach are kept whole (a short
  // junction lane must not leave a gap).
  const bool whole = a <= 0.0 && b >= len;
  if (b - a < (whole ? Polyline::kMinSpacing_m : options_.min_area_piece_m)) return;
  out.push_back({id, a, b, join_start && a <= 1e-9, join_end && b >= len - 1e-9});
}

std::vector<AreaPiece> DrivingAreaBuilder::route_area(
    const Chain& c, const std::vector<std::string>& route, const std::string& vclass, double lo,
    double hi, const std::unordered_set<std::string>& ego_lanes) {
  std::vector<AreaPiece> out;
  std::unordered_set<std::string> seen;
  const int n = static_cast<int>(c.pieces.size());
  for (int k = 0; k < n; ++k) {
    const ChainPiece& p = c.pieces[static_cast<std::size_t>(k)];
    // The first piece's lanes run on into the lead-in (before their start) where there is one,
    // the last piece's into the lead-out (past their end).
    const double min_s = k == 0 ? -c.lead_in_m : 0.0;
    const double lead_out = k + 1 == n ? c.lead_out_m : 0.0;
    if (p.s0 > hi || p.s0 + p.length + lead_out < lo) continue;
    add_area_lane(out, seen, p.lane, p.s0, lo, hi, k > 0, k + 1 < n, min_s, lead_out);
    if (p.internal) continue;
    // Every lane of this edge that continues the route, and its junction lanes (also behind
    // the ego, so that an ego straddling two lanes stays inside the area).
    const int ei = p.edge_index;
    const bool last = ei + 1 >= static_cast<int>(route.size());
    const double junction_s = p.s0 + p.length;
    for (const std::string& l : net_.lanes(route[static_cast<std::size_t>(ei)])) {
      if (!allows(net_.lane_info(l), vclass)) continue;
      std::vector<const LinkInfo*> onward;
      if (!last) {
        for (const LinkInfo& link : net_.links(l)) {
          if (net_.edge_of(link.to_lane) == route[static_cast<std::size_t>(ei) + 1])
            onward.push_back(&link);
        }
      }
      if (!last && onward.empty() && l != p.lane && ego_lanes.count(l) == 0) continue;
      add_area_lane(out, seen, l, p.s0, lo, hi, k > 0, !onward.empty(), min_s, lead_out);
      for (const LinkInfo* link : onward) {
        double s = junction_s;
        for (const std::string& via : net_.via_chain(*link)) {
          add_area_lane(out, seen, via, s, lo, hi, true, true);
          s += net_.polyline(via).length();
        }
      }
    }
  }
  return out;
}

std::vector<Blocker> DrivingAreaBuilder::blockers(const Chain& c,
                                                  const std::vector<world::Obstacle>& obstacles,
                                                  double s_rear, double s_front,
                                                  const Vec2& ego_pos) {
  std::vector<Blocker> out;
  const double lo = s_rear - options_.passing_behind_m;
  const double hi = s_front + options_.passing_lookahead_m;
  const double margin = options_.blocker_projection_margin_m;
  for (const world::Obstacle& o : obstacles) {
    if (!o.is_static) continue;
    const Polygon fp = world_footprint(o);
    if (fp.vertices.empty()) continue;
    if ((fp.vertices.front() - ego_pos).norm() >
        options_.passing_lookahead_m + options_.blocker_search_extra_m) {
      continue;
    }
    double s_min = std::numeric_limits<double>::infinity();
    double s_max = -s_min;
    double d_min = s_min;
    double d_max = -s_min;
    for (const Vec2& v : fp.vertices) {
      const auto proj = c.line.project(v, lo - margin, hi + margin);
      s_min = std::min(s_min, proj.s_m);
      s_max = std::max(s_max, proj.s_m);
      d_min = std::min(d_min, proj.d_m);
      d_max = std::max(d_max, proj.d_m);
    }
    if (s_max < lo || s_min > hi) continue;
    const double s_mid = 0.5 * (s_min + s_max);
    int piece = -1;
    for (int k = 0; k < static_cast<int>(c.pieces.size()); ++k) {
      const ChainPiece& p = c.pieces[static_cast<std::size_t>(k)];
      if (s_mid >= p.s0 && s_mid <= p.s0 + p.length) piece = k;
    }
    if (piece < 0 || c.pieces[static_cast<std::size_t>(piece)].internal) continue;
    const double hw = 0.5 * net_.lane_info(c.pieces[static_cast<std::size_t>(piece)].lane).width_m;
    const double overlap = std::min(d_max, hw) - std::max(d_min, -hw);
    if (overlap > options_.blocking_overlap_m) out.push_back({s_min, s_max, piece});
  }
  return out;
}

void DrivingAreaBuilder::add_passing(std::vector<AreaPiece>& area, const Chain& c,
                                     const std::string& vclass, const std::vector<Blocker>& blocks,
                                     double lo, double hi, std::set<std::string>& opened) {
  const double quantum = options_.area_quantum_m;
  const double margin = options_.passing_margin_m;
  std::unordered_set<std::string> seen;
  for (const AreaPiece& a : area) seen.insert(a.lane);
  for (const Blocker& b : blocks) {
    const ChainPiece& p = c.pieces[static_cast<std::size_t>(b.piece)];
    const LaneInfo& x = net_.lane_info(p.lane);
    const auto& edge = net_.lanes(x.edge_id);
    // Quantised so that the area stays cached while the blocker stays where it is.
    const double a_s = std::max(lo, quantum * std::floor((b.s_min - margin) / quantum));
    const double b_s = std::min(hi, quantum * std::ceil((b.s_max + margin) / quantum));
    if (b_s <= a_s) continue;
    std::vector<std::string> same;
    for (int di : {1, -1}) {
      const int idx = x.index + di;
      if (idx < 0 || idx >= static_cast<int>(edge.size())) continue;
      const std::string& l = edge[static_cast<std::size_t>(idx)];
      if (allows(net_.lane_info(l), vclass)) same.push_back(l);
    }
    if (!same.empty()) {
      for (const std::string& l : same) {
        opened.insert(l);
        add_area_lane(area, seen, l, p.s0, a_s, b_s, false, false);
      }
      continue;
    }
    if (!options_.allow_opposite_lane) continue;
    const std::string o = net_.opposite_lane(p.lane);
    if (o.empty()) continue;
    // Map the chain range onto the opposite lane's own arc length (it runs the other way).
    const Polyline& ol = net_.polyline(o);
    const double s_a = ol.project(c.line.point_at(a_s)).s_m;
    const double s_b = ol.project(c.line.point_at(b_s)).s_m;
    opened.insert(o);
    if (seen.insert(o).second) {
      const double a = std::clamp(std::min(s_a, s_b), 0.0, ol.length());
      const double e = std::clamp(std::max(s_a, s_b), 0.0, ol.length());
      if (e - a >= options_.min_area_piece_m) area.push_back({o, a, e, false, false});
    }
  }
}

std::unordered_set<std::string> DrivingAreaBuilder::ego_lanes(const std::string& sumo_lane,
                                                              const Pose2& rear_axle,
                                                              const geometry::VehicleShape& shape) {
  std::unordered_set<std::string> out;
  if (sumo_lane.empty()) return out;
  out.insert(sumo_lane);
  const LaneInfo& own = net_.lane_info(sumo_lane);
  // The lanes of its edge; on a junction-internal lane, those of the edges it leads to (SUMO's
  // sublane model has the ego off its lane's centre while it changes lanes across a junction:
  // its side may reach into a neighbour lane that does not continue the route, e.g. a lane drop).
  std::vector<std::string> candidates;
  if (!own.internal) {
    candidates = net_.lanes(own.edge_id);
  } else {
    for (const LinkInfo& link : net_.links(sumo_lane)) {
      const LaneInfo& to = net_.lane_info(link.to_lane);
      if (to.internal) continue;
      for (const std::string& l : net_.lanes(to.edge_id)) {
        if (std::find(candidates.begin(), candidates.end(), l) == candidates.end())
          candidates.push_back(l);
      }
    }
  }
  const double radius =
      std::hypot(shape.length_m / 6.0, 0.5 * shape.width_m) + options_.ego_lane_margin_m;
  for (const std::string& l : candidates) {
    const Polyline& pl = net_.polyline(l);
    const double reach = 0.5 * net_.lane_info(l).width_m + radius;
    for (int k = 0; k <= 4; ++k) {
      const double x = -shape.rear_overhang_m + shape.length_m * k / 4.0;
      const auto proj = pl.project(geometry::to_world(rear_axle, Vec2(x, 0.0)));
      // ... up to a cover circle's radius before the lane's start (the ego drives into it).
      if (std::abs(proj.d_m) < reach && proj.s_m >= -radius && proj.s_m <= pl.length()) {
        out.insert(l);
        break;
      }
    }
  }
  return out;
}

void DrivingAreaBuilder::keep_overlapped_passing(std::vector<AreaPiece>& area,
                                                 const Pose2& rear_axle,
                                                 const geometry::VehicleShape& shape,
                                                 std::set<std::string>& opened) {
  const double quantum = options_.area_quantum_m;
  const double ahead = options_.keep_passing_quanta_ahead;
  const double behind = options_.keep_passing_quanta_behind;
  std::unordered_set<std::string> seen;
  for (const AreaPiece& a : area) seen.insert(a.lane);
  const double radius =
      std::hypot(shape.length_m / 6.0, 0.5 * shape.width_m) + options_.keep_passing_margin_m;
  for (const std::string& l : passing_lanes_) {
    if (opened.count(l) != 0) continue;
    const Polyline& pl = net_.polyline(l);
    const double reach = 0.5 * net_.lane_info(l).width_m + radius;
    std::optional<Polyline::Projection> hit;
    for (int k = 0; k <= 4; ++k) {
      const double x = -shape.rear_overhang_m + shape.length_m * k / 4.0;
      const auto proj = pl.project(geometry::to_world(rear_axle, Vec2(x, 0.0)));
      if (std::abs(proj.d_m) < reach && proj.s_m >= 0.0 && proj.s_m <= pl.length()) hit = proj;
    }
    if (!hit) continue;
    opened.insert(l);
    if (!seen.insert(l).second) continue;
    // The lane's direction relative to the ego decides which way "ahead" is along it.
    const bool along = std::cos(pl.segment_yaw(hit->segment) - rear_axle.yaw_rad) >= 0.0;
    const double s_q = quantum * std::round(hit->s_m / quantum);
    const double a = std::clamp(s_q - (along ? behind : ahead) * quantum, 0.0, pl.length());
    const double b = std::clamp(s_q + (along ? ahead : behind) * quantum, 0.0, pl.length());
    if (b - a >= options_.min_area_piece_m) area.push_back({l, a, b, false, false});
  }
}

std::vector<Polygon> DrivingAreaBuilder::area_polygons(const std::vector<AreaPiece>& pieces) {
  return road::lane_union(area_strips(pieces));
}

std::vector<Polygon> DrivingAreaBuilder::area_strips(const std::vector<AreaPiece>& pieces) {
  std::vector<Polygon> strips;
  if (options_.junction_area) {
    // The junctions of the internal lanes in the area, each once, in the pieces' order.
    std::vector<std::string> junctions;
    for (const AreaPiece& a : pieces) {
      const std::string j = junction_of_internal_lane(a.lane);
      if (j.empty() || std::find(junctions.begin(), junctions.end(), j) != junctions.end())
        continue;
      junctions.push_back(j);
      const Polygon& shape = net_.junction_shape(j);
      if (!shape.vertices.empty()) strips.push_back(shape);
    }
  }
  for (const AreaPiece& a : pieces) {
    const Polyline& line = net_.polyline(a.lane);
    std::vector<Vec2> centre = line.clip(a.s0, a.s1);
    // A piece starting before its lane's start (the lead-in) runs on straight along the lane's
    // first segment: its first point moved back keeps the direction exactly.
    if (a.s0 < 0.0 && line.valid()) {
      if (centre.size() >= 2) {
        centre.front() = line.point_at(a.s0);
      } else if (a.s1 - a.s0 >= Polyline::kMinSpacing_m) {
        centre = {line.point_at(a.s0), line.point_at(a.s1)};  // wholly in the lead-in
      }
    }
    // ... and one ending past its lane's end (the lead-out) along the lane's last segment.
    if (a.s1 > line.length() && line.valid()) {
      if (centre.size() >= 2) {
        centre.back() = line.point_at(a.s1);
      } else if (a.s1 - a.s0 >= Polyline::kMinSpacing_m) {
        centre = {line.point_at(a.s0), line.point_at(a.s1)};  // wholly in the lead-out
      }
    }
    const LaneInfo& info = net_.lane_info(a.lane);
    const double w = info.width_m + 2.0 * (options_.strip_inflation_m +
                                           (info.internal ? options_.junction_inflation_m : 0.0));
    const double es = a.join_start ? options_.strip_join_m : 0.0;
    const double ee = a.join_end ? options_.strip_join_m : 0.0;
    add_strip(strips, centre, w, es, ee);
    // A tight turn driven along its fillet (NetworkCache::polyline) keeps the strip of SUMO's
    // own shape too, over the same share of its length: the area is never less than the lane's.
    const Polyline& own = net_.sumo_polyline(a.lane);
    if (info.internal && own.valid() && own.points() != line.points() && line.length() > 0.0) {
      const double k = own.length() / line.length();
      add_strip(strips, own.clip(std::max(a.s0, 0.0) * k, std::min(a.s1, line.length()) * k), w, es,
                ee);
    }
  }
  return strips;
}

}  // namespace swarmdrive::sumo
