// Lane choice (SUMO-free): invariants on random best-lane tables, then hand-built edges (a right
// lane that ends in an exit off the route, lane drops, a bus lane, overtaking, the hold).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "swarmdrive/road/lane_choice.hpp"

namespace swarmdrive::road {
namespace {

constexpr double kFar = 5000.0;  // a lane that goes on along the route beyond every look-ahead

LaneChoiceInput edge(std::vector<double> route_m, int current, double speed, double desired) {
  LaneChoiceInput in;
  for (double r : route_m) {
    LaneOption l;
    l.route_m = r;
    in.lanes.push_back(l);
  }
  in.current = current;
  in.speed_mps = speed;
  in.desired_speed_mps = desired;
  return in;
}

std::string describe(const LaneChoiceInput& in) {
  std::ostringstream os;
  os << "current " << in.current << " v " << in.speed_mps << " desired " << in.desired_speed_mps;
  for (std::size_t i = 0; i < in.lanes.size(); ++i) {
    const LaneOption& l = in.lanes[i];
    os << "\n  lane " << i << (l.allowed ? "" : " (not allowed)") << " route " << l.route_m
       << " leader " << l.leader_gap_m << "@" << l.leader_speed_mps << " follower "
       << l.follower_gap_m << "@" << l.follower_speed_mps;
  }
  return os.str();
}

/// A random edge of 1..5 lanes: permissions, route distances (short ones end within a few
/// hundred metres), traffic next to the ego, the ego's lane, speed and wish.
LaneChoiceInput random_edge(std::mt19937& rng) {
  std::uniform_int_distribution<int> lanes(1, 5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  LaneChoiceInput in;
  const int n = lanes(rng);
  for (int i = 0; i < n; ++i) {
    LaneOption l;
    l.allowed = u(rng) < 0.8;
    l.route_m = u(rng) < 0.5 ? kFar : 400.0 * u(rng) - 20.0;
    if (u(rng) < 0.5) {
      l.leader_gap_m = 120.0 * u(rng) - 10.0;
      l.leader_speed_mps = 35.0 * u(rng);
    }
    if (u(rng) < 0.5) {
      l.follower_gap_m = 80.0 * u(rng);
      l.follower_speed_mps = 35.0 * u(rng);
    }
    in.lanes.push_back(l);
  }
  in.current = std::uniform_int_distribution<int>(0, n - 1)(rng);
  in.speed_mps = 35.0 * u(rng);
  in.desired_speed_mps = 5.0 + 30.0 * u(rng);
  return in;
}

/// The lanes reachable from the current one without crossing a lane the ego may not drive.
std::vector<int> reachable(const LaneChoiceInput& in) {
  std::vector<int> out;
  const int n = static_cast<int>(in.lanes.size());
  for (int i = in.current - 1; i >= 0 && in.lanes[static_cast<std::size_t>(i)].allowed; --i) {
    out.push_back(i);
  }
  for (int i = in.current + 1; i < n && in.lanes[static_cast<std::size_t>(i)].allowed; ++i) {
    out.push_back(i);
  }
  return out;
}

TEST(LaneChoice, InvariantsOnRandomBestLaneTables) {
  const LaneChoiceOptions o;
  std::mt19937 rng(12);
  int route_changes = 0;
  int urgent_cases = 0;
  int urgent_waits = 0;
  for (int k = 0; k < 20000; ++k) {
    const LaneChoiceInput in = random_edge(rng);
    const LaneDecision d = choose_lane(in, o);
    const int n = static_cast<int>(in.lanes.size());
    const int c = in.current;
    const LaneOption& cur = in.lanes[static_cast<std::size_t>(c)];
    ASSERT_GE(d.target, 0) << describe(in);
    ASSERT_LT(d.target, n) << describe(in);
    ASSERT_LE(std::abs(d.target - c), 1) << "one lane per decision\n" << describe(in);
    const LaneOption& t = in.lanes[static_cast<std::size_t>(d.target)];
    const std::vector<int> reach = reachable(in);
    // The target allows the ego's vClass: it leaves a lane it may not drive whenever it can.
    if (cur.allowed || !reach.empty()) {
      ASSERT_TRUE(t.allowed) << describe(in);
    }
    if (!cur.allowed && !reach.empty()) {
      ASSERT_NE(d.target, c) << describe(in);
    }
    ASSERT_EQ(d.reason == LaneReason::kStay, d.target == c) << describe(in);
    // Short of the lane's end on the route: the target is the neighbour towards a lane that goes
    // on farther once that lane has an urgent gap (else the ego waits in its lane); a lane
    // change chosen so urgently always leaves SUMO's follower and the leader their room.
    bool better = false;
    for (int j : reach) {
      better = better ||
               in.lanes[static_cast<std::size_t>(j)].route_m > cur.route_m + o.route_tolerance_m;
    }
    if (cur.allowed && better && cur.route_m <= change_distance_m(o, in.speed_mps)) {
      ++urgent_cases;
      if (d.reason == LaneReason::kStay) {
        ++urgent_waits;
        continue;
      }
      ASSERT_EQ(d.reason, LaneReason::kRoute) << describe(in);
      ASSERT_GE(t.follower_gap_m, o.urgent_follower_gap_m) << describe(in);
      ASSERT_GE(t.leader_gap_m, o.urgent_leader_gap_m) << describe(in);
      bool towards = false;
      for (int j : reach) {
        towards = towards || ((j - c) * (d.target - c) > 0 &&
                              in.lanes[static_cast<std::size_t>(j)].route_m > cur.route_m);
      }
      ASSERT_TRUE(towards) << describe(in);
    }
    // A change the route does not need never goes to a lane that leaves the route sooner.
    if (d.reason == LaneReason::kKeepRight || d.reason == LaneReason::kOvertake) {
      const double look = std::max(o.lookahead_min_m, in.speed_mps * o.lookahead_time_s);
      ASSERT_GE(t.route_m,
                std::min(cur.route_m - o.route_tolerance_m, o.discretionary_margin * look))
          << describe(in);
      ASSERT_EQ(d.reason == LaneReason::kKeepRight, d.target == c - 1) << describe(in);
    }
    route_changes += d.reason == LaneReason::kRoute ? 1 : 0;
  }
  // The tables exercise the cases above (not a vacuous loop).
  EXPECT_GT(urgent_cases, 500);
  EXPECT_GT(urgent_waits, 50);
  EXPECT_GT(urgent_cases - urgent_waits, 250);
  EXPECT_GT(route_changes, 1000);
}

TEST(LaneChoice, KeepsRightWhenNothingForcesOtherwise) {
  const LaneChoiceOptions o;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> speed(0.0, 35.0);
  for (int k = 0; k < 2000; ++k) {
    const int n = 1 + k % 5;
    const int c = static_cast<int>(rng() % static_cast<unsigned>(n));
    const double v = speed(rng);
    const LaneChoiceInput in =
        edge(std::vector<double>(static_cast<std::size_t>(n), kFar), c, v, v + 2.0);
    const LaneDecision d = choose_lane(in, o);
    if (c == 0) {
      EXPECT_EQ(d.target, 0);
      EXPECT_EQ(d.reason, LaneReason::kStay);
    } else {
      EXPECT_EQ(d.target, c - 1) << describe(in);
      EXPECT_EQ(d.reason, LaneReason::kKeepRight);
    }
  }
}

TEST(LaneChoice, RightLaneEndingInAnExitOffTheRoute) {
  // A 3-lane motorway: lane 0 leads only to an off-ramp 250 m ahead, lanes 1 and 2 go on.
  const LaneChoiceOptions o;
  LaneChoiceInput in = edge({250.0, kFar, kFar}, 0, 25.0, 30.0);
  // 25 m/s: the look-ahead is 250 m: the change starts.
  EXPECT_EQ(choose_lane(in, o).target, 1);
  EXPECT_EQ(choose_lane(in, o).reason, LaneReason::kRoute);
  // Far from the exit the ego keeps its (rightmost) lane.
  in.lanes[0].route_m = 1500.0;
  EXPECT_EQ(choose_lane(in, o).target, 0);
  EXPECT_EQ(choose_lane(in, o).reason, LaneReason::kStay);
  // A car alongside in lane 1: it waits for a gap while there is room ...
  in.lanes[0].route_m = 200.0;
  in.lanes[1].leader_gap_m = -2.0;
  in.lanes[1].leader_speed_mps = 25.0;
  EXPECT_EQ(choose_lane(in, o).target, 0);
  // ... and, once the change is urgent (25 m/s · 3 s = 75 m), also while the car is alongside:
  // it waits in its lane, whose driving area ends at the exit, until the car is past ...
  in.lanes[0].route_m = 70.0;
  EXPECT_EQ(choose_lane(in, o).target, 0);
  // ... and then merges behind it with less room than a change that could wait.
  in.lanes[1].leader_gap_m = 2.0;
  EXPECT_EQ(choose_lane(in, o).target, 1);
  EXPECT_EQ(choose_lane(in, o).reason, LaneReason::kRoute);
  in.lanes[0].route_m = 200.0;
  EXPECT_EQ(choose_lane(in, o).target, 0) << "not urgent: the full gap is needed";
  // On lane 1 it does not keep right into the exit lane.
  LaneChoiceInput on1 = edge({400.0, kFar, kFar}, 1, 25.0, 30.0);
  EXPECT_EQ(choose_lane(on1, o).target, 1);
  on1.current = 2;  // ... but from lane 2 it keeps right to lane 1
  EXPECT_EQ(choose_lane(on1, o).target, 1);
  EXPECT_EQ(choose_lane(on1, o).reason, LaneReason::kKeepRight);
  // The ego starting at rest 90 m before the lane's end: the 100 m minimum look-ahead applies.
  const LaneChoiceInput slow = edge({90.0, kFar, kFar}, 0, 0.0, 30.0);
  EXPECT_EQ(choose_lane(slow, o).target, 1);
}

TEST(LaneChoice, RouteOnlyContinuesFromTheLeftmostLaneTwoChangesAway) {
  // A left turn from lane 2 only: from lane 0 it needs two changes, one per decision, started
  // twice as far ahead.
  const LaneChoiceOptions o;
  LaneChoiceInput in = edge({380.0, 380.0, kFar}, 0, 15.0, 15.0);  // look-ahead 150 m per change
  EXPECT_EQ(choose_lane(in, o).target, 0);
  in.lanes[0].route_m = in.lanes[1].route_m = 290.0;
  EXPECT_EQ(choose_lane(in, o).target, 1);
  EXPECT_EQ(choose_lane(in, o).reason, LaneReason::kRoute);
  // In lane 1 one change is left: it starts at the one-change look-ahead.
  in.current = 1;
  EXPECT_EQ(choose_lane(in, o).target, 1);
  in.lanes[0].route_m = in.lanes[1].route_m = 140.0;
  EXPECT_EQ(choose_lane(in, o).target, 2);
  EXPECT_EQ(choose_lane(in, o).reason, LaneReason::kRoute);
}

TEST(LaneChoice, LaneDrops) {
  const LaneChoiceOptions o;
  // The left lane ends (a lane drop): change right.
  const LaneChoiceInput left_drop = edge({kFar, 80.0}, 1, 20.0, 20.0);
  EXPECT_EQ(choose_lane(left_drop, o).target, 0);
  EXPECT_EQ(choose_lane(left_drop, o).reason, LaneReason::kRoute);
  // An on-ramp's acceleration lane (the right lane ends): merge left, into the gap.
  LaneChoiceInput ramp = edge({120.0, kFar, kFar}, 0, 15.0, 25.0);
  ramp.lanes[1].leader_gap_m = 15.0;
  ramp.lanes[1].leader_speed_mps = 20.0;
  ramp.lanes[1].follower_gap_m = 40.0;
  ramp.lanes[1].follower_speed_mps = 22.0;
  EXPECT_EQ(choose_lane(ramp, o).target, 1);
  // A follower closing in fast leaves no gap: wait while the lane is long enough.
  ramp.lanes[1].follower_gap_m = 12.0;
  EXPECT_EQ(choose_lane(ramp, o).target, 0);
}

TEST(LaneChoice, BusLaneIsNeverChosenForAPassengerCar) {
  const LaneChoiceOptions o;
  // Lane 0 is a bus lane (vClass bus only).
  LaneChoiceInput in = edge({kFar, kFar, kFar}, 1, 12.0, 14.0);
  in.lanes[0].allowed = false;
  EXPECT_EQ(choose_lane(in, o).target, 1) << "no keep right into the bus lane";
  // Only the bus lane would go on along the route: still not chosen.
  in.lanes[0].route_m = kFar;
  in.lanes[1].route_m = in.lanes[2].route_m = 40.0;
  EXPECT_EQ(choose_lane(in, o).target, 1);
  // SUMO mapped the ego onto the bus lane: it leaves it.
  in = edge({kFar, kFar, kFar}, 0, 12.0, 14.0);
  in.lanes[0].allowed = false;
  EXPECT_EQ(choose_lane(in, o).target, 1);
  EXPECT_EQ(choose_lane(in, o).reason, LaneReason::kRoute);
  // A bus lane in the middle is not crossed.
  in = edge({40.0, kFar, kFar}, 0, 12.0, 14.0);
  in.lanes[1].allowed = false;
  EXPECT_EQ(choose_lane(in, o).target, 0);
}

TEST(LaneChoice, OvertakesASlowerLeaderOnTheLeftAndReturnsRight) {
  const LaneChoiceOptions o;
  LaneChoiceInput in = edge({kFar, kFar}, 0, 20.0, 25.0);
  in.lanes[0].leader_gap_m = 40.0;
  in.lanes[0].leader_speed_mps = 12.0;
  EXPECT_EQ(choose_lane(in, o).target, 1);
  EXPECT_EQ(choose_lane(in, o).reason, LaneReason::kOvertake);
  // A leader only a little slower than wished is followed.
  in.lanes[0].leader_speed_mps = 24.0;
  EXPECT_EQ(choose_lane(in, o).target, 0);
  // The left lane occupied: stay behind.
  in.lanes[0].leader_speed_mps = 12.0;
  in.lanes[1].follower_gap_m = 5.0;
  in.lanes[1].follower_speed_mps = 25.0;
  EXPECT_EQ(choose_lane(in, o).target, 0);
  // In the left lane next to the slow car: no return; 30 m past it: back to the right.
  LaneChoiceInput left = edge({kFar, kFar}, 1, 22.0, 25.0);
  left.lanes[0].leader_gap_m = -3.0;
  left.lanes[0].leader_speed_mps = 12.0;
  EXPECT_EQ(choose_lane(left, o).target, 1);
  left.lanes[0].leader_gap_m = kNoVehicle;
  left.lanes[0].follower_gap_m = 30.0;
  left.lanes[0].follower_speed_mps = 12.0;
  EXPECT_EQ(choose_lane(left, o).target, 0);
  EXPECT_EQ(choose_lane(left, o).reason, LaneReason::kKeepRight);
  // Never overtakes on the right: slow leader in the left lane, free right lane.
  LaneChoiceInput right = edge({kFar, kFar}, 1, 20.0, 25.0);
  right.lanes[1].leader_gap_m = 30.0;
  right.lanes[1].leader_speed_mps = 10.0;
  EXPECT_EQ(choose_lane(right, o).target, 1);
}

TEST(LaneChoice, ChooserHoldsADiscretionaryChoiceButNotAgainstTheRoute) {
  LaneChoiceOptions o;
  o.hold_s = 3.0;
  LaneChooser chooser(o);
  LaneChoiceInput in = edge({kFar, kFar}, 0, 20.0, 25.0);
  in.lanes[0].leader_gap_m = 40.0;
  in.lanes[0].leader_speed_mps = 12.0;
  EXPECT_EQ(chooser.decide("A", in, 0.0).reason, LaneReason::kOvertake);
  // Now in lane 1, the slow car gone: keep right waits for the hold.
  LaneChoiceInput left = edge({kFar, kFar}, 1, 20.0, 25.0);
  EXPECT_EQ(choose_lane(left, o).target, 0);
  EXPECT_EQ(chooser.decide("A", left, 1.0).target, 1);
  EXPECT_EQ(chooser.decide("A", left, 2.9).target, 1);
  EXPECT_EQ(chooser.decide("A", left, 3.1).target, 0);
  EXPECT_EQ(chooser.decide("A", left, 3.2).reason, LaneReason::kKeepRight);
  // The route overrides a hold at once.
  LaneChooser again(o);
  EXPECT_EQ(again.decide("A", in, 0.0).target, 1);
  LaneChoiceInput ends = edge({kFar, 50.0}, 1, 20.0, 25.0);
  EXPECT_EQ(again.decide("A", ends, 0.5).target, 0);
  EXPECT_EQ(again.decide("A", ends, 0.5).reason, LaneReason::kRoute);
}

TEST(LaneChoice, DisabledKeepsTheEgosLane) {
  LaneChoiceOptions o;
  o.enabled = false;
  const LaneChoiceInput in = edge({10.0, kFar, kFar}, 0, 25.0, 30.0);
  EXPECT_EQ(choose_lane(in, o).target, 0);
  EXPECT_EQ(choose_lane(in, o).reason, LaneReason::kStay);
  EXPECT_EQ(choose_lane(in, LaneChoiceOptions{}).target, 1);
}

TEST(LaneChoice, FillTrafficFindsLeadersFollowersAndNeighboursAlongside) {
  std::vector<LaneOption> lanes(3);
  // The ego: front at 100 m, 4.5 m long (rear at 95.5 m).
  fill_traffic(lanes, 100.0, 4.5,
               {{0, 130.0, 5.0, 10.0},   // lane 0: leader, rear at 125 → gap 25
                {0, 160.0, 5.0, 11.0},   //          farther leader
                {0, 90.0, 4.5, 20.0},    //          follower, gap 5.5
                {1, 102.0, 4.5, 19.0},   // lane 1: alongside
                {2, 60.0, 4.5, 30.0},    // lane 2: follower only
                {7, 100.0, 4.5, 1.0}});  // not a lane of the edge
  EXPECT_DOUBLE_EQ(lanes[0].leader_gap_m, 25.0);
  EXPECT_DOUBLE_EQ(lanes[0].leader_speed_mps, 10.0);
  EXPECT_DOUBLE_EQ(lanes[0].follower_gap_m, 5.5);
  EXPECT_DOUBLE_EQ(lanes[0].follower_speed_mps, 20.0);
  EXPECT_LT(lanes[1].leader_gap_m, 0.0);
  EXPECT_EQ(lanes[1].follower_gap_m, kNoVehicle);
  EXPECT_EQ(lanes[2].leader_gap_m, kNoVehicle);
  EXPECT_DOUBLE_EQ(lanes[2].follower_gap_m, 35.5);
}

TEST(LaneChoice, UrgentChangeWaitsForRoomSumosFollowerAccepts) {
  // rand_3l_s16 d120: lane 0 leaves the route 20 m ahead; the target lane 1 is a standing
  // queue. A 4.7 m hole for the 4.5 m ego (leader 0.1 m ahead, follower 0.1 m behind) made
  // SUMO register two collisions (its 1-D lane view): the ego waits.
  const LaneChoiceOptions o;
  LaneChoiceInput in = edge({20.0, kFar}, 0, 0.0, 13.9);
  in.lanes[1].leader_gap_m = 0.1;
  in.lanes[1].leader_speed_mps = 0.0;
  in.lanes[1].follower_gap_m = 0.1;
  in.lanes[1].follower_speed_mps = 0.0;
  EXPECT_EQ(choose_lane(in, o).target, 0);
  EXPECT_EQ(choose_lane(in, o).reason, LaneReason::kStay);
  // The queue moves up and leaves 3 m behind the ego and 1 m ahead: it goes.
  in.lanes[1].leader_gap_m = 1.0;
  in.lanes[1].follower_gap_m = 3.0;
  EXPECT_EQ(choose_lane(in, o).target, 1);
  EXPECT_EQ(choose_lane(in, o).reason, LaneReason::kRoute);
  // A follower closing in at 4 m/s needs 2 s of that more.
  in.lanes[1].follower_speed_mps = 4.0;
  EXPECT_EQ(choose_lane(in, o).target, 0);
  in.lanes[1].follower_gap_m = 11.0;
  EXPECT_EQ(choose_lane(in, o).target, 1);
  // The control: with no urgent room asked for, the old behaviour (merge into the hole).
  LaneChoiceOptions none = o;
  none.urgent_leader_gap_m = none.urgent_follower_gap_m = 0.0;
  in.lanes[1].leader_gap_m = in.lanes[1].follower_gap_m = 0.1;
  in.lanes[1].follower_speed_mps = 0.0;
  EXPECT_EQ(choose_lane(in, none).target, 1);
  // A lane the ego may not drive is still left at once, room or not.
  in.lanes[0].allowed = false;
  EXPECT_EQ(choose_lane(in, o).target, 1);
}

TEST(LaneChoice, NoChangeButAnUrgentOneInTheEdgesEntryZone) {
  // Seed 430: the ego departs at an edge's start and changes lanes in its first metres, where
  // SUMO inserts a car on the lane it enters; rand_2l_s12: the ego keeps right just out of a
  // junction while a car turns into the right lane behind it.
  const LaneChoiceOptions o;
  LaneChoiceInput in = edge({kFar, kFar}, 1, 7.0, 13.9);  // keep right calls
  in.rear_pos_m = 5.0;
  EXPECT_EQ(choose_lane(in, o).target, 1);
  in.rear_pos_m = o.entry_zone_m + 0.1;
  EXPECT_EQ(choose_lane(in, o).target, 0);
  EXPECT_EQ(choose_lane(in, o).reason, LaneReason::kKeepRight);
  // A route change that could wait waits too ...
  LaneChoiceInput route = edge({80.0, kFar}, 0, 0.0, 13.9);
  route.rear_pos_m = 0.0;
  EXPECT_EQ(choose_lane(route, o).target, 0);
  route.rear_pos_m = 25.0;
  EXPECT_EQ(choose_lane(route, o).target, 1);
  // ... an urgent one does not (a short edge).
  route.lanes[0].route_m = 25.0;
  route.rear_pos_m = 0.0;
  EXPECT_EQ(choose_lane(route, o).target, 1);
  // The control: entry_zone_m 0 changes at once.
  LaneChoiceOptions off = o;
  off.entry_zone_m = 0.0;
  in.rear_pos_m = 5.0;
  EXPECT_EQ(choose_lane(in, off).target, 0);
}

TEST(LaneChoice, OptionsAreValidated) {
  LaneChoiceOptions o;
  EXPECT_EQ(o.validate(), "");
  o.change_time_s = -1.0;
  EXPECT_EQ(o.validate(), "lane_choice.change_time_s = -1: expected >= 0");
  o.gap_min_m = -2.0;  // the first offending field is named
  EXPECT_EQ(o.validate(), "lane_choice.change_time_s = -1: expected >= 0");
  o = LaneChoiceOptions{};
  o.discretionary_margin = 0.5;
  EXPECT_EQ(o.validate(), "lane_choice.discretionary_margin = 0.5: expected >= 1");
  o = LaneChoiceOptions{};
  o.urgent_follower_gap_m = -1.0;
  EXPECT_EQ(o.validate(), "lane_choice.urgent_follower_gap_m = -1: expected >= 0");
  o = LaneChoiceOptions{};
  o.entry_zone_m = std::nan("");
  EXPECT_NE(o.validate().find("lane_choice.entry_zone_m = "), std::string::npos);
  o = LaneChoiceOptions{};
  o.hold_s = std::nan("");
  EXPECT_THROW(LaneChooser{o}, std::invalid_argument);
}

}  // namespace
}  // namespace swarmdrive::road
