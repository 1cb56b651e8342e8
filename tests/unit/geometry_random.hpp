#pragma once
/// Random inputs for the geometry property tests (seeded, so failures reproduce).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "swarmdrive/geometry/polygon.hpp"

namespace swarmdrive::geometry::test {

inline double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

inline int uniform_int(std::mt19937& rng, int lo, int hi) {
  return std::uniform_int_distribution<int>(lo, hi)(rng);
}

/// A star-shaped (hence simple, usually non-convex) polygon around `centre`: n >= 3 vertices at
/// jittered, strictly increasing angles (consecutive gaps < π, so `centre` is inside) and radii in
/// [r_min, r_max] (m); random orientation.
inline Polygon random_star(std::mt19937& rng, const Vec2& centre, int n, double r_min,
                           double r_max) {
  Polygon poly;
  const double phase = uniform(rng, 0.0, 2.0 * std::numbers::pi);
  for (int k = 0; k < n; ++k) {
    const double angle = phase + 2.0 * std::numbers::pi * (k + uniform(rng, 0.3, 0.7)) / n;
    const double radius = uniform(rng, r_min, r_max);
    poly.vertices.push_back(centre + radius * Vec2(std::cos(angle), std::sin(angle)));
  }
  if (uniform_int(rng, 0, 1) == 1) std::reverse(poly.vertices.begin(), poly.vertices.end());
  return poly;
}

/// A random pose with position in [-extent, extent]² (m) and any yaw.
inline Pose2 random_pose(std::mt19937& rng, double extent) {
  return {uniform(rng, -extent, extent), uniform(rng, -extent, extent),
          uniform(rng, -std::numbers::pi, std::numbers::pi)};
}

}  // namespace swarmdrive::geometry::test
