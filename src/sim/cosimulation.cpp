#include "swarmdrive/sim/cosimulation.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <sstream>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/geometry/footprint.hpp"
#include "swarmdrive/planner/plan_json.hpp"
#include "swarmdrive/planner/planner.hpp"
#include "swarmdrive/sim/ego_motion.hpp"
#include "swarmdrive/sim/ego_placement.hpp"
#include "swarmdrive/sim/gui_overlay.hpp"
#include "swarmdrive/sim/observed_motion.hpp"
#include "swarmdrive/sim/off_network.hpp"
#include "swarmdrive/sim/phase_timer.hpp"
#include "swarmdrive/sim/safety_monitor.hpp"
#include "swarmdrive/sumo/bridge.hpp"
#include "swarmdrive/sumo/world_builder.hpp"
#include "swarmdrive/world/snapshot_json.hpp"

#ifndef SWARMDRIVE_VERSION
#define SWARMDRIVE_VERSION "0.1.0"
#endif

namespace swarmdrive::sim {
namespace {

namespace fs = std::filesystem;
using geometry::Pose2;

std::atomic<int> g_signal{0};
extern "C" void on_signal(int sig) {
  g_signal.store(sig);
}

/// Installs SIGINT/SIGTERM handlers for the run and restores the old ones afterwards, so an
/// interrupted run still flushes and closes its outputs (outcome "interrupted").
class SignalGuard {
 public:
  SignalGuard() {
    g_signal.store(0);
    old_int_ = std::signal(SIGINT, on_signal);
    old_term_ = std::signal(SIGTERM, on_signal);
  }
  ~SignalGuard() {
    std::signal(SIGINT, old_int_);
    std::signal(SIGTERM, old_term_);
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

 private:
  void (*old_int_)(int) = SIG_DFL;
  void (*old_term_)(int) = SIG_DFL;
};

/// Shortest text that parses back to exactly v ("3", "0.05").
std::string format_number(double v) {
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return {buf.data(), r.ptr};
}

std::string read_file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

bool is_gzip(const std::string& bytes) {
  return bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0x1f &&
         static_cast<unsigned char>(bytes[1]) == 0x8b;
}

std::string strip_xml_comments(std::string xml) {
  for (std::size_t open = xml.find("<!--"); open != std::string::npos; open = xml.find("<!--")) {
    const std::size_t close = xml.find("-->", open + 4);
    xml.erase(open, close == std::string::npos ? std::string::npos : close + 3 - open);
  }
  return xml;
}

/// SUMO loads any XML file as a network and ignores unknown elements (a routes file given as
/// sim.net loads as an empty net, and SUMO then complains about the routes' edges): check the
/// root element first, so the message names the net file.
void check_net_file(const Scenario& scenario) {
  if (!scenario.sumocfg.empty() || scenario.net.empty()) return;
  std::ifstream in(scenario.net, std::ios::binary);
  std::string head(64 * 1024, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  if (is_gzip(head)) return;  // SUMO reads .net.xml.gz: not checked here
  head = strip_xml_comments(head);
  std::smatch m;
  static const std::regex root(R"(<([A-Za-z_][\w.:-]*))");
  if (!std::regex_search(head, m, root)) {
    throw InputError(scenario.file + ": sim.net: " + scenario.net +
                     ": not a SUMO network (no XML root element)");
  }
  if (m[1].str() != "net") {
    throw InputError(scenario.file + ": sim.net: " + scenario.net +
                     ": not a SUMO network (root element <" + m[1].str() + ">, expected <net>)");
  }
}

/// For a .ini scenario: the ego must be a <vehicle> or <trip> of the route files and depart
/// before the end of the run (checked once SUMO accepted the files, so XML errors come first).
void check_ego_in_routes(const Scenario& scenario) {
  if (!scenario.sumocfg.empty()) return;
  std::string files;
  for (const std::string& r : scenario.routes) files += (files.empty() ? "" : ", ") + r;
  for (const std::string& r : scenario.routes) {
    const std::string raw = read_file_text(r);
    if (is_gzip(raw)) return;  // a gzipped route file (SUMO reads them) is not scanned
    const std::string xml = strip_xml_comments(raw);
    static const std::regex element(R"(<(vehicle|trip)\b[^>]*>)");
    for (auto it = std::sregex_iterator(xml.begin(), xml.end(), element);
         it != std::sregex_iterator(); ++it) {
      const std::string tag = it->str();
      std::smatch m;
      static const std::regex id_attr(R"re(\bid\s*=\s*"([^"]*)")re");
      if (!std::regex_search(tag, m, id_attr) || m[1].str() != scenario.ego_id) continue;
      static const std::regex depart_attr(R"re(\bdepart\s*=\s*"([^"]*)")re");
      if (std::regex_search(tag, m, depart_attr)) {
        const std::string text = m[1].str();
        double depart = 0.0;
        const auto res = std::from_chars(text.data(), text.data() + text.size(), depart);
        if (res.ec == std::errc() && res.ptr == text.data() + text.size() &&
            depart >= scenario.duration_s) {
          throw InputError(scenario.file + ": ego.id '" + scenario.ego_id + "' departs at " + text +
                           " s in " + r + ", not before the end of the run (sim.duration = " +
                           format_number(scenario.duration_s) + " s)");
        }
      }
      return;
    }
  }
  throw InputError(scenario.file + ": ego.id '" + scenario.ego_id +
                   "': no <vehicle> or <trip> with this id in the route files (" + files + ")");
}

/// SUMO's start-up error as one line: line breaks folded, the long command line dropped.
std::string one_line(std::string what) {
  if (const auto cmd = what.find("; command line: "); cmd != std::string::npos) what.erase(cmd);
  std::string out;
  bool space = false;
  for (const char ch : what) {
    if (ch == '\n' || ch == '\r' || ch == ' ' || ch == '\t') {
      space = !out.empty();
      continue;
    }
    if (space) out += ' ';
    space = false;
    out += ch;
  }
  return out;
}

/// Sends fd 2 to a temporary file while SUMO starts: a start that fails is reported in one
/// line (the exception) and SUMO's own lines go to sumo.log; after a good start the captured
/// text (warnings) is written to stderr as usual.
class StartupStderr {
 public:
  StartupStderr() {
    std::fflush(stderr);
    file_ = std::tmpfile();
    if (file_ == nullptr) return;
    saved_ = ::dup(2);
    if (saved_ < 0 || ::dup2(::fileno(file_), 2) < 0) restore();
  }
  ~StartupStderr() { finish(""); }
  StartupStderr(const StartupStderr&) = delete;
  StartupStderr& operator=(const StartupStderr&) = delete;
  /// Restores stderr and writes the captured text to `log` (appended) or, if empty, stderr.
  void finish(const std::string& log) {
    if (file_ == nullptr) return;
    std::fflush(stderr);
    std::string text;
    std::rewind(file_);
    std::array<char, 4096> buf{};
    std::size_t n = 0;
    while ((n = std::fread(buf.data(), 1, buf.size(), file_)) > 0) text.append(buf.data(), n);
    restore();
    if (text.empty()) return;
    if (!log.empty()) {
      std::ofstream(log, std::ios::app | std::ios::binary) << text;
    } else {
      std::fwrite(text.data(), 1, text.size(), stderr);
      std::fflush(stderr);
    }
  }

 private:
  void restore() {
    if (saved_ >= 0) {
      ::dup2(saved_, 2);
      ::close(saved_);
    }
    saved_ = -1;
    if (file_ != nullptr) std::fclose(file_);
    file_ = nullptr;
  }
  std::FILE* file_ = nullptr;
  int saved_ = -1;
};

/// Removes the outputs of a run that failed before its first cycle (bad input found by SUMO or
/// the ego check), so the folder holds no header-only cycles.csv or empty SUMO outputs and a
/// corrected re-run needs no --overwrite. sumo.log stays: it has SUMO's explanation. Declared
/// before the Bridge, so it runs after SUMO closed its files.
class StartupCleanup {
 public:
  explicit StartupCleanup(std::string dir)
      : dir_(std::move(dir)), exceptions_(std::uncaught_exceptions()) {}
  ~StartupCleanup() {
    if (!armed_ || std::uncaught_exceptions() <= exceptions_) return;
    std::error_code ec;
    for (const char* f :
         {"cycles.csv", "collisions.xml", "tripinfo.xml", "fcd.xml", "summary.json.tmp"}) {
      fs::remove(fs::path(dir_) / f, ec);
    }
  }
  StartupCleanup(const StartupCleanup&) = delete;
  StartupCleanup& operator=(const StartupCleanup&) = delete;
  void disarm() { armed_ = false; }

 private:
  std::string dir_;
  int exceptions_;
  bool armed_ = true;
};

void prepare_out_dir(const RunOptions& options) {
  const fs::path dir(options.out_dir);
  std::error_code ec;
  if (fs::exists(dir / "summary.json", ec) || fs::exists(dir / "cycles.csv", ec)) {
    if (!options.overwrite) {
      throw InputError(options.out_dir + ": run folder exists (use --overwrite to replace it)");
    }
    for (const char* f :
         {"summary.json", "cycles.csv", "tripinfo.xml", "collisions.xml", "sumo.log", "fcd.xml"}) {
      fs::remove(dir / f, ec);
    }
    fs::remove_all(dir / "snapshots", ec);
  }
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw InputError(options.out_dir + ": cannot create the run folder (" + ec.message() + ")");
  }
}

/// The ego's executed motion and the statistics of the summary.
struct Stats {
  double distance_m = 0.0;
  double max_abs_accel = 0.0;
  double sum_jerk2 = 0.0;
  int samples = 0;
  double driven_s = 0.0;
};

/// Writes <out>/snapshots/cycle_NNNNNN.json: the snapshot and the plan with both swarms, for
/// replaying (`swarmdrive plan`) and the scene plots.
void write_cycle_dump(const std::string& out_dir, int cycle, const world::Snapshot& snapshot,
                      const planner::Plan& plan) {
  const fs::path dir = fs::path(out_dir) / "snapshots";
  fs::create_directories(dir);
  char name[32];
  std::snprintf(name, sizeof name, "cycle_%06d.json", cycle);
  nlohmann::json j = {{"cycle", cycle},
                      {"snapshot", world::to_json(snapshot)},
                      {"plan", planner::plan_to_json(plan, true)}};
  std::ofstream out(dir / name);
  out << j.dump() << '\n';
  if (!out) {
    throw InputError((dir / name).string() + ": cannot write the cycle dump");
  }
}

/// The ego's front bumper is on the goal edge and at least 20 m into it (or past its middle on
/// a short edge).
bool goal_reached(const sumo::Bridge& bridge, const sumo::VehicleInfo& ego,
                  const std::string& goal_edge) {
  if (ego.lane_id.empty()) {
    return false;
  }
  const sumo::LaneInfo& lane = bridge.lane(ego.lane_id);
  return lane.edge_id == goal_edge && ego.lane_pos_m >= std::min(20.0, 0.5 * lane.length_m);
}

/// Who drives the ego in this run: swarmdrive's planner (the pose follows each plan and is handed
/// to SUMO) or SUMO's own driver model (the baseline: the pose is read back from SUMO).
class EgoDriver {
 public:
  EgoDriver(Driver driver, const sumo::VehicleInfo& first, double dt_s, double step_s,
            double time_s)
      : driver_(driver),
        planned_(first, dt_s, step_s, time_s),
        observed_(first, dt_s, step_s, time_s) {}
  bool planner_drives() const { return driver_ == Driver::kSwarmdrive; }
  EgoMotion& planned() { return planned_; }
  /// The ego's state for the world builder.
  sumo::EgoTrack track() const { return planner_drives() ? planned_.track() : observed_.track(); }
  const geometry::Pose2& pose() const {
    return planner_drives() ? planned_.pose() : observed_.pose();
  }
  world::Polygon footprint() const {
    return planner_drives() ? planned_.footprint() : observed_.footprint();
  }
  /// Baseline only: takes in SUMO's ego after a step.
  ObservedMotion::Step observe(const sumo::VehicleInfo& ego, double time_s) {
    return observed_.observe(ego, time_s);
  }

 private:
  Driver driver_;
  EgoMotion planned_;        ///< used when the planner drives
  ObservedMotion observed_;  ///< used when SUMO drives
};

/// What the ego did in one step, whoever drove it.
struct StepMotion {
  double speed_mps = 0.0, accel_mps2 = 0.0, jerk_mps3 = 0.0, yaw_rate_radps = 0.0;
  double distance_m = 0.0;
};
template <class S>
StepMotion motion_of(const S& s) {
  return {s.speed_mps, s.accel_mps2, s.jerk_mps3, s.yaw_rate_radps, s.distance_m};
}

}  // namespace

const char* driver_name(Driver driver) {
  return driver == Driver::kSumo ? "sumo" : "swarmdrive";
}

Summary run_cosimulation(const Scenario& scenario, const RunOptions& options) {
  PhaseTimer timer(Phase::kStartup);
  if (options.driver == Driver::kSumo && options.snapshot_every > 0) {
    throw InputError(
        "--snapshot-every: needs --driver swarmdrive (SUMO's driver makes no plan to dump)");
  }
  check_net_file(scenario);
  prepare_out_dir(options);
  Recorder recorder(options.out_dir);
  StartupCleanup cleanup(options.out_dir);
  Summary summary;
  summary.scenario = scenario.name;
  summary.seed = scenario.seed;
  summary.driver = driver_name(options.driver);
  summary.swarmdrive_version = SWARMDRIVE_VERSION;
  summary.sumo_version = sumo::Bridge::sumo_version();
  summary.outcome = "completed";
  SignalGuard signals;
  Stats stats;
  SafetyMonitor monitor;
  OffNetworkWatch off_network(std::cerr);

  auto finish = [&](const std::string& outcome, const std::string& message) {
    timer.enter(Phase::kRecord);
    summary.outcome = outcome;
    summary.message = message;
    summary.collisions = monitor.collisions();
    summary.min_clearance_m = monitor.min_clearance_m() >= kNoClearance_m
                                  ? std::numeric_limits<double>::quiet_NaN()
                                  : monitor.min_clearance_m();
    summary.events = monitor.events();
    summary.distance_m = stats.distance_m;
    summary.mean_speed_mps = stats.driven_s > 0.0 ? stats.distance_m / stats.driven_s : 0.0;
    summary.max_abs_accel_mps2 = stats.max_abs_accel;
    summary.rms_jerk_mps3 = stats.samples > 0 ? std::sqrt(stats.sum_jerk2 / stats.samples) : 0.0;
    summary.off_network_cycles = off_network.cycles();
    summary.wall_s = timer.lap();
    summary.timing_s = timer.seconds();
    recorder.write_summary(summary);
    return summary;
  };

  std::vector<std::string> args = scenario.sumo_args(options.out_dir);
  if (options.fcd) {
    args.insert(args.end(), {"--fcd-output", (fs::path(options.out_dir) / "fcd.xml").string()});
  }
  sumo::Bridge::Options bridge_options;
  bridge_options.args = args;
  bridge_options.gui = options.gui;
  if (options.gui) {  // a view big enough for the whole horizon (screenshots have this size)
    bridge_options.args.insert(bridge_options.args.end(), {"--window-size", "1280,800"});
  }
  // A start that fails is SUMO rejecting the scenario's files (malformed XML, unknown edges,
  // ...): invalid input, named by SUMO's message ("In file ...") and the scenario.
  std::unique_ptr<sumo::Bridge> started;
  {
    StartupStderr startup_stderr;
    try {
      started = sumo::open_bridge(bridge_options);
    } catch (const SimulationError& e) {
      const std::string log = (fs::path(options.out_dir) / "sumo.log").string();
      startup_stderr.finish(log);
      const std::string prefix = "sumo: Simulation::start failed: ";
      const std::string what = e.what();
      if (what.rfind(prefix, 0) != 0) throw;
      throw InputError(scenario.file +
                       ": SUMO rejected the input files: " + one_line(what.substr(prefix.size())));
    }
  }
  sumo::Bridge& bridge = *started;
  check_ego_in_routes(scenario);

  planner::Planner planner(scenario.planner);
  const planner::Options& popt = planner.options();
  sumo::WorldOptions world_options;
  world_options.prediction_steps = popt.controls();
  world_options.prediction_dt_s = popt.dt_s;
  world_options.desired_speed_mps = scenario.desired_speed_mps;
  sumo::WorldBuilder world(bridge, world_options);

  // --- Wait for the ego to depart.
  const std::string& ego_id = scenario.ego_id;
  while (!bridge.has_vehicle(ego_id)) {
    if (bridge.time_s() >= scenario.duration_s) {
      throw InputError(scenario.file + ": ego.id '" + ego_id + "' did not depart within the " +
                       format_number(scenario.duration_s) + " s of the run");
    }
    if (bridge.min_expected_vehicles() == 0 && bridge.time_s() > 0.0) {
      throw InputError(scenario.file + ": ego.id '" + ego_id +
                       "' is not in the route files (no such vehicle will depart)");
    }
    bridge.step();
  }
  const double step = bridge.step_length_s();
  const double depart_s = bridge.time_s();
  EgoDriver ego(options.driver, bridge.vehicle(ego_id), popt.dt_s, step, depart_s);
  // The baseline leaves the ego to SUMO's car-following and lane-changing (its vType).
  if (ego.planner_drives()) bridge.take_over(ego_id);
  cleanup.disarm();
  bridge.subscribe_neighbours(ego_id, world_options.neighbour_radius_m);
  summary.goal_reached = false;
  NeighbourLaneVisibility neighbour_lanes(scenario.lateral_resolution_m > 0.0);
  // --gui: the swarms and the chosen trajectory drawn into sumo-gui (charged to the SUMO phase).
  std::optional<GuiOverlay> overlay;
  if (options.gui) {
    GuiOverlayOptions gui_options;
    gui_options.screenshot_dir = options.screenshots_dir;
    gui_options.screenshot_every = options.screenshot_every;
    overlay.emplace(bridge, ego_id, gui_options);
  }
  OppositeLanePassing opposite_lane;

  // --- The loop: snapshot → plan → move → step → check → record.
  int cycle = 0;
  world::Snapshot snapshot;
  // Whether SUMO lists the ego: known after the departure wait, then read once after every step
  // (Vehicle::getIDList is the whole vehicle list: not twice per cycle).
  bool ego_in_sim = true;
  // A SUMO failure mid-run ends the run with what has been recorded so far (exit code 3).
  try {
    while (bridge.time_s() < scenario.duration_s - 1e-9) {
      timer.enter(Phase::kSumo);
      if (g_signal.load() != 0) {
        return finish("interrupted", "signal " + std::to_string(g_signal.load()));
      }
      if (!ego_in_sim) {
        return finish("ego_lost", "the ego left the simulation at t = " +
                                      std::to_string(bridge.time_s()) + " s");
      }
      timer.enter(Phase::kWorld);
      snapshot = world.build(ego.track());

      // The planner drives: plan, follow the plan to the next step and hand the pose to SUMO.
      std::optional<planner::Plan> plan;
      StepMotion moved;
      if (ego.planner_drives()) {
        timer.enter(Phase::kPlan);
        const bool dump = options.snapshot_every > 0 && cycle % options.snapshot_every == 0;
        plan = planner.plan(snapshot, dump || overlay.has_value());
        if (dump) {
          timer.enter(Phase::kRecord);
          write_cycle_dump(options.out_dir, cycle, snapshot, *plan);
          timer.enter(Phase::kPlan);
        }
        summary.plan_ms.push_back(plan->wall_ms);
        summary.fallback_cycles += plan->status == planner::PlanStatus::kFallback ? 1 : 0;
        summary.budget_exceeded_cycles += plan->budget_exceeded ? 1 : 0;
        const EgoMotion::Step next = ego.planned().advance(*plan, bridge.time_s() + step);
        moved = motion_of(next);
        // keepRoute 3: the ego stays mapped onto its route's lanes, inside junctions too (2 would
        // re-map it onto crossing lanes and rewrite its route, docs/sumo_bridge.md); 2 only while
        // it passes in the opposite lane, so that oncoming traffic sees it there.
        const EgoMotion& planned = ego.planned();
        const geometry::Vec2 centre = geometry::to_world(
            planned.pose(), geometry::Vec2(planned.shape().centre_offset_m(), 0.0));
        timer.enter(Phase::kSumo);
        const OppositeLanePassing::Placement placement =
            opposite_lane.place(bridge, world, snapshot, centre, planned.shape().width_m);
        bridge.move_ego(ego_id, next.front, next.speed_mps, placement.keep_route,
                        placement.edge_hint, placement.lane_hint);
        if (overlay) {
          overlay->draw(snapshot, *plan, cycle);
        }
      }

      timer.enter(Phase::kSumo);
      bridge.step();
      ++cycle;
      const double now_s = bridge.time_s();
      if (ego.planner_drives()) opposite_lane.after_step(bridge, world, ego_id);
      // SUMO's view of the ego after the step ("" lane: off the network).
      std::optional<sumo::VehicleInfo> sumo_ego;
      ego_in_sim = bridge.has_vehicle(ego_id);
      if (ego_in_sim) sumo_ego = bridge.vehicle(ego_id);
      if (ego.planner_drives()) {
        if (sumo_ego && neighbour_lanes.update(bridge, *sumo_ego, ego.planned().shape().width_m)) {
          sumo_ego = bridge.vehicle(ego_id);  // re-inserted onto the neighbour lane
        }
      } else {
        if (!sumo_ego) {  // SUMO's driver ended its trip (arrived) before the goal was seen
          return finish("ego_lost",
                        "the ego left the simulation at t = " + std::to_string(now_s) + " s");
        }
        moved = motion_of(ego.observe(*sumo_ego, now_s));
      }
      if (sumo_ego) off_network.update(ego_id, sumo_ego->lane_id, now_s);

      timer.enter(Phase::kOther);
      stats.distance_m += moved.distance_m;
      stats.driven_s += step;
      stats.max_abs_accel = std::max(stats.max_abs_accel, std::abs(moved.accel_mps2));
      stats.sum_jerk2 += moved.jerk_mps3 * moved.jerk_mps3;
      ++stats.samples;

      // Independent safety check at the new time: exact footprints against every neighbour.
      timer.enter(Phase::kSumo);
      const std::vector<sumo::VehicleInfo> neighbours = bridge.neighbours(ego_id);
      timer.enter(Phase::kSafety);
      std::vector<std::pair<std::string, world::Polygon>> others;
      others.reserve(neighbours.size());
      for (const sumo::VehicleInfo& v : neighbours) others.emplace_back(v.id, footprint_of(v));
      const auto events = monitor.check(now_s, ego.footprint(), others, snapshot.area.rings);
      const double clearance = monitor.step_min_clearance_m();

      timer.enter(Phase::kRecord);
      CycleRecord row;
      row.time_s = now_s;
      row.x = ego.pose().x;
      row.y = ego.pose().y;
      row.yaw_rad = ego.pose().yaw_rad;
      row.speed_mps = moved.speed_mps;
      row.accel_mps2 = moved.accel_mps2;
      row.jerk_mps3 = moved.jerk_mps3;
      row.yaw_rate_radps = moved.yaw_rate_radps;
      row.plan = plan ? &*plan : nullptr;
      row.min_clearance_m = clearance >= kNoClearance_m ? -1.0 : clearance;
      // Stop lines are the planner's maneuver layer: the baseline's column stays empty.
      if (ego.planner_drives() && snapshot.mode.stop_line) {
        row.stop_line = snapshot.mode.stop_line->reason;
      }
      row.obstacles = static_cast<int>(snapshot.obstacles.size());
      recorder.record(row);
      summary.cycles = cycle;
      summary.sim_time_s = now_s;

      timer.enter(Phase::kOther);
      if (!events.empty() && options.stop_on_violation) {
        return finish(events.front().kind, "stopped on violation at t = " +
                                               std::to_string(events.front().time_s) + " s");
      }
      if (!scenario.goal_edge.empty() && sumo_ego &&
          goal_reached(bridge, *sumo_ego, scenario.goal_edge)) {
        summary.goal_reached = true;
        summary.travel_time_s = now_s - depart_s;
        break;
      }
    }
  } catch (const SimulationError& e) {
    return finish("simulation_error", e.what());
  }
  std::string outcome = "completed";
  for (const SafetyEvent& e : monitor.events()) {
    outcome = e.kind;  // collision or left_driving_area
    if (e.kind == "collision") {
      break;
    }
  }
  return finish(outcome, summary.goal_reached ? "goal reached" : "duration reached");
}

}  // namespace swarmdrive::sim
