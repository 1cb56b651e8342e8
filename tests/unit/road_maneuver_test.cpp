// The maneuver layer without SUMO: stop lines for lights, stop signs and yield links.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "swarmdrive/road/maneuver.hpp"

namespace swarmdrive::road {
namespace {

LinkAhead link(char state, double stop_s, const std::string& junction = "J") {
  LinkAhead l;
  l.key = junction + "_in";
  l.junction = junction;
  l.via_lane = ":" + junction + "_0_0";
  l.state = state;
  l.stop_s_m = stop_s;
  return l;
}

const FoeCheck kNoFoe = [](const LinkAhead&) { return false; };
const FoeCheck kFoe = [](const LinkAhead&) { return true; };

TEST(RoadManeuver, TrafficLightStates) {
  ManeuverLayer m;
  const ManeuverEgo ego{0.0, 10.0, 8.0, 4.0};
  for (char s : {'r', 'u'}) {
    const auto stop = m.stop_line({link(s, 40.0)}, ego, kNoFoe);
    ASSERT_TRUE(stop);
    EXPECT_DOUBLE_EQ(stop->s_m, 40.0);
    EXPECT_EQ(stop->reason, "red");
  }
  const auto yellow = m.stop_line({link('y', 40.0)}, ego, kNoFoe);
  ASSERT_TRUE(yellow);
  EXPECT_EQ(yellow->reason, "yellow");
  for (char s : {'G', 'M', 'O'}) EXPECT_FALSE(m.stop_line({link(s, 40.0)}, ego, kFoe)) << s;
  // A red light whose line the front bumper has passed does not stop the ego.
  EXPECT_FALSE(m.stop_line({link('r', 9.0)}, ego, kNoFoe));
}

TEST(RoadManeuver, AYellowTooCloseToStopForIsDrivenThroughAlsoWhenItTurnsRed) {
  // 12.9 m/s, 4.5 m/s² at 4 m/s³: v²/2d = 18.5 m, but with the jerk ramp and the 0.35 s the plan
  // has committed to it takes 30.0 m to stand (spider_2l_tls_s34 at 177.5 s: the ego braked for
  // such a yellow 18 m before the line and crept across it at red).
  ManeuverLayer m;
  const ManeuverEgo near{0.0, 0.0, 12.9, 4.5, 0.0, 4.0};
  EXPECT_FALSE(m.stop_line({link('y', 20.0)}, near, kNoFoe)) << "the dilemma zone: go";
  const ManeuverEgo nearer{1.0, 12.9, 12.9, 4.5, 0.0, 4.0};
  EXPECT_FALSE(m.stop_line({link('r', 20.0)}, nearer, kNoFoe)) << "committed through the red";
  // Committed, but slowed down enough to stop before the line after all: it stops.
  const ManeuverEgo slowed{1.5, 12.9, 3.0, 4.5, -2.0, 4.0};
  const auto stop = m.stop_line({link('r', 20.0)}, slowed, kNoFoe);
  ASSERT_TRUE(stop);
  EXPECT_EQ(stop->reason, "red");

  // Control: the same yellow with room to stop is a stop line; a red never seen yellow is one
  // however close (the old rule, which made the ego brake into the junction above).
  ManeuverLayer fresh;
  const auto yellow = fresh.stop_line({link('y', 31.0)}, near, kNoFoe);
  ASSERT_TRUE(yellow);
  EXPECT_EQ(yellow->reason, "yellow");
  ManeuverLayer red_only;
  ASSERT_TRUE(red_only.stop_line({link('r', 20.0)}, near, kNoFoe));
}

TEST(RoadManeuver, FirstStoppingLinkWins) {
  ManeuverLayer m;
  const ManeuverEgo ego{0.0, 0.0, 10.0, 4.0};
  const auto stop =
      m.stop_line({link('r', 90.0, "B"), link('G', 30.0, "A"), link('y', 60.0, "C")}, ego, kNoFoe);
  ASSERT_TRUE(stop);
  EXPECT_DOUBLE_EQ(stop->s_m, 60.0);
  EXPECT_EQ(stop->reason, "yellow");
}

TEST(RoadManeuver, YieldOnlyWithFoeAndCommitsWithinBrakingDistance) {
  ManeuverLayer m;
  // Far from the link: a foe makes it a stop line, no foe not.
  const ManeuverEgo far{0.0, 0.0, 10.0, 4.0};
  const auto stop = m.stop_line({link('m', 50.0)}, far, kFoe);
  ASSERT_TRUE(stop);
  EXPECT_EQ(stop->reason, "yield");
  EXPECT_FALSE(m.stop_line({link('g', 50.0)}, far, kNoFoe));
  // Close (braking distance 10²/8 + 1 = 13.5 m) and free: committed, a late foe does not stop it.
  const ManeuverEgo close{1.0, 40.0, 10.0, 4.0};
  EXPECT_FALSE(m.stop_line({link('m', 50.0)}, close, kNoFoe));
  EXPECT_FALSE(m.stop_line({link('m', 50.0)}, {1.05, 40.5, 10.0, 4.0}, kFoe));
}

TEST(RoadManeuver, StopSignNeedsRestThenAGap) {
  ManeuverLayer m;
  const std::vector<LinkAhead> links{link('s', 30.0)};
  double t = 0.0;
  // Approaching: stop line.
  auto stop = m.stop_line(links, {t, 10.0, 8.0, 4.0}, kNoFoe);
  ASSERT_TRUE(stop);
  EXPECT_EQ(stop->reason, "stop_sign");
  EXPECT_DOUBLE_EQ(stop->s_m, 30.0);
  // Standing 1 m before the line: the line stays for 1 s, also while a foe approaches.
  for (; t < 0.95; t += 0.05) {
    ASSERT_TRUE(m.stop_line(links, {t, 29.0, 0.0, 4.0}, kNoFoe)) << t;
  }
  for (; t < 3.0; t += 0.05) {
    ASSERT_TRUE(m.stop_line(links, {t, 29.0, 0.0, 4.0}, kFoe)) << t;
  }
  EXPECT_FALSE(m.stop_sign_completed("J"));
  // Foe gone: go, and stay gone while the ego pulls away.
  EXPECT_FALSE(m.stop_line(links, {t, 29.0, 0.0, 4.0}, kNoFoe));
  EXPECT_TRUE(m.stop_sign_completed("J"));
  EXPECT_FALSE(m.stop_line(links, {t + 0.05, 29.1, 0.5, 4.0}, kFoe));
}

TEST(RoadManeuver, StopSignRestMustBeAtTheLine) {
  ManeuverLayer m;
  const std::vector<LinkAhead> links{link('s', 30.0)};
  // Standing 10 m before the line (e.g. queued behind a car) does not count.
  for (double t = 0.0; t < 3.0; t += 0.05) {
    ASSERT_TRUE(m.stop_line(links, {t, 20.0, 0.0, 4.0}, kNoFoe));
  }
  EXPECT_FALSE(m.stop_sign_completed("J"));
  // Rolling through slowly near the line does not count either.
  for (double t = 3.0; t < 5.0; t += 0.05) {
    ASSERT_TRUE(m.stop_line(links, {t, 28.0, 0.5, 4.0}, kNoFoe));
  }
  EXPECT_FALSE(m.stop_sign_completed("J"));
}

TEST(RoadManeuver, MemoryIsPerJunctionAndForgotten) {
  ManeuverLayer m;
  const std::vector<LinkAhead> a{link('s', 30.0, "A")};
  double t = 0.0;
  for (; t < 1.1; t += 0.05) m.stop_line(a, {t, 29.5, 0.0, 4.0}, kNoFoe);
  EXPECT_TRUE(m.stop_sign_completed("A"));
  // Another junction's stop sign is separate.
  EXPECT_TRUE(m.stop_line({link('s', 80.0, "B")}, {t, 30.0, 3.0, 4.0}, kNoFoe));
  // Junction A out of sight for longer than memory_s: forgotten.
  m.stop_line({}, {t + 10.0, 0.0, 0.0, 4.0}, kNoFoe);
  EXPECT_FALSE(m.stop_sign_completed("A"));
}

TEST(RoadManeuver, SpeedLimitBrakingProfile) {
  // 13.9 m/s now, 6.8 m/s starting 40 m ahead, 2 m/s² comfortable deceleration.
  const double far = speed_limit_ahead(13.9, {{100.0, 6.8}}, 2.0);
  EXPECT_DOUBLE_EQ(far, 13.9);  // sqrt(6.8² + 400) > 13.9: not yet within braking distance
  const double near = speed_limit_ahead(13.9, {{20.0, 6.8}}, 2.0);
  EXPECT_NEAR(near, std::sqrt(6.8 * 6.8 + 80.0), 1e-12);
  EXPECT_DOUBLE_EQ(speed_limit_ahead(13.9, {{0.0, 6.8}}, 2.0), 6.8);
  EXPECT_DOUBLE_EQ(speed_limit_ahead(13.9, {{5.0, 20.0}}, 2.0), 13.9);  // higher limits ignored
}

}  // namespace
}  // namespace swarmdrive::road
