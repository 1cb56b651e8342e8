#pragma once
// The co-simulation's loop in a test (snapshot → plan → move the ego along the plan → SUMO step,
// or SUMO's own driver as `run --driver sumo`) with the independent safety monitor, on a net
// netconvert builds from plain XML in a scratch dir of the test's own: for the real-SUMO tests
// of the world builder under either driver (lane changes, sharp turns, ramps).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "swarmdrive/planner/planner.hpp"
#include "swarmdrive/sim/ego_driver.hpp"
#include "swarmdrive/sim/ego_motion.hpp"
#include "swarmdrive/sim/observed_motion.hpp"
#include "swarmdrive/sim/outcome.hpp"
#include "swarmdrive/sim/safety_monitor.hpp"
#include "swarmdrive/sumo/bridge.hpp"
#include "swarmdrive/sumo/world_builder.hpp"

namespace swarmdrive::sim::test {

namespace fs = std::filesystem;

/// A scratch dir (named after the running test) with `files` (name → text) and the net
/// netconvert builds from them with `netconvert_args` (run inside the dir, output net.xml).
class NetconvertNet {
 public:
  NetconvertNet(const std::string& prefix,
                const std::vector<std::pair<std::string, std::string>>& files,
                const std::string& netconvert_args) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           (prefix + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    for (const auto& [name, text] : files) std::ofstream(dir_ / name) << text;
    const std::string cmd = "cd '" + dir_.string() + "' && netconvert " + netconvert_args +
                            " -o net.xml > netconvert.log 2>&1";
    ok_ = std::system(cmd.c_str()) == 0 && fs::exists(dir_ / "net.xml");
  }
  ~NetconvertNet() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  NetconvertNet(const NetconvertNet&) = delete;
  NetconvertNet& operator=(const NetconvertNet&) = delete;
  bool ok() const { return ok_; }

  /// A SUMO run (50 ms steps, collisions only warned) on the net with this <routes> file text and
  /// `extra` SUMO arguments.
  std::unique_ptr<sumo::Bridge> start(const std::string& routes_xml,
                                      const std::vector<std::string>& extra = {}) const {
    const fs::path routes = dir_ / "routes.rou.xml";
    std::ofstream(routes) << routes_xml;
    std::vector<std::string> args{"-n",
                                  (dir_ / "net.xml").string(),
                                  "-r",
                                  routes.string(),
                                  "--step-length",
                                  "0.05",
                                  "--no-step-log",
                                  "--no-warnings",
                                  "--collision.action",
                                  "warn"};
    args.insert(args.end(), extra.begin(), extra.end());
    return sumo::open_bridge(sumo::Bridge::Options{args, false});
  }

 private:
  fs::path dir_;
  bool ok_ = false;
};

/// How a drive ended.
struct Drive {
  bool reached = false;  ///< the goal predicate held
  bool arrived = false;  ///< SUMO no longer lists the ego (it arrived at its route's end)
  double end_time_s = 0.0;
  double distance_m = 0.0;        ///< driven by the ego
  int collisions = 0;             ///< the safety monitor's collision episodes
  int area_exits = 0;             ///< ... and its exits from the driving area
  std::set<std::string> lanes;    ///< every lane SUMO had the ego on
  std::string lane_sequence;      ///< ... in driving order, " a b c"
  std::set<std::string> targets;  ///< every target lane of the world builder
  std::string events;             ///< the safety events, kind@time (lane, front pose, overlap)
  std::string last_lane;          ///< SUMO's lane of the ego at the end
  double last_pos_m = 0.0;        ///< ... and its position there (m)
};

inline std::string describe(const Drive& d) {
  std::string s = "t = " + std::to_string(d.end_time_s) + " s, " + std::to_string(d.distance_m) +
                  " m, last on " + d.last_lane + " at " + std::to_string(d.last_pos_m) +
                  " m, lanes:";
  for (const std::string& l : d.lanes) s += " " + l;
  s += "; targets:";
  for (const std::string& l : d.targets) s += " " + l;
  return s + "; events:" + d.events;
}

/// The co-simulation's loop with the planner's default options and world options `wo` (its
/// prediction steps set to the planner's), for at most `duration_s` of simulated time or until
/// `reached` holds for SUMO's view of the ego (or SUMO no longer lists it); `each_step` (if any)
/// sees that view after every SUMO step. `driver`: the planner drives (SUMO's control of the ego
/// taken over, the ego moved along each plan: EgoMotion) or SUMO's own driver does (the ego
/// observed: ObservedMotion); either way the world builder builds every step's snapshot and the
/// safety monitor checks the ego's footprint after the step against its area.
inline Drive drive(sumo::Bridge& b, sumo::WorldOptions wo, double duration_s,
                   const std::function<bool(const sumo::VehicleInfo&)>& reached,
                   const std::function<void(const sumo::VehicleInfo&)>& each_step = {},
                   Driver driver = Driver::kSwarmdrive) {
  while (!b.has_vehicle("ego")) b.step();
  const bool planned = driver == Driver::kSwarmdrive;
  if (planned) b.take_over("ego");
  planner::Options popt;
  planner::Planner planner(popt);
  wo.prediction_steps = popt.controls();
  wo.prediction_dt_s = popt.dt_s;
  sumo::WorldBuilder world(b, wo);
  const double step = b.step_length_s();
  std::optional<EgoMotion> moved;      // the planner's ego
  std::optional<ObservedMotion> seen;  // SUMO's
  if (planned) {
    moved.emplace(b.vehicle("ego"), popt.dt_s, step, b.time_s());
  } else {
    seen.emplace(b.vehicle("ego"), popt.dt_s, step, b.time_s());
  }
  SafetyMonitor monitor;
  Drive out;
  const double t_end = b.time_s() + duration_s;
  while (b.time_s() < t_end) {
    const world::Snapshot snap = world.build(planned ? moved->track() : seen->track());
    out.targets.insert(world.last_stats().ego_lane);
    if (planned) {
      const planner::Plan plan = planner.plan(snap);
      const EgoMotion::Step next = moved->advance(plan, b.time_s() + step);
      out.distance_m += next.distance_m;
      b.move_ego("ego", next.front, next.speed_mps, 3);
    }
    b.step();
    if (!b.has_vehicle("ego")) {
      out.arrived = true;
      break;
    }
    const sumo::VehicleInfo v = b.vehicle("ego");
    if (!planned) out.distance_m += seen->observe(v, b.time_s()).distance_m;
    if (each_step) each_step(v);
    out.lanes.insert(v.lane_id);
    if (v.lane_id != out.last_lane) out.lane_sequence += " " + v.lane_id;
    out.last_lane = v.lane_id;
    out.last_pos_m = v.lane_pos_m;
    std::vector<std::pair<std::string, world::Polygon>> others;
    for (const sumo::VehicleInfo& o : b.neighbours("ego"))
      others.emplace_back(o.id, footprint_of(o));
    const world::Polygon own = planned ? moved->footprint() : seen->footprint();
    for (const SafetyEvent& e : monitor.check(b.time_s(), own, others, snap.area.rings)) {
      out.events += " " + std::string(outcome_name(e.kind)) + "@" + std::to_string(e.time_s) +
                    " (" + v.lane_id + " at x " + std::to_string(v.front.x) + ", y " +
                    std::to_string(v.front.y) + ", yaw " + std::to_string(v.front.yaw_rad) + ", " +
                    std::to_string(e.overlap_m2) + " m2)";
    }
    if (reached(v)) {
      out.reached = true;
      break;
    }
  }
  out.end_time_s = b.time_s();
  out.collisions = monitor.collisions();
  for (const SafetyEvent& e : monitor.events())
    out.area_exits += e.kind == Outcome::kLeftDrivingArea;
  return out;
}

/// The goal predicate: SUMO has the ego more than `past_m` into a lane of `edge`.
inline std::function<bool(const sumo::VehicleInfo&)> into_edge(const std::string& edge,
                                                               double past_m = 30.0) {
  return [edge, past_m](const sumo::VehicleInfo& v) {
    return v.lane_id.rfind(edge + "_", 0) == 0 && v.lane_pos_m > past_m;
  };
}

}  // namespace swarmdrive::sim::test
