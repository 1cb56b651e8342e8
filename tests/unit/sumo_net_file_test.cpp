// sumo::NetFile: one .net.xml, plain or gzipped, parsed once for the three readers over it
// (lane neighbours, per-vClass speed restrictions, junction requests), on a net netconvert writes
// both ways; a corrupt file is one InputError naming it and what was expected.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "../../src/sumo/bridge_junction_requests.hpp"  // detail: the bridge's private reader
#include "swarmdrive/common/error.hpp"
#include "swarmdrive/sumo/bridge.hpp"
#include "swarmdrive/sumo/net_file.hpp"
#include "swarmdrive/sumo/network_cache.hpp"
#include "swarmdrive/sumo/speed_restrictions.hpp"
#include "test_support.hpp"

namespace swarmdrive::sumo {
namespace {

namespace support = swarmdrive::test;

/// A priority crossing of four two-way arms (so: <neigh> pairs with --opposites.guess, a request
/// row per link); wc has the edge type "slowcars" (passengers 8 m/s). Written by netconvert as
/// n.net.xml and as n.net.xml.gz.
class CrossingNet : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new support::ScratchDir;
    const std::string nodes = dir_->write(
        "n.nod.xml",
        "<nodes><node id=\"c\" x=\"0\" y=\"0\" type=\"priority\"/>"
        "<node id=\"n\" x=\"0\" y=\"100\"/><node id=\"s\" x=\"0\" y=\"-100\"/>"
        "<node id=\"e\" x=\"100\" y=\"0\"/><node id=\"w\" x=\"-100\" y=\"0\"/></nodes>\n");
    std::string edges = "<edges>";
    for (const char* arm : {"w", "e", "n", "s"}) {
      const std::string a = arm;
      const std::string prio = a == "w" || a == "e" ? "2" : "1";
      const std::string type = a == "w" ? " type=\"slowcars\"" : "";
      edges += "<edge id=\"" + a + "c\" from=\"" + a +
               "\" to=\"c\" numLanes=\"1\" speed=\"20\" "
               "priority=\"" +
               prio + "\"" + type + "/>";
      edges += "<edge id=\"c" + a + "\" from=\"c\" to=\"" + a +
               "\" numLanes=\"1\" speed=\"20\" "
               "priority=\"" +
               prio + "\"/>";
    }
    edges += "</edges>\n";
    const std::string edg = dir_->write("n.edg.xml", edges);
    const std::string types =
        dir_->write("n.typ.xml",
                    "<types><type id=\"slowcars\" numLanes=\"1\" speed=\"20\">"
                    "<restriction vClass=\"passenger\" speed=\"8\"/></type></types>\n");
    for (const char* out : {"n.net.xml", "n.net.xml.gz"}) {
      const std::string cmd = "netconvert -n " + support::quote(nodes) + " -e " +
                              support::quote(edg) + " -t " + support::quote(types) +
                              " --opposites.guess true -o " + support::quote(dir_->path(out)) +
                              " >" + support::quote(dir_->path("netconvert.log")) + " 2>&1";
      ASSERT_EQ(std::system(cmd.c_str()), 0) << support::slurp(dir_->path("netconvert.log"));
    }
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string plain() { return dir_->path("n.net.xml"); }
  static std::string gzipped() { return dir_->path("n.net.xml.gz"); }

  /// The message of the InputError that loading `path` throws ("" if it loads).
  static std::string load_error(const std::string& path) {
    try {
      (void)NetFile::load(path);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }

  static support::ScratchDir* dir_;
};
support::ScratchDir* CrossingNet::dir_ = nullptr;

TEST_F(CrossingNet, TheGzippedFileIsReallyGzip) {
  const std::string bytes = support::slurp(gzipped());
  ASSERT_GE(bytes.size(), 2u);
  EXPECT_EQ(static_cast<unsigned char>(bytes[0]), 0x1f);
  EXPECT_EQ(static_cast<unsigned char>(bytes[1]), 0x8b);
  EXPECT_EQ(support::slurp(plain()).rfind("<?xml", 0), 0u) << "and the plain one XML";
}

TEST_F(CrossingNet, PlainAndGzippedGiveTheSameNeighbours) {
  const auto a = read_net_neighbours(NetFile::load(plain()));
  const auto b = read_net_neighbours(NetFile::load(gzipped()));
  ASSERT_EQ(a.count("wc_0"), 1u) << "control: the feature is present";
  EXPECT_EQ(a.at("wc_0"), "cw_0");
  EXPECT_EQ(a, b);
}

TEST_F(CrossingNet, PlainAndGzippedGiveTheSameSpeedRestrictions) {
  const SpeedRestrictions a = read_speed_restrictions(NetFile::load(plain()));
  const SpeedRestrictions b = read_speed_restrictions(NetFile::load(gzipped()));
  ASSERT_EQ(a.count("wc_0"), 1u) << "control: the feature is present";
  EXPECT_DOUBLE_EQ(a.at("wc_0").at("passenger"), 8.0);
  EXPECT_EQ(a.size(), 1u) << "only wc has the type";
  EXPECT_EQ(a, b);
}

TEST_F(CrossingNet, PlainAndGzippedGiveTheSameJunctionRequests) {
  const detail::JunctionRequests a = detail::read_junction_requests(NetFile::load(plain()));
  const detail::JunctionRequests b = detail::read_junction_requests(NetFile::load(gzipped()));
  // c: 4 arms x 4 links (right, straight, left, turnaround), 16 rows; each fringe node: its
  // turnaround, 1 row.
  ASSERT_EQ(a.size(), 20u) << "control: the feature is present";
  ASSERT_EQ(b.size(), a.size());
  int at_c = 0;
  for (const auto& [via, row] : a) {
    const bool c = row.junction == "c";
    at_c += c;
    EXPECT_EQ(via.rfind(":" + row.junction + "_", 0), 0u) << via;
    EXPECT_EQ(row.foes.size(), c ? 16u : 1u) << via;
    const auto other = b.find(via);
    ASSERT_NE(other, b.end()) << via;
    EXPECT_EQ(other->second.index, row.index) << via;
    EXPECT_EQ(other->second.foes, row.foes) << via;
    EXPECT_EQ(other->second.response, row.response) << via;
  }
  EXPECT_EQ(at_c, 16);
  EXPECT_EQ(a.at(":c_13_0").foes, "0000011111000110") << "wc straight on: as netconvert wrote it";
}

TEST_F(CrossingNet, NoNetworkGivesEmptyReadings) {
  const NetFile none;
  EXPECT_TRUE(none.empty());
  EXPECT_TRUE(read_net_neighbours(none).empty());
  EXPECT_TRUE(read_speed_restrictions(none).empty());
  EXPECT_TRUE(detail::read_junction_requests(none).empty());
}

TEST_F(CrossingNet, ACorruptGzipIsOneErrorNamingTheFile) {
  const std::string bytes = support::slurp(gzipped());
  const std::string cut = dir_->write("cut.net.xml.gz", bytes.substr(0, bytes.size() / 2));
  EXPECT_EQ(load_error(cut),
            cut + ": truncated gzip data (expected a complete gzipped SUMO network)");
  const std::string junk = dir_->write("junk.net.xml.gz", "\x1f\x8bnot deflate data at all");
  const std::string e = load_error(junk);
  EXPECT_EQ(e.rfind(junk + ": not valid gzip data (zlib: ", 0), 0u) << e;
  EXPECT_NE(e.find("expected a gzipped SUMO network)"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << "one line";
}

TEST_F(CrossingNet, AnUnreadableOrForeignFileIsOneErrorNamingTheFile) {
  const std::string missing = dir_->path("missing.net.xml");
  EXPECT_EQ(load_error(missing),
            missing + ": cannot open the network file (No such file or directory)");
  const std::string bad = dir_->write("bad.net.xml", "<net>\n<edge");
  EXPECT_EQ(load_error(bad).rfind(bad + ": not well-formed XML (line 2): ", 0), 0u)
      << load_error(bad);
  const std::string routes = dir_->write("r.net.xml", "<routes/>");
  EXPECT_EQ(load_error(routes),
            routes + ": not a SUMO network (root element <routes>, expected <net>)");
  EXPECT_EQ(load_error(plain()), "") << "control: the good one loads";
}

TEST_F(CrossingNet, TheBridgeLoadsSumosGzippedNetOnceForTheWorld) {
  const std::string routes =
      dir_->write("r.rou.xml",
                  "<routes><vType id=\"p\" vClass=\"passenger\"/><route id=\"r\" edges=\"wc ce\"/>"
                  "<vehicle id=\"car\" type=\"p\" route=\"r\" depart=\"0\"/></routes>\n");
  auto bridge = open_bridge(Bridge::Options{
      {"-n", gzipped(), "-r", routes, "--step-length", "0.1", "--no-step-log", "--no-warnings"}});
  EXPECT_EQ(bridge->net_file().path(), gzipped());
  const WorldOptions options;
  NetworkCache net(*bridge, options);
  EXPECT_DOUBLE_EQ(net.speed_limit("wc_0", "passenger"), 8.0) << "the restriction, gunzipped";
  EXPECT_DOUBLE_EQ(net.speed_limit("wc_0", "truck"), 20.0);
  EXPECT_EQ(net.opposite_lane("wc_0"), "cw_0") << "the <neigh>: no name rule finds it";
}

}  // namespace
}  // namespace swarmdrive::sumo
