// The world.<field> keys (sumo::WorldOptions) of a scenario .ini reach the world builder of a
// real run: a car standing 40 m ahead of the ego is an obstacle of the planner's snapshot with the
// default world.neighbour_radius_m (120 m), none with 10 m (SUMO's context subscription around
// the ego is that small).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using swarmdrive::test::quote;
using swarmdrive::test::slurp;
using Scratch = swarmdrive::test::ScratchDir;

/// The `obstacles` column of every cycles.csv row.
std::vector<int> obstacles_of(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) header.push_back(c);
  std::size_t col = header.size();
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == "obstacles") col = i;
  }
  EXPECT_LT(col, header.size()) << "no obstacles column: " << line;
  std::vector<int> out;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    if (col < cells.size()) out.push_back(std::stoi(cells[col]));
  }
  return out;
}

/// 3 s of the ego on a straight 400 m road with a car stopped 40 m ahead; `world` is the .ini's
/// [world] section. Returns the obstacles per cycle.
std::vector<int> drive(const std::string& world) {
  Scratch dir;
  dir.write("n.nod.xml",
            "<nodes><node id=\"a\" x=\"0\" y=\"0\"/><node id=\"b\" x=\"400\" y=\"0\"/></nodes>\n");
  dir.write("n.edg.xml",
            "<edges><edge id=\"ab\" from=\"a\" to=\"b\" numLanes=\"1\" speed=\"13.9\"/></edges>\n");
  const std::string cmd = "netconvert -n " + quote(dir.path("n.nod.xml")) + " -e " +
                          quote(dir.path("n.edg.xml")) + " -o " + quote(dir.path("n.net.xml")) +
                          " >/dev/null 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  dir.write("ego.rou.xml",
            "<routes><vType id=\"t\" vClass=\"passenger\" length=\"4.5\" width=\"1.8\" "
            "sigma=\"0\" maxSpeed=\"13.9\"/><route id=\"r\" edges=\"ab\"/>"
            "<vehicle id=\"ego\" type=\"t\" route=\"r\" depart=\"0\" departPos=\"20\"/>"
            "<vehicle id=\"stopped\" type=\"t\" route=\"r\" depart=\"0\" departPos=\"65\">"
            "<stop lane=\"ab_0\" endPos=\"65\" duration=\"1000\"/></vehicle></routes>\n");
  dir.write("traffic.rou.xml", "<routes/>\n");
  const std::string ini = dir.write(
      "s.ini",
      "[sim]\nnet = n.net.xml\nroutes = ego.rou.xml\nstep_length = 0.05\nduration = 3\n"
      "seed = 1\n\n[ego]\nid = ego\n\n[traffic]\ndensity = 0\nroutes = traffic.rou.xml\n\n"
      "[planner]\nparticles = 20\niterations = 10\n\n[world]\n" +
          world);
  const auto r =
      swarmdrive::test::run_swarmdrive("run " + quote(ini) + " --out " + quote(dir.path("out")));
  EXPECT_EQ(r.code, 5) << "goal_not_reached in 3 s\n" << r.out << r.err;
  return obstacles_of(slurp(fs::path(dir.path("out")) / "cycles.csv"));
}

TEST(RunWorldKeys, NeighbourRadiusReachesTheWorldBuilder) {
  const std::vector<int> near = drive("");
  ASSERT_FALSE(near.empty());
  for (const int n : near) EXPECT_EQ(n, 1) << "default 120 m: the stopped car is seen";
  const std::vector<int> blind = drive("neighbour_radius_m = 10\n");
  ASSERT_EQ(blind.size(), near.size());
  EXPECT_EQ(blind.front(), 0) << "10 m: the car 40 m ahead is not";
}

TEST(RunWorldKeys, ABadWorldValueNamesFileKeyAndExpectation) {
  Scratch dir;
  dir.write("traffic.rou.xml", "<routes/>\n");
  dir.write("ego.rou.xml", "<routes/>\n");
  dir.write("n.net.xml", "<net/>\n");
  const std::string ini = dir.write(
      "s.ini",
      "[sim]\nnet = n.net.xml\nroutes = ego.rou.xml\nstep_length = 0.05\nduration = 3\n"
      "seed = 1\n\n[ego]\nid = ego\n\n[traffic]\ndensity = 0\nroutes = traffic.rou.xml\n\n"
      "[world]\narea_quantum_m = 0\n");
  const auto r =
      swarmdrive::test::run_swarmdrive("run " + quote(ini) + " --out " + quote(dir.path("out")));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "swarmdrive: error: " + ini + ": world.area_quantum_m: expected > 0, got 0\n");
}

TEST(RunWorldKeys, TheCommandLineTakesWorldKeysToo) {
  Scratch dir;
  const std::string ini = dir.write("s.ini", "[sim]\n");
  auto r = swarmdrive::test::run_swarmdrive(
      "run " + quote(ini) + " --world.area_quantum_m 0 --out " + quote(dir.path("out")));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "swarmdrive: error: command line: world.area_quantum_m: expected > 0, got 0\n");
  r = swarmdrive::test::run_swarmdrive("run " + quote(ini) + " --world.area_quantum 5 --out " +
                                       quote(dir.path("out")));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "swarmdrive: error: command line: unknown key 'world.area_quantum'\n");
}

}  // namespace
