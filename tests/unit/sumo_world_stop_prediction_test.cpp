// Obstacle prediction before a red light and behind a queue, with real SUMO (issue 12, random
// network seed 4: the ego followed t14 into a red light's queue; t14 braked behind the queue, was
// predicted to drive on at constant speed through the red, and the ego ran into it at 68.55 s).
// SUMO's vehicles stop at red lights and behind the vehicle ahead; the world builder must predict
// them so. Each case has its control: the same check fails with a green light, or with
// WorldOptions::predict_stops = false (the constant-speed prediction of before the fix).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "sumo_test_run.hpp"
#include "swarmdrive/sumo/bridge.hpp"
#include "swarmdrive/sumo/world_builder.hpp"

namespace swarmdrive::sumo {
namespace {

namespace fs = std::filesystem;
using test::find_obstacle;
using test::SumoRun;
using test::track_of;

/// urban_grid: W1_J01_0 runs east from x = −100 to its end (the stop line of signal J01) at
/// x = −7.25; the route goes straight on to J01_J11.
constexpr double kLaneEndX = -7.25;
constexpr double kHalfLength = 2.25;  // test::kTypes' cars are 4.5 m long

/// An additional file that gives signal J01 a program with every link `state` (SUMO runs the
/// program loaded last), after `first_s` s of `first` (if > 0).
std::string signal_program(char state, double first_s = 0.0, char first = 'G') {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path p = fs::temp_directory_path() / ("swarmdrive_tls_" + std::string(info->name()) +
                                                  "_" + std::to_string(::getpid()) + ".add.xml");
  std::ofstream out(p);
  out << "<additional><tlLogic id=\"J01\" type=\"static\" programID=\"test\" "
         "offset=\"0\">";
  if (first_s > 0.0) {
    out << "<phase duration=\"" << first_s << "\" state=\"" << std::string(14, first) << "\"/>";
  }
  out << "<phase duration=\"1000\" state=\"" << std::string(14, state)
      << "\"/></tlLogic></additional>\n";
  return p.string();
}

std::string vehicle(const std::string& id, const std::string& type, double pos, double speed) {
  return "<vehicle id=\"" + id + "\" type=\"" + type + "\" route=\"r\" depart=\"0\" " +
         "departLane=\"0\" departPos=\"" + std::to_string(pos) + "\" departSpeed=\"" +
         std::to_string(speed) + "\"/>";
}

/// SUMO drives the others for `steps` steps while the ego (taken over) stands where it is.
void hold_ego(Bridge& b, int steps) {
  const VehicleInfo start = b.vehicle("ego");
  for (int i = 0; i < steps; ++i) {
    b.move_ego("ego", start.front, 0.0, 3);
    b.step();
  }
}

/// One step, the ego taken over at the start of W1_J01, hold_ego for `steps`, then the world
/// builder's snapshot.
world::Snapshot snapshot_after(SumoRun& run, int steps, const WorldOptions& options) {
  Bridge& b = run.bridge();
  b.step();
  b.take_over("ego");
  hold_ego(b, steps);
  WorldBuilder wb(b, options);
  EgoTrack ego = track_of(b, "ego");
  ego.speed_mps = 0.0;
  return wb.build(ego);
}

const std::string kRoute = R"(<route id="r" edges="W1_J01 J01_J11"/>)";

/// Front bumper x of an east-heading obstacle's predicted pose k.
double front_x(const world::Obstacle& o, std::size_t k) {
  return o.predicted[k].x + kHalfLength;
}

struct Approach {
  world::Obstacle lead;
  double speed_mps = 0.0;
  double sumo_front_x = 0.0;  ///< where SUMO's car really is at the horizon's end
};

/// A car at 10 m/s, 50 m before signal J01 whose links all show `state`.
Approach approach(char state, const WorldOptions& options) {
  const std::string tls = signal_program(state);
  SumoRun run("urban_grid",
              kRoute + vehicle("ego", "ego_type", 5.0, 0.0) + vehicle("lead", "car", 40.0, 10.0),
              {"-a", tls});
  fs::remove(tls);  // read at the start
  const world::Snapshot snap = snapshot_after(run, 1, options);
  const world::Obstacle* o = find_obstacle(snap, "lead");
  EXPECT_NE(o, nullptr);
  const double v = run.bridge().vehicle("lead").speed_mps;
  hold_ego(run.bridge(), 150);  // 7.5 s: the prediction horizon
  const VehicleInfo later = run.bridge().vehicle("lead");
  return {o != nullptr ? *o : world::Obstacle{}, v, later.front.x};
}

TEST(SumoStopPrediction, CarApproachingARedLightIsPredictedToStopBeforeIt) {
  const Approach a = approach('r', WorldOptions{});
  ASSERT_EQ(a.lead.predicted.size(), 26U);
  ASSERT_GT(a.speed_mps, 9.0);
  ASSERT_LT(front_x(a.lead, 0), kLaneEndX - 40.0);
  // It stands before the stop line within the horizon (7.5 s), close to it, never beyond it.
  for (std::size_t k = 0; k < a.lead.predicted.size(); ++k) {
    EXPECT_LE(front_x(a.lead, k), kLaneEndX) << "step " << k;
  }
  // Braking uniformly to the line (~1.2 m/s²) it is down to below a third of its speed at the
  // horizon's end; SUMO's car, braking later and harder, stands at the line by then, close to
  // the prediction.
  EXPECT_GT(front_x(a.lead, 25), kLaneEndX - 6.0);
  EXPECT_LT(a.lead.predicted[25].x - a.lead.predicted[24].x, 0.3 * a.speed_mps / 3.0);
  EXPECT_LE(a.sumo_front_x, kLaneEndX);
  EXPECT_NEAR(a.sumo_front_x, front_x(a.lead, 25), 5.0);
  // It brakes: every step covers less than the one before it, until it stands.
  for (std::size_t k = 2; k < a.lead.predicted.size(); ++k) {
    const double dx = a.lead.predicted[k].x - a.lead.predicted[k - 1].x;
    const double dx0 = a.lead.predicted[k - 1].x - a.lead.predicted[k - 2].x;
    EXPECT_LE(dx, dx0 + 1e-9) << "step " << k;
  }
}

TEST(SumoStopPrediction, ControlGreenLightIsDrivenThroughAtConstantSpeed) {
  const Approach a = approach('G', WorldOptions{});
  ASSERT_EQ(a.lead.predicted.size(), 26U);
  EXPECT_GT(front_x(a.lead, 25), kLaneEndX + 20.0);
  EXPECT_NEAR(a.lead.predicted[25].x - a.lead.predicted[24].x, a.speed_mps * 0.3, 0.05);
  EXPECT_GT(a.sumo_front_x, kLaneEndX);  // SUMO's car drove through as well
}

TEST(SumoStopPrediction, ControlWithoutStopPredictionTheCarRunsTheRedLight) {
  WorldOptions o;
  o.predict_stops = false;
  const Approach a = approach('r', o);
  ASSERT_EQ(a.lead.predicted.size(), 26U);
  EXPECT_GT(front_x(a.lead, 25), kLaneEndX + 20.0);  // the seed-4 prediction: on through the red
  EXPECT_LE(a.sumo_front_x, kLaneEndX);              // while SUMO's car stops before it
}

/// The lead car (10 m/s from 40 m) when J01 turns `state` after `green_s` s of green, and where
/// SUMO has it 2 s later.
struct YellowCase {
  world::Obstacle lead;
  double sumo_front_x = 0.0;
};
YellowCase signal_after(char state, double green_s) {
  const std::string tls = signal_program(state, green_s);
  SumoRun run("urban_grid",
              kRoute + vehicle("ego", "ego_type", 5.0, 0.0) + vehicle("lead", "car", 40.0, 10.0),
              {"-a", tls});
  fs::remove(tls);
  const world::Snapshot snap =
      snapshot_after(run, static_cast<int>(std::lround(green_s / 0.05)), WorldOptions{});
  const world::Obstacle* o = find_obstacle(snap, "lead");
  EXPECT_NE(o, nullptr);
  hold_ego(run.bridge(), 40);
  return {o != nullptr ? *o : world::Obstacle{}, run.bridge().vehicle("lead").front.x};
}
YellowCase yellow_after(double green_s) {
  return signal_after('y', green_s);
}

TEST(SumoStopPrediction, YellowTooCloseToStopIsDrivenThrough) {
  // Yellow with the front ~6 m before the line at 10 m/s: stopping needs ~8 m/s², more than SUMO's
  // 4.5; SUMO drives on, and so does the prediction.
  const YellowCase y = yellow_after(4.5);
  ASSERT_EQ(y.lead.predicted.size(), 26U);
  ASSERT_LT(front_x(y.lead, 0), kLaneEndX);
  ASSERT_GT(front_x(y.lead, 0), kLaneEndX - 10.0);
  EXPECT_GT(front_x(y.lead, 25), kLaneEndX + 20.0);
  EXPECT_GT(y.sumo_front_x, kLaneEndX);
}

TEST(SumoStopPrediction, YellowWithRoomToStopIsPredictedToStop) {
  // Yellow ~30 m before the line: SUMO's car stops, and so does the prediction.
  const YellowCase y = yellow_after(2.0);
  ASSERT_EQ(y.lead.predicted.size(), 26U);
  ASSERT_LT(front_x(y.lead, 0), kLaneEndX - 25.0);
  for (std::size_t k = 0; k < y.lead.predicted.size(); ++k) {
    EXPECT_LE(front_x(y.lead, k), kLaneEndX) << "step " << k;
  }
  EXPECT_LE(y.sumo_front_x, kLaneEndX);
}

TEST(SumoStopPrediction, RedTooCloseForComfortIsStillPredictedToStop) {
  // Red with the front ~9 m before the line at 10 m/s: stopping needs ~6 m/s², more than the 4.5
  // of a yellow, but at a red SUMO's car brakes up to its emergency decel (9) and stops (corpus
  // grid_2l_tls_turn_s22 d120, D3 at 137 s: a car predicted to run its red, the ego crossing on
  // green slowed to 2 m/s for it). The prediction stops it too.
  const YellowCase r = signal_after('r', 4.3);
  ASSERT_EQ(r.lead.predicted.size(), 26U);
  ASSERT_LT(front_x(r.lead, 0), kLaneEndX - 6.0);
  ASSERT_GT(front_x(r.lead, 0), kLaneEndX - 12.0);
  EXPECT_LE(r.sumo_front_x, kLaneEndX);  // SUMO's car stops before the line
  for (std::size_t k = 0; k < r.lead.predicted.size(); ++k) {
    EXPECT_LE(front_x(r.lead, k), kLaneEndX) << "step " << k;
  }
}

TEST(SumoStopPrediction, ControlRedTooCloseEvenForAnEmergencyStopIsDrivenThrough) {
  // Red with the front ~4 m before the line at 10 m/s (> 12 m/s² to stop): beyond
  // signal_red_stop_decel_mps2 (9), so the prediction drives it through. SUMO 1.15's car stops
  // even then (it brakes beyond its emergencyDecel at a red); the prediction stays on the safe
  // side there, as it was before for every red stop that needed more than 4.5 m/s².
  const YellowCase r = signal_after('r', 4.8);
  ASSERT_EQ(r.lead.predicted.size(), 26U);
  ASSERT_LT(front_x(r.lead, 0), kLaneEndX);
  ASSERT_GT(front_x(r.lead, 0), kLaneEndX - 5.0);
  EXPECT_LE(r.sumo_front_x, kLaneEndX);
  EXPECT_GT(front_x(r.lead, 25), kLaneEndX + 20.0);
}

struct Queue {
  world::Obstacle head;
  world::Obstacle second;
};

/// `head` stands at red signal J01; `second` comes up behind it at 10 m/s.
Queue queue(const WorldOptions& options) {
  const std::string tls = signal_program('r');
  SumoRun run("urban_grid",
              kRoute + vehicle("ego", "ego_type", 5.0, 0.0) + vehicle("second", "car", 30.0, 10.0) +
                  vehicle("head", "car", 91.0, 0.0),
              {"-a", tls});
  fs::remove(tls);
  const world::Snapshot snap = snapshot_after(run, 50, options);
  const VehicleInfo head = run.bridge().vehicle("head");
  const VehicleInfo second = run.bridge().vehicle("second");
  EXPECT_LT(head.speed_mps, 0.1);
  EXPECT_GT(second.speed_mps, 9.0);
  const world::Obstacle* h = find_obstacle(snap, "head");
  const world::Obstacle* s = find_obstacle(snap, "second");
  EXPECT_TRUE(h != nullptr && s != nullptr);
  if (h == nullptr || s == nullptr) return {};
  return {*h, *s};
}

TEST(SumoStopPrediction, CarBehindAQueueAtARedLightIsPredictedToStopBehindIt) {
  const Queue q = queue(WorldOptions{});
  ASSERT_EQ(q.second.predicted.size(), 26U);
  ASSERT_FALSE(q.head.predicted.empty());
  ASSERT_LT(front_x(q.second, 0), front_x(q.head, 0) - 30.0);
  // The follower's front stays behind the head's rear at every predicted step, and it stands.
  for (std::size_t k = 0; k < q.second.predicted.size(); ++k) {
    const double head_rear =
        q.head.predicted[std::min(k, q.head.predicted.size() - 1)].x - kHalfLength;
    EXPECT_LT(front_x(q.second, k), head_rear) << "step " << k;
  }
  EXPECT_GT(front_x(q.second, 25), q.head.predicted.back().x - kHalfLength - 4.0);
  EXPECT_NEAR(q.second.predicted[25].x, q.second.predicted[24].x, 1e-9);
}

TEST(SumoStopPrediction, ControlWithoutStopPredictionTheFollowerDrivesThroughTheQueue) {
  WorldOptions o;
  o.predict_stops = false;
  const Queue q = queue(o);
  ASSERT_EQ(q.second.predicted.size(), 26U);
  EXPECT_GT(front_x(q.second, 25), q.head.predicted.back().x + 20.0);
}

}  // namespace
}  // namespace swarmdrive::sumo
