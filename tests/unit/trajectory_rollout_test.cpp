// Rollout, derived kinematics with the prefix, pose_at and shift.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "swarmdrive/trajectory/rollout.hpp"

namespace swarmdrive::trajectory {
namespace {

using geometry::Vec2;
using geometry::wrap_angle;

constexpr double k_dt = 0.3;
constexpr double k_wheelbase = 2.8;
constexpr std::size_t k_n = 25;

void expect_pose_near(const Pose2& a, const Pose2& b, double tol_m, double tol_rad) {
  EXPECT_NEAR(a.x, b.x, tol_m);
  EXPECT_NEAR(a.y, b.y, tol_m);
  EXPECT_NEAR(wrap_angle(a.yaw_rad - b.yaw_rad), 0.0, tol_rad);
}

void expect_kin_near(const StepKinematics& a, const StepKinematics& b, double tol) {
  EXPECT_NEAR(a.speed_mps, b.speed_mps, tol);
  EXPECT_NEAR(a.accel_mps2, b.accel_mps2, tol);
  EXPECT_NEAR(a.jerk_mps3, b.jerk_mps3, tol);
  EXPECT_NEAR(a.yaw_rate_radps, b.yaw_rate_radps, tol);
  EXPECT_NEAR(a.curvature_1pm, b.curvature_1pm, tol);
  EXPECT_NEAR(a.steer_rad, b.steer_rad, tol);
  EXPECT_NEAR(a.steer_rate_radps, b.steer_rate_radps, tol);
}

/// The control of a step of arc length s (m) on exact curvature k (1/m).
Control control_from_arc(double s, double k) {
  const double l = k == 0.0 ? s : 2.0 * std::sin(0.5 * k * s) / k;
  return control_from_curvature(l, k);
}

/// Random, jagged controls (independent per step), forwards.
std::vector<Control> random_controls(std::mt19937& rng, std::size_t n) {
  std::uniform_real_distribution<double> l(0.5, 4.0);
  std::uniform_real_distribution<double> kappa(-0.3, 0.3);
  std::vector<Control> cs(n);
  for (Control& c : cs) {
    c = {l(rng), kappa(rng)};
  }
  return cs;
}

/// Smooth controls: speed and curvature vary sinusoidally with random phase.
std::vector<Control> smooth_controls(std::mt19937& rng, std::size_t n) {
  std::uniform_real_distribution<double> u(0.0, 2.0 * std::numbers::pi);
  const double phase_v = u(rng);
  const double phase_k = u(rng);
  std::vector<Control> cs(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * k_dt;
    const double v = 8.0 + 2.0 * std::sin(0.5 * t + phase_v);
    const double k = 0.05 * std::sin(0.3 * t + phase_k);
    cs[i] = control_from_arc(v * k_dt, k);
  }
  return cs;
}

std::vector<Pose2> rolled_out(const Pose2& start, const std::vector<Control>& cs) {
  std::vector<Pose2> poses(cs.size() + 1);
  rollout(start, cs, poses);
  return poses;
}

std::vector<StepKinematics> kinematics(const Prefix& prefix, std::span<const Control> cs) {
  std::vector<StepKinematics> kin(cs.size());
  derive_kinematics(prefix, cs, k_dt, k_wheelbase, kin);
  return kin;
}

// --- rollout ------------------------------------------------------------------------------------

TEST(TrajectoryRollout, StraightLineAdvancesAlongHeading) {
  const Pose2 start{1.0, 2.0, 0.5};
  const std::vector<Control> cs(k_n, Control{1.5, 0.0});
  const auto poses = rolled_out(start, cs);
  ASSERT_EQ(poses.size(), k_n + 1);
  for (std::size_t i = 0; i <= k_n; ++i) {
    const Vec2 expected = start.position() + 1.5 * static_cast<double>(i) * start.heading();
    EXPECT_NEAR((poses[i].position() - expected).norm(), 0.0, 1e-12);
    EXPECT_NEAR(poses[i].yaw_rad, 0.5, 1e-15);
  }
}

TEST(TrajectoryRollout, ConstantControlTracesTheAnalyticCircle) {
  const Control c{2.0, 0.1};
  const std::vector<Control> cs(k_n, c);
  const auto poses = rolled_out(Pose2{}, cs);
  const double r = 1.0 / arc_curvature(c);  // start at origin heading +x: centre (0, r)
  for (std::size_t i = 0; i <= k_n; ++i) {
    const double phi = static_cast<double>(i) * turn_rad(c);
    EXPECT_NEAR(poses[i].x, r * std::sin(phi), 1e-10);
    EXPECT_NEAR(poses[i].y, r * (1.0 - std::cos(phi)), 1e-10);
    EXPECT_NEAR(wrap_angle(poses[i].yaw_rad - phi), 0.0, 1e-12);
  }
}

TEST(TrajectoryRollout, EmptyControlsGiveTheStart) {
  const Pose2 start{4.0, 5.0, -1.0};
  std::vector<Pose2> poses(1);
  rollout(start, {}, poses);
  expect_pose_near(poses[0], start, 0.0, 0.0);
}

// --- kinematics ---------------------------------------------------------------------------------

TEST(TrajectoryKinematics, ConstantSpeedStraightHasNoAccelOrJerk) {
  for (const double v : {10.0, -2.0}) {  // forwards and reversing
    const std::vector<Control> cs(k_n, Control{v * k_dt, 0.0});
    const auto kin = kinematics(prefix_from_state(v, 0.0, 0.0, k_dt), cs);
    for (const StepKinematics& k : kin) {
      EXPECT_NEAR(k.speed_mps, v, 1e-12);
      EXPECT_NEAR(k.accel_mps2, 0.0, 1e-10);
      EXPECT_NEAR(k.jerk_mps3, 0.0, 1e-9);
      EXPECT_EQ(k.yaw_rate_radps, 0.0);
      EXPECT_EQ(k.curvature_1pm, 0.0);
      EXPECT_EQ(k.steer_rad, 0.0);
      EXPECT_EQ(k.steer_rate_radps, 0.0);
    }
  }
}

TEST(TrajectoryKinematics, ConstantAccelerationOnACircle) {
  const double v0 = 5.0;
  const double a = 1.5;
  const double kappa = 0.05;
  std::vector<Control> cs(k_n);
  for (std::size_t i = 0; i < k_n; ++i) {
    // Mean speed of step i is the speed at its midpoint.
    const double v_mid = v0 + a * (static_cast<double>(i) + 0.5) * k_dt;
    cs[i] = control_from_arc(v_mid * k_dt, kappa);
  }
  const auto kin = kinematics(prefix_from_state(v0, a, kappa, k_dt), cs);
  for (std::size_t i = 0; i < k_n; ++i) {
    const double v_mid = v0 + a * (static_cast<double>(i) + 0.5) * k_dt;
    EXPECT_NEAR(kin[i].speed_mps, v_mid, 1e-12);
    EXPECT_NEAR(kin[i].accel_mps2, a, 1e-9) << "step " << i;
    EXPECT_NEAR(kin[i].jerk_mps3, 0.0, 1e-8) << "step " << i;  // including j_0: prefix
    EXPECT_NEAR(kin[i].curvature_1pm, kappa, 1e-14);
    EXPECT_NEAR(kin[i].yaw_rate_radps, kappa * v_mid, 1e-12);  // θ/Δt = κ·s/Δt
    EXPECT_NEAR(kin[i].steer_rad, std::atan(k_wheelbase * kappa), 1e-14);
    EXPECT_NEAR(kin[i].steer_rate_radps, 0.0, 1e-12);
  }
}

TEST(TrajectoryKinematics, PrefixFromStateIsTheBackExtrapolatedPast) {
  // A constant-accel, constant-curvature motion that started at −2Δt: its first two steps are
  // exactly what prefix_from_state reconstructs from the state at t = 0.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> v(2.0, 20.0);
  std::uniform_real_distribution<double> acc(-3.0, 3.0);
  std::uniform_real_distribution<double> k(-0.2, 0.2);
  for (int trial = 0; trial < 500; ++trial) {
    const double v0 = v(rng);
    const double a = acc(rng);
    const double kappa = k(rng);
    const auto step = [&](int i) {
      return control_from_arc((v0 + a * (i + 0.5) * k_dt) * k_dt, kappa);
    };
    const Prefix p = prefix_from_state(v0, a, kappa, k_dt);
    EXPECT_NEAR(p.before_last.l_m, step(-2).l_m, 1e-12);
    EXPECT_NEAR(p.before_last.kappa_1pm, step(-2).kappa_1pm, 1e-12);
    EXPECT_NEAR(p.last.l_m, step(-1).l_m, 1e-12);
    EXPECT_NEAR(p.last.kappa_1pm, step(-1).kappa_1pm, 1e-12);
    EXPECT_NEAR(arc_curvature(p.last), kappa, 1e-14);
  }
}

TEST(TrajectoryKinematics, YawRateAndSteerFollowTheControls) {
  std::mt19937 rng(12);
  const auto cs = random_controls(rng, k_n);
  const Prefix prefix{Control{3.0, 0.02}, Control{3.1, -0.05}};
  const auto kin = kinematics(prefix, cs);
  double v_prev = arc_length(prefix.last) / k_dt;
  double v_prev2 = arc_length(prefix.before_last) / k_dt;
  double steer_prev = std::atan(k_wheelbase * arc_curvature(prefix.last));
  for (std::size_t i = 0; i < k_n; ++i) {
    const double v = arc_length(cs[i]) / k_dt;
    const double steer = std::atan(k_wheelbase * arc_curvature(cs[i]));
    EXPECT_NEAR(kin[i].yaw_rate_radps, turn_rad(cs[i]) / k_dt, 1e-14);
    EXPECT_NEAR(kin[i].curvature_1pm, 2.0 * std::sin(0.5 * turn_rad(cs[i])) / cs[i].l_m, 1e-14);
    EXPECT_NEAR(kin[i].steer_rad, steer, 1e-14);
    EXPECT_NEAR(kin[i].steer_rate_radps, (steer - steer_prev) / k_dt, 1e-12);
    EXPECT_NEAR(kin[i].speed_mps, v, 1e-12);
    EXPECT_NEAR(kin[i].accel_mps2, (v - v_prev) / k_dt, 1e-10);
    EXPECT_NEAR(kin[i].jerk_mps3, ((v - v_prev) - (v_prev - v_prev2)) / (k_dt * k_dt), 1e-8);
    v_prev2 = v_prev;
    v_prev = v;
    steer_prev = steer;
  }
}

TEST(TrajectoryKinematics, YawRateIntegratesToTheRolloutHeading) {
  std::mt19937 rng(15);
  const auto cs = smooth_controls(rng, k_n);
  const Pose2 start{0.0, 0.0, 0.4};
  const auto poses = rolled_out(start, cs);
  const auto kin = kinematics(prefix_from_state(8.0, 0.0, 0.0, k_dt), cs);
  double yaw = start.yaw_rad;
  for (std::size_t i = 0; i < k_n; ++i) {
    yaw += kin[i].yaw_rate_radps * k_dt;
    EXPECT_NEAR(wrap_angle(yaw - poses[i + 1].yaw_rad), 0.0, 1e-12);
  }
}

TEST(TrajectoryKinematics, PrefixFromOwnPastPosesIsContinuous) {
  // Cutting a trajectory after two steps and using the two cut steps' poses as the prefix gives
  // exactly the kinematics of the uncut trajectory: no jump in a, j or steer rate at the start.
  std::mt19937 rng(13);
  for (int trial = 0; trial < 50; ++trial) {
    const auto cs = smooth_controls(rng, k_n + 2);
    const Pose2 start{10.0 * trial, -3.0, 0.1 * trial};
    const auto poses = rolled_out(start, cs);
    const auto full = kinematics(prefix_from_state(8.0, 0.0, 0.0, k_dt), cs);
    const Prefix prefix = prefix_from_poses(poses[0], poses[1], poses[2]);
    const auto cut = kinematics(prefix, std::span<const Control>(cs).subspan(2));
    ASSERT_EQ(cut.size(), k_n);
    for (std::size_t i = 0; i < k_n; ++i) {
      expect_kin_near(cut[i], full[i + 2], 1e-8);
    }
    // And the smooth motion has small first differences at the junction.
    EXPECT_LT(std::abs(cut[0].accel_mps2 - cut[1].accel_mps2), 0.2);
    EXPECT_LT(std::abs(cut[0].jerk_mps3), 2.0);
  }
}

TEST(TrajectoryKinematics, MakeTrajectoryBundlesRolloutAndKinematics) {
  std::mt19937 rng(14);
  const auto cs = random_controls(rng, k_n);
  const Pose2 start{1.0, 1.0, 1.0};
  const Prefix prefix = prefix_from_state(5.0, 0.5, 0.01, k_dt);
  const Trajectory t = make_trajectory(start, cs, k_dt, prefix, k_wheelbase);
  EXPECT_EQ(t.dt_s, k_dt);
  ASSERT_EQ(t.controls.size(), k_n);
  ASSERT_EQ(t.poses.size(), k_n + 1);
  ASSERT_EQ(t.kinematics.size(), k_n);
  const auto poses = rolled_out(start, cs);
  const auto kin = kinematics(prefix, cs);
  for (std::size_t i = 0; i <= k_n; ++i) {
    expect_pose_near(t.poses[i], poses[i], 0.0, 0.0);
  }
  for (std::size_t i = 0; i < k_n; ++i) {
    expect_kin_near(t.kinematics[i], kin[i], 0.0);
  }
}

// --- pose_at ------------------------------------------------------------------------------------

TEST(TrajectoryPoseAt, GridTimesAreTheRolloutPoses) {
  // Bit-exact: t = i·Δt is snapped onto pose i even when i·Δt/Δt is not exactly i.
  std::mt19937 rng(21);
  const auto cs = random_controls(rng, k_n);
  const Pose2 start{-5.0, 7.0, 2.0};
  const auto poses = rolled_out(start, cs);
  for (std::size_t i = 0; i <= k_n; ++i) {
    const Pose2 q = pose_at(start, cs, k_dt, static_cast<double>(i) * k_dt);
    EXPECT_EQ(q.x, poses[i].x) << "pose " << i;
    EXPECT_EQ(q.y, poses[i].y) << "pose " << i;
    EXPECT_EQ(q.yaw_rad, poses[i].yaw_rad) << "pose " << i;
  }
}

TEST(TrajectoryPoseAt, BetweenGridTimesLiesOnTheStepArc) {
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> frac(0.05, 0.95);
  for (int trial = 0; trial < 20; ++trial) {
    const auto cs = random_controls(rng, k_n);
    const Pose2 start{0.0, 0.0, 0.3 * trial};
    const auto poses = rolled_out(start, cs);
    for (std::size_t i = 0; i < k_n; ++i) {
      const double f = frac(rng);
      const Pose2 q = pose_at(start, cs, k_dt, (static_cast<double>(i) + f) * k_dt);
      // Same circle, the fraction f of its arc length (constant speed along the step) ...
      const Control part = control_between(poses[i], q);
      EXPECT_NEAR(arc_curvature(part), arc_curvature(cs[i]), 1e-8);
      EXPECT_NEAR(arc_length(part), f * arc_length(cs[i]), 1e-9);
      // ... tangent to it, and the rest of the arc leads to the next pose.
      EXPECT_NEAR(wrap_angle(q.yaw_rad - poses[i].yaw_rad - f * turn_rad(cs[i])), 0.0, 1e-12);
      const Control rest = control_between(q, poses[i + 1]);
      EXPECT_NEAR(arc_curvature(rest), arc_curvature(cs[i]), 1e-8);
      EXPECT_NEAR(arc_length(rest), (1.0 - f) * arc_length(cs[i]), 1e-9);
    }
  }
}

TEST(TrajectoryPoseAt, ClampsOutsideTheHorizon) {
  std::mt19937 rng(23);
  const auto cs = random_controls(rng, k_n);
  const Pose2 start{2.0, 3.0, -0.5};
  const auto poses = rolled_out(start, cs);
  const double horizon = k_n * k_dt;
  expect_pose_near(pose_at(start, cs, k_dt, -1.0), start, 0.0, 0.0);
  expect_pose_near(pose_at(start, cs, k_dt, horizon + 10.0), poses.back(), 1e-12, 1e-12);
  expect_pose_near(pose_at(start, cs, k_dt, horizon), poses.back(), 1e-12, 1e-12);
  expect_pose_near(pose_at(start, {}, k_dt, 1.0), start, 0.0, 0.0);
}

// --- shift --------------------------------------------------------------------------------------

TEST(TrajectoryShift, OnGridReproducesTheTailAndRepeatsTheLastControl) {
  std::mt19937 rng(31);
  const auto cs = random_controls(rng, k_n);
  const Pose2 start{1.0, -2.0, 0.7};
  const auto poses = rolled_out(start, cs);
  for (std::size_t k = 0; k <= k_n + 3; ++k) {
    std::vector<Control> out(k_n);
    const Pose2 s = shift(start, cs, k_dt, static_cast<double>(k) * k_dt, out);
    if (k <= k_n) {
      expect_pose_near(s, poses[k], 1e-12, 1e-12);
    }
    for (std::size_t j = 0; j < k_n; ++j) {
      if (k + j < k_n) {
        EXPECT_NEAR(out[j].l_m, cs[k + j].l_m, 1e-9);
        EXPECT_NEAR(out[j].kappa_1pm, cs[k + j].kappa_1pm, 1e-9);
      } else {
        EXPECT_EQ(out[j].l_m, cs.back().l_m);
        EXPECT_EQ(out[j].kappa_1pm, cs.back().kappa_1pm);
      }
    }
    const auto shifted = rolled_out(s, out);
    for (std::size_t j = 0; k + j <= k_n; ++j) {
      expect_pose_near(shifted[j], poses[k + j], 1e-9, 1e-9);
    }
  }
}

TEST(TrajectoryShift, OffGridMatchesPoseAtInsideTheOldHorizon) {
  std::mt19937 rng(32);
  std::uniform_real_distribution<double> t0s(0.0, 5.0);
  const double horizon = k_n * k_dt;
  for (int trial = 0; trial < 100; ++trial) {
    const bool smooth = trial % 2 == 1;
    const auto cs = smooth ? smooth_controls(rng, k_n) : random_controls(rng, k_n);
    const Pose2 start{3.0 * trial, 1.0, -0.2 * trial};
    const double t0 = trial == 0 ? 0.05 : t0s(rng);
    std::vector<Control> out(k_n);
    const Pose2 s = shift(start, cs, k_dt, t0, out);
    expect_pose_near(s, pose_at(start, cs, k_dt, t0), 0.0, 0.0);
    const auto shifted = rolled_out(s, out);
    for (std::size_t j = 0; j <= k_n; ++j) {
      const double t = t0 + static_cast<double>(j) * k_dt;
      if (t > horizon) {
        break;
      }
      const Pose2 expected = pose_at(start, cs, k_dt, t);
      EXPECT_NEAR(shifted[j].x, expected.x, 1e-6) << "t0 " << t0 << " j " << j;
      EXPECT_NEAR(shifted[j].y, expected.y, 1e-6) << "t0 " << t0 << " j " << j;
      // Where the curvature jumps inside a resampled step the yaw follows the chord instead:
      // for smooth motion it stays close (jagged particles can be off by tenths of a radian).
      if (smooth) {
        EXPECT_NEAR(wrap_angle(shifted[j].yaw_rad - expected.yaw_rad), 0.0, 0.01);
      }
    }
    // Steps wholly beyond the old horizon are the last control.
    for (std::size_t j = 0; j < k_n; ++j) {
      if (t0 + static_cast<double>(j) * k_dt >= horizon) {
        EXPECT_EQ(out[j].l_m, cs.back().l_m);
        EXPECT_EQ(out[j].kappa_1pm, cs.back().kappa_1pm);
      }
    }
  }
}

TEST(TrajectoryShift, ConstantArcIsTimeInvariant) {
  // On a single circle at constant speed, any shift gives back the same control everywhere and
  // the resampled poses (yaw included) are the old ones at t0 + k·Δt, also beyond the horizon.
  const Control c{2.4, -0.12};
  const std::vector<Control> cs(k_n, c);
  const std::vector<Control> longer(3 * k_n, c);
  const Pose2 start{-1.0, 4.0, 2.5};
  for (const double t0 : {0.05, 0.31, 1.7, 7.4, 9.0}) {
    std::vector<Control> out(k_n);
    const Pose2 s = shift(start, cs, k_dt, t0, out);
    for (const Control& o : out) {
      EXPECT_NEAR(o.l_m, c.l_m, 1e-9);
      EXPECT_NEAR(o.kappa_1pm, c.kappa_1pm, 1e-9);
    }
    const auto shifted = rolled_out(s, out);
    for (std::size_t j = 0; j <= k_n; ++j) {
      const double t = t0 + static_cast<double>(j) * k_dt;
      expect_pose_near(shifted[j], pose_at(start, longer, k_dt, t), 1e-8, 1e-9);
    }
  }
}

TEST(TrajectoryShift, StartBeyondTheHorizonExtendsWithTheLastControl) {
  std::mt19937 rng(33);
  const auto cs = random_controls(rng, k_n);
  const Pose2 start{0.0, 0.0, 0.0};
  const auto poses = rolled_out(start, cs);
  std::vector<Control> out(5);
  const Pose2 s = shift(start, cs, k_dt, (k_n + 2.25) * k_dt, out);
  const Control& last = cs.back();
  expect_pose_near(s, apply(apply(apply(poses.back(), last), last), split(last, 0.25)), 1e-9,
                   1e-12);
  for (const Control& o : out) {
    EXPECT_EQ(o.l_m, last.l_m);
    EXPECT_EQ(o.kappa_1pm, last.kappa_1pm);
  }
}

TEST(TrajectoryShift, EmptyInputKeepsTheStart) {
  const Pose2 start{1.0, 2.0, 3.0};
  std::vector<Control> out(4, Control{1.0, 1.0});
  expect_pose_near(shift(start, {}, k_dt, 0.7, out), start, 0.0, 0.0);
  for (const Control& o : out) {
    EXPECT_EQ(o.l_m, 0.0);
    EXPECT_EQ(o.kappa_1pm, 0.0);
  }
}

}  // namespace
}  // namespace swarmdrive::trajectory
