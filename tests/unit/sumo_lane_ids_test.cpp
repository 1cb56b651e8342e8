// SUMO's id conventions read from ids (lane_ids.hpp).
#include <gtest/gtest.h>

#include "swarmdrive/sumo/lane_ids.hpp"

namespace swarmdrive::sumo {
namespace {

TEST(SumoLaneIds, JunctionOfInternalLane) {
  EXPECT_EQ(junction_of_internal_lane(":J1_6_0"), "J1");
  EXPECT_EQ(junction_of_internal_lane(":cluster_1_2_13_0"), "cluster_1_2");
  EXPECT_EQ(junction_of_internal_lane("eb1_0"), "");
}

}  // namespace
}  // namespace swarmdrive::sumo
