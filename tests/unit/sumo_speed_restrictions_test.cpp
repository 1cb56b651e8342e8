// sumo::read_speed_restrictions on a net netconvert builds with a per-vClass <restriction> in an
// edge type, and SUMO's own view of it (Vehicle::getAllowedSpeed through Bridge::speed_profile),
// which the co-simulation's lane limits ahead must match.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "swarmdrive/sumo/bridge.hpp"
#include "swarmdrive/sumo/speed_restrictions.hpp"
#include "test_support.hpp"

namespace swarmdrive::sumo {
namespace {

namespace support = swarmdrive::test;

/// ab (200 m, 20 m/s) → bc (200 m, 20 m/s, type "slowcars": passengers 8 m/s).
class RestrictedNet : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string nodes =
        dir_.write("n.nod.xml",
                   "<nodes><node id=\"a\" x=\"0\" y=\"0\"/><node id=\"b\" x=\"200\" y=\"0\"/>"
                   "<node id=\"c\" x=\"400\" y=\"0\"/></nodes>\n");
    const std::string edges = dir_.write(
        "n.edg.xml",
        "<edges><edge id=\"ab\" from=\"a\" to=\"b\" numLanes=\"1\" speed=\"20\"/>"
        "<edge id=\"bc\" from=\"b\" to=\"c\" numLanes=\"1\" speed=\"20\" type=\"slowcars\"/>"
        "</edges>\n");
    const std::string types =
        dir_.write("n.typ.xml",
                   "<types><type id=\"slowcars\" numLanes=\"1\" speed=\"20\">"
                   "<restriction vClass=\"passenger\" speed=\"8\"/></type></types>\n");
    net_ = dir_.path("n.net.xml");
    const std::string cmd = "netconvert -n " + support::quote(nodes) + " -e " +
                            support::quote(edges) + " -t " + support::quote(types) + " -o " +
                            support::quote(net_) + " >" +
                            support::quote(dir_.path("netconvert.log")) + " 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << support::slurp(dir_.path("netconvert.log"));
  }
  support::ScratchDir dir_;
  std::string net_;
};

TEST_F(RestrictedNet, TheEdgeTypesRestrictionAppliesToItsEdgesLanes) {
  const SpeedRestrictions r = read_speed_restrictions(NetFile::load(net_));
  ASSERT_EQ(r.count("bc_0"), 1u);
  EXPECT_DOUBLE_EQ(r.at("bc_0").at("passenger"), 8.0);
  EXPECT_EQ(r.count("ab_0"), 0u) << "ab has no type";
  EXPECT_DOUBLE_EQ(restricted_speed(r, "bc_0", "passenger", 20.0), 8.0);
  EXPECT_DOUBLE_EQ(restricted_speed(r, "bc_0", "truck", 20.0), 20.0) << "another class";
  EXPECT_DOUBLE_EQ(restricted_speed(r, "ab_0", "passenger", 20.0), 20.0);
  for (const auto& [lane, classes] : r) EXPECT_NE(lane.front(), ':') << "internal: none";
}

// A file that cannot be read is NetFile::load's InputError (sumo_net_file_test.cpp).
TEST_F(RestrictedNet, NoNetworkHasNone) {
  EXPECT_TRUE(read_speed_restrictions(NetFile{}).empty());
}

TEST_F(RestrictedNet, SumoAppliesItToThePassengerOnly) {
  // SUMO's allowed speed on bc: 8 m/s for a passenger car, the lane's 20 m/s for a truck.
  const std::string routes = dir_.write(
      "r.rou.xml",
      "<routes><vType id=\"p\" vClass=\"passenger\" speedDev=\"0\" maxSpeed=\"30\"/>"
      "<vType id=\"t\" vClass=\"truck\" speedDev=\"0\" maxSpeed=\"30\"/>"
      "<route id=\"r\" edges=\"bc\"/>"
      "<vehicle id=\"car\" type=\"p\" route=\"r\" depart=\"0\" departPos=\"50\"/>"
      "<vehicle id=\"lorry\" type=\"t\" route=\"r\" depart=\"0\" departPos=\"20\"/></routes>\n");
  auto bridge = open_bridge(Bridge::Options{
      {"-n", net_, "-r", routes, "--step-length", "0.1", "--no-step-log", "--no-warnings"}});
  bridge->step();
  ASSERT_TRUE(bridge->has_vehicle("car"));
  ASSERT_TRUE(bridge->has_vehicle("lorry"));
  EXPECT_DOUBLE_EQ(bridge->speed_profile("car").allowed_speed_mps, 8.0);
  EXPECT_DOUBLE_EQ(bridge->speed_profile("lorry").allowed_speed_mps, 20.0);
  EXPECT_DOUBLE_EQ(bridge->lane("bc_0").max_speed_mps, 20.0) << "Lane::getMaxSpeed ignores it";
}

}  // namespace
}  // namespace swarmdrive::sumo
