#include "swarmdrive/sumo/world_options.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace swarmdrive::sumo {
namespace {

/// Collects the first violated range check as "world.<field> = <value>: expected <what>".
class Checker {
 public:
  void positive(const char* name, double v) { check(name, v, std::isfinite(v) && v > 0.0, "> 0"); }
  void non_negative(const char* name, double v) {
    check(name, v, std::isfinite(v) && v >= 0.0, ">= 0");
  }
  void at_least(const char* name, int v, int min) {
    check(name, v, v >= min, ">= " + std::to_string(min));
  }
  void cosine(const char* name, double v) {
    check(name, v, std::isfinite(v) && v >= -1.0 && v <= 1.0, "in [-1, 1]");
  }
  void fraction(const char* name, double v) {
    check(name, v, std::isfinite(v) && v > 0.0 && v <= 1.0, "in (0, 1]");
  }
  const std::string& error() const { return error_; }

 private:
  template <typename T>
  void check(const char* name, T v, bool ok, const std::string& expected) {
    if (ok || !error_.empty()) return;
    std::ostringstream os;
    os << "world." << name << " = " << v << ": expected " << expected;
    error_ = os.str();
  }
  std::string error_;
};

}  // namespace

std::string WorldOptions::validate() const {
  Checker c;
  c.positive("neighbour_radius_m", neighbour_radius_m);
  c.non_negative("area_behind_m", area_behind_m);
  c.positive("area_ahead_min_m", area_ahead_min_m);
  c.at_least("prediction_steps", prediction_steps, 1);
  c.positive("prediction_dt_s", prediction_dt_s);
  if (desired_speed_mps) c.positive("desired_speed_mps", *desired_speed_mps);
  if (arrival_speed_mps) c.non_negative("arrival_speed_mps", *arrival_speed_mps);
  c.non_negative("arrival_window_m", arrival_window_m);
  c.positive("arrival_creep_mps", arrival_creep_mps);
  c.non_negative("arrival_lead_m", arrival_lead_m);
  c.positive("arrival_decel_fraction", arrival_decel_fraction);
  c.positive("stop_gap_s", stop_gap_s);
  c.non_negative("stop_line_margin_m", stop_line_margin_m);
  c.non_negative("area_ahead_time_s", area_ahead_time_s);
  c.non_negative("area_ahead_extra_m", area_ahead_extra_m);
  c.positive("area_quantum_m", area_quantum_m);
  c.non_negative("chain_margin_m", chain_margin_m);
  c.at_least("max_chain_pieces", max_chain_pieces, 1);
  c.positive("localise_window_m", localise_window_m);
  c.positive("reference_spacing_m", reference_spacing_m);
  c.positive("fallback_box_width_m", fallback_box_width_m);
  c.non_negative("min_area_piece_m", min_area_piece_m);
  c.non_negative("lead_in_max_m", lead_in_max_m);
  c.non_negative("lead_out_max_m", lead_out_max_m);
  c.non_negative("ego_patch_margin_m", ego_patch_margin_m);
  c.non_negative("ego_patch_ahead_m", ego_patch_ahead_m);
  c.at_least("localise_edges_ahead", localise_edges_ahead, 1);
  c.non_negative("strip_inflation_m", strip_inflation_m);
  c.non_negative("strip_join_m", strip_join_m);
  c.non_negative("junction_inflation_m", junction_inflation_m);
  c.non_negative("turn_min_radius_m", turn_min_radius_m);
  c.non_negative("opposite_distance_tol_m", opposite_distance_tol_m);
  c.cosine("opposite_antiparallel_cos", opposite_antiparallel_cos);
  c.non_negative("passing_lookahead_m", passing_lookahead_m);
  c.non_negative("passing_behind_m", passing_behind_m);
  c.non_negative("passing_margin_m", passing_margin_m);
  c.non_negative("blocker_search_extra_m", blocker_search_extra_m);
  c.non_negative("blocker_projection_margin_m", blocker_projection_margin_m);
  c.non_negative("blocking_overlap_m", blocking_overlap_m);
  c.non_negative("keep_passing_margin_m", keep_passing_margin_m);
  c.at_least("keep_passing_quanta_ahead", keep_passing_quanta_ahead, 0);
  c.at_least("keep_passing_quanta_behind", keep_passing_quanta_behind, 0);
  c.non_negative("static_speed_mps", static_speed_mps);
  c.positive("on_lane_m", on_lane_m);
  c.non_negative("route_match_window_m", route_match_window_m);
  c.non_negative("straight_extra_m", straight_extra_m);
  c.non_negative("follow_gap_m", follow_gap_m);
  c.non_negative("follow_lateral_m", follow_lateral_m);
  c.cosine("follow_aligned_cos", follow_aligned_cos);
  c.cosine("against_lane_cos", against_lane_cos);
  c.non_negative("sees_ahead_m", sees_ahead_m);
  c.non_negative("signal_stop_offset_m", signal_stop_offset_m);
  c.positive("signal_stop_decel_mps2", signal_stop_decel_mps2);
  c.positive("signal_red_stop_decel_mps2", signal_red_stop_decel_mps2);
  c.non_negative("queue_gap_m", queue_gap_m);
  c.positive("foe_speed_max_mps", foe_speed_max_mps);
  c.fraction("comfort_decel_fraction", comfort_decel_fraction);
  c.non_negative("ego_lane_margin_m", ego_lane_margin_m);
  if (c.error().empty()) {
    const std::string e = lane_choice.validate();
    if (!e.empty()) return "world." + e;
  }
  return c.error();
}

bool WorldOptions::is_valid(std::string* error) const {
  std::string e = validate();
  if (error != nullptr) *error = e;
  return e.empty();
}

void require_valid(const WorldOptions& options) {
  const std::string e = options.validate();
  if (!e.empty()) throw std::invalid_argument("sumo::WorldOptions: " + e);
}

}  // namespace swarmdrive::sumo
