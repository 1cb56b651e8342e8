#include "swarmdrive/planner/fallback.hpp"

#include <algorithm>
#include <cmath>

#include "swarmdrive/planner/sampler.hpp"

namespace swarmdrive::planner {

void fallback_controls(const Scene& scene, std::span<const trajectory::Control> path,
                       std::span<trajectory::Control> out) {
  const double dt = scene.dt_s;
  const world::VehicleLimits& lim = scene.limits;
  const double decel = std::min(scene.options->fallback_decel_mps2, lim.max_decel_mps2);
  // The frozen horizon is kept unchanged (the vehicle is already executing it); braking starts
  // from the state at its end: the last two controls before the free part.
  const std::size_t nf = std::min(scene.frozen.size(), out.size());
  std::copy(scene.frozen.begin(), scene.frozen.begin() + static_cast<std::ptrdiff_t>(nf),
            out.begin());
  const trajectory::Control& last = nf >= 1 ? out[nf - 1] : scene.prefix.last;
  const trajectory::Control& before_last =
      nf >= 2 ? out[nf - 2] : (nf == 1 ? scene.prefix.last : scene.prefix.before_last);
  double v = std::max(0.0, trajectory::arc_length(last) / dt);
  double a = (v - trajectory::arc_length(before_last) / dt) / dt;
  double curvature = trajectory::arc_curvature(last);

  // Curvature of the previous path as a function of the distance travelled along it (the
  // frozen part of it already travelled).
  std::size_t seg = 0;
  double seg_start = 0.0;
  double travelled = 0.0;
  for (std::size_t i = 0; i < nf; ++i) {
    travelled += std::abs(trajectory::arc_length(out[i]));
  }
  for (std::size_t i = nf; i < out.size(); ++i) {
    // Deceleration ramps up at the jerk limit and fades out before standstill: after this step
    // the speed left, v + a·Δt, must cover the fade-out a²/(2j), i.e.
    // |a| <= j·(sqrt(Δt² + 2v/j) − Δt), so the stop itself stays within the jerk limit.
    const double j = lim.max_jerk_mps3;
    const double fade = j * (std::sqrt(dt * dt + 2.0 * std::max(v, 0.0) / j) - dt);
    const double target = -std::min(decel, fade);
    const double da = lim.max_jerk_mps3 * dt;
    a = std::clamp(target, a - da, a + da);
    a = std::max(a, -v / dt);
    v = std::max(0.0, v + a * dt);
    const double arc = v * dt;
    if (!path.empty()) {
      const double mid = travelled + 0.5 * arc;
      while (seg + 1 < path.size() &&
             mid > seg_start + std::abs(trajectory::arc_length(path[seg]))) {
        seg_start += std::abs(trajectory::arc_length(path[seg]));
        ++seg;
      }
      curvature = trajectory::arc_curvature(path[seg]);
    } else {
      curvature *= 0.8;  // cold start: straighten out
    }
    const double k_max = scene.max_curvature_1pm;
    out[i] = control_from_arc(arc, std::clamp(curvature, -k_max, k_max));
    travelled += arc;
  }
}

}  // namespace swarmdrive::planner
