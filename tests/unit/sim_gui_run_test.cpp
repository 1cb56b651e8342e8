// `swarmdrive run --gui` end to end under xvfb-run: sumo-gui through libtraci, the swarms drawn
// in, screenshots written, and the same driving as the headless run (skipped without xvfb-run).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "test_support.hpp"

namespace swarmdrive::test {
namespace {

const std::string kScenario = std::string(SWARMDRIVE_SOURCE_DIR) + "/scenarios/suburban_main.ini";

nlohmann::json summary(const std::string& dir) {
  std::ifstream in(fs::path(dir) / "summary.json");
  return nlohmann::json::parse(in);
}

/// cycles.csv without its plan_ms column (wall time, the one column that differs between runs).
std::string without_plan_ms(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  int drop = -1;
  while (std::getline(in, line)) {
    std::istringstream cells(line);
    std::string cell, row;
    for (int i = 0; std::getline(cells, cell, ','); ++i) {
      if (drop < 0 && cell == "plan_ms") {
        drop = i;
      }
      if (i != drop) {
        row += cell + ",";
      }
    }
    out += row + "\n";
  }
  return out;
}

bool have_xvfb_run() {
  return std::system("command -v xvfb-run >/dev/null 2>&1") == 0;
}

TEST(SimGuiRun, ScreenshotsOfTheDrawnSwarmAndTheSameRunAsHeadless) {
  if (!have_xvfb_run()) {
    GTEST_SKIP() << "xvfb-run not installed (Debian package xvfb)";
  }
  const ScratchDir dir;
  const std::string gui_out = dir.path("gui"), headless_out = dir.path("headless");
  const std::string shots = dir.path("shots");
  // xvfb-run wraps the executable: run_swarmdrive's first word is the binary, so call it here.
  const std::string common = quote(kScenario) + " --duration 3 --seed 3";
  const std::string cmd = "xvfb-run -a -s '-screen 0 1024x768x24' " + quote(SWARMDRIVE_BINARY) +
                          " run " + common + " --out " + quote(gui_out) + " --gui --screenshots " +
                          quote(shots) + " --screenshot-every 10 >/dev/null 2>" +
                          quote(dir.path("gui.err"));
  // 3 s end before the goal: exit 5, goal_not_reached (docs/cli.md), for both runs.
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status)) << slurp(dir.path("gui.err"));
  ASSERT_EQ(WEXITSTATUS(status), 5) << slurp(dir.path("gui.err"));
  const CommandResult headless = run_swarmdrive("run " + common + " --out " + quote(headless_out));
  ASSERT_EQ(headless.code, 5) << headless.err;

  // One screenshot every 10 cycles of the ~2 s after the ego departs.
  int pngs = 0;
  for (const auto& e : fs::directory_iterator(shots)) {
    EXPECT_EQ(e.path().extension(), ".png");
    ++pngs;
  }
  EXPECT_GE(pngs, 3);
  const fs::path last = fs::path(shots) / "cycle_000030.png";
  ASSERT_TRUE(fs::exists(last));
  // What the user sees: pixels of the overlay's colours (gui_overlay.cpp) in the picture —
  // initial swarm orange, optimised swarm green, chosen trajectory blue — counted by Debian's
  // matplotlib (scripts need it anyway).
  const std::string count_cmd =
      "/usr/bin/python3 -c \"import sys, matplotlib.image as m; a = (m.imread(sys.argv[1])[:, :, "
      ":3] * 255).astype(int); near = lambda c: int((abs(a - c).sum(axis=2) < 60).sum()); "
      "print(a.shape[1], a.shape[0], near([255, 140, 0]), near([30, 170, 40]), near([20, 90, "
      "255]))\" " +
      quote(last.string()) + " >" + quote(dir.path("counts"));
  ASSERT_EQ(std::system(count_cmd.c_str()), 0);
  std::istringstream counts(slurp(dir.path("counts")));
  int width = 0, height = 0, orange = 0, green = 0, blue = 0;
  counts >> width >> height >> orange >> green >> blue;
  EXPECT_GT(width, 1000);  // --window-size 1280,800 of the --gui run, less the frame
  EXPECT_GT(height, 500);
  EXPECT_GT(orange, 50) << "initial swarm drawn";
  EXPECT_GT(green, 50) << "optimised swarm drawn";
  EXPECT_GT(blue, 200) << "chosen trajectory drawn";

  // The GUI changes nothing in the driving: same SUMO run, same plans (libtraci = libsumo).
  const auto g = summary(gui_out), h = summary(headless_out);
  EXPECT_EQ(g.at("outcome"), "goal_not_reached");
  EXPECT_EQ(h.at("outcome"), "goal_not_reached");
  EXPECT_EQ(g.at("cycles"), h.at("cycles"));
  EXPECT_EQ(g.at("distance_m"), h.at("distance_m"));
  EXPECT_EQ(g.at("min_clearance_m"), h.at("min_clearance_m"));
  EXPECT_EQ(without_plan_ms(slurp(fs::path(gui_out) / "cycles.csv")),
            without_plan_ms(slurp(fs::path(headless_out) / "cycles.csv")));
}

TEST(SimGuiRun, ScreenshotsWithoutGuiAndGuiWithoutDisplayAreInputErrors) {
  const ScratchDir dir;
  const CommandResult no_gui =
      run_swarmdrive("run " + quote(kScenario) + " --out " + quote(dir.path("a")) +
                     " --screenshots " + quote(dir.path("s")));
  EXPECT_EQ(no_gui.code, 2);
  EXPECT_NE(no_gui.err.find("--screenshots: needs --gui"), std::string::npos) << no_gui.err;
  const CommandResult bad_every = run_swarmdrive("run " + quote(kScenario) + " --out " +
                                                 quote(dir.path("b")) + " --screenshot-every 0");
  EXPECT_EQ(bad_every.code, 2);
  EXPECT_NE(bad_every.err.find("--screenshot-every"), std::string::npos) << bad_every.err;
  // Without a display: unset DISPLAY for this one through env(1).
  const std::string cmd = "env -u DISPLAY " + quote(SWARMDRIVE_BINARY) + " run " +
                          quote(kScenario) + " --out " + quote(dir.path("d")) +
                          " --gui --duration 1 >/dev/null 2>" + quote(dir.path("d.err"));
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2);
  const std::string err = slurp(dir.path("d.err"));
  EXPECT_NE(err.find("DISPLAY"), std::string::npos) << err;
  EXPECT_EQ(err.find('\n'), err.size() - 1) << "one line: " << err;
}

}  // namespace
}  // namespace swarmdrive::test
