// sumo::Bridge leaves the process as it found it: SUMO_HOME (for SUMO's XML schemas) only while
// libsumo runs, in the child's environment for libtraci; SIGPIPE ignored only while a libtraci
// Bridge is open. Both backends (libsumo in process, libtraci to a `sumo` child).
#include <gtest/gtest.h>
#include <signal.h>

#include <cstdlib>
#include <memory>
#include <string>

#include "swarmdrive/sumo/bridge.hpp"
#include "test_support.hpp"

namespace swarmdrive::sumo {
namespace {

/// SUMO_HOME unset for the test's lifetime (restored after).
class WithoutSumoHome {
 public:
  WithoutSumoHome() {
    const char* home = std::getenv("SUMO_HOME");
    had_ = home != nullptr;
    saved_ = had_ ? home : "";
    ::unsetenv("SUMO_HOME");
  }
  ~WithoutSumoHome() {
    if (had_) {
      ::setenv("SUMO_HOME", saved_.c_str(), 1);
    } else {
      ::unsetenv("SUMO_HOME");
    }
  }
  WithoutSumoHome(const WithoutSumoHome&) = delete;
  WithoutSumoHome& operator=(const WithoutSumoHome&) = delete;

 private:
  bool had_ = false;
  std::string saved_;
};

void (*sigpipe_handler())(int) {
  struct sigaction now {};
  ::sigaction(SIGPIPE, nullptr, &now);
  return now.sa_handler;
}

void count_sigpipe(int /*signal*/) {}

/// Fixture parameter: true = libtraci (a `sumo` process), false = libsumo (in process).
class SumoBridgeSideEffects : public ::testing::TestWithParam<bool> {
 protected:
  /// A route file that names its XML schema: SUMO validates it against $SUMO_HOME/data/xsd and,
  /// without SUMO_HOME (offline), refuses it ("Quitting (on error)", measured with `sumo`).
  Bridge::Options options() const {
    const std::string routes = dir_.write(
        "schema.rou.xml",
        "<routes xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
        "xsi:noNamespaceSchemaLocation=\"http://sumo.dlr.de/xsd/routes_file.xsd\">\n"
        "<route id=\"e\" edges=\"east\"/>\n<vehicle id=\"v\" route=\"e\" depart=\"0\"/>\n"
        "</routes>\n");
    Bridge::Options o;
    o.args = {"-n",
              std::string(SWARMDRIVE_SOURCE_DIR) + "/sumo_nets/straight_test/straight_test.net.xml",
              "-r", routes, "--no-step-log"};
    o.libtraci = GetParam();
    return o;
  }
  const test::ScratchDir dir_;
};

TEST_P(SumoBridgeSideEffects, SumoHomeOnlyWhileTheBridgeIsOpen) {
  const WithoutSumoHome without;
  {
    const std::unique_ptr<Bridge> bridge = open_bridge(options());
    bridge->step();
    EXPECT_TRUE(bridge->has_vehicle("v")) << "SUMO read the schema-validated route file";
    const char* home = std::getenv("SUMO_HOME");
    if (GetParam()) {
      EXPECT_EQ(home, nullptr) << "libtraci: SUMO_HOME only in the child's environment";
    } else {
      ASSERT_NE(home, nullptr);
      EXPECT_EQ(std::string(home), "/usr/share/sumo");
    }
  }
  EXPECT_EQ(std::getenv("SUMO_HOME"), nullptr);
}

TEST_P(SumoBridgeSideEffects, SumoHomeOfTheEnvironmentIsKept) {
  const WithoutSumoHome without;
  ::setenv("SUMO_HOME", "/usr/share/sumo/", 1);
  {
    const std::unique_ptr<Bridge> bridge = open_bridge(options());
    bridge->step();
    EXPECT_TRUE(bridge->has_vehicle("v"));
  }
  ASSERT_NE(std::getenv("SUMO_HOME"), nullptr);
  EXPECT_EQ(std::string(std::getenv("SUMO_HOME")), "/usr/share/sumo/");
}

TEST_P(SumoBridgeSideEffects, SigpipeDispositionRestoredOnClose) {
  struct sigaction mine {};
  mine.sa_handler = count_sigpipe;
  sigemptyset(&mine.sa_mask);
  struct sigaction before {};
  ASSERT_EQ(::sigaction(SIGPIPE, &mine, &before), 0);
  {
    const std::unique_ptr<Bridge> bridge = open_bridge(options());
    bridge->step();
    // libtraci: a write to a SUMO that died must fail, not kill this process.
    EXPECT_EQ(sigpipe_handler(), GetParam() ? SIG_IGN : &count_sigpipe);
  }
  EXPECT_EQ(sigpipe_handler(), &count_sigpipe);
  ::sigaction(SIGPIPE, &before, nullptr);
}

INSTANTIATE_TEST_SUITE_P(Backends, SumoBridgeSideEffects, ::testing::Values(false, true),
                         [](const auto& param_info) {
                           return param_info.param ? "Libtraci" : "Libsumo";
                         });

}  // namespace
}  // namespace swarmdrive::sumo
