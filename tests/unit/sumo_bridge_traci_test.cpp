// sumo::Bridge over libtraci (a `sumo` / `sumo-gui` child process) against the libsumo backend,
// and sumo-gui drawing and screenshots under a private Xvfb display (skipped without Xvfb).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/sumo/bridge.hpp"
#include "test_support.hpp"

namespace swarmdrive::sumo {
namespace {

namespace fs = std::filesystem;

std::string net_path(const std::string& name) {
  return std::string(SWARMDRIVE_SOURCE_DIR) + "/sumo_nets/" + name + "/" + name + ".net.xml";
}

class SumoBridgeTraci : public ::testing::Test {
 protected:
  std::string write(const std::string& name, const std::string& text) const {
    return dir_.write(name, text);
  }
  /// Three cars with SUMO's stochastic driver (sigma 0.5) and a lane change: enough for any
  /// difference between the backends to show in the positions.
  Bridge::Options options() const {
    const std::string routes =
        write("t.rou.xml",
              "<routes>\n<vType id=\"car\" sigma=\"0.5\" speedDev=\"0.1\"/>\n"
              "<route id=\"e\" edges=\"east\"/>\n"
              "<vehicle id=\"a\" type=\"car\" route=\"e\" depart=\"0\" departLane=\"0\" "
              "departPos=\"20\" departSpeed=\"5\"/>\n"
              "<vehicle id=\"b\" type=\"car\" route=\"e\" depart=\"0\" departLane=\"0\" "
              "departPos=\"40\" departSpeed=\"0\"/>\n"
              "<vehicle id=\"c\" type=\"car\" route=\"e\" depart=\"1\" departLane=\"1\" "
              "departPos=\"5\" departSpeed=\"10\"/>\n</routes>\n");
    Bridge::Options o;
    o.args = {"-n",
              net_path("straight_test"),
              "-r",
              routes,
              "--step-length",
              "0.05",
              "--seed",
              "7",
              "--no-step-log"};
    return o;
  }
  const test::ScratchDir dir_;  ///< this test's scratch folder (removed at the end)
};

struct Trace {
  std::vector<double> xs, ys, speeds;
};

Trace drive(Bridge& b, int steps) {
  Trace t;
  for (int i = 0; i < steps; ++i) {
    b.step();
    for (const auto& id : b.vehicle_ids()) {
      const VehicleInfo v = b.vehicle(id);
      t.xs.push_back(v.front.x);
      t.ys.push_back(v.front.y);
      t.speeds.push_back(v.speed_mps);
    }
  }
  return t;
}

TEST_F(SumoBridgeTraci, LibtraciRunsTheSameSimulationAsLibsumo) {
  Trace in_process, over_traci;
  {
    const std::unique_ptr<Bridge> b_owner = open_bridge(options());
    Bridge& b = *b_owner;
    in_process = drive(b, 200);
  }
  {
    Bridge::Options o = options();
    o.libtraci = true;
    const std::unique_ptr<Bridge> b_owner = open_bridge(o);
    Bridge& b = *b_owner;
    EXPECT_NEAR(b.step_length_s(), 0.05, 1e-12);
    over_traci = drive(b, 200);
    EXPECT_NEAR(b.time_s(), 10.0, 1e-9);
  }
  ASSERT_GT(in_process.xs.size(), 400u);
  ASSERT_EQ(in_process.xs.size(), over_traci.xs.size());
  for (std::size_t i = 0; i < in_process.xs.size(); ++i) {
    // TraCI sends doubles as 8 bytes: the same simulation gives the same numbers.
    ASSERT_EQ(in_process.xs[i], over_traci.xs[i]) << i;
    ASSERT_EQ(in_process.ys[i], over_traci.ys[i]) << i;
    ASSERT_EQ(in_process.speeds[i], over_traci.speeds[i]) << i;
  }
}

TEST_F(SumoBridgeTraci, FailedStartQuotesSumoAndReturnsAtOnce) {
  const std::string bad_net = write("bad.net.xml", "<net><garbage");
  Bridge::Options o;
  o.args = {"-n", bad_net};
  o.libtraci = true;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    open_bridge(o);
    ADD_FAILURE() << "no exception";
  } catch (const SimulationError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("SUMO exited"), std::string::npos) << what;
    EXPECT_NE(what.find(bad_net), std::string::npos) << "SUMO's own message: " << what;
  }
  // Not libtraci's connection retries (1 s each): SUMO's exit is noticed.
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
  Bridge::Options ok = options();
  ok.libtraci = true;
  const std::unique_ptr<Bridge> b_owner = open_bridge(ok);
  Bridge& b = *b_owner;  // the failed start left nothing open
  b.step();
  EXPECT_NEAR(b.time_s(), 0.05, 1e-9);
}

TEST_F(SumoBridgeTraci, DrawShapeNeedsTwoPointsAndGuiCallsNeedTheGui) {
  const std::unique_ptr<Bridge> b_owner = open_bridge(options());
  Bridge& b = *b_owner;
  EXPECT_THROW(b.draw_shape("p", {Vec2(0, 0)}, Rgba{255, 0, 0}), InputError);
  b.draw_shape("p", {Vec2(0, 0), Vec2(10, 0)}, Rgba{255, 0, 0});
  b.draw_shape("p", {Vec2(0, 0), Vec2(10, 5), Vec2(20, 5)}, Rgba{0, 255, 0});  // replaced
  b.remove_shape("p");
  b.remove_shape("never_drawn");
  EXPECT_FALSE(b.gui());
  EXPECT_THROW(b.gui_screenshot(dir_.path("x.png")), SimulationError);
  EXPECT_THROW(b.gui_track("a"), SimulationError);
}

/// Pids of the processes whose parent is `parent` (/proc/<pid>/stat), with their command names.
std::vector<std::pair<pid_t, std::string>> children_of(pid_t parent) {
  std::vector<std::pair<pid_t, std::string>> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) {
      continue;
    }
    std::ifstream in(e.path() / "stat");
    std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto open = stat.find('('), close = stat.rfind(')');
    if (open == std::string::npos || close == std::string::npos) {
      continue;
    }
    std::istringstream rest(stat.substr(close + 2));  // "<state> <ppid> ..."
    char state = 0;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent) {
      out.emplace_back(std::stoi(name), stat.substr(open + 1, close - open - 1));
    }
  }
  return out;
}

/// The process exists and has not exited (a zombie nobody reaped counts as exited).
bool alive(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = stat.rfind(')');
  return close != std::string::npos && close + 2 < stat.size() && stat[close + 2] != 'Z' &&
         stat[close + 2] != 'X';
}

TEST_F(SumoBridgeTraci, SumoEndsWhenTheProcessThatStartedItDies) {
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  Bridge::Options o = options();
  o.libtraci = true;
  const pid_t owner = ::fork();
  ASSERT_GE(owner, 0);
  if (owner == 0) {  // a process with a Bridge that is killed without closing it
    ::close(ready[0]);
    try {
      const std::unique_ptr<Bridge> b = open_bridge(o);
      b->step();
      (void)!::write(ready[1], "r", 1);
      for (;;) {
        ::pause();
      }
    } catch (...) {
      ::_exit(1);
    }
  }
  ::close(ready[1]);
  char c = 0;
  const bool started = ::read(ready[0], &c, 1) == 1;
  ::close(ready[0]);
  std::vector<std::pair<pid_t, std::string>> sumo;
  for (const auto& child : children_of(owner)) {
    if (child.second == "sumo") {
      sumo.push_back(child);
    }
  }
  ::kill(owner, SIGKILL);
  ::waitpid(owner, nullptr, 0);
  ASSERT_TRUE(started) << "the Bridge did not start in the child process";
  // The killed process's TraCI connection closes and SUMO ends (up to 30 s). Not a test of the
  // SIGTERM that PR_SET_PDEATHSIG sends as well: SUMO's handler only asks it to stop at the end
  // of a step, which a SUMO blocked on an open connection never reaches (measured).
  for (int i = 0; i < 600 && sumo.size() == 1 && alive(sumo[0].first); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const bool outlived = sumo.size() == 1 && alive(sumo[0].first);
  for (const auto& p : sumo) {
    ::kill(p.first, SIGKILL);  // no-op when it exited as it should
  }
  ASSERT_EQ(sumo.size(), 1u) << "one `sumo` child of the Bridge's process";
  EXPECT_FALSE(outlived) << "SUMO (pid " << sumo[0].first << ") outlived its parent";
}

/// A private Xvfb server for the test's lifetime (DISPLAY set while it lives).
class Xvfb {
 public:
  Xvfb() {
    installed_ = std::system("command -v Xvfb >/dev/null 2>&1") == 0;
    if (!installed_) {
      return;
    }
    // A display number no other X server holds (its lock file); Xvfb refuses a taken one, so
    // parallel tests that race for the same number just try the next. One bounded wait for all
    // attempts (60 s: a loaded machine is slow, not broken); a server that is still starting
    // when it ends is a failure, not a reason to try another number.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    for (int n = 100 + ::getpid() % 400; n < 1000 && pid_ <= 0; n += 7) {
      const std::string lock = "/tmp/.X" + std::to_string(n) + "-lock";
      const std::string socket = "/tmp/.X11-unix/X" + std::to_string(n);
      if (fs::exists(lock) || fs::exists(socket)) {
        continue;
      }
      display_ = ":" + std::to_string(n);
      pid_ = ::fork();
      if (pid_ == 0) {
        ::execlp("Xvfb", "Xvfb", display_.c_str(), "-screen", "0", "1280x1024x24", "-nolisten",
                 "tcp", static_cast<char*>(nullptr));
        ::_exit(127);
      }
      while (!fs::exists(socket) && std::chrono::steady_clock::now() < deadline) {
        int status = 0;
        if (::waitpid(pid_, &status, WNOHANG) == pid_) {  // refused (taken) or failed
          pid_ = -1;
          break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(25));
      }
      if (pid_ > 0 && !fs::exists(socket)) {
        stop();  // still starting after the whole wait: broken, not slow
        why_ = "Xvfb " + display_ + " did not open its socket within 60 s";
        return;
      }
      if (pid_ <= 0 && std::chrono::steady_clock::now() >= deadline) {
        why_ = "Xvfb refused every display number tried within 60 s";
        return;
      }
    }
    if (pid_ <= 0) {
      return;
    }
    const char* old = std::getenv("DISPLAY");
    saved_ = old != nullptr ? old : "";
    had_ = old != nullptr;
    ::setenv("DISPLAY", display_.c_str(), 1);
  }
  ~Xvfb() {
    stop();
    if (had_) {
      ::setenv("DISPLAY", saved_.c_str(), 1);
    } else {
      ::unsetenv("DISPLAY");
    }
  }
  Xvfb(const Xvfb&) = delete;
  Xvfb& operator=(const Xvfb&) = delete;
  bool installed() const { return installed_; }    ///< the Xvfb binary is on PATH
  bool ok() const { return pid_ > 0; }             ///< it runs and DISPLAY names it
  const std::string& why() const { return why_; }  ///< why it is not ok

 private:
  void stop() {
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      ::waitpid(pid_, nullptr, 0);
    }
    pid_ = -1;
  }
  std::string display_, saved_;
  std::string why_ = "Xvfb did not start a display";
  bool had_ = false;
  bool installed_ = false;
  pid_t pid_ = -1;
};

/// Reads the width and height of a PNG file from its IHDR chunk (0 if it is not a PNG).
std::pair<int, int> png_size(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  unsigned char h[24] = {};
  in.read(reinterpret_cast<char*>(h), sizeof h);
  if (!in || h[1] != 'P' || h[2] != 'N' || h[3] != 'G') {
    return {0, 0};
  }
  const auto be32 = [&](int at) {
    return (h[at] << 24) | (h[at + 1] << 16) | (h[at + 2] << 8) | h[at + 3];
  };
  return {be32(16), be32(20)};
}

TEST_F(SumoBridgeTraci, SumoGuiDrawsTracksAndTakesScreenshots) {
  // Skipped only where a dependency is absent; installed but broken is a failure.
  if (std::system("command -v sumo-gui >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "no sumo-gui on PATH (Debian package sumo)";
  }
  Xvfb x;
  if (!x.installed()) {
    GTEST_SKIP() << "no Xvfb (Debian package xvfb)";
  }
  ASSERT_TRUE(x.ok()) << "Xvfb is installed but broken: " << x.why();
  Bridge::Options o = options();
  o.gui = true;
  o.args.insert(o.args.end(), {"--window-size", "800,600", "--delay", "0"});
  const std::unique_ptr<Bridge> b_owner = open_bridge(o);
  Bridge& b = *b_owner;
  EXPECT_TRUE(b.gui());
  b.step();
  b.gui_track("a", 400.0);
  b.draw_shape("swarm_0", {Vec2(0, -1.6), Vec2(30, -1.6), Vec2(60, 0)}, Rgba{255, 140, 0}, false,
               0.2, 30);
  const fs::path shot = dir_.path("view.png");
  b.gui_screenshot(shot.string());
  b.step();  // the screenshot is taken when this step is drawn
  b.step();
  for (int i = 0; i < 40 && !fs::exists(shot); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_TRUE(fs::exists(shot));
  const auto [w, h] = png_size(shot);
  EXPECT_GT(w, 200);
  EXPECT_GT(h, 200);
  EXPECT_GT(fs::file_size(shot), 2000u) << "more than a blank image";
}

}  // namespace
}  // namespace swarmdrive::sumo
