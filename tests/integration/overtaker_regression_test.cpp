// Regression of the density sweep's side_street_junction density 300 seed 3 collision: SUMO's
// eb_through.0 overtakes the ego and the parked car through the westbound lane from t ≈ 19 s;
// the world builder predicted it along that lane's direction (driving west, away from the ego),
// the ego pulled out beside it and the two touched at 24.45 s and again when the car cut back in
// at 25.4 s (1.09 m² overlap). Now it is predicted eastwards and the ego tucks in behind the
// parked car until it has passed. At most 40 s of simulated time (~8 s wall).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace {

namespace fs = std::filesystem;

TEST(OvertakerRegression, SideStreetDensity300Seed3EndsWithoutCollision) {
  const fs::path out = fs::temp_directory_path() / "swarmdrive_it_overtaker_d300_s3";
  fs::remove_all(out);
  const std::string cmd = std::string("SUMO_HOME=/usr/share/sumo ") + SWARMDRIVE_BINARY + " run " +
                          SWARMDRIVE_SOURCE_DIR +
                          "/scenarios/side_street_junction.ini --density 300 --seed 3 "
                          "--duration 40 --stop-on-violation --out " +
                          out.string() + " > " + out.string() + ".log 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  std::ifstream js(out / "summary.json");
  ASSERT_TRUE(js) << "no summary.json in " << out;
  const nlohmann::json summary = nlohmann::json::parse(js);
  // Since foes_approaching counts only the vehicles that come through a foe link (branch
  // misses) the ego leaves the stop sign earlier and reaches its goal within the 40 s (32.2 s;
  // before: goal_not_reached at 40 s, exit 5): completed, exit 0 (docs/cli.md).
  EXPECT_EQ(WEXITSTATUS(status), 0) << summary.dump(2);
  EXPECT_EQ(summary.at("collisions").get<int>(), 0) << summary.at("events").dump(2);
  EXPECT_EQ(summary.at("outcome"), "completed");
  EXPECT_TRUE(summary.at("goal_reached").get<bool>());
  EXPECT_LT(summary.at("travel_time_s").get<double>(), 40.0);
  // It passed the parked car (x ≈ 35–39.5) and kept its distance doing so.
  EXPECT_GT(summary.at("distance_m").get<double>(), 120.0);
  EXPECT_GT(summary.at("min_clearance_m").get<double>(), 0.1);
  // One fallback cycle, at rest at the stop sign (t = 17.9 s: no sampled trajectory valid while
  // a foe crosses the junction mouth) — braking while standing; none while driving.
  EXPECT_LE(summary.at("fallback_cycles").get<int>(), 1);
}

}  // namespace
