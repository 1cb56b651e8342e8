#include "swarmdrive/planner/sampler.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace swarmdrive::planner {

using geometry::Pose2;
using trajectory::Control;

Control control_from_arc(double arc_m, double curvature_1pm) {
  const double theta = curvature_1pm * arc_m;
  const double half = 0.5 * theta;
  // chord = arc · sin(θ/2) / (θ/2); series for tiny angles.
  const double sinc = std::abs(half) < 1e-4 ? 1.0 - half * half / 6.0 : std::sin(half) / half;
  const double chord = arc_m * sinc;
  return {chord, std::abs(chord) > 1e-12 ? theta / chord : curvature_1pm};
}

namespace {
/// Fraction of each limit the sampler uses, so samples are valid with some room to move.
constexpr double kUse = 0.95;
}  // namespace

Sampler::Sampler(const Scene& scene) : scene_(scene) {
  // State after the frozen controls: pose, last speed, acceleration and steering angle.
  const std::size_t nf = scene.frozen.size();
  std::array<trajectory::StepKinematics, 64> kin{};
  std::array<Pose2, 65> poses{};
  const std::size_t m = std::min<std::size_t>(nf, 64);
  pose0_ = scene.start;
  if (m > 0) {
    std::span<const Control> frozen(scene.frozen.data(), m);
    trajectory::rollout(scene.start, frozen, std::span<Pose2>(poses.data(), m + 1));
    trajectory::derive_kinematics(scene.prefix, frozen, scene.dt_s, scene.shape.wheelbase_m,
                                  std::span<trajectory::StepKinematics>(kin.data(), m));
    pose0_ = poses[m];
    speed0_ = kin[m - 1].speed_mps;
    accel0_ = kin[m - 1].accel_mps2;
    steer0_ = kin[m - 1].steer_rad;
  } else {
    const double dt = scene.dt_s;
    speed0_ = trajectory::arc_length(scene.prefix.last) / dt;
    accel0_ = (speed0_ - trajectory::arc_length(scene.prefix.before_last) / dt) / dt;
    steer0_ = std::atan(scene.shape.wheelbase_m * trajectory::arc_curvature(scene.prefix.last));
  }

  // Lateral room: offsets where the ego's circles fit into the area a little ahead.
  if (!scene.area.empty() && scene.reference.valid()) {
    const double s0 = scene.reference.project(scene.start.position()).s_m;
    double lo = 1e9;
    double hi = -1e9;
    for (const double ahead : {8.0, 20.0, 40.0}) {
      const double s = s0 + ahead;
      const geometry::Vec2 p = scene.reference.point_at(s);
      const geometry::Vec2 q = scene.reference.point_at(s + 0.5);
      const geometry::Vec2 dir = (q - p).normalized();
      const geometry::Vec2 normal(-dir.y(), dir.x());
      for (double d = -8.0; d <= 8.0; d += 0.25) {
        if (scene.area.signed_inside_distance(p + d * normal) >= scene.circles.radius_m) {
          lo = std::min(lo, d);
          hi = std::max(hi, d);
        }
      }
    }
    if (lo <= hi) {
      lateral_min_m_ = lo;
      lateral_max_m_ = hi;
    }
  }
}

SampleSpec Sampler::nominal() const {
  SampleSpec spec;
  spec.target_speed_mps = scene_.desired_speed_mps;
  spec.target_offset_m = scene_.lateral_bias_m;
  return spec;
}

SampleSpec Sampler::draw(Rng& rng) const {
  SampleSpec spec;
  const double v_des = scene_.desired_speed_mps;
  const double u = uniform01(rng);
  if (u < 0.5) {
    spec.target_speed_mps = v_des * uniform(rng, 0.75, 1.0);
  } else if (u < 0.85) {
    spec.target_speed_mps = v_des * uniform(rng, 0.0, 0.75);
  } else {
    spec.target_speed_mps = 0.0;
  }
  if (uniform01(rng) < 0.5) {
    spec.target_offset_m = scene_.lateral_bias_m + uniform(rng, -0.4, 0.4);
  } else {
    spec.target_offset_m = uniform(rng, lateral_min_m_, lateral_max_m_);
  }
  spec.time_constant_s = uniform(rng, 0.8, 4.0);
  spec.lookahead_gain_s = uniform(rng, 0.8, 2.5);
  spec.accel_noise_mps2 = uniform(rng, 0.0, 0.4);
  spec.steer_noise_rad = uniform(rng, 0.0, 0.02);
  spec.stop_margin_m = uniform(rng, 0.3, 3.0);
  return spec;
}

void Sampler::generate(const SampleSpec& spec, Rng& rng, std::span<Control> out) const {
  const Scene& sc = scene_;
  const world::VehicleLimits& lim = sc.limits;
  const double dt = sc.dt_s;
  const double wb = sc.shape.wheelbase_m;
  const std::size_t nf = sc.frozen.size();
  std::copy(sc.frozen.begin(), sc.frozen.end(), out.begin());

  Pose2 pose = pose0_;
  double v = speed0_;
  double a = accel0_;
  double steer = steer0_;
  const bool has_ref = sc.reference.valid();
  const double front_m = sc.shape.length_m - sc.shape.rear_overhang_m;
  int hint = -1;
  for (std::size_t i = nf; i < out.size(); ++i) {
    // Longitudinal: first-order speed tracking, limited in acceleration and jerk.
    double v_goal = std::min(spec.target_speed_mps, sc.speed_limit_mps);
    ReferencePath::Projection pr;
    if (has_ref) {
      pr = sc.reference.project_near(pose.position(), hint);
      hint = pr.segment;
    }
    double a_des =
        (v_goal - v) / spec.time_constant_s + spec.accel_noise_mps2 * uniform(rng, -1.0, 1.0);
    if (has_ref && sc.stop_s_m && sc.stop_line_enforced) {
      // Stop before the line: brake at least as hard as a constant deceleration that stops the
      // front bumper `stop_margin_m` before it (with 15 % in hand for the jerk-limited ramp), and
      // start early enough that the comfortable deceleration does (the halting profile).
      const double gap = *sc.stop_s_m - (pr.s_m + front_m) - spec.stop_margin_m;
      const double a_needed = gap > 0.05 ? -v * v / (2.0 * gap) : -lim.max_decel_mps2;
      const double v_profile = std::sqrt(2.0 * 0.6 * lim.max_decel_mps2 * std::max(0.0, gap));
      a_des = std::min(a_des, (v_profile - v) / std::max(dt, 0.5 * spec.time_constant_s));
      if (a_needed < -0.05) {
        a_des = std::min(a_des, 1.15 * a_needed);
      }
    }
    if (v > sc.speed_limit_mps) {
      a_des = -lim.max_decel_mps2;  // above a (lowered) limit: brake as the envelope demands
    }
    a_des = std::clamp(a_des, -kUse * lim.max_decel_mps2, kUse * lim.max_accel_mps2);
    const double da = kUse * lim.max_jerk_mps3 * dt;
    double a_new = std::clamp(a_des, a - da, a + da);
    a_new = std::clamp(a_new, -kUse * lim.max_decel_mps2, kUse * lim.max_accel_mps2);
    double v_new = v + a_new * dt;
    if (!lim.allow_reverse) {
      v_new = std::max(v_new, 0.0);
    }
    a = (v_new - v) / dt;
    v = v_new;

    // Lateral: pure pursuit towards the offset reference line, limited in steering angle, steering
    // rate and yaw rate.
    double steer_des = steer;
    if (has_ref) {
      const double look = std::max(4.0, spec.lookahead_gain_s * std::abs(v));
      const geometry::Vec2 p = sc.reference.point_at(pr.s_m + look);
      const geometry::Vec2 q = sc.reference.point_at(pr.s_m + look + 0.5);
      const geometry::Vec2 dir = (q - p).normalized();
      const geometry::Vec2 target = p + spec.target_offset_m * geometry::Vec2(-dir.y(), dir.x());
      const geometry::Vec2 to = target - pose.position();
      const double alpha = geometry::wrap_angle(std::atan2(to.y(), to.x()) - pose.yaw_rad);
      const double dist = std::max(1.0, to.norm());
      steer_des = std::atan(wb * 2.0 * std::sin(alpha) / dist);
    }
    steer_des += spec.steer_noise_rad * uniform(rng, -1.0, 1.0);
    const double ds = kUse * lim.max_steer_rate_radps * dt;
    steer = std::clamp(steer_des, steer - ds, steer + ds);
    steer = std::clamp(steer, -kUse * lim.max_steer_rad, kUse * lim.max_steer_rad);
    double curvature = std::tan(steer) / wb;
    const double k_yaw = kUse * lim.max_yaw_rate_radps / std::max(std::abs(v), 1e-3);
    curvature = std::clamp(curvature, -k_yaw, k_yaw);
    steer = std::atan(wb * curvature);

    out[i] = control_from_arc(v * dt, curvature);
    pose = trajectory::apply(pose, out[i]);
  }
}

}  // namespace swarmdrive::planner
