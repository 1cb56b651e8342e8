// planner::Options <-> "planner.<name>" and sumo::WorldOptions <-> "world.<name>" program options
// (include/swarmdrive/sim/options_binding.hpp). Part of swarmdrive_sim: the scenario loader and the
// executable share this one binding.
#include "swarmdrive/sim/options_binding.hpp"

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string_view>
#include <system_error>
#include <type_traits>

#include "swarmdrive/common/text.hpp"

namespace swarmdrive::sim {
namespace po = boost::program_options;

namespace {

/// What each cost term measures (for the weight descriptions); order of planner::CostTerm.
constexpr std::array<const char*, planner::kNumCostTerms> kCostTermMeaning = {
    "deviation from the desired speed",
    "acceleration relative to its comfort scale",
    "jerk relative to its comfort scale",
    "closeness to the driving-area boundary",
    "heading against the lane direction",
    "yaw rate relative to its comfort scale",
    "speed above the stopping profile before a stop line",
    "closeness to obstacles (safe distance grows with speed)",
    "lateral offset from the reference line + bias",
};

/// Calls f(name, field, description) for every field of planner::Options, name without the
/// "planner." prefix. The one place that lists the keys: registration, table and docs follow it.
template <class F>
void for_each_field(planner::Options& o, F&& f) {
  f("poses", o.poses, "poses per trajectory, the start included (controls = poses - 1)");
  f("dt", o.dt_s, "time between poses (s)");
  f("frozen_horizon", o.frozen_horizon_s,
    "leading part kept from the previous plan, rounded up to whole steps (s)");
  f("particles", o.particles, "particles in the swarm");
  f("iterations", o.pso.max_iterations, "PSO iteration limit");
  f("w_v", o.pso.w_v, "PSO inertia weight w_v (-)");
  f("w_p", o.pso.w_p, "PSO cognitive weight w_p: pull towards the particle's own best (-)");
  f("w_g", o.pso.w_g, "PSO social weight w_g: pull towards the swarm's best (-)");
  f("max_velocity_fraction", o.pso.max_velocity_fraction,
    "PSO |velocity| limit per dimension, as a fraction of the bound range (-)");
  f("per_particle_draws", o.pso.per_particle_draws,
    "draw the PSO factors u1, u2 once per particle instead of per dimension (true/false)");
  f("initial_velocity_fraction", o.pso.initial_velocity_fraction,
    "initial PSO velocities within +-this fraction of the bound range (-)");
  f("warm_initial_velocity_fraction", o.warm_initial_velocity_fraction,
    "initial PSO velocity noise of a warm-started swarm, +-this fraction of the bound range "
    "(-; initial_velocity_fraction is the cold start's)");
  f("scale_velocity", o.pso.scale_velocity,
    "with per_particle_draws: scale a particle's whole velocity to its limit (no per-dimension "
    "clamp, no absorbing wall) (true/false)");
  f("target_fitness", o.pso.target_fitness, "stop once the best fitness <= this (-; -inf: off)");
  f("time_budget_ms", o.pso.time_budget_ms,
    "wall-clock budget of the PSO (ms; 0: none; > 0 makes results machine dependent)");
  f("stagnation_iterations", o.pso.stagnation_iterations,
    "stop when the best fitness improved less than stagnation_tolerance over this many "
    "iterations (0: off)");
  f("stagnation_tolerance", o.pso.stagnation_tolerance,
    "relative improvement that still counts as progress (-)");
  f("stagnation_after_recovery", o.pso.stagnation_after_recovery,
    "the stagnation rule holds only once as many particles are valid as after initialisation "
    "(true/false)");
  f("min_diversity", o.pso.min_diversity,
    "stop when the swarm's mean distance to its centroid / bound-range norm < this (-; 0: off)");
  f("seed", o.pso.seed, "seed of the per-particle random streams");
  f("threads", o.threads, "evaluation threads (results do not depend on it)");
  f("drop_fraction", o.drop_fraction,
    "share of still-valid previous particles dropped at random on a warm start (-)");
  f("min_valid_initial", o.min_valid_initial,
    "resample until at least this many initial particles are valid");
  f("max_sampling_rounds", o.max_sampling_rounds,
    "resampling rounds before giving up (then the fallback trajectory)");
  f("remember_personal_bests", o.remember_personal_bests,
    "the next cycle starts from each particle's valid personal best, not its final position "
    "(true/false)");
  f("ego_circles", o.ego_circles, "circles covering the ego footprint (1..8)");
  f("ignore_followers", o.ignore_followers,
    "road users behind the ego in its own path do not constrain it (true/false)");
  f("safety_margin", o.safety_margin_m, "hard constraint: circle-to-obstacle distance >= this (m)");
  f("area_margin", o.area_margin_m,
    "hard constraint: circles stay this far inside the driving area (m)");
  f("speed_tolerance", o.speed_tolerance,
    "fraction by which the speed limit may be exceeded, for numerics (-)");
  f("max_steer_accel", o.max_steer_accel_radps2,
    "hard constraint: steering acceleration |δ̈| <= this, 0 = no limit (rad/s²)");
  for (std::size_t k = 0; k < planner::kNumCostTerms; ++k) {
    f(std::string("weight.") + planner::kCostTermNames[k], o.weights[k],
      std::string("weight of the ") + planner::kCostTermNames[k] +
          " cost term: " + kCostTermMeaning[k] + " (-)");
  }
  f("shape.speed_scale", o.shape.speed_scale_mps, "velocity term: ((v - v_des) / this)^2 (m/s)");
  f("shape.area_comfort", o.shape.area_comfort_m,
    "driving-area term grows inside this distance to the edge (m)");
  f("shape.clearance_base", o.shape.clearance_base_m,
    "obstacle term: safe distance = clearance_base + clearance_time_gap * v (m)");
  f("shape.clearance_time_gap", o.shape.clearance_time_gap_s,
    "obstacle term: growth of the safe distance with speed (s)");
  f("shape.following_base", o.shape.following_base_m,
    "obstacle term: gap kept to a road user ahead in the ego's path at standstill (m)");
  f("shape.following_time_gap", o.shape.following_time_gap_s,
    "obstacle term: time headway to a road user ahead, added to the standstill gap (s)");
  f("shape.lateral_scale", o.shape.lateral_scale_m, "lateral-bias term: ((d - bias) / this)^2 (m)");
  f("shape.halting_decel", o.shape.halting_decel_mps2,
    "comfortable deceleration of the halting profile (m/s^2)");
  f("shape.halting_speed_scale", o.shape.halting_speed_scale_mps,
    "halting term: (max(0, v - v_stop(s)) / this)^2 (m/s)");
  f("shape.accel_scale", o.shape.accel_scale_mps2,
    "acceleration term: (a / this)^2 for a >= 0; a comfort scale, not the hard limit (m/s^2)");
  f("shape.decel_scale", o.shape.decel_scale_mps2,
    "acceleration term: (a / this)^2 for a < 0; a comfort scale, not the hard limit (m/s^2)");
  f("shape.jerk_scale", o.shape.jerk_scale_mps3,
    "jolt term: (j / this)^2; a comfort scale, not the hard limit (m/s^3)");
  f("shape.yaw_rate_scale", o.shape.yaw_rate_scale_radps,
    "yaw-rate term: (omega / this)^2; a comfort scale, not the hard limit (rad/s)");
  f("fallback_decel", o.fallback_decel_mps2,
    "braking of the fallback trajectory (m/s^2, <= the ego's max deceleration)");
}

/// Calls f(name, field, description) for every user-settable field of sumo::WorldOptions, name
/// without the "world." prefix (= the field's name). Not listed: what the co-simulation sets
/// itself (prediction_steps/prediction_dt_s from the planner, desired_speed_mps from
/// ego.desired_speed, arrival_* from the ego's trip and sim.arrival_tolerance).
template <class F>
void for_each_world_field(sumo::WorldOptions& o, F&& f) {
  f("neighbour_radius_m", o.neighbour_radius_m,
    "SUMO vehicles within this of the ego are seen (m)");
  f("area_behind_m", o.area_behind_m, "driving area reaches this far behind the ego's rear (m)");
  f("area_ahead_min_m", o.area_ahead_min_m, "... and at least this far ahead of it (m)");
  f("area_ahead_time_s", o.area_ahead_time_s,
    "area ahead = max(area_ahead_min_m, speed * this + area_ahead_extra_m) (s)");
  f("area_ahead_extra_m", o.area_ahead_extra_m, "... the extra of that (m)");
  f("area_quantum_m", o.area_quantum_m, "the area's reach is rounded outwards to this (m)");
  f("chain_margin_m", o.chain_margin_m, "lane chain reaches this beyond area + quantum (m)");
  f("max_chain_pieces", o.max_chain_pieces, "at most this many lanes in the chain (-)");
  f("localise_window_m", o.localise_window_m, "ego located within its lane +- this (m)");
  f("localise_edges_ahead", o.localise_edges_ahead,
    "SUMO's lane for the ego accepted up to this many route edges ahead (-)");
  f("reference_spacing_m", o.reference_spacing_m, "max point spacing of the reference line (m)");
  f("fallback_box_width_m", o.fallback_box_width_m, "box area width when no lane is in reach (m)");
  f("min_area_piece_m", o.min_area_piece_m, "shorter lane parts at the reach are dropped (m)");
  f("lead_in_max_m", o.lead_in_max_m, "straight lead-in before a route's first lane, at most (m)");
  f("lead_out_max_m", o.lead_out_max_m, "straight lead-out after a route's last lane, at most (m)");
  f("ego_patch_margin_m", o.ego_patch_margin_m,
    "an ego partly off the lanes gets a box this much wider per side (m)");
  f("ego_patch_ahead_m", o.ego_patch_ahead_m, "... reaching this far ahead of its front (m)");
  f("strip_inflation_m", o.strip_inflation_m, "lane strips widened per side (m)");
  f("strip_join_m", o.strip_join_m, "strips lengthened where a lane joins the next (m)");
  f("junction_inflation_m", o.junction_inflation_m, "junction lanes widened per side on top (m)");
  f("junction_area", o.junction_area, "the crossed junctions' shapes join the area (true/false)");
  f("turn_min_radius_m", o.turn_min_radius_m,
    "junction lanes turning tighter are driven along a fillet (m; 0: SUMO's shapes)");
  f("stop_gap_s", o.stop_gap_s, "stop sign / yield: go when no foe is nearer in time (s)");
  f("stop_line_margin_m", o.stop_line_margin_m,
    "a stop line lies this far before the lane end (m)");
  f("foe_speed_max_mps", o.foe_speed_max_mps, "foes queried within stop_gap_s * this (m/s)");
  f("comfort_decel_fraction", o.comfort_decel_fraction,
    "lower limits ahead anticipated at this fraction of the max deceleration (-, (0, 1])");
  f("allow_passing", o.allow_passing, "a blocked ego lane may open the adjacent lane (true/false)");
  f("allow_opposite_lane", o.allow_opposite_lane, "... including the opposite one (true/false)");
  f("passing_lookahead_m", o.passing_lookahead_m, "static blockers this far ahead open a lane (m)");
  f("passing_behind_m", o.passing_behind_m, "... until their end is this far behind the ego (m)");
  f("passing_margin_m", o.passing_margin_m, "passing lane opened this far around a blocker (m)");
  f("blocker_search_extra_m", o.blocker_search_extra_m,
    "blockers looked for within passing_lookahead_m + this (m)");
  f("blocker_projection_margin_m", o.blocker_projection_margin_m,
    "a blocker's corners projected within the reach +- this (m)");
  f("blocking_overlap_m", o.blocking_overlap_m,
    "lateral overlap with the ego lane that blocks (m)");
  f("keep_passing_margin_m", o.keep_passing_margin_m,
    "a passing lane stays open while the ego's cover + this touches it (m)");
  f("keep_passing_quanta_ahead", o.keep_passing_quanta_ahead,
    "... kept this many area quanta ahead (-)");
  f("keep_passing_quanta_behind", o.keep_passing_quanta_behind, "... and this many behind (-)");
  f("opposite_distance_tol_m", o.opposite_distance_tol_m,
    "opposite lane by name: centre distance within +-this of the half widths (m)");
  f("opposite_antiparallel_cos", o.opposite_antiparallel_cos,
    "... and directions differing by more than acos(this) (-, [-1, 1])");
  f("static_shape_types", o.static_shape_types,
    "SUMO polygon types that are static obstacles (comma-separated; default none)");
  f("static_speed_mps", o.static_speed_mps, "vehicles slower than this are static (m/s)");
  f("on_lane_m", o.on_lane_m, "farther from its lane a vehicle is predicted straight on (m)");
  f("route_match_window_m", o.route_match_window_m,
    "a vehicle's route path matched within -(length + this) .. +this (m)");
  f("straight_extra_m", o.straight_extra_m, "straight-on prediction paths reach this beyond (m)");
  f("follow_gap_m", o.follow_gap_m, "followers predicted to stop this far behind the ego (m)");
  f("follow_lateral_m", o.follow_lateral_m, "... when overlapping the ego laterally + this (m)");
  f("follow_aligned_cos", o.follow_aligned_cos, "... and heading within acos(this) of it (-)");
  f("against_lane_cos", o.against_lane_cos,
    "heading more than acos(this) off its lane: driving it the wrong way (-)");
  f("sees_ahead_m", o.sees_ahead_m, "a vehicle's lanes this far ahead can hold the ego (m)");
  f("predict_stops", o.predict_stops,
    "vehicles that must stop (red, yellow, a queue) are predicted to brake (true/false)");
  f("signal_stop_offset_m", o.signal_stop_offset_m,
    "SUMO's vehicles stand this far before a red lane end (m)");
  f("signal_stop_decel_mps2", o.signal_stop_decel_mps2,
    "a vehicle stops for yellow if it can with at most this (m/s^2)");
  f("signal_red_stop_decel_mps2", o.signal_red_stop_decel_mps2,
    "... for red with at most this (m/s^2)");
  f("queue_gap_m", o.queue_gap_m, "queueing vehicles stand this far behind the one ahead (m)");
  f("arrival_creep_mps", o.arrival_creep_mps,
    "an arrivalSpeed below this is approached at this (m/s, > 0)");
  f("arrival_decel_fraction", o.arrival_decel_fraction,
    "the ramp to the arrival speed at this fraction of the max deceleration (-)");
  f("arrival_lead_m", o.arrival_lead_m, "the ramp reaches the arrival speed this far early (m)");
  f("ego_lane_margin_m", o.ego_lane_margin_m,
    "the area holds the ego edge's lanes its cover + this reaches into (m)");
  road::LaneChoiceOptions& c = o.lane_choice;
  f("lane_choice.enabled", c.enabled, "choose a target lane (false: keep the ego's) (true/false)");
  f("lane_choice.change_min_m", c.change_min_m,
    "one lane change needs max(this, speed * change_time_s) of road (m)");
  f("lane_choice.change_time_s", c.change_time_s, "... (s)");
  f("lane_choice.lookahead_min_m", c.lookahead_min_m,
    "route changes start within changes * max(this, speed * lookahead_time_s) (m)");
  f("lane_choice.lookahead_time_s", c.lookahead_time_s, "... (s)");
  f("lane_choice.route_tolerance_m", c.route_tolerance_m,
    "lanes whose route distance is within this of the longest are equally good (m)");
  f("lane_choice.discretionary_margin", c.discretionary_margin,
    "a lane not needed by the route must continue it this many times farther (-)");
  f("lane_choice.gap_min_m", c.gap_min_m,
    "min free space to the target lane's leader/follower (m)");
  f("lane_choice.gap_time_s", c.gap_time_s, "... plus the closing speed times this (s)");
  f("lane_choice.follower_headway_s", c.follower_headway_s,
    "... plus the follower's speed times this (s)");
  f("lane_choice.keep_right_free_s", c.keep_right_free_s,
    "keep right when the right lane is free ahead this long (s)");
  f("lane_choice.overtake_speed_gain_mps", c.overtake_speed_gain_mps,
    "overtake a leader slower than the desired speed by more than this (m/s)");
  f("lane_choice.overtake_lookahead_s", c.overtake_lookahead_s,
    "... that the ego would reach within this (s)");
  f("lane_choice.hold_s", c.hold_s, "a keep-right or overtaking choice is kept this long (s)");
}

/// The only planner key whose value may be infinite.
bool allows_infinite(std::string_view name) {
  return name == "target_fitness";
}

/// Shortest text that parses back to exactly v ("0.3", "1e-06", "-inf").
std::string format_value(double v) {
  return text::format_number(v);
}
std::string format_value(bool v) {
  return v ? "true" : "false";
}
template <class T>
std::string format_value(T v) {
  return std::to_string(v);
}
std::string format_value(const std::vector<std::string>& v) {
  std::string out;
  for (const std::string& x : v) out += (out.empty() ? "" : ",") + x;
  return out;
}

template <class T>
const char* value_name() {
  if constexpr (std::is_floating_point_v<T>) {
    return "X";
  } else if constexpr (std::is_same_v<T, bool>) {
    return "true|false";
  } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
    return "A,B";
  } else {
    return "N";
  }
}

using text::trim;

/// The value as shown in an error message: control characters escaped ("\\n") and cut after
/// 60 characters, so the message stays one line (a .sumocfg value may span lines; found by
/// tests/fuzz).
std::string shown(std::string_view text) {
  constexpr std::size_t kMax = 60;
  std::string out;
  for (std::size_t i = 0; i < text.size() && i < kMax; ++i) {
    const auto ch = static_cast<unsigned char>(text[i]);
    if (ch == '\n') {
      out += "\\n";
    } else if (ch == '\r') {
      out += "\\r";
    } else if (ch == '\t') {
      out += "\\t";
    } else if (ch < 0x20 || ch == 0x7f) {
      static constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[ch >> 4];
      out += kHex[ch & 0xf];
    } else {
      out += static_cast<char>(ch);
    }
  }
  if (text.size() > kMax) out += "...";
  return out;
}

}  // namespace

template <>
bool parse_option_value<bool>(const std::string& key, const std::string& text, bool /*unused*/) {
  const std::string_view s = trim(text);
  if (s == "true" || s == "1" || s == "yes" || s == "on") return true;
  if (s == "false" || s == "0" || s == "no" || s == "off") return false;
  throw InputError("", key, "expected true or false, got '" + shown(text) + "'");
}

template <>
std::vector<std::string> parse_option_value<std::vector<std::string>>(const std::string& /*key*/,
                                                                      const std::string& text,
                                                                      bool /*unused*/) {
  std::vector<std::string> out;
  for (std::string& part : text::split(text, ',')) {
    if (!part.empty()) out.push_back(std::move(part));
  }
  return out;
}

template <class T>
T parse_option_value(const std::string& key, const std::string& text, bool allow_infinite) {
  std::string_view s = trim(text);
  if (s.size() > 1 && s.front() == '+' && s[1] != '-') s.remove_prefix(1);  // from_chars: no '+'
  T value{};
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  const bool complete = ec == std::errc() && ptr == s.data() + s.size() && !s.empty();
  const auto fail = [&](const std::string& expected) {
    return InputError("", key, "expected " + expected + ", got '" + shown(text) + "'");
  };
  if constexpr (std::is_floating_point_v<T>) {
    if (ec == std::errc::result_out_of_range) throw fail("a finite number");
    if (!complete || std::isnan(value)) throw fail("a number");
    if (!allow_infinite && std::isinf(value)) throw fail("a finite number");
  } else if constexpr (std::is_unsigned_v<T>) {
    if (ec == std::errc::result_out_of_range) {
      throw fail("an integer in [0, " + std::to_string(std::numeric_limits<T>::max()) + "]");
    }
    if (!complete) throw fail("a non-negative integer");
  } else {
    if (ec == std::errc::result_out_of_range) {
      throw fail("an integer in [" + std::to_string(std::numeric_limits<T>::min()) + ", " +
                 std::to_string(std::numeric_limits<T>::max()) + "]");
    }
    if (!complete) throw fail("an integer");
  }
  return value;
}

template int parse_option_value<int>(const std::string&, const std::string&, bool);
template std::uint64_t parse_option_value<std::uint64_t>(const std::string&, const std::string&,
                                                         bool);
template double parse_option_value<double>(const std::string&, const std::string&, bool);

std::vector<OptionInfo> planner_option_table(const planner::Options& defaults) {
  planner::Options copy = defaults;
  std::vector<OptionInfo> table;
  for_each_field(copy, [&table](const std::string& name, auto& field, const std::string& text) {
    table.push_back({"planner." + name, format_value(field), text});
  });
  return table;
}

void add_planner_options(po::options_description& desc, planner::Options& target) {
  auto add = desc.add_options();
  for_each_field(target, [&add](const std::string& name, auto& field, const std::string& text) {
    using T = std::remove_reference_t<decltype(field)>;
    const std::string key = "planner." + name;
    const bool infinite = allows_infinite(name);
    // Values are taken as text and converted here (not by boost::lexical_cast), so that a bad
    // one is an InputError naming the key and the value, from the command line or a file.
    add(key.c_str(),
        po::value<std::string>()
            ->value_name(value_name<T>())
            ->default_value(format_value(field))
            ->notifier([&field, key, infinite](const std::string& v) {
              field = parse_option_value<T>(key, v, infinite);
            }),
        text.c_str());
  });
}

std::vector<OptionInfo> world_option_table(const sumo::WorldOptions& defaults) {
  sumo::WorldOptions copy = defaults;
  std::vector<OptionInfo> table;
  for_each_world_field(copy,
                       [&table](const std::string& name, auto& field, const std::string& text) {
                         table.push_back({"world." + name, format_value(field), text});
                       });
  return table;
}

void add_world_options(po::options_description& desc, sumo::WorldOptions& target) {
  auto add = desc.add_options();
  for_each_world_field(
      target, [&add](const std::string& name, auto& field, const std::string& text) {
        using T = std::remove_reference_t<decltype(field)>;
        const std::string key = "world." + name;
        add(key.c_str(),
            po::value<std::string>()
                ->value_name(value_name<T>())
                ->default_value(format_value(field))
                ->notifier(
                    [&field, key](const std::string& v) { field = parse_option_value<T>(key, v); }),
            text.c_str());
      });
}

void validate_world_options(const sumo::WorldOptions& options) {
  // WorldOptions::validate(): "world.<field> = <value>: expected <what>" (world_options.hpp).
  const std::string e = options.validate();
  if (e.empty()) return;
  const std::size_t eq = e.find(" = ");
  const std::size_t colon = e.find(": expected ", eq == std::string::npos ? 0 : eq);
  if (eq == std::string::npos || colon == std::string::npos) throw InputError("", "", e);
  throw InputError("", e.substr(0, eq),
                   e.substr(colon + 2) + ", got " + e.substr(eq + 3, colon - eq - 3));
}

void validate_options(const planner::Options& options) {
  // Options::frozen_controls() converts frozen_horizon / dt to an int, which is undefined for a
  // horizon (or a Δt) off by hundreds of orders of magnitude ("frozen_horizon = 1e300", found by
  // tests/fuzz): reject it here with Options::validate()'s own message before it is converted.
  const double steps = options.frozen_horizon_s / options.dt_s;
  if (options.poses >= 3 && options.poses <= 200 && options.dt_s > 0.0 &&
      std::isfinite(options.dt_s) && std::isfinite(options.frozen_horizon_s) &&
      options.frozen_horizon_s >= 0.0 && !(steps < options.controls())) {
    std::ostringstream os;
    os << "must be shorter than the trajectory ((poses - 2) * dt = "
       << (options.poses - 2) * options.dt_s << " s), got " << options.frozen_horizon_s;
    throw InputError("", "planner.frozen_horizon", os.str());
  }
  options.validate();
}

InputError to_input_error(const po::error& e, const std::string& source) {
  std::string name;
  if (const auto* named = dynamic_cast<const po::error_with_option_name*>(&e)) {
    name = named->get_option_name();
  }
  std::string what;
  if (dynamic_cast<const po::unknown_option*>(&e) != nullptr) {
    what = "unknown option";
  } else if (dynamic_cast<const po::multiple_occurrences*>(&e) != nullptr) {
    what = "given more than once";
  } else if (const auto* syntax = dynamic_cast<const po::invalid_syntax*>(&e);
             syntax != nullptr && syntax->kind() == po::invalid_syntax::missing_parameter) {
    what = "expected a value";
  } else if (dynamic_cast<const po::too_many_positional_options_error*>(&e) != nullptr) {
    what = "too many arguments";
  } else {
    what = e.what();
  }
  for (std::string* part : {&name, &what}) {
    for (char& ch : *part) {
      if (ch == '\n') ch = ' ';
    }
  }
  return InputError(source, name, what);
}

planner::Options parse_planner_config(std::istream& in, const std::string& source,
                                      const planner::Options& base, bool other_sections_allowed) {
  planner::Options options = base;
  po::options_description desc;
  add_planner_options(desc, options);
  try {
    const po::parsed_options parsed = po::parse_config_file(in, desc, /*allow_unregistered=*/true);
    for (const po::option& o : parsed.options) {
      const bool planner_key = o.string_key.rfind("planner.", 0) == 0;
      if (o.unregistered && (planner_key || !other_sections_allowed)) {
        throw InputError("", o.string_key, "unknown key");
      }
    }
    po::variables_map vm;
    po::store(parsed, vm);
    po::notify(vm);
    validate_options(options);
  } catch (const po::error& e) {
    throw to_input_error(e, source);
  } catch (const InputError& e) {
    throw e.with_source(source);
  }
  return options;
}

planner::Options load_planner_config(const std::string& path, const planner::Options& base,
                                     bool other_sections_allowed) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open file (" + std::strerror(errno) + ")");
  return parse_planner_config(in, path, base, other_sections_allowed);
}

}  // namespace swarmdrive::sim
