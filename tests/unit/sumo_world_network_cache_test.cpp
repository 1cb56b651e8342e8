// The network cache: its SUMO-free parts (the .net.xml <neigh> scanner, the reverse-edge names)
// and, on a shipped net, the lane polylines it keeps.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <deque>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "sumo_test_run.hpp"
#include "swarmdrive/sumo/network_cache.hpp"

namespace swarmdrive::sumo {
namespace {

namespace fs = std::filesystem;

bool has(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

TEST(SumoWorldNetworkCache, ReadsTheNeighPairingOfANetFile) {
  const fs::path path =
      fs::temp_directory_path() / ("swarmdrive_neigh_" + std::to_string(::getpid()) + ".net.xml");
  std::ofstream(path) << R"(<net>
    <edge id="a" from="J0" to="J1">
        <lane id="a_0" index="0" speed="13.9" length="100" shape="0,0 100,0"/>
        <lane id="a_1" index="1" speed="13.9" length="100" shape="0,3.2 100,3.2">
            <neigh lane="-a_0"/>
        </lane>
    </edge>
    <edge id="-a" from="J1" to="J0">
        <lane id="-a_0" index="0" speed="13.9" length="100" shape="100,6.4 0,6.4">
            <param key="x" value="y"/>
        </lane>
        <lane id="-a_1" index="1" speed="13.9" length="100" shape="100,9.6 0,9.6"/>
    </edge>
    <edge id="b" from="J1" to="J2">
        <lane id="b_0" index="0" speed="13.9" length="50" shape="100,0 150,0"><neigh lane="-b_0"/></lane>
        <lane id="b_1" index="1" speed="13.9" length="50" shape="100,3.2 150,3.2">
            <!-- <neigh lane="-b_1"/> -->
        </lane>
    </edge>
</net>
)";
  const auto n = read_net_neighbours(NetFile::load(path.string()));
  fs::remove(path);
  // Only <neigh> children count: not other children, comments or self-closed lanes; an element
  // on one line with its lane counts (an XML parser, not a line scanner).
  ASSERT_EQ(n.size(), 2u);
  EXPECT_EQ(n.at("a_1"), "-a_0");
  EXPECT_EQ(n.at("b_0"), "-b_0");
  EXPECT_TRUE(read_net_neighbours(NetFile{}).empty()) << "no network";
}

TEST(SumoWorldNetworkCache, ReverseEdgeNamesFollowTheCommonConventions) {
  EXPECT_TRUE(has(reverse_edge_names("eb1"), "wb1"));
  EXPECT_TRUE(has(reverse_edge_names("north_x"), "south_x"));
  EXPECT_TRUE(has(reverse_edge_names("main_in"), "main_out"));
  EXPECT_TRUE(has(reverse_edge_names("main_out"), "main_in"));
  EXPECT_TRUE(has(reverse_edge_names("A_B"), "B_A"));
  EXPECT_TRUE(has(reverse_edge_names("E3"), "-E3"));
  EXPECT_TRUE(has(reverse_edge_names("-E3"), "E3"));
  EXPECT_FALSE(has(reverse_edge_names("A_B_C"), "C_B_A"));  // only one underscore is swapped
}

TEST(SumoWorldNetworkCache, AnEmptyAllowListAdmitsEveryClass) {
  LaneInfo lane;
  EXPECT_TRUE(allows(lane, "bus"));
  lane.allowed = {"bus", "taxi"};
  EXPECT_TRUE(allows(lane, "bus"));
  EXPECT_FALSE(allows(lane, "passenger"));
}

TEST(SumoWorldNetworkCache, KeepsSumosLaneShapeApartOnlyWhereThePolylineIsAFillet) {
  // Every lane reachable from the side street junction's edges: sumo_polyline() is SUMO's shape
  // for each; it is polyline()'s very object where that is SUMO's shape too (no second copy),
  // and a separate one only for the tight turns polyline() replaces by a fillet.
  test::SumoRun run("side_street_junction", R"(
    <route id="r" edges="eb_e1 eb_e2"/>
    <vehicle id="ego" type="ego_type" route="r" depart="0" departPos="8" departSpeed="0"/>)");
  const WorldOptions options;
  NetworkCache net(run.bridge(), options);
  std::deque<std::string> todo;
  for (const char* edge :
       {"eb_e1", "eb_e2", "eb_w", "side_in", "side_out", "wb_e1", "wb_e2", "wb_w"}) {
    for (const std::string& lane : net.lanes(edge)) todo.push_back(lane);
  }
  std::set<std::string> seen;
  int filleted = 0;
  while (!todo.empty()) {
    const std::string id = todo.front();
    todo.pop_front();
    if (id.empty() || !seen.insert(id).second) continue;
    const Polyline& sumo = net.sumo_polyline(id);
    const Polyline& own = net.polyline(id);
    const std::vector<Vec2> shape = Polyline(run.bridge().lane(id).shape).points();
    EXPECT_EQ(sumo.points(), shape) << id;
    if (own.points() == shape) {
      EXPECT_EQ(&sumo, &own) << id << ": SUMO's shape is cached twice";
    } else {
      ++filleted;
      EXPECT_TRUE(net.lane_info(id).internal) << id;
      EXPECT_NE(&sumo, &own) << id;
    }
    EXPECT_EQ(&net.sumo_polyline(id), &sumo) << id << ": cached once";
    for (const LinkInfo& link : net.links(id)) {
      todo.push_back(link.via_lane);
      todo.push_back(link.to_lane);
    }
  }
  EXPECT_EQ(seen.size(), 17u);  // its 8 edge lanes and 9 internal lanes
  EXPECT_GE(filleted, 1) << "no tight turn: the net no longer tests the fillet case";
}

}  // namespace
}  // namespace swarmdrive::sumo
