#include "swarmdrive/geometry/footprint.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace swarmdrive::geometry {
namespace {

void require_positive(const char* name, double value) {
  if (std::isfinite(value) && value > 0.0) return;
  std::ostringstream msg;
  msg << "make_circle_cover: shape." << name << " = " << value << " must be positive and finite";
  throw std::invalid_argument(msg.str());
}

}  // namespace

Polygon footprint_polygon(const VehicleShape& shape, const Pose2& pose) {
  const double rear = -shape.rear_overhang_m;
  const double front = shape.length_m - shape.rear_overhang_m;
  const double hw = 0.5 * shape.width_m;
  return to_world(pose, Polygon{{{rear, -hw}, {front, -hw}, {front, hw}, {rear, hw}}});
}

CircleCover make_circle_cover(const VehicleShape& shape, int count) {
  if (count < 1 || count > kMaxCircles) {
    throw std::invalid_argument("make_circle_cover: count = " + std::to_string(count) +
                                " must be in [1, " + std::to_string(kMaxCircles) + "]");
  }
  require_positive("length_m", shape.length_m);
  require_positive("width_m", shape.width_m);
  CircleCover cover;
  cover.count = count;
  const double half_slice = shape.length_m / (2.0 * count);  // m
  cover.radius_m = std::hypot(half_slice, 0.5 * shape.width_m);
  for (int i = 0; i < count; ++i) {
    cover.offsets_m[i] = -shape.rear_overhang_m + half_slice * (2 * i + 1);
  }
  return cover;
}

}  // namespace swarmdrive::geometry
