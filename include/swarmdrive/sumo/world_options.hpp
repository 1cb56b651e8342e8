#pragma once
/// sumo::WorldOptions: every tuning value of the world builder (SUMO state → world::Snapshot), with
/// its default, unit and meaning; validated once when a WorldBuilder is made. Units: m, s, m/s,
/// rad.
#include <optional>
#include <string>
#include <vector>

#include "swarmdrive/road/lane_choice.hpp"

namespace swarmdrive::sumo {

struct WorldOptions {
  // --- scenario-facing settings
  double neighbour_radius_m = 120.0;  ///< context subscription radius around the ego (m)
  double area_behind_m = 15.0;        ///< driving area reaches this far behind the ego's rear (m)
  double area_ahead_min_m = 60.0;     ///< ... and at least this far ahead of it (m; more at speed)
  int prediction_steps = 25;          ///< predicted poses per obstacle (the planner's poses)
  double prediction_dt_s = 0.3;       ///< their spacing (s; the planner's Δt)
  /// The scenario's desired speed (m/s), capped by the lane's limit. Unset: SUMO's rule, per lane
  /// min(vType maxSpeed, lane limit × the vehicle's speedFactor) (sumo::desired_speed), with the
  /// lane limits ahead scaled the same way.
  std::optional<double> desired_speed_mps;
  bool allow_passing = true;        ///< a blocked ego lane may open the adjacent lane
  bool allow_opposite_lane = true;  ///< ... including the opposite-direction lane
  double stop_gap_s = 4.0;          ///< stop sign / yield: go when no foe is nearer in time (s)
  /// A stop line lies this far before its lane's end (m): SUMO maps a front bumper standing on
  /// the lane's very end onto the junction lane, i.e. across the line (a red-light crossing in
  /// SUMO's FCD; found by scripts/check_fcd.py on the corpus grid_1l_tls_s21).
  double stop_line_margin_m = 0.5;
  std::vector<std::string> static_shape_types;  ///< SUMO polygon types that are obstacles

  // --- reach of the driving area and the reference line
  double area_ahead_time_s = 7.5;  ///< area ahead = max(area_ahead_min_m, speed·this + extra) (s)
  double area_ahead_extra_m = 20.0;  ///< ... the extra of that (m)
  /// The area's reach is rounded outwards to multiples of this, relative to the current lane's
  /// start, so that its union can be reused while the ego moves within one quantum (m).
  double area_quantum_m = 10.0;
  double chain_margin_m = 10.0;  ///< the lane chain reaches this far beyond area + quantum (m)
  int max_chain_pieces = 60;     ///< at most this many lanes in the chain (-)
  /// The ego is located on the chain within its current lane ± this (m).
  double localise_window_m = 40.0;
  double reference_spacing_m = 2.0;   ///< max point spacing of the reference line (m)
  double fallback_box_width_m = 3.5;  ///< width of the box area when no lane is in reach (m)
  double min_area_piece_m = 0.5;      ///< shorter lane parts at the reach are dropped (m)
  /// Where no lane leads back along the route (the route starts here: a fringe edge, the ego
  /// departing at its start) the chain, its lanes' strips and so the reference line and area run
  /// on straight backwards along the first lane's start direction, as far as area_behind_m (plus
  /// the quantum and chain margin) needs, but at most this far (m; 0: no lead-in).
  double lead_in_max_m = 40.0;
  /// Symmetric at the route's end (its last edge reached: the destination, SUMO's arrivalPos,
  /// lies on it): the chain, the strips of the last edge's lanes and so the reference line and
  /// area run on straight along the last lane's end direction as far as the reach ahead needs,
  /// but at most this far (m; 0: none — the area then ends at the route's end and the planner
  /// brakes to a stop before it, while SUMO's vehicles drive through their arrivalPos).
  double lead_out_max_m = 200.0;
  /// If the ego's footprint is not inside the lanes' area (SUMO inserted or moved it partly off
  /// its lane), a box around the footprint, widened by this per side, joins the area (m) ...
  double ego_patch_margin_m = 0.5;
  double ego_patch_ahead_m = 5.0;  ///< ... reaching this far ahead of its front bumper (m)
  /// SUMO's lane for the ego is accepted if its edge is one of this many route edges from the
  /// current one on (-).
  int localise_edges_ahead = 3;

  // --- lane strips
  double strip_inflation_m = 0.03;  ///< strips widened per side: adjacent lanes overlap (m)
  double strip_join_m = 0.25;       ///< strips lengthened where a lane joins the next (m)
  /// Junction-internal lanes widened by this per side on top: a turning car's front swings out of
  /// its lane (radius 8 m: ~0.45 m at the front circle), and the junction offers the room (m).
  double junction_inflation_m = 0.25;
  /// The shape of every junction the route's lanes in the area cross (SUMO's junction polygon,
  /// Junction::getShape) joins the area: the paved junction, not only the internal lanes' strips.
  /// A sharp turn (a 110° right turn on a 9 m internal lane) is not drivable inside its lane strip
  /// with the ego's steering limit; SUMO's cars swing out into the junction there, so may the ego.
  bool junction_area = true;
  /// A junction-internal lane turning tighter than this (its tightest_radius) is driven along
  /// its widest fillet instead (turn_fillet.hpp; reference line, localisation, area strip): the
  /// ego's smallest turning circle is 3.95 m at the rear axle (max steer 0.6 rad, wheelbase
  /// 2.7 m), its front bumper's wider, and steering in takes time (m; 0: SUMO's shapes).
  double turn_min_radius_m = 5.0;

  // --- passing lanes around static blockers
  double passing_lookahead_m = 60.0;  ///< static blockers this far ahead open a lane (m)
  double passing_behind_m = 30.0;     ///< ... until their end is this far behind the ego (m)
  double passing_margin_m = 40.0;     ///< passing lane opened this far around a blocker (m)
  /// Blockers are looked for within passing_lookahead_m + this of the ego (m).
  double blocker_search_extra_m = 60.0;
  /// A blocker's corners are projected onto the chain within its reach ± this (m).
  double blocker_projection_margin_m = 10.0;
  double blocking_overlap_m = 0.8;  ///< lateral overlap with the ego lane that blocks (m)
  /// A passing lane stays open while the ego's axis, widened by its 3-circle cover radius plus
  /// this, still touches it (m).
  double keep_passing_margin_m = 0.3;
  int keep_passing_quanta_ahead = 4;   ///< ... kept this many area quanta ahead of the ego (-)
  int keep_passing_quanta_behind = 2;  ///< ... and this many behind it (-)

  // --- opposite lanes found by name (no <neigh> in the net file)
  double opposite_distance_tol_m = 1.0;  ///< centre distance within ±this of the half widths (m)
  double opposite_antiparallel_cos = -0.8;  ///< and directions differing by more than acos(this)

  // --- obstacle prediction
  double static_speed_mps = 0.1;  ///< stopped vehicles slower than this are static (m/s)
  double on_lane_m = 3.0;         ///< farther from its lane: predicted straight on (m)
  /// A vehicle's route path is matched to its lane position within −(length + this) … +this (m).
  double route_match_window_m = 10.0;
  double straight_extra_m = 10.0;     ///< straight-on prediction paths reach this beyond it (m)
  double follow_gap_m = 2.0;          ///< followers predicted to stop this far behind the ego (m)
  double follow_lateral_m = 0.3;      ///< ... when laterally overlapping the ego + this (m)
  double follow_aligned_cos = 0.866;  ///< ... and heading within acos(this) of the ego (-; 30°)
  /// A vehicle heading more than acos(this) away from its lane's direction drives it the wrong way
  /// (SUMO's overtaking through the opposite lane) (-; 120°).
  double against_lane_cos = -0.5;
  double sees_ahead_m = 60.0;  ///< a vehicle's lanes this far ahead can hold the ego (m)
  /// Vehicles that have to stop within the horizon — before a red (or red-yellow) light, before
  /// a yellow one they can stop for, or behind a vehicle ahead of them that comes to rest — are
  /// predicted to brake to a stop there (sumo::stop_decel), not at constant speed through it.
  /// false: constant speed (the behaviour up to issue 12's collision on random network seed 4,
  /// where a car braking into a red light's queue was predicted to drive on and the ego,
  /// following it, ran into it).
  bool predict_stops = true;
  /// SUMO's vehicles stand with their front this far before the end of a lane whose signal is
  /// red (m; seen: 1.0-1.6 m in SUMO 1.15).
  double signal_stop_offset_m = 1.0;
  /// A vehicle stops for a yellow light if it can with at most this deceleration, else it
  /// passes (m/s²; SUMO's default passenger decel).
  double signal_stop_decel_mps2 = 4.5;
  /// A vehicle stops for a red (or red-yellow) light if it can with at most this deceleration,
  /// else it passes (m/s²; SUMO's default passenger emergencyDecel: at a red SUMO's vehicles
  /// brake beyond their decel, up to it, to stop; corpus grid_2l_tls_turn_s22 d120, D3).
  double signal_red_stop_decel_mps2 = 9.0;
  /// Vehicles queueing behind a vehicle that comes to rest stand this far behind it (m; SUMO's
  /// default minGap).
  double queue_gap_m = 2.5;

  // --- driving mode
  double foe_speed_max_mps = 20.0;  ///< foes are queried within stop_gap_s · this of a link (m/s)
  /// Lower speed limits ahead are anticipated at this fraction of the ego's max deceleration (-).
  double comfort_decel_fraction = 0.5;

  // --- arrival (the end of the ego's route is its destination)
  /// SUMO's arrivalSpeed of the ego's trip (m/s, >= 0), when given: the desired speed and the
  /// speed limit ramp down to it (at arrival_decel_fraction) so that the ego reaches the arrival
  /// window — arrival_window_m before its arrivalPos on the route's last edge — at this speed.
  /// Unset: no ramp (the ego drives through its destination as SUMO's vehicles do).
  std::optional<double> arrival_speed_mps;
  /// SUMO's arrivalPos (m from the last edge's start; < 0: from its end; unset: its end).
  std::optional<double> arrival_pos_m;
  /// The arrival test's tolerance (m): the ego has arrived this far before arrivalPos.
  double arrival_window_m = 3.0;
  /// An arrivalSpeed below this is approached at this speed (m/s, > 0), so that the ego still
  /// enters the arrival window instead of stopping at its edge.
  double arrival_creep_mps = 1.0;
  /// The ramp to the arrival speed decelerates at this fraction of the ego's max deceleration,
  /// gentler than comfort_decel_fraction: the plans lag a falling limit (measured at 0.5 with no
  /// lead: 1 m/s too fast at the window; at 0.25 with arrival_lead_m 2 m: within 0.1 m/s) (-).
  double arrival_decel_fraction = 0.25;
  /// The ramp reaches the arrival speed this far before the arrival window and holds it (m).
  double arrival_lead_m = 2.0;

  // --- lane choice
  /// The target lane among the lanes of the ego's edge: route-required lane changes from SUMO's
  /// best lanes, keep right, overtaking (lane_choice.hpp); enabled = false keeps the ego's lane.
  road::LaneChoiceOptions lane_choice;
  /// The area holds every lane of the ego's edge that its 3-circle cover, widened by this,
  /// reaches into (the lane it leaves while it changes lanes) (m).
  double ego_lane_margin_m = 0.3;

  /// "" if every field is in range, else the first offending field, its value and what is
  /// expected (e.g. "world.area_quantum_m = 0: expected > 0").
  std::string validate() const;
  /// validate() == "" (the error, if any, written to *error when given).
  bool is_valid(std::string* error = nullptr) const;
};

/// Throws std::invalid_argument with validate()'s message unless `options` are valid.
void require_valid(const WorldOptions& options);

}  // namespace swarmdrive::sumo
