// The network cache's SUMO-free parts: the .net.xml <neigh> scanner and the reverse-edge names.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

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
</net>
)";
  const auto n = read_net_neighbours(path.string());
  fs::remove(path);
  ASSERT_EQ(n.size(), 1u);  // only <neigh> children count, not other children or self-closed lanes
  EXPECT_EQ(n.at("a_1"), "-a_0");
  EXPECT_TRUE(read_net_neighbours("/nonexistent/file.net.xml").empty());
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

}  // namespace
}  // namespace swarmdrive::sumo
