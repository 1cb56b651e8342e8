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
using Clock = std::chrono::steady_clock;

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

}  // namespace

Summary run_cosimulation(const Scenario& scenario, const RunOptions& options) {
  const Clock::time_point wall0 = Clock::now();
  check_net_file(scenario);
  prepare_out_dir(options);
  Recorder recorder(options.out_dir);
  StartupCleanup cleanup(options.out_dir);
  Summary summary;
  summary.scenario = scenario.name;
  summary.seed = scenario.seed;
  summary.swarmdrive_version = SWARMDRIVE_VERSION;
  summary.sumo_version = sumo::Bridge::sumo_version();
  summary.outcome = "completed";
  SignalGuard signals;
  Stats stats;
  SafetyMonitor monitor;

  auto finish = [&](const std::string& outcome, const std::string& message) {
    summary.outcome = outcome;
    summary.message = message;
    summary.collisions = monitor.collisions();
    summary.min_clearance_m =
        monitor.min_clearance_m() >= kNoClearance_m ? -1.0 : monitor.min_clearance_m();
    summary.distance_m = stats.distance_m;
    summary.mean_speed_mps = stats.driven_s > 0.0 ? stats.distance_m / stats.driven_s : 0.0;
    summary.max_abs_accel_mps2 = stats.max_abs_accel;
    summary.rms_jerk_mps3 = stats.samples > 0 ? std::sqrt(stats.sum_jerk2 / stats.samples) : 0.0;
    summary.wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();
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
  // A start that fails is SUMO rejecting the scenario's files (malformed XML, unknown edges,
  // ...): invalid input, named by SUMO's message ("In file ...") and the scenario.
  std::optional<sumo::Bridge> started;
  {
    StartupStderr startup_stderr;
    try {
      started.emplace(bridge_options);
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
  const sumo::VehicleInfo first = bridge.vehicle(ego_id);
  EgoMotion ego(first, popt.dt_s, bridge.step_length_s(), bridge.time_s());
  bridge.take_over(ego_id);
  cleanup.disarm();
  bridge.subscribe_neighbours(ego_id, world_options.neighbour_radius_m);
  summary.goal_reached = false;
  NeighbourLaneVisibility neighbour_lanes(scenario.lateral_resolution_m > 0.0);
  OppositeLanePassing opposite_lane;

  // --- The loop: snapshot → plan → move → step → check → record.
  int cycle = 0;
  const double step = bridge.step_length_s();
  world::Snapshot snapshot;
  // A SUMO failure mid-run ends the run with what has been recorded so far (exit code 3).
  try {
    while (bridge.time_s() < scenario.duration_s - 1e-9) {
      if (g_signal.load() != 0) {
        return finish("interrupted", "signal " + std::to_string(g_signal.load()));
      }
      if (!bridge.has_vehicle(ego_id)) {
        return finish("ego_lost", "the ego left the simulation at t = " +
                                      std::to_string(bridge.time_s()) + " s");
      }
      snapshot = world.build(ego.track());
      const planner::Plan plan =
          planner.plan(snapshot, options.snapshot_every > 0 && cycle % options.snapshot_every == 0);
      if (options.snapshot_every > 0 && cycle % options.snapshot_every == 0) {
        write_cycle_dump(options.out_dir, cycle, snapshot, plan);
      }
      summary.plan_ms.push_back(plan.wall_ms);
      summary.fallback_cycles += plan.status == planner::PlanStatus::kFallback ? 1 : 0;

      // Follow the plan to the next step and hand the pose to SUMO.
      const EgoMotion::Step moved = ego.advance(plan, bridge.time_s() + step);
      // keepRoute 3: the ego stays mapped onto its route's lanes, inside junctions too (2 would
      // re-map it onto crossing lanes and rewrite its route, docs/sumo_bridge.md); 2 only while
      // it passes in the opposite lane, so that oncoming traffic sees it there.
      const geometry::Vec2 centre =
          geometry::to_world(ego.pose(), geometry::Vec2(ego.shape().centre_offset_m(), 0.0));
      const OppositeLanePassing::Placement placement =
          opposite_lane.place(bridge, world, snapshot, centre, ego.shape().width_m);
      bridge.move_ego(ego_id, moved.front, moved.speed_mps, placement.keep_route,
                      placement.edge_hint, placement.lane_hint);
      bridge.step();
      opposite_lane.after_step(bridge, world, ego_id);
      if (bridge.has_vehicle(ego_id)) {
        neighbour_lanes.update(bridge, bridge.vehicle(ego_id), ego.shape().width_m);
      }
      ++cycle;

      stats.distance_m += moved.distance_m;
      stats.driven_s += step;
      stats.max_abs_accel = std::max(stats.max_abs_accel, std::abs(moved.accel_mps2));
      stats.sum_jerk2 += moved.jerk_mps3 * moved.jerk_mps3;
      ++stats.samples;

      // Independent safety check at the new time: exact footprints against every neighbour.
      std::vector<std::pair<std::string, world::Polygon>> others;
      for (const sumo::VehicleInfo& v : bridge.neighbours(ego_id)) {
        others.emplace_back(v.id, footprint_of(v));
      }
      const world::Polygon ego_poly = ego.footprint();
      const auto events = monitor.check(bridge.time_s(), ego_poly, others, snapshot.area.rings);
      const double clearance = monitor.step_min_clearance_m();

      CycleRecord row;
      row.time_s = bridge.time_s();
      row.x = ego.pose().x;
      row.y = ego.pose().y;
      row.yaw_rad = ego.pose().yaw_rad;
      row.speed_mps = moved.speed_mps;
      row.accel_mps2 = moved.accel_mps2;
      row.jerk_mps3 = moved.jerk_mps3;
      row.yaw_rate_radps = moved.yaw_rate_radps;
      row.plan = &plan;
      row.min_clearance_m = clearance >= kNoClearance_m ? -1.0 : clearance;
      row.stop_line = snapshot.mode.stop_line ? snapshot.mode.stop_line->reason : std::string();
      row.obstacles = static_cast<int>(snapshot.obstacles.size());
      recorder.record(row);
      summary.cycles = cycle;
      summary.sim_time_s = bridge.time_s();

      if (!events.empty() && options.stop_on_violation) {
        return finish(events.front().kind, "stopped on violation at t = " +
                                               std::to_string(events.front().time_s) + " s");
      }
      if (!scenario.goal_edge.empty() && bridge.has_vehicle(ego_id)) {
        const sumo::VehicleInfo v = bridge.vehicle(ego_id);
        if (goal_reached(bridge, v, scenario.goal_edge)) {
          summary.goal_reached = true;
          break;
        }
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
