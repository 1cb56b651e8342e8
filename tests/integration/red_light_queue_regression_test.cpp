// Regression of issue 12's random network seed 4 (`SEED=4 ../shared/tools/random-network-check`):
// the ego followed t14 on edge -3 towards a red light; t14 braked behind the queue standing at
// the light (t7) but the world builder predicted it at constant speed through the red, the
// planner kept a ~6 m gap at 12 m/s, every particle was invalid from 68.05 s and the fallback
// ran into t14 from behind at 68.55 s (SUMO's FCD: t14 ahead of the ego on -3_1, both SUMO-known
// lanes; t14 could not have avoided it). Now t14 is predicted to stop behind t7 and the ego
// stops behind t14. The network, traffic and ego route are made here with the random-network
// check's own commands and seeds (SUMO 1.15 tools: deterministic); 75 s of simulated time
// (~30 s wall), judged by the safety monitor and independently by scripts/check_fcd.py.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "integration_support.hpp"

namespace {

namespace fs = std::filesystem;
using swarmdrive::integration::shell;
using swarmdrive::integration::text_of;

TEST(RedLightQueueRegression, RandomNetworkSeed4FollowsIntoTheQueueWithoutCollision) {
  const fs::path dir = fs::temp_directory_path() / "swarmdrive_it_red_light_queue_seed4";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string tools = "/usr/share/sumo/tools/randomTrips.py";
  // ../shared/tools/random-network-check with SEED=4 (2 lanes = 4 % 3 + 1), but ending at 75 s.
  const std::string make =
      "cd " + dir.string() +
      " && export SUMO_HOME=/usr/share/sumo"
      " && netgenerate --rand --rand.iterations 60 --seed 4 -L 2 --tls.guess"
      " --rand.max-distance 250 --rand.min-distance 100 --default.speed 16.7 -o rand.net.xml"
      " && python3 " +
      tools +
      " -n rand.net.xml -r traffic.rou.xml -o t.xml -b 0 -e 200 -p 2"
      " --fringe-factor 10 --min-distance 800 --seed 4 --validate --prefix t"
      " && python3 " +
      tools +
      " -n rand.net.xml -r ego.rou.xml -o e.xml -b 20 -e 21 -p 1"
      " --fringe-factor 1000 --min-distance 1200 --seed 5 --validate --prefix ego"
      " && printf '<configuration><input><net-file value=\"rand.net.xml\"/><route-files "
      "value=\"traffic.rou.xml,ego.rou.xml\"/></input><time><begin value=\"0\"/><end "
      "value=\"75\"/></time></configuration>\\n' > rand.sumocfg";
  ASSERT_EQ(shell("(" + make + ") > " + (dir / "make.log").string() + " 2>&1"), 0)
      << text_of(dir / "make.log");
  // The situation is there: t14 and the ego on edge -3 ahead of the light (route files).
  ASSERT_NE(text_of(dir / "ego.rou.xml").find(" -3 "), std::string::npos)
      << text_of(dir / "ego.rou.xml");

  const int run =
      shell("cd " + dir.string() + " && SUMO_HOME=/usr/share/sumo " + SWARMDRIVE_BINARY +
            " run --sumocfg rand.sumocfg --ego ego0 --fcd --out " + "out > run.log 2>&1");
  std::ifstream js(dir / "out" / "summary.json");
  ASSERT_TRUE(js) << text_of(dir / "run.log");
  const nlohmann::json summary = nlohmann::json::parse(js);
  // 75 s is before the destination: goal_not_reached (exit 5), not a collision (exit 1).
  EXPECT_EQ(summary.at("collisions").get<int>(), 0) << summary.at("events").dump(2);
  EXPECT_EQ(summary.at("outcome"), "goal_not_reached") << summary.dump(2);
  EXPECT_EQ(run, 5);
  EXPECT_DOUBLE_EQ(summary.at("sim_time_s").get<double>(), 75.0);
  EXPECT_GT(summary.at("min_clearance_m").get<double>(), 0.1);

  // SUMO's own account: no footprint overlap, no SUMO collision, no red light crossed.
  const int check = shell("cd " + dir.string() + " && /usr/bin/python3 " + SWARMDRIVE_SOURCE_DIR +
                          "/scripts/check_fcd.py out rand.net.xml " +
                          "--routes traffic.rou.xml,ego.rou.xml --ego ego0 > check.log 2>&1");
  std::ifstream cj(dir / "out" / "fcd_check.json");
  ASSERT_TRUE(cj) << text_of(dir / "check.log");
  const nlohmann::json c = nlohmann::json::parse(cj);
  EXPECT_EQ(check, 0) << text_of(dir / "check.log");
  EXPECT_EQ(c.at("overlaps").get<int>(), 0) << c.at("overlap_episodes").dump();
  EXPECT_EQ(c.at("sumo_collisions").get<int>(), 0);
  EXPECT_EQ(c.at("red_crossings").get<int>(), 0);
  // It followed t14 up the queue on -3 (its front ~200 m along that 223 m edge at 75 s, after
  // the route's 177 m first edge -23), not stopping short of it.
  EXPECT_GT(c.at("distance_covered_m").get<double>(), 330.0);
  if (check == 0 && run == 5) fs::remove_all(dir);  // keep the evidence of failures only
}

}  // namespace
