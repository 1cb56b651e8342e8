// sim::check_net_file: the net's root element, read by pugixml before SUMO starts (issue 14: no
// regex over XML): comments, declarations and a truncated rest do not matter, the root does.
#include <gtest/gtest.h>

#include <string>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/sim/input_checks.hpp"
#include "test_support.hpp"

namespace {

using swarmdrive::InputError;
using swarmdrive::sim::check_net_file;
using swarmdrive::sim::Scenario;

/// The InputError of check_net_file for a net with `content` ("" if it passes).
std::string net_error(const std::string& content) {
  const swarmdrive::test::ScratchDir dir;
  Scenario s;
  s.file = dir.path("s.ini");
  s.net = dir.write("x.net.xml", content);
  try {
    check_net_file(s);
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), s.file);
    EXPECT_EQ(e.key(), "sim.net");
    EXPECT_EQ(e.message().rfind(s.net + ": not a SUMO network (", 0), 0u) << e.what();
    return e.message().substr(s.net.size());
  }
  return "";
}

TEST(SimInputChecks, NetRootAfterDeclarationCommentsAndDoctypePasses) {
  EXPECT_EQ(net_error("<?xml version=\"1.0\"?>\n<!-- <routes> -->\n<!DOCTYPE net>\n"
                      "<net version=\"1.9\"><edge id=\"e\"/></net>\n"),
            "");
  // Only the first 64 KiB are read: a net cut there (or broken later) still has its root.
  EXPECT_EQ(net_error("<net version=\"1.9\">\n  <edge id=\"east\"\n"), "");
  EXPECT_EQ(net_error("<net>" + std::string(100000, ' ') + "<edge id=\"e\"/></net>"), "");
}

TEST(SimInputChecks, OtherRootOrNoneIsNamed) {
  EXPECT_EQ(net_error("<!-- <net> -->\n<routes><vehicle id=\"v\"/></routes>\n"),
            ": not a SUMO network (root element <routes>, expected <net>)");
  EXPECT_EQ(net_error(""), ": not a SUMO network (no XML root element)");
  EXPECT_EQ(net_error("<!-- only a comment -->\n"), ": not a SUMO network (no XML root element)");
}

TEST(SimInputChecks, GzippedNetAndSumocfgRunsAreNotChecked) {
  EXPECT_EQ(net_error(std::string("\x1f\x8b\x08\x00garbage", 12)), "");
  const swarmdrive::test::ScratchDir dir;
  Scenario s;
  s.sumocfg = dir.write("a.sumocfg", "<configuration/>");
  s.net = dir.write("x.net.xml", "<routes/>");
  EXPECT_NO_THROW(check_net_file(s));
}

}  // namespace
