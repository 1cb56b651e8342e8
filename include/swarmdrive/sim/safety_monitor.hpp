#pragma once
/// sim::SafetyMonitor: independent of the planner, every step compares the ego's exact footprint
/// with every other road user's (exact polygon intersection) and with the driving area; SUMO
/// itself misses side overlaps and contacts with off-lane vehicles.
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "swarmdrive/sim/outcome.hpp"
#include "swarmdrive/world/snapshot.hpp"

namespace swarmdrive::sim {

/// min_clearance_m() / step_min_clearance_m() while no other road user has been seen (m).
inline constexpr double kNoClearance_m = 1e9;

/// One contact episode (collision) or one exit from the driving area: recorded at its first step,
/// then kept up to date while it lasts (end_time_s, max_overlap_m2).
struct SafetyEvent {
  double time_s = 0.0;
  Outcome kind = Outcome::kCollision;  ///< kCollision or kLeftDrivingArea (the run's outcome)
  std::string other_id;                ///< the other road user ("" for the area)
  double overlap_m2 = 0.0;      ///< overlap area (collision) or area outside the driving area
  double end_time_s = 0.0;      ///< last step of the episode seen so far (s)
  double max_overlap_m2 = 0.0;  ///< largest overlap_m2 over the episode so far (m²)
};

class SafetyMonitor {
 public:
  /// Checks one step: `ego` footprint polygon and the others' footprints (id, polygon) at the
  /// same time, and the driving area rings (even-odd union; none: no area check). Returns the
  /// events that start in this step (also kept): a contact with the same id, or an exit from the
  /// area, that continues from the previous step is the same episode and not reported again.
  /// Touching counts as contact (overlap 0). Throws std::invalid_argument if the ego has < 3
  /// vertices.
  std::vector<SafetyEvent> check(double time_s, const world::Polygon& ego,
                                 const std::vector<std::pair<std::string, world::Polygon>>& others,
                                 const std::vector<world::Polygon>& area_rings);
  /// Smallest distance (m) between the ego footprint and any other footprint seen so far.
  double min_clearance_m() const { return min_clearance_m_; }
  /// The same over the last check() only (kNoClearance_m if it had no others).
  double step_min_clearance_m() const { return step_min_clearance_m_; }
  /// Area of the ego outside the driving area in the last check() (m²; 0 without rings).
  double step_outside_m2() const { return step_outside_m2_; }
  const std::vector<SafetyEvent>& events() const { return events_; }
  int collisions() const;  ///< number of collision episodes

 private:
  std::vector<SafetyEvent> events_;
  double min_clearance_m_ = kNoClearance_m;
  double step_min_clearance_m_ = kNoClearance_m;
  double step_outside_m2_ = 0.0;
  std::map<std::string, std::size_t> open_contacts_;  ///< other id → its episode in events_
  std::optional<std::size_t> open_exit_;              ///< the ongoing area exit in events_
};

// --- Exact polygon helpers of the monitor (m, m²) ---

/// True if the polygon (>= 3 vertices) is convex (collinear vertices allowed).
bool is_convex(const world::Polygon& poly);

/// Area of a ∩ b (m²). Exact (up to rounding) when at least one of them is convex: the other, any
/// simple polygon, is clipped against it with Sutherland–Hodgman, which keeps the winding number
/// inside the clip polygon; the degenerate edges it may add along the clip lines enclose no area.
/// If neither is convex, b is replaced by its convex hull: an upper bound.
double overlap_area(const world::Polygon& a, const world::Polygon& b);

/// Area of `ego` outside the even-odd union of `rings` (m²). Exact for a convex ego (else its
/// convex hull is used) and rings that do not cross each other (outer boundaries and holes, in
/// any nesting): the inside area is Σ_r (−1)^depth(r) · area(r ∩ ego), depth(r) = number of other
/// rings containing r.
double area_outside(const world::Polygon& ego, const std::vector<world::Polygon>& rings);

/// True if p lies inside the even-odd union of the rings.
bool inside_rings(const std::vector<world::Polygon>& rings, const world::Vec2& p);

}  // namespace swarmdrive::sim
