// sim::CoSimulation: the run as named phases — start SUMO, wait for the ego, take it over, then
// per SUMO step: (once per planning period: snapshot → plan) → drive → step → observe → check →
// record → arrived? stuck?
#include "swarmdrive/sim/cosimulation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/common/run_files.hpp"
#include "swarmdrive/common/text.hpp"
#include "swarmdrive/common/version.hpp"
#include "swarmdrive/sim/ego_motion.hpp"
#include "swarmdrive/sim/ego_trip.hpp"
#include "swarmdrive/sim/input_checks.hpp"
#include "swarmdrive/sim/off_network.hpp"
#include "swarmdrive/sim/phase_timer.hpp"
#include "swarmdrive/sim/progress_watch.hpp"
#include "swarmdrive/sim/run_folder.hpp"
#include "swarmdrive/sim/safety_monitor.hpp"
#include "swarmdrive/sim/signal_guard.hpp"
#include "swarmdrive/sim/startup_stderr.hpp"
#include "swarmdrive/sumo/bridge.hpp"
#include "swarmdrive/sumo/start_error.hpp"
#include "swarmdrive/sumo/world_builder.hpp"

namespace swarmdrive::sim {
namespace {

namespace fs = std::filesystem;

using text::format_number;

/// The ego's executed motion, for the statistics of the summary.
struct Stats {
  double distance_m = 0.0;
  double max_abs_accel = 0.0;
  double sum_jerk2 = 0.0;
  int samples = 0;
  double driven_s = 0.0;
};

/// The destination of the scenario's ego: ego.goal_edge, else the end of its route with the
/// arrival attributes of its trip (read_ego_trip).
Destination destination_of(const Scenario& scenario, const EgoTrip& trip,
                           const RunOptions& options) {
  Destination d;
  d.goal_edge = scenario.goal_edge;
  d.arrival_pos_m = trip.arrival_pos_m;
  d.arrival_lane = trip.arrival_lane;
  d.arrival_speed_mps = trip.arrival_speed_mps;
  d.tolerance_m = options.arrival_tolerance_m;
  return d;
}

/// Road users within this gap (m) ahead of a stuck ego block it (StuckCause::kBlockedByVehicle).
constexpr double kBlockingGap_m = 5.0;

/// Why and how a run ends.
struct RunEnd {
  Outcome outcome = Outcome::kCompleted;
  std::string message;
};

/// The checks before SUMO starts; returns the run folder, prepared.
const std::string& checked_out_dir(const Scenario& scenario, const RunOptions& options) {
  if (options.driver == Driver::kSumo && options.snapshot_every > 0) {
    throw InputError(
        "--snapshot-every: needs --driver swarmdrive (SUMO's driver makes no plan to dump)");
  }
  check_net_file(scenario);
  prepare_out_dir(options.out_dir, options.overwrite);
  return options.out_dir;
}

class CoSimulation {
 public:
  CoSimulation(const Scenario& scenario, const RunOptions& options);
  Summary run();

 private:
  void start_sumo();
  void wait_for_departure();
  void take_over_ego();
  std::optional<RunEnd> run_cycle();
  EgoOnRoad on_road(const sumo::VehicleInfo& ego) const;
  std::optional<RunEnd> check_trip(const std::optional<sumo::VehicleInfo>& sumo_ego,
                                   const StepMotion& moved, const planner::Plan* plan);
  RunEnd arrive(double now_s, double speed_mps);
  RunEnd ego_gone(double now_s);
  RunEnd stuck(const std::optional<sumo::VehicleInfo>& sumo_ego, const planner::Plan* plan);
  std::optional<RunEnd> run_traffic_to_end();
  RunEnd end_of_run() const;
  std::optional<double> metres_to_go() const;
  std::optional<StepMotion> step_and_observe(std::optional<sumo::VehicleInfo>& sumo_ego);
  void count_plan(const planner::Plan* plan);
  void account(const StepMotion& moved);
  std::vector<SafetyEvent> check_safety(double now_s);
  void record(double now_s, const StepMotion& moved, const planner::Plan* plan);
  Outcome violation_or(Outcome otherwise) const;
  bool ego_listed_as_arrived() const;
  Summary finish(const RunEnd& end);

  const Scenario& scenario_;
  const RunOptions& options_;
  PhaseTimer timer_{Phase::kStartup};
  Recorder recorder_;
  StartupCleanup cleanup_;  ///< before the bridge: runs after SUMO closed its files
  Summary summary_;
  SignalGuard signals_;
  Stats stats_;
  SafetyMonitor monitor_;
  OffNetworkWatch off_network_{std::cerr};
  sumo::WorldOptions world_options_;
  std::unique_ptr<sumo::Bridge> bridge_;
  std::optional<sumo::WorldBuilder> world_;
  std::unique_ptr<EgoDriver> driver_;  ///< after the bridge and world it refers to
  Destination destination_;
  std::optional<ProgressWatch> progress_;
  std::vector<std::pair<std::string, world::Polygon>> others_;  ///< footprints of the step
  std::optional<EgoOnRoad> last_on_road_;  ///< SUMO's view of the ego at the last step
  double step_s_ = 0.0;
  double depart_s_ = 0.0;
  int cycle_ = 0;           ///< SUMO steps since the takeover (cycles.csv rows)
  int plans_ = 0;           ///< planning periods begun since the takeover
  int steps_per_plan_ = 1;  ///< SUMO steps per planning period (Scenario::steps_per_plan)
  const planner::Plan* plan_ = nullptr;  ///< the plan being followed (the driver's; null: SUMO's)
  world::Snapshot snapshot_;
  /// Whether SUMO lists the ego: known after the departure wait, then read once after every step
  /// (Vehicle::getIDList is the whole vehicle list: not twice per cycle).
  bool ego_in_sim_ = true;
};

CoSimulation::CoSimulation(const Scenario& scenario, const RunOptions& options)
    : scenario_(scenario),
      options_(options),
      recorder_(checked_out_dir(scenario, options)),
      cleanup_(options.out_dir) {
  summary_.scenario = scenario.name;
  summary_.seed = scenario.seed;
  summary_.driver = driver_name(options.driver);
  summary_.swarmdrive_version = kVersion;
  summary_.sumo_version = sumo::Bridge::sumo_version();
  summary_.outcome = Outcome::kCompleted;
  summary_.notices = scenario.notices;
  for (const std::string& notice : scenario.notices) {
    std::cerr << "swarmdrive: notice: " << notice << '\n';
  }
  world_options_ = scenario.world;  // the world.<field> keys
  world_options_.prediction_steps = scenario.planner.controls();
  world_options_.prediction_dt_s = scenario.planner.dt_s;
  world_options_.desired_speed_mps = scenario.desired_speed_mps;  // unset: SUMO's rule
}

Summary CoSimulation::run() {
  start_sumo();
  // The ego's trip (checked once SUMO accepted the files, so XML errors come first).
  destination_ = destination_of(scenario_, read_ego_trip(scenario_), options_);
  if (destination_.goal_edge.empty()) {  // the route's end: arrive at its arrivalSpeed
    world_options_.arrival_speed_mps = destination_.arrival_speed_mps;
    world_options_.arrival_pos_m = destination_.arrival_pos_m;
    world_options_.arrival_window_m = destination_.tolerance_m;
  }
  world_.emplace(*bridge_, world_options_);
  wait_for_departure();
  take_over_ego();
  // A SUMO failure mid-run ends the run with what has been recorded so far (exit code 3).
  try {
    while (bridge_->time_s() < scenario_.end_s() - 1e-9) {
      if (const std::optional<RunEnd> end = run_cycle()) return finish(*end);
    }
    return finish(end_of_run());
  } catch (const SimulationError& e) {
    return finish({Outcome::kSimulationError, e.what()});
  }
}

/// A start that fails is SUMO rejecting the scenario's files (malformed XML, unknown edges, ...):
/// invalid input, named by SUMO's message ("In file ...") and the scenario.
void CoSimulation::start_sumo() {
  sumo::Bridge::Options bridge_options;
  bridge_options.args = scenario_.sumo_args(options_.out_dir);
  scenario_.write_sumo_files(options_.out_dir);
  if (options_.fcd) {
    bridge_options.args.insert(
        bridge_options.args.end(),
        {"--fcd-output", (fs::path(options_.out_dir) / run_files::kFcd).string()});
  }
  bridge_options.gui = options_.gui;
  if (options_.gui) {  // a view big enough for the whole horizon (screenshots have this size)
    bridge_options.args.insert(bridge_options.args.end(), {"--window-size", "1280,800"});
  }
  StartupStderr startup_stderr;
  try {
    bridge_ = sumo::open_bridge(bridge_options);
  } catch (const sumo::StartError& e) {
    startup_stderr.finish((fs::path(options_.out_dir) / run_files::kSumoLog).string());
    throw InputError(scenario_.file, "", "SUMO rejected the input files: " + one_line(e.reason()));
  } catch (const SimulationError&) {
    startup_stderr.finish((fs::path(options_.out_dir) / run_files::kSumoLog).string());
    throw;
  }
}

void CoSimulation::wait_for_departure() {
  const std::string& ego_id = scenario_.ego_id;
  sumo::Bridge& bridge = *bridge_;
  while (!bridge.has_vehicle(ego_id)) {
    if (bridge.time_s() >= scenario_.end_s()) {
      throw InputError(scenario_.file + ": ego.id '" + ego_id + "' did not depart within the " +
                       format_number(scenario_.duration_s) + " s of the run");
    }
    if (bridge.min_expected_vehicles() == 0 && bridge.time_s() > 0.0) {
      throw InputError(scenario_.file + ": ego.id '" + ego_id +
                       "' is not in the route files (no such vehicle will depart)");
    }
    bridge.step();
  }
}

/// The baseline leaves the ego to SUMO's car-following and lane-changing (its vType); the
/// planner's driver takes SUMO's control of it over.
void CoSimulation::take_over_ego() {
  step_s_ = bridge_->step_length_s();
  steps_per_plan_ = scenario_.steps_per_plan();
  depart_s_ = bridge_->time_s();
  EgoDriverSetup setup;
  setup.driver = options_.driver;
  setup.ego_id = scenario_.ego_id;
  setup.planner = scenario_.planner;
  setup.step_s = step_s_;
  setup.depart_s = depart_s_;
  setup.sublanes = scenario_.lateral_resolution_m > 0.0;
  setup.out_dir = options_.out_dir;
  setup.snapshot_every = options_.snapshot_every;
  setup.gui = options_.gui;
  setup.screenshots_dir = options_.screenshots_dir;
  setup.screenshot_every = options_.screenshot_every;
  const sumo::VehicleInfo first = bridge_->vehicle(scenario_.ego_id);
  driver_ = make_ego_driver(setup, *bridge_, *world_, timer_);
  cleanup_.disarm();
  bridge_->subscribe_neighbours(scenario_.ego_id, world_options_.neighbour_radius_m);
  summary_.goal_reached = false;
  progress_.emplace(options_.stuck_after_s, options_.stuck_progress_m, depart_s_,
                    options_.stuck_signal_after_s);
  DestinationReport& report = summary_.destination;
  report.rule = destination_.goal_edge.empty() ? "route_end" : "goal_edge";
  report.edge = destination_.goal_edge.empty() && !first.route.empty() ? first.route.back()
                                                                       : destination_.goal_edge;
  report.arrival_lane = destination_.arrival_lane;
  report.arrival_speed_mps = destination_.arrival_speed_mps;
  report.tolerance_m = destination_.tolerance_m;
}

/// One SUMO step: at the start of a planning period snapshot → plan, else follow the current
/// plan; then step → observe → check → record; the run's end if it ends. Every check and a
/// cycles.csv row at every SUMO step (the plan columns only on the step that planned).
std::optional<RunEnd> CoSimulation::run_cycle() {
  timer_.enter(Phase::kSumo);
  if (const int signal = SignalGuard::received(); signal != 0) {
    return RunEnd{Outcome::kInterrupted, "signal " + std::to_string(signal)};
  }
  if (!ego_in_sim_) return ego_gone(bridge_->time_s());
  const double t_next_s = bridge_->time_s() + step_s_;
  const planner::Plan* planned = nullptr;  // made at this step
  if (cycle_ % steps_per_plan_ == 0) {
    timer_.enter(Phase::kWorld);
    snapshot_ = world_->build(driver_->track());
    planned = driver_->drive(snapshot_, plans_, t_next_s);
    ++plans_;
    plan_ = planned;
    count_plan(planned);
  } else {
    driver_->follow(snapshot_, t_next_s);
  }
  std::optional<sumo::VehicleInfo> sumo_ego;
  const std::optional<StepMotion> moved = step_and_observe(sumo_ego);
  const double now_s = bridge_->time_s();
  if (!moved) return ego_gone(now_s);  // SUMO's driver ended its trip
  if (sumo_ego) off_network_.update(scenario_.ego_id, sumo_ego->lane_id, now_s);
  account(*moved);
  const std::vector<SafetyEvent> events = check_safety(now_s);
  record(now_s, *moved, planned);

  timer_.enter(Phase::kOther);
  if (!events.empty() && options_.stop_on_violation) {
    return RunEnd{events.front().kind,
                  "stopped on violation at t = " + std::to_string(events.front().time_s) + " s"};
  }
  return check_trip(sumo_ego, *moved, plan_);
}

EgoOnRoad CoSimulation::on_road(const sumo::VehicleInfo& ego) const {
  EgoOnRoad road;
  if (ego.lane_id.empty()) return road;
  const sumo::LaneInfo& lane = bridge_->lane(ego.lane_id);
  road.edge_id = lane.edge_id;
  road.lane_index = lane.index;
  road.lane_pos_m = ego.lane_pos_m;
  road.lane_length_m = lane.length_m;
  const auto last = static_cast<int>(ego.route.size()) - 1;
  road.on_last_route_edge = !ego.route.empty() && lane.edge_id == ego.route.back() &&
                            (ego.route_index < 0 || ego.route_index == last);
  return road;
}

/// After the cycle's record: has the ego arrived, or is it stuck?
std::optional<RunEnd> CoSimulation::check_trip(const std::optional<sumo::VehicleInfo>& sumo_ego,
                                               const StepMotion& moved, const planner::Plan* plan) {
  if (sumo_ego) {
    last_on_road_ = on_road(*sumo_ego);
    if (destination_.goal_edge.empty() && !sumo_ego->route.empty()) {
      summary_.destination.edge = sumo_ego->route.back();  // re-routing moves the destination
    }
    if (const auto at = arrival_position_on(destination_, *last_on_road_)) {
      summary_.destination.arrival_pos_m = *at;
    }
    if (has_arrived(destination_, *last_on_road_))
      return arrive(bridge_->time_s(), moved.speed_mps);
  }
  const auto& stop = snapshot_.mode.stop_line;
  const bool at_signal = stop && (stop->reason == "red" || stop->reason == "yellow");
  if (progress_->update(bridge_->time_s(), stats_.distance_m, at_signal))
    return stuck(sumo_ego, plan);
  return std::nullopt;
}

/// The ego reached its destination: it leaves the simulation as SUMO's vehicles do (tripinfo).
RunEnd CoSimulation::arrive(double now_s, double speed_mps) {
  summary_.goal_reached = true;
  summary_.travel_time_s = now_s - depart_s_;
  summary_.arrival_speed_mps = speed_mps;
  if (ego_in_sim_) bridge_->arrive(scenario_.ego_id);
  ego_in_sim_ = false;
  if (options_.until_end) {
    if (std::optional<RunEnd> interrupted = run_traffic_to_end()) return *interrupted;
  }
  return RunEnd{violation_or(Outcome::kCompleted), "goal reached"};
}

/// SUMO no longer lists the ego: arrived if SUMO says so (its own driver at the route's end),
/// else lost.
RunEnd CoSimulation::ego_gone(double now_s) {
  if (ego_listed_as_arrived()) return arrive(now_s, driver_->track().speed_mps);
  return RunEnd{Outcome::kEgoLost,
                "the ego left the simulation at t = " + std::to_string(now_s) + " s"};
}

bool CoSimulation::ego_listed_as_arrived() const {
  const std::vector<std::string> arrived = bridge_->arrived_ids();
  return std::find(arrived.begin(), arrived.end(), scenario_.ego_id) != arrived.end();
}

/// No progress for stuck_after_s: where, since when and why (from the last cycle).
RunEnd CoSimulation::stuck(const std::optional<sumo::VehicleInfo>& sumo_ego,
                           const planner::Plan* plan) {
  StuckReport r;
  r.since_s = progress_->since_s();
  r.time_s = bridge_->time_s();
  r.x_m = driver_->pose().x;
  r.y_m = driver_->pose().y;
  if (sumo_ego) {
    r.lane = sumo_ego->lane_id;
    if (last_on_road_) r.edge = last_on_road_->edge_id;
  }
  const geometry::VehicleShape& shape = driver_->shape();
  r.vehicle = vehicle_ahead(driver_->pose(), shape.length_m - shape.rear_overhang_m,
                            0.5 * shape.width_m, driver_->footprint(), others_, kBlockingGap_m);
  if (snapshot_.mode.stop_line) r.stop_line = snapshot_.mode.stop_line->reason;
  const bool fallback = plan != nullptr && plan->status == planner::PlanStatus::kFallback;
  r.cause = stuck_cause(fallback, r.vehicle, snapshot_.mode.stop_line, metres_to_go());
  std::string message = "no progress for " + format_number(options_.stuck_after_s) +
                        " s (since t = " + format_number(r.since_s) + " s) on lane '" + r.lane +
                        "': " + std::string(stuck_cause_name(r.cause));
  if (!r.vehicle.empty()) message += " '" + r.vehicle + "'";
  if (!r.stop_line.empty()) message += " (stop line: " + r.stop_line + ")";
  summary_.stuck = r;
  return RunEnd{violation_or(Outcome::kStuck), message};
}

/// --until-end: SUMO's traffic runs on without the ego to the run's end.
std::optional<RunEnd> CoSimulation::run_traffic_to_end() {
  timer_.enter(Phase::kSumo);
  while (bridge_->time_s() < scenario_.end_s() - 1e-9) {
    if (const int signal = SignalGuard::received(); signal != 0) {
      return RunEnd{Outcome::kInterrupted, "signal " + std::to_string(signal)};
    }
    bridge_->step();
  }
  summary_.sim_time_s = bridge_->time_s();
  return std::nullopt;
}

/// How far the ego's front was from its arrival position at the last step, if it was on the
/// destination edge.
std::optional<double> CoSimulation::metres_to_go() const {
  if (!last_on_road_) return std::nullopt;
  const std::optional<double> at = arrival_position_on(destination_, *last_on_road_);
  if (!at) return std::nullopt;
  return std::max(0.0, *at - last_on_road_->lane_pos_m);
}

/// The run's end came before the ego arrived.
RunEnd CoSimulation::end_of_run() const {
  std::string message = "the run ended at t = " + format_number(bridge_->time_s()) +
                        " s before the ego reached its destination (edge '" +
                        summary_.destination.edge + "'";
  if (const std::optional<double> to_go = metres_to_go()) {
    message += ", " + format_number(std::round(*to_go * 10.0) / 10.0) + " m to go";
  }
  return RunEnd{violation_or(Outcome::kGoalNotReached), message + ")"};
}

/// SUMO steps; then SUMO's view of the ego ("" lane: off the network; none: not listed) and
/// what the ego did in the step.
std::optional<StepMotion> CoSimulation::step_and_observe(
    std::optional<sumo::VehicleInfo>& sumo_ego) {
  timer_.enter(Phase::kSumo);
  bridge_->step();
  ++cycle_;
  driver_->after_step();
  ego_in_sim_ = bridge_->has_vehicle(scenario_.ego_id);
  if (ego_in_sim_) sumo_ego = bridge_->vehicle(scenario_.ego_id);
  return driver_->observe(sumo_ego, bridge_->time_s());
}

void CoSimulation::count_plan(const planner::Plan* plan) {
  if (plan == nullptr) return;
  summary_.plan_ms.push_back(plan->wall_ms);
  summary_.fallback_cycles += plan->status == planner::PlanStatus::kFallback ? 1 : 0;
  summary_.budget_exceeded_cycles += plan->budget_exceeded ? 1 : 0;
}

void CoSimulation::account(const StepMotion& moved) {
  timer_.enter(Phase::kOther);
  stats_.distance_m += moved.distance_m;
  stats_.driven_s += step_s_;
  stats_.max_abs_accel = std::max(stats_.max_abs_accel, std::abs(moved.accel_mps2));
  stats_.sum_jerk2 += moved.jerk_mps3 * moved.jerk_mps3;
  ++stats_.samples;
}

/// Independent safety check at the new time: exact footprints against every neighbour.
std::vector<SafetyEvent> CoSimulation::check_safety(double now_s) {
  timer_.enter(Phase::kSumo);
  const std::vector<sumo::VehicleInfo> neighbours = bridge_->neighbours(scenario_.ego_id);
  timer_.enter(Phase::kSafety);
  std::vector<std::pair<std::string, world::Polygon>> others;
  others.reserve(neighbours.size());
  for (const sumo::VehicleInfo& v : neighbours) others.emplace_back(v.id, footprint_of(v));
  std::vector<SafetyEvent> events =
      monitor_.check(now_s, driver_->footprint(), others, snapshot_.area.rings);
  others_ = std::move(others);
  return events;
}

void CoSimulation::record(double now_s, const StepMotion& moved, const planner::Plan* plan) {
  timer_.enter(Phase::kRecord);
  const double clearance = monitor_.step_min_clearance_m();
  CycleRecord row;
  row.time_s = now_s;
  row.x = driver_->pose().x;
  row.y = driver_->pose().y;
  row.yaw_rad = driver_->pose().yaw_rad;
  row.speed_mps = moved.speed_mps;
  row.accel_mps2 = moved.accel_mps2;
  row.jerk_mps3 = moved.jerk_mps3;
  row.yaw_rate_radps = moved.yaw_rate_radps;
  row.plan = plan;
  row.min_clearance_m = clearance >= kNoClearance_m ? -1.0 : clearance;
  if (driver_->follows_stop_lines() && snapshot_.mode.stop_line) {
    row.stop_line = snapshot_.mode.stop_line->reason;
  }
  row.obstacles = static_cast<int>(snapshot_.obstacles.size());
  recorder_.record(row);
  summary_.cycles = cycle_;
  summary_.sim_time_s = now_s;
}

/// A collision if there was one, else an area exit if there was one, else `otherwise`.
Outcome CoSimulation::violation_or(Outcome otherwise) const {
  Outcome outcome = otherwise;
  for (const SafetyEvent& e : monitor_.events()) {
    outcome = e.kind;
    if (e.kind == Outcome::kCollision) break;
  }
  return outcome;
}

Summary CoSimulation::finish(const RunEnd& end) {
  timer_.enter(Phase::kRecord);
  summary_.outcome = end.outcome;
  summary_.message = end.message;
  summary_.collisions = monitor_.collisions();
  summary_.min_clearance_m = monitor_.min_clearance_m() >= kNoClearance_m
                                 ? std::numeric_limits<double>::quiet_NaN()
                                 : monitor_.min_clearance_m();
  summary_.events = monitor_.events();
  summary_.distance_m = stats_.distance_m;
  summary_.mean_speed_mps = stats_.driven_s > 0.0 ? stats_.distance_m / stats_.driven_s : 0.0;
  summary_.max_abs_accel_mps2 = stats_.max_abs_accel;
  summary_.rms_jerk_mps3 = stats_.samples > 0 ? std::sqrt(stats_.sum_jerk2 / stats_.samples) : 0.0;
  summary_.off_network_cycles = off_network_.cycles();
  summary_.wall_s = timer_.lap();
  summary_.timing_s = timer_.seconds();
  recorder_.write_summary(summary_);
  return summary_;
}

}  // namespace

Summary run_cosimulation(const Scenario& scenario, const RunOptions& options) {
  CoSimulation simulation(scenario, options);
  return simulation.run();
}

}  // namespace swarmdrive::sim
