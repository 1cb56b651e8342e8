// Per-vClass speed restrictions of the lanes ahead with real SUMO (issue 12, "Speeds as SUMO
// defines them"): on a net netconvert builds with an edge type whose <restriction> limits
// passenger cars to 8 m/s on the second edge, the planner's ego (desired speed by SUMO's rule)
// slows to its class's limit before it enters that edge; a truck ego, not restricted, does not.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using swarmdrive::test::quote;
using swarmdrive::test::slurp;
using Scratch = swarmdrive::test::ScratchDir;

/// One cycles.csv row: the ego's rear-axle x (m) and speed (m/s).
struct Row {
  double x_m = 0.0;
  double speed_mps = 0.0;
};

std::vector<Row> rows_of(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // header: time_s,x_m,y_m,yaw_rad,speed_mps,...
  std::vector<Row> out;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    if (cells.size() > 4) out.push_back({std::stod(cells[1]), std::stod(cells[4])});
  }
  return out;
}

/// The ego (vClass `vclass`, maxSpeed 30, speedFactor 1) on ab (200 m, 20 m/s) → bc (200 m,
/// 20 m/s, passengers 8 m/s), from 20 m on ab at 18 m/s; cycles.csv rows of the run.
std::vector<Row> drive(const std::string& vclass) {
  Scratch dir;
  dir.write("n.nod.xml",
            "<nodes><node id=\"a\" x=\"0\" y=\"0\"/><node id=\"b\" x=\"200\" y=\"0\"/>"
            "<node id=\"c\" x=\"400\" y=\"0\"/></nodes>\n");
  dir.write("n.edg.xml",
            "<edges><edge id=\"ab\" from=\"a\" to=\"b\" numLanes=\"1\" speed=\"20\"/>"
            "<edge id=\"bc\" from=\"b\" to=\"c\" numLanes=\"1\" speed=\"20\" type=\"slowcars\"/>"
            "</edges>\n");
  dir.write("n.typ.xml",
            "<types><type id=\"slowcars\" numLanes=\"1\" speed=\"20\">"
            "<restriction vClass=\"passenger\" speed=\"8\"/></type></types>\n");
  const std::string cmd = "netconvert -n " + quote(dir.path("n.nod.xml")) + " -e " +
                          quote(dir.path("n.edg.xml")) + " -t " + quote(dir.path("n.typ.xml")) +
                          " -o " + quote(dir.path("n.net.xml")) + " >/dev/null 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  dir.write("ego.rou.xml",
            "<routes><vType id=\"ego_type\" vClass=\"" + vclass +
                "\" length=\"4.5\" width=\"1.8\" accel=\"2.6\" decel=\"4.5\" sigma=\"0\" "
                "maxSpeed=\"30\" speedDev=\"0\"/><route id=\"r\" edges=\"ab bc\"/>"
                "<vehicle id=\"ego\" type=\"ego_type\" route=\"r\" depart=\"0\" departPos=\"20\" "
                "departSpeed=\"18\"/></routes>\n");
  dir.write("traffic.rou.xml", "<routes/>\n");
  const std::string ini = dir.write(
      "s.ini",
      "[sim]\nnet = n.net.xml\nroutes = ego.rou.xml\nstep_length = 0.05\nduration = 60\n"
      "seed = 1\n\n[ego]\nid = ego\n\n[traffic]\ndensity = 0\nroutes = traffic.rou.xml\n\n"
      "[planner]\nparticles = 20\niterations = 10\n");
  const auto r =
      swarmdrive::test::run_swarmdrive("run " + quote(ini) + " --out " + quote(dir.path("out")));
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  return rows_of(slurp(fs::path(dir.path("out")) / "cycles.csv"));
}

/// The ego's highest speed (m/s) while its front bumper (3.51 m ahead of the rear axle) is in
/// [from_m, to_m) of x.
double max_speed_with_front_in(const std::vector<Row>& rows, double from_m, double to_m) {
  double v = -1.0;
  for (const Row& row : rows) {
    const double front = row.x_m + 3.51;
    if (front >= from_m && front < to_m) v = std::max(v, row.speed_mps);
  }
  return v;
}

TEST(CliRunSpeedRestriction, APassengerEgoSlowsToItsClasssLimitBeforeTheRestrictedEdge) {
  const std::vector<Row> rows = drive("passenger");
  ASSERT_FALSE(rows.empty());
  EXPECT_GT(max_speed_with_front_in(rows, 60.0, 120.0), 17.0) << "fast on ab (20 m/s)";
  // Entering bc (x = 200 m, the junction is a point) and on it: the 8 m/s restriction, with the
  // ramp's allowance for the last metre and the plan's lag (measured: at most 8.59 m/s).
  const double entering = max_speed_with_front_in(rows, 199.0, 260.0);
  EXPECT_GT(entering, 0.0) << "it got there";
  EXPECT_LT(entering, 8.0 * 1.1 + 0.1);
  EXPECT_GT(entering, 6.5) << "and drives the limit, not slower";
  std::cout << "passenger: max speed with the front on ab 60-120 m "
            << max_speed_with_front_in(rows, 60.0, 120.0) << " m/s, entering bc " << entering
            << " m/s\n";
}

TEST(CliRunSpeedRestriction, ATruckEgoIsNotRestricted) {
  const std::vector<Row> rows = drive("truck");
  ASSERT_FALSE(rows.empty());
  EXPECT_GT(max_speed_with_front_in(rows, 199.0, 260.0), 17.0);
}

}  // namespace
