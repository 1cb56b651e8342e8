// sim::Destination: SUMO's arrival rule for the ego (arrivalPos, arrivalLane, tolerance) and the
// old ego.goal_edge rule.
#include <gtest/gtest.h>

#include "swarmdrive/sim/destination.hpp"

namespace {

using swarmdrive::sim::arrival_position_m;
using swarmdrive::sim::arrival_position_on;
using swarmdrive::sim::Destination;
using swarmdrive::sim::EgoOnRoad;
using swarmdrive::sim::has_arrived;

EgoOnRoad at(double lane_pos_m, bool last_edge = true, int lane = 0) {
  EgoOnRoad e;
  e.edge_id = "end";
  e.lane_index = lane;
  e.lane_pos_m = lane_pos_m;
  e.lane_length_m = 200.0;
  e.on_last_route_edge = last_edge;
  return e;
}

TEST(SimDestination, ArrivalPositionFollowsSumosArrivalPos) {
  EXPECT_DOUBLE_EQ(arrival_position_m(std::nullopt, 200.0), 200.0);  // default: the edge's end
  EXPECT_DOUBLE_EQ(arrival_position_m(150.0, 200.0), 150.0);
  EXPECT_DOUBLE_EQ(arrival_position_m(-50.0, 200.0), 150.0);  // negative: from the end
  EXPECT_DOUBLE_EQ(arrival_position_m(0.0, 200.0), 0.0);
  EXPECT_DOUBLE_EQ(arrival_position_m(500.0, 200.0), 200.0);  // beyond the edge: its end
  EXPECT_DOUBLE_EQ(arrival_position_m(-500.0, 200.0), 0.0);
}

TEST(SimDestination, RouteEndIsReachedWithinTheTolerance) {
  Destination d;  // route end, default tolerance
  d.tolerance_m = 3.0;
  EXPECT_FALSE(has_arrived(d, at(196.9)));
  EXPECT_TRUE(has_arrived(d, at(197.0)));
  EXPECT_TRUE(has_arrived(d, at(200.0)));
  EXPECT_FALSE(has_arrived(d, at(200.0, /*last_edge=*/false))) << "not on the route's last edge";
  EgoOnRoad off = at(200.0);
  off.edge_id.clear();
  EXPECT_FALSE(has_arrived(d, off)) << "off the network";
  d.tolerance_m = 0.0;
  EXPECT_FALSE(has_arrived(d, at(199.9)));
}

TEST(SimDestination, ArrivalPosAndLaneAreHonoured) {
  Destination d;
  d.tolerance_m = 3.0;
  d.arrival_pos_m = -100.0;  // 100 m before the end
  EXPECT_FALSE(has_arrived(d, at(96.0)));
  EXPECT_TRUE(has_arrived(d, at(97.5)));
  ASSERT_TRUE(arrival_position_on(d, at(10.0)).has_value());
  EXPECT_DOUBLE_EQ(*arrival_position_on(d, at(10.0)), 100.0);
  d.arrival_lane = 1;
  EXPECT_FALSE(has_arrived(d, at(150.0, true, 0))) << "on the wrong lane";
  EXPECT_TRUE(has_arrived(d, at(150.0, true, 1)));
  d.arrival_speed_mps = 5.0;  // recorded only: SUMO's vehicles arrive whatever their speed
  EXPECT_TRUE(has_arrived(d, at(150.0, true, 1)));
}

TEST(SimDestination, GoalEdgeKeepsItsRule) {
  Destination d;
  d.goal_edge = "end";
  EXPECT_FALSE(has_arrived(d, at(19.9, /*last_edge=*/false)));
  EXPECT_TRUE(has_arrived(d, at(20.0, /*last_edge=*/false))) << "20 m into the goal edge";
  EgoOnRoad elsewhere = at(150.0);
  elsewhere.edge_id = "other";
  EXPECT_FALSE(has_arrived(d, elsewhere)) << "the route's last edge is not the goal edge";
  EgoOnRoad short_edge = at(5.0, false);
  short_edge.lane_length_m = 10.0;
  EXPECT_TRUE(has_arrived(d, short_edge)) << "past the middle of a short goal edge";
}

}  // namespace
