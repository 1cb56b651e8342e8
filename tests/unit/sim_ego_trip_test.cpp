// sim::read_ego_trip: the ego found by pugixml in generated route files (vehicle, trip, flow
// vehicle, route reference; comments, nested elements, decoys), its depart and arrival
// attributes, and the errors that name the files.
#include <gtest/gtest.h>

#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/sim/ego_trip.hpp"
#include "test_support.hpp"

namespace swarmdrive::sim {
namespace {

using TempDir = test::ScratchDir;

#define EXPECT_CONTAINS(text, part) EXPECT_NE((text).find(part), std::string::npos) << (text)

std::string error_of(const Scenario& s) {
  try {
    read_ego_trip(s);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return {};
}

Scenario ini_scenario(const std::vector<std::string>& routes, double duration_s = 3600.0) {
  Scenario s;
  s.file = "/scenarios/test.ini";
  s.routes = routes;
  s.duration_s = duration_s;
  return s;
}

/// What the generator put into a route file for the ego.
struct Expected {
  std::optional<double> depart_s;
  std::optional<double> arrival_pos_m;
  std::optional<int> arrival_lane;
  std::optional<double> arrival_speed_mps;
};

/// A route file with decoys around the ego, defined in one of four ways (kind 0..3).
class RouteFileGenerator {
 public:
  explicit RouteFileGenerator(unsigned seed) : rng_(seed) {}

  /// The file text; the ego's id and what read_ego_trip must find are written to id/expected.
  std::string make(int kind, std::string& id, Expected& expected) {
    std::ostringstream x;
    x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- generated for a test -->\n"
         "<routes xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\">\n"
         "  <vType id=\"t\" maxSpeed=\"20\"/>\n  <route id=\"shared\" edges=\"a b c\"/>\n";
    id = kind == 2 ? "ego_flow." + std::to_string(pick(0, 5)) : "ego";
    // Decoys before: a commented-out ego, other ids sharing a prefix, a flow of another name.
    x << "  <!-- <vehicle id=\"" << id << "\" depart=\"999\" arrivalPos=\"-1\"/> -->\n";
    x << "  <vehicle id=\"" << id << "x\" depart=\"1\" arrivalPos=\"2\"><route edges=\"a\"/>"
      << "</vehicle>\n";
    x << "  <trip id=\"x" << id << "\" depart=\"2\" from=\"a\" to=\"c\" arrivalLane=\"1\"/>\n";
    x << "  <flow id=\"ego_flo\" begin=\"0\" end=\"100\" period=\"3\" route=\"shared\"/>\n";
    const double depart = pick(0, 200) * 0.5;
    const std::string arrival = arrival_attributes(expected);
    switch (kind) {
      case 0:  // vehicle with a nested route, stops and params
        x << "  <vehicle id=\"ego\" type=\"t\" depart=\"" << depart << "\"" << arrival
          << ">\n    <route edges=\"a b c\"/>\n    <stop lane=\"b_0\" duration=\"5\">"
          << "<param key=\"k\" value=\"v\"/></stop>\n    <param key=\"id\" value=\"ego2\"/>\n"
          << "  </vehicle>\n";
        expected.depart_s = depart;
        break;
      case 1:  // vehicle with a route reference (SUMO's <route> has no arrival attributes)
        x << "  <vehicle id='ego' route='shared' depart='" << depart << "'" << arrival << "/>\n";
        expected.depart_s = depart;
        break;
      case 2: {  // the n-th vehicle of a flow
        const double begin = pick(0, 20);
        static constexpr double kPeriods[] = {1, 2, 3, 4, 5, 6, 8, 9, 10};  // 3600 / p exact
        const double period = kPeriods[pick(0, 8)];
        const int mode = pick(0, 2);
        x << "  <flow id=\"ego_flow\" type=\"t\" begin=\"" << begin << "\" ";
        if (mode == 0) x << "period=\"" << period << "\" end=\"" << begin + 10 * period << "\"";
        if (mode == 1) x << "vehsPerHour=\"" << 3600.0 / period << "\" number=\"6\"";
        if (mode == 2) x << "number=\"8\" end=\"" << begin + 8 * period << "\"";
        x << arrival << ">\n    <route edges=\"a b\"/>\n  </flow>\n";
        const int n = std::stoi(id.substr(id.find('.') + 1));
        expected.depart_s = begin + n * period;
        break;
      }
      default:  // a trip, depart as SUMO's H:M:S
        x << "  <trip id=\"ego\" depart=\"0:01:" << depart / 10 << "\" from=\"a\" to=\"c\""
          << arrival << "/>\n";
        expected.depart_s = 60.0 + depart / 10;
        break;
    }
    x << "  <vehicle id=\"after\" depart=\"300\" arrivalSpeed=\"4\"><route edges=\"c\"/>"
      << "</vehicle>\n</routes>\n";
    return x.str();
  }

 private:
  int pick(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }

  /// Random arrival attributes, numeric or one of SUMO's words (→ nullopt).
  std::string arrival_attributes(Expected& e) {
    std::string a;
    e = {};
    switch (pick(0, 3)) {
      case 0:
        break;
      case 1:
        a += " arrivalPos=\"max\"";
        break;
      case 2:
        a += " arrivalPos=\"random\"";
        break;
      default: {
        const double pos = pick(-40, 40) * 0.25;
        a += " arrivalPos=\"" + number(pos) + "\"";
        e.arrival_pos_m = pos;
      }
    }
    switch (pick(0, 3)) {
      case 0:
        break;
      case 1:
        a += " arrivalLane=\"current\"";
        break;
      case 2:
        a += " arrivalLane=\"first\"";
        break;
      default: {
        const int lane = pick(0, 3);
        a += " arrivalLane=\"" + std::to_string(lane) + "\"";
        e.arrival_lane = lane;
      }
    }
    switch (pick(0, 2)) {
      case 0:
        break;
      case 1:
        a += " arrivalSpeed=\"current\"";
        break;
      default: {
        const double v = pick(0, 30) * 0.5;
        a += " arrivalSpeed=\"" + number(v) + "\"";
        e.arrival_speed_mps = v;
      }
    }
    return a;
  }
  static std::string number(double v) {
    std::ostringstream os;
    os << v;
    return os.str();
  }
  std::mt19937 rng_;
};

// The property: whatever way the ego is defined, in whichever file, among decoys, comments and
// nested elements, read_ego_trip finds exactly the generated values.
TEST(EgoTrip, FindsTheEgoInGeneratedRouteFiles) {
  for (unsigned seed = 1; seed <= 200; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    TempDir dir;
    RouteFileGenerator gen(seed);
    std::string id;
    Expected want;
    const int kind = static_cast<int>(seed % 4);
    const std::string ego_file = dir.write("ego.rou.xml", gen.make(kind, id, want));
    // The ego's file first, last or between files without it.
    std::vector<std::string> files = {
        dir.write("parked.rou.xml", "<routes><vehicle id=\"p\" depart=\"0\"/></routes>"),
        dir.write("traffic.rou.xml", "<routes><flow id=\"f\" begin=\"0\" number=\"3\"/></routes>")};
    files.insert(files.begin() + (seed % 3), ego_file);
    Scenario s = ini_scenario(files);
    s.ego_id = id;
    const EgoTrip trip = read_ego_trip(s);
    EXPECT_EQ(trip.file, ego_file);
    ASSERT_TRUE(trip.depart_s.has_value());
    EXPECT_NEAR(*trip.depart_s, *want.depart_s, 1e-9);
    EXPECT_EQ(trip.arrival_pos_m, want.arrival_pos_m);
    EXPECT_EQ(trip.arrival_lane, want.arrival_lane);
    EXPECT_EQ(trip.arrival_speed_mps, want.arrival_speed_mps);
  }
}

// Not defined: one line naming the scenario, the id and every file searched.
TEST(EgoTrip, MissingEgoNamesTheFiles) {
  TempDir dir;
  const std::string a = dir.write("a.rou.xml",
                                  "<routes><!-- <vehicle id=\"ego\" depart=\"0\"/> -->"
                                  "<vehicle id=\"egon\" depart=\"0\"/><flow id=\"ego\" number=\"2\""
                                  " begin=\"0\" end=\"10\"/></routes>");
  const std::string b =
      dir.write("b.rou.xml", "<routes><person id=\"ego\" depart=\"0\"/></routes>");
  const std::string e = error_of(ini_scenario({a, b}));
  EXPECT_EQ(e,
            "/scenarios/test.ini: ego.id 'ego': no <vehicle> or <trip> with this id, nor a "
            "<flow> making it, in the route files (" +
                a + ", " + b + ")");
  // A flow makes only the vehicles of its schedule: ego.2 of a 2-vehicle flow does not exist.
  Scenario s = ini_scenario({a});
  s.ego_id = "ego.2";
  EXPECT_CONTAINS(error_of(s), "ego.id 'ego.2': no <vehicle> or <trip>");
  s.ego_id = "ego.1";
  EXPECT_EQ(read_ego_trip(s).depart_s, 5.0);
  s.ego_id = "ego.x";
  EXPECT_CONTAINS(error_of(s), "ego.id 'ego.x'");
}

// The departure must lie in the run; the messages of the co-simulation's former check.
TEST(EgoTrip, DepartOutsideTheRunIsAnInputError) {
  TempDir dir;
  const std::string r = dir.write("ego.rou.xml",
                                  "<routes><vehicle id=\"ego\" depart=\"10\">"
                                  "<route edges=\"a\"/></vehicle></routes>");
  EXPECT_EQ(error_of(ini_scenario({r}, 3.0)),
            "/scenarios/test.ini: ego.id 'ego' departs at 10 s in " + r +
                ", not before the end of the run (sim.duration = 3 s)");
  Scenario late = ini_scenario({r}, 60.0);
  late.begin_s = 20.0;  // SUMO skips vehicles that depart before the begin
  EXPECT_EQ(error_of(late), "/scenarios/test.ini: ego.id 'ego' departs at 10 s in " + r +
                                ", before the begin of the run (20 s): SUMO skips it");
  EXPECT_EQ(read_ego_trip(ini_scenario({r}, 10.5)).depart_s, 10.0);
}

// SUMO numbers a flow's vehicles from the run's begin: those scheduled before it are skipped
// (measured with SUMO 1.15: period 4 from 0, --begin 10 → f.0 is the 12 s vehicle; number 4 over
// [0, 20], --begin 10 → g.0 at 10 s, g.2 does not exist).
TEST(EgoTrip, FlowVehiclesAreCountedFromTheBegin) {
  TempDir dir;
  const std::string r = dir.write(
      "f.rou.xml",
      "<routes><flow id=\"f\" begin=\"0\" end=\"20\" period=\"4\"/>"
      "<flow id=\"g\" begin=\"0\" end=\"20\" number=\"4\"/>"
      "<flow id=\"p\" begin=\"0\" end=\"20\" probability=\"0.2\" number=\"5\"/></routes>");
  Scenario s = ini_scenario({r});
  s.begin_s = 10.0;
  s.ego_id = "f.0";
  EXPECT_EQ(read_ego_trip(s).depart_s, 12.0);
  s.ego_id = "g.0";
  EXPECT_EQ(read_ego_trip(s).depart_s, 10.0);
  s.ego_id = "g.1";
  EXPECT_EQ(read_ego_trip(s).depart_s, 15.0);
  s.ego_id = "g.2";
  EXPECT_CONTAINS(error_of(s), "'g.2'");
  s.ego_id = "p.4";  // random departures: defined, depart unknown
  const EgoTrip p = read_ego_trip(s);
  EXPECT_EQ(p.file, r);
  EXPECT_FALSE(p.depart_s.has_value());
}

// A .sumocfg: its route files, then the additional files that may hold vehicles.
TEST(EgoTrip, SumocfgFilesIncludeAdditionalFiles) {
  TempDir dir;
  Scenario s;
  s.file = dir.path("x.sumocfg");
  s.sumocfg = s.file;
  s.sumocfg_settings.route_files = {dir.write("r.rou.xml", "<routes/>")};
  s.sumocfg_settings.additional_files = {
      dir.write("v.add.xml",
                "<additional><vehicle id=\"ego\" depart=\"1\" arrivalLane=\"2\"/>"
                "</additional>")};
  const EgoTrip t = read_ego_trip(s);
  EXPECT_EQ(t.file, dir.path("v.add.xml"));
  EXPECT_EQ(t.arrival_lane, 2);
}

// Gzipped route files are SUMO's to read: without the ego elsewhere, an empty EgoTrip.
TEST(EgoTrip, GzippedFilesAreNotScanned) {
  TempDir dir;
  const std::string gz = dir.write("r.rou.xml.gz", std::string("\x1f\x8b\x08\x00garbage", 12));
  const std::string plain = dir.write("p.rou.xml", "<routes/>");
  const EgoTrip t = read_ego_trip(ini_scenario({plain, gz}));
  EXPECT_TRUE(t.file.empty());
  EXPECT_FALSE(t.depart_s || t.arrival_pos_m || t.arrival_lane || t.arrival_speed_mps);
  const std::string ego =
      dir.write("e.rou.xml", "<routes><trip id=\"ego\" depart=\"3\"/></routes>");
  EXPECT_EQ(read_ego_trip(ini_scenario({gz, ego})).file, ego);
}

// A file that is not well-formed XML: named, with the line.
TEST(EgoTrip, MalformedRouteFileIsNamed) {
  TempDir dir;
  const std::string bad = dir.write("bad.rou.xml",
                                    "<routes>\n<vehicle id=\"ego\"\n depart=0/>\n"
                                    "</routes>\n");
  EXPECT_CONTAINS(error_of(ini_scenario({bad})), bad + ": not well-formed XML (line 3): ");
}

}  // namespace
}  // namespace swarmdrive::sim
