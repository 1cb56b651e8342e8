// world::snapshot_from_json / to_json / load_snapshot / save_snapshot (schema: docs/snapshot.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/common/random.hpp"
#include "swarmdrive/geometry/footprint.hpp"
#include "swarmdrive/world/snapshot_json.hpp"

namespace swarmdrive::world {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

/// A complete document with every field present (one obstacle, stop line set).
json full_json() {
  return json::parse(R"({
    "schema": "swarmdrive.snapshot/1",
    "time_s": 12.5,
    "ego": {
      "pose": [1.0, 2.0, 0.1],
      "speed_mps": 8.0,
      "accel_mps2": 0.5,
      "yaw_rate_radps": 0.01,
      "past_poses": [[-3.8, 2.0, 0.1], [-1.4, 2.0, 0.1]],
      "past_dt_s": 0.3,
      "shape": {"length_m": 4.8, "width_m": 1.9, "rear_overhang_m": 1.1, "wheelbase_m": 2.9},
      "limits": {"max_accel_mps2": 2.5, "max_decel_mps2": 5.0, "max_jerk_mps3": 3.0,
                 "max_yaw_rate_radps": 0.7, "max_steer_rad": 0.5, "max_steer_rate_radps": 0.4,
                 "allow_reverse": true}
    },
    "obstacles": [
      {"id": "car_1", "shape": [[2.25, -0.9], [2.25, 0.9], [-2.25, 0.9], [-2.25, -0.9]],
       "static": false, "predicted": [[30.0, 0.0, 0.0], [33.0, 0.0, 0.0]],
       "prediction_dt_s": 0.3, "speed_mps": 10.0}
    ],
    "area": {"rings": [[[-10.0, -1.75], [120.0, -1.75], [120.0, 1.75], [-10.0, 1.75]]],
             "reference": [[-10.0, 0.0], [120.0, 0.0]]},
    "mode": {"desired_speed_mps": 12.0, "speed_limit_mps": 13.9,
             "stop_line": {"s_m": 35.0, "reason": "red"}, "lateral_bias_m": 0.2}
  })");
}

/// The message of the InputError that parsing `j` throws ("" if it does not throw).
std::string parse_error(const json& j) {
  try {
    snapshot_from_json(j);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

/// Expects parsing to fail with "snapshot: <path>: ..." containing `what`.
void expect_parse_error(const json& j, const std::string& path, const std::string& what) {
  const std::string message = parse_error(j);
  EXPECT_EQ(message.rfind("snapshot: " + path + ": ", 0), 0U) << message;
  EXPECT_NE(message.find(what), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

class TempDir {
 public:
  TempDir()
      : path_(fs::temp_directory_path() /
              ("swarmdrive_world_" + std::to_string(std::random_device{}()))) {
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name, const std::string& content) const {
    const std::string p = (path_ / name).string();
    std::ofstream(p, std::ios::binary) << content;
    return p;
  }
  std::string path(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

std::string load_error(const std::string& path) {
  try {
    load_snapshot(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// ---------------------------------------------------------------------------------------------
// Bitwise comparison of two snapshots (a round trip must be exact, -0.0 and all).

void expect_same(double a, double b, const std::string& what) {
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a), std::bit_cast<std::uint64_t>(b))
      << what << ": " << a << " vs " << b;
}
void expect_same(const Pose2& a, const Pose2& b, const std::string& what) {
  expect_same(a.x, b.x, what + ".x");
  expect_same(a.y, b.y, what + ".y");
  expect_same(a.yaw_rad, b.yaw_rad, what + ".yaw");
}
void expect_same(const std::vector<Vec2>& a, const std::vector<Vec2>& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) {
    expect_same(a[i].x(), b[i].x(), what);
    expect_same(a[i].y(), b[i].y(), what);
  }
}
void expect_same(const std::vector<Pose2>& a, const std::vector<Pose2>& b,
                 const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) expect_same(a[i], b[i], what);
}

void expect_same(const Snapshot& a, const Snapshot& b) {
  expect_same(a.time_s, b.time_s, "time_s");
  expect_same(a.ego.pose, b.ego.pose, "ego.pose");
  expect_same(a.ego.speed_mps, b.ego.speed_mps, "ego.speed_mps");
  expect_same(a.ego.accel_mps2, b.ego.accel_mps2, "ego.accel_mps2");
  expect_same(a.ego.yaw_rate_radps, b.ego.yaw_rate_radps, "ego.yaw_rate_radps");
  expect_same(a.ego.past_poses, b.ego.past_poses, "ego.past_poses");
  expect_same(a.ego.past_dt_s, b.ego.past_dt_s, "ego.past_dt_s");
  expect_same(a.ego.shape.length_m, b.ego.shape.length_m, "length_m");
  expect_same(a.ego.shape.width_m, b.ego.shape.width_m, "width_m");
  expect_same(a.ego.shape.rear_overhang_m, b.ego.shape.rear_overhang_m, "rear_overhang_m");
  expect_same(a.ego.shape.wheelbase_m, b.ego.shape.wheelbase_m, "wheelbase_m");
  const VehicleLimits& la = a.ego.limits;
  const VehicleLimits& lb = b.ego.limits;
  expect_same(la.max_accel_mps2, lb.max_accel_mps2, "max_accel_mps2");
  expect_same(la.max_decel_mps2, lb.max_decel_mps2, "max_decel_mps2");
  expect_same(la.max_jerk_mps3, lb.max_jerk_mps3, "max_jerk_mps3");
  expect_same(la.max_yaw_rate_radps, lb.max_yaw_rate_radps, "max_yaw_rate_radps");
  expect_same(la.max_steer_rad, lb.max_steer_rad, "max_steer_rad");
  expect_same(la.max_steer_rate_radps, lb.max_steer_rate_radps, "max_steer_rate_radps");
  EXPECT_EQ(la.allow_reverse, lb.allow_reverse);
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    const Obstacle& oa = a.obstacles[i];
    const Obstacle& ob = b.obstacles[i];
    EXPECT_EQ(oa.id, ob.id);
    expect_same(oa.shape.vertices, ob.shape.vertices, "shape");
    EXPECT_EQ(oa.is_static, ob.is_static);
    expect_same(oa.predicted, ob.predicted, "predicted");
    expect_same(oa.prediction_dt_s, ob.prediction_dt_s, "prediction_dt_s");
    expect_same(oa.speed_mps, ob.speed_mps, "speed_mps");
  }
  ASSERT_EQ(a.area.rings.size(), b.area.rings.size());
  for (std::size_t i = 0; i < a.area.rings.size(); ++i) {
    expect_same(a.area.rings[i].vertices, b.area.rings[i].vertices, "ring");
  }
  expect_same(a.area.reference.points, b.area.reference.points, "reference");
  expect_same(a.mode.desired_speed_mps, b.mode.desired_speed_mps, "desired_speed_mps");
  expect_same(a.mode.speed_limit_mps, b.mode.speed_limit_mps, "speed_limit_mps");
  ASSERT_EQ(a.mode.stop_line.has_value(), b.mode.stop_line.has_value());
  if (a.mode.stop_line) {
    expect_same(a.mode.stop_line->s_m, b.mode.stop_line->s_m, "stop_line.s_m");
    EXPECT_EQ(a.mode.stop_line->reason, b.mode.stop_line->reason);
  }
  expect_same(a.mode.lateral_bias_m, b.mode.lateral_bias_m, "lateral_bias_m");
}

// ---------------------------------------------------------------------------------------------
// Random snapshots for the property tests.

/// A finite double of any magnitude: uniform, huge, tiny, subnormal, ±0, integers.
double any_double(Rng& rng) {
  switch (rng() % 8U) {
    case 0:
      return uniform(rng, -1e3, 1e3);
    case 1:
      return std::ldexp(uniform(rng, -1.0, 1.0), static_cast<int>(rng() % 2000U) - 1000);
    case 2:
      return (rng() % 2U == 0U ? 1.0 : -1.0) * std::numeric_limits<double>::denorm_min() *
             static_cast<double>(rng() % 1000U + 1U);
    case 3:
      return rng() % 2U == 0U ? 0.0 : -0.0;
    case 4:
      return static_cast<double>(static_cast<std::int64_t>(rng() % 20001U) - 10000);
    case 5:
      return (rng() % 2U == 0U ? 1.0 : -1.0) * std::numeric_limits<double>::max();
    case 6:
      return std::bit_cast<double>((rng() & ~(0x7ffULL << 52U)) | (0x3ffULL << 52U));  // [1, 2)
    default:
      return uniform(rng, -1.0, 1.0) * 0.1;  // 0.1-ish: not exactly representable decimals
  }
}

Pose2 any_pose(Rng& rng) {
  return {any_double(rng), any_double(rng), any_double(rng)};
}

std::string any_string(Rng& rng) {
  // Includes what JSON must escape, a JSON-pointer '/' and '~', and a multi-byte UTF-8 letter.
  static const char* const pieces[] = {"a", "Z", "_",  "0",  " ",  "-",
                                       "/", "~", "\"", "\\", "\n", "\xc3\xa4"};
  std::string s;
  const std::size_t n = rng() % 8U;
  for (std::size_t i = 0; i < n; ++i) s += pieces[rng() % std::size(pieces)];
  return s;
}

std::vector<Vec2> any_points(Rng& rng, std::size_t max_n) {
  std::vector<Vec2> v(rng() % (max_n + 1U));
  for (Vec2& p : v) p = {any_double(rng), any_double(rng)};
  return v;
}

/// Any parseable snapshot (not necessarily valid for the planner).
Snapshot any_snapshot(Rng& rng) {
  Snapshot s;
  s.time_s = any_double(rng);
  s.ego.pose = any_pose(rng);
  s.ego.speed_mps = any_double(rng);
  s.ego.accel_mps2 = any_double(rng);
  s.ego.yaw_rate_radps = any_double(rng);
  s.ego.past_poses.resize(rng() % 4U);
  for (Pose2& p : s.ego.past_poses) p = any_pose(rng);
  s.ego.past_dt_s = any_double(rng);
  s.ego.shape = {any_double(rng), any_double(rng), any_double(rng), any_double(rng)};
  s.ego.limits = {any_double(rng), any_double(rng), any_double(rng), any_double(rng),
                  any_double(rng), any_double(rng), rng() % 2U == 0U};
  s.obstacles.resize(rng() % 5U);
  for (Obstacle& o : s.obstacles) {
    o.id = any_string(rng);
    o.shape.vertices = any_points(rng, 6);
    o.is_static = rng() % 2U == 0U;
    o.predicted.resize(rng() % 27U);
    for (Pose2& p : o.predicted) p = any_pose(rng);
    o.prediction_dt_s = any_double(rng);
    o.speed_mps = any_double(rng);
  }
  s.area.rings.resize(rng() % 3U);
  for (Polygon& r : s.area.rings) r.vertices = any_points(rng, 8);
  s.area.reference.points = any_points(rng, 10);
  s.mode.desired_speed_mps = any_double(rng);
  s.mode.speed_limit_mps = any_double(rng);
  if (rng() % 2U == 0U) s.mode.stop_line = StopLine{any_double(rng), any_string(rng)};
  s.mode.lateral_bias_m = any_double(rng);
  return s;
}

/// A random snapshot that passes validate(): convex obstacles, a straight area and reference.
Snapshot any_valid_snapshot(Rng& rng) {
  Snapshot s;
  s.time_s = uniform(rng, 0.0, 1e4);
  s.ego.pose = {uniform(rng, -5.0, 5.0), uniform(rng, -1.0, 1.0), uniform(rng, -0.3, 0.3)};
  s.ego.speed_mps = uniform(rng, 0.0, 30.0);
  s.ego.accel_mps2 = uniform(rng, -3.0, 2.0);
  s.ego.past_poses = {{s.ego.pose.x - 2.0, s.ego.pose.y, 0.0}, {s.ego.pose.x - 1.0, 0.0, 0.0}};
  s.ego.shape.length_m = uniform(rng, 4.0, 5.0);
  s.obstacles.resize(rng() % 6U);
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    Obstacle& o = s.obstacles[i];
    o.id = "obstacle_" + std::to_string(i);
    const std::size_t n = 3U + rng() % 6U;
    const double radius = uniform(rng, 0.5, 3.0);
    for (std::size_t k = 0; k < n; ++k) {
      const double a = 2.0 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(n);
      o.shape.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a));
    }
    o.is_static = rng() % 3U == 0U;
    o.predicted.resize(o.is_static ? 1U : 1U + rng() % 26U);
    for (Pose2& p : o.predicted)
      p = {uniform(rng, 0, 100), uniform(rng, -5, 5), uniform(rng, -4, 4)};
    o.speed_mps = uniform(rng, 0.0, 20.0);
  }
  const double w = uniform(rng, 1.75, 6.0);
  s.area.rings = {{{{-10.0, -w}, {120.0, -w}, {120.0, w}, {-10.0, w}}}};
  for (int k = 0; k <= 13; ++k) s.area.reference.points.emplace_back(-10.0 + 10.0 * k, 0.0);
  s.mode.desired_speed_mps = uniform(rng, 0.0, 20.0);
  if (rng() % 2U == 0U) s.mode.stop_line = StopLine{uniform(rng, 0.0, 100.0), "red"};
  s.mode.lateral_bias_m = uniform(rng, -1.0, 1.0);
  return s;
}

// ---------------------------------------------------------------------------------------------

TEST(WorldJson, ParsesEveryField) {
  const Snapshot s = snapshot_from_json(full_json());
  EXPECT_EQ(s.time_s, 12.5);
  EXPECT_EQ(s.ego.pose.x, 1.0);
  EXPECT_EQ(s.ego.pose.y, 2.0);
  EXPECT_EQ(s.ego.pose.yaw_rad, 0.1);
  EXPECT_EQ(s.ego.speed_mps, 8.0);
  EXPECT_EQ(s.ego.accel_mps2, 0.5);
  EXPECT_EQ(s.ego.yaw_rate_radps, 0.01);
  ASSERT_EQ(s.ego.past_poses.size(), 2U);
  EXPECT_EQ(s.ego.past_poses[0].x, -3.8);
  EXPECT_EQ(s.ego.past_dt_s, 0.3);
  EXPECT_EQ(s.ego.shape.length_m, 4.8);
  EXPECT_EQ(s.ego.shape.width_m, 1.9);
  EXPECT_EQ(s.ego.shape.rear_overhang_m, 1.1);
  EXPECT_EQ(s.ego.shape.wheelbase_m, 2.9);
  EXPECT_EQ(s.ego.limits.max_accel_mps2, 2.5);
  EXPECT_EQ(s.ego.limits.max_decel_mps2, 5.0);
  EXPECT_EQ(s.ego.limits.max_jerk_mps3, 3.0);
  EXPECT_EQ(s.ego.limits.max_yaw_rate_radps, 0.7);
  EXPECT_EQ(s.ego.limits.max_steer_rad, 0.5);
  EXPECT_EQ(s.ego.limits.max_steer_rate_radps, 0.4);
  EXPECT_TRUE(s.ego.limits.allow_reverse);
  ASSERT_EQ(s.obstacles.size(), 1U);
  EXPECT_EQ(s.obstacles[0].id, "car_1");
  ASSERT_EQ(s.obstacles[0].shape.vertices.size(), 4U);
  EXPECT_EQ(s.obstacles[0].shape.vertices[3], Vec2(-2.25, -0.9));
  EXPECT_FALSE(s.obstacles[0].is_static);
  ASSERT_EQ(s.obstacles[0].predicted.size(), 2U);
  EXPECT_EQ(s.obstacles[0].predicted[1].x, 33.0);
  EXPECT_EQ(s.obstacles[0].speed_mps, 10.0);
  ASSERT_EQ(s.area.rings.size(), 1U);
  EXPECT_EQ(s.area.rings[0].vertices.size(), 4U);
  ASSERT_EQ(s.area.reference.points.size(), 2U);
  EXPECT_EQ(s.area.reference.points[1], Vec2(120.0, 0.0));
  EXPECT_EQ(s.mode.desired_speed_mps, 12.0);
  EXPECT_EQ(s.mode.speed_limit_mps, 13.9);
  ASSERT_TRUE(s.mode.stop_line.has_value());
  EXPECT_EQ(s.mode.stop_line->s_m, 35.0);
  EXPECT_EQ(s.mode.stop_line->reason, "red");
  EXPECT_EQ(s.mode.lateral_bias_m, 0.2);
  EXPECT_EQ(validate(s), "");
}

TEST(WorldJson, OptionalFieldsTakeTheCppDefaults) {
  json j = full_json();
  j.erase("time_s");
  j.erase("obstacles");
  j.erase("mode");
  for (const char* key :
       {"accel_mps2", "yaw_rate_radps", "past_poses", "past_dt_s", "shape", "limits"}) {
    j["ego"].erase(key);
  }
  const Snapshot s = snapshot_from_json(j);
  const Snapshot d;
  EXPECT_EQ(s.time_s, d.time_s);
  EXPECT_EQ(s.ego.accel_mps2, d.ego.accel_mps2);
  EXPECT_EQ(s.ego.yaw_rate_radps, d.ego.yaw_rate_radps);
  EXPECT_TRUE(s.ego.past_poses.empty());
  EXPECT_EQ(s.ego.past_dt_s, d.ego.past_dt_s);
  EXPECT_EQ(s.ego.shape.length_m, d.ego.shape.length_m);
  EXPECT_EQ(s.ego.shape.wheelbase_m, d.ego.shape.wheelbase_m);
  EXPECT_EQ(s.ego.limits.max_decel_mps2, d.ego.limits.max_decel_mps2);
  EXPECT_EQ(s.ego.limits.allow_reverse, d.ego.limits.allow_reverse);
  EXPECT_TRUE(s.obstacles.empty());
  EXPECT_EQ(s.mode.desired_speed_mps, d.mode.desired_speed_mps);
  EXPECT_EQ(s.mode.speed_limit_mps, d.mode.speed_limit_mps);
  EXPECT_FALSE(s.mode.stop_line.has_value());
  EXPECT_EQ(s.mode.lateral_bias_m, d.mode.lateral_bias_m);
}

TEST(WorldJson, OptionalFieldsInsideObjectsTakeTheCppDefaults) {
  json j = full_json();
  j["ego"]["shape"] = json::object({{"width_m", 2.0}});
  j["ego"]["limits"] = json::object();
  for (const char* key : {"static", "prediction_dt_s", "speed_mps"}) j["obstacles"][0].erase(key);
  j["mode"] = json::object({{"stop_line", {{"s_m", 3.0}}}});
  const Snapshot s = snapshot_from_json(j);
  const Snapshot d;
  EXPECT_EQ(s.ego.shape.width_m, 2.0);
  EXPECT_EQ(s.ego.shape.length_m, d.ego.shape.length_m);
  EXPECT_EQ(s.ego.shape.rear_overhang_m, d.ego.shape.rear_overhang_m);
  EXPECT_EQ(s.ego.limits.max_accel_mps2, d.ego.limits.max_accel_mps2);
  EXPECT_EQ(s.ego.limits.max_steer_rate_radps, d.ego.limits.max_steer_rate_radps);
  EXPECT_FALSE(s.obstacles[0].is_static);
  EXPECT_EQ(s.obstacles[0].prediction_dt_s, Obstacle{}.prediction_dt_s);
  EXPECT_EQ(s.obstacles[0].speed_mps, 0.0);
  ASSERT_TRUE(s.mode.stop_line.has_value());
  EXPECT_EQ(s.mode.stop_line->reason, "");
  EXPECT_EQ(s.mode.desired_speed_mps, d.mode.desired_speed_mps);
}

TEST(WorldJson, NullStopLineMeansNone) {
  json j = full_json();
  j["mode"]["stop_line"] = nullptr;
  EXPECT_FALSE(snapshot_from_json(j).mode.stop_line.has_value());
}

TEST(WorldJson, EveryMissingRequiredFieldIsNamed) {
  const char* required[] = {"/schema",
                            "/ego",
                            "/ego/pose",
                            "/ego/speed_mps",
                            "/area",
                            "/area/rings",
                            "/area/reference",
                            "/obstacles/0/id",
                            "/obstacles/0/shape",
                            "/obstacles/0/predicted",
                            "/mode/stop_line/s_m"};
  for (const char* pointer : required) {
    SCOPED_TRACE(pointer);
    json j = full_json();
    const json::json_pointer p(pointer);
    j[p.parent_pointer()].erase(p.back());
    expect_parse_error(j, pointer, "missing required key (expected ");
  }
}

TEST(WorldJson, UnknownKeysAreErrorsAtEveryLevel) {
  const char* objects[] = {"",      "/ego",  "/ego/shape",     "/ego/limits", "/obstacles/0",
                           "/area", "/mode", "/mode/stop_line"};
  for (const char* pointer : objects) {
    SCOPED_TRACE(pointer);
    json j = full_json();
    j[json::json_pointer(pointer)]["sped_mps"] = 1.0;
    expect_parse_error(j, std::string(pointer) + "/sped_mps", "unknown key (allowed: ");
  }
}

TEST(WorldJson, UnknownKeyMessageListsTheAllowedKeys) {
  json j = full_json();
  j["ego"]["speed"] = 3.0;
  expect_parse_error(j, "/ego/speed", "speed_mps");
}

TEST(WorldJson, WrongTypesNameThePathAndTheExpectation) {
  struct Case {
    const char* pointer;
    json value;
    const char* error_path;
    const char* what;
  };
  const Case cases[] = {
      {"/time_s", "0", "/time_s", "expected a number, got string"},
      {"/schema", 1, "/schema", "expected \"swarmdrive.snapshot/1\", got 1"},
      {"/schema", "swarmdrive.snapshot/2", "/schema", "expected \"swarmdrive.snapshot/1\""},
      {"/ego", json::array(), "/ego", "expected an object, got array"},
      {"/ego/pose", {1.0, 2.0}, "/ego/pose", "expected [x, y, yaw] of 3 numbers"},
      {"/ego/pose", {1.0, 2.0, 3.0, 4.0}, "/ego/pose", "expected [x, y, yaw] of 3 numbers"},
      {"/ego/pose", {1.0, "2", 3.0}, "/ego/pose", "expected [x, y, yaw] of 3 numbers"},
      {"/ego/pose", {{"x", 1.0}}, "/ego/pose", "expected [x, y, yaw] of 3 numbers"},
      {"/ego/speed_mps", nullptr, "/ego/speed_mps", "expected a number, got null"},
      {"/ego/past_poses", 3.0, "/ego/past_poses", "expected an array of [x, y, yaw]"},
      {"/ego/past_poses/1", {1.0}, "/ego/past_poses/1", "expected [x, y, yaw] of 3 numbers"},
      {"/ego/shape", 4.5, "/ego/shape", "expected an object, got number"},
      {"/ego/shape/length_m", true, "/ego/shape/length_m", "expected a number, got boolean"},
      {"/ego/limits/allow_reverse", 1, "/ego/limits/allow_reverse", "expected true or false"},
      {"/obstacles", json::object(), "/obstacles", "expected an array of obstacle objects"},
      {"/obstacles/0", "car", "/obstacles/0", "expected an object, got string"},
      {"/obstacles/0/id", 5, "/obstacles/0/id", "expected a string, got number"},
      {"/obstacles/0/shape/2", {1.0, 2.0, 3.0}, "/obstacles/0/shape/2", "expected [x, y] of 2"},
      {"/obstacles/0/static", "no", "/obstacles/0/static", "expected true or false, got string"},
      {"/obstacles/0/predicted",
       {1.0, 2.0, 3.0},
       "/obstacles/0/predicted/0",
       "expected [x, y, yaw] of 3 numbers"},
      {"/area/rings", {1.0}, "/area/rings/0", "expected an array of [x, y] of 2 numbers"},
      {"/area/rings/0/1", {1.0}, "/area/rings/0/1", "expected [x, y] of 2 numbers"},
      {"/area/reference", "line", "/area/reference", "expected an array of [x, y]"},
      {"/mode", 1, "/mode", "expected an object, got number"},
      {"/mode/stop_line", 35.0, "/mode/stop_line", "expected null or {s_m, reason}"},
      {"/mode/stop_line/reason", 1, "/mode/stop_line/reason", "expected a string, got number"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.pointer);
    json j = full_json();
    j[json::json_pointer(c.pointer)] = c.value;
    expect_parse_error(j, c.error_path, c.what);
  }
}

TEST(WorldJson, NonFiniteNumbersAreRejected) {
  const char* pointers[] = {"/time_s",
                            "/ego/pose/2",
                            "/ego/speed_mps",
                            "/ego/shape/width_m",
                            "/obstacles/0/predicted/1/0",
                            "/area/reference/0/1",
                            "/mode/stop_line/s_m"};
  for (const char* pointer : pointers) {
    for (const double bad :
         {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
          -std::numeric_limits<double>::infinity()}) {
      SCOPED_TRACE(pointer);
      json j = full_json();
      j[json::json_pointer(pointer)] = bad;
      expect_parse_error(j, pointer, "expected a finite number");
    }
  }
}

TEST(WorldJson, RoundTripOfRandomSnapshotsIsExact) {
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    Rng rng = make_stream(2024, seed);
    const Snapshot original = any_snapshot(rng);
    const json j = to_json(original);
    const std::string text = j.dump();
    const Snapshot back = snapshot_from_json(json::parse(text));
    SCOPED_TRACE("seed " + std::to_string(seed));
    expect_same(original, back);
    EXPECT_EQ(to_json(back).dump(), text);
    if (::testing::Test::HasFailure()) break;
  }
}

TEST(WorldJson, SaveAndLoadOfRandomValidSnapshotsIsExact) {
  const TempDir dir;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    Rng rng = make_stream(7, seed);
    const Snapshot original = any_valid_snapshot(rng);
    ASSERT_EQ(validate(original), "") << "seed " << seed;
    const std::string path = dir.path("s" + std::to_string(seed) + ".json");
    save_snapshot(original, path);
    SCOPED_TRACE("seed " + std::to_string(seed));
    expect_same(original, load_snapshot(path));
  }
}

TEST(WorldJson, ToJsonWritesTheDocumentedLayout) {
  const json j = to_json(snapshot_from_json(full_json()));
  EXPECT_EQ(j, full_json());
  EXPECT_EQ(to_json(Snapshot{})["mode"]["stop_line"], nullptr);
  EXPECT_EQ(to_json(Snapshot{})["schema"], "swarmdrive.snapshot/1");
}

// ---------------------------------------------------------------------------------------------
// Files.

TEST(WorldLoad, MissingFileNamesTheFile) {
  const std::string message = load_error("/nonexistent/dir/nope.json");
  EXPECT_EQ(message.rfind("/nonexistent/dir/nope.json: ", 0), 0U) << message;
  EXPECT_NE(message.find("cannot open"), std::string::npos) << message;
}

TEST(WorldLoad, DirectoryIsAnError) {
  const TempDir dir;
  const std::string d = dir.path("");
  EXPECT_NE(load_error(d).find("is a directory"), std::string::npos) << load_error(d);
}

TEST(WorldLoad, MalformedJsonNamesFileAndPosition) {
  const TempDir dir;
  const std::string path =
      dir.file("bad.json", "{\n  \"schema\": \"swarmdrive.snapshot/1\",\n  \"ego\": {\n}}}\n");
  const std::string message = load_error(path);
  EXPECT_EQ(message.rfind(path + ": malformed JSON", 0), 0U) << message;
  EXPECT_NE(message.find("line 4"), std::string::npos) << message;
  EXPECT_NE(message.find("byte "), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;

  const std::string empty = dir.file("empty.json", "");
  EXPECT_EQ(load_error(empty).rfind(empty + ": malformed JSON", 0), 0U) << load_error(empty);
  const std::string nan = dir.file("nan.json", R"({"schema": NaN})");
  EXPECT_EQ(load_error(nan).rfind(nan + ": malformed JSON", 0), 0U) << load_error(nan);
}

TEST(WorldLoad, OverflowingNumberIsRejected) {
  json j = full_json();
  std::string text = j.dump();
  text.replace(text.find("12.5"), 4, "1e999");
  const TempDir dir;
  const std::string path = dir.file("huge.json", text);
  const std::string message = load_error(path);
  EXPECT_EQ(message.rfind(path + ": malformed JSON: ", 0), 0U) << message;
  EXPECT_NE(message.find("1e999"), std::string::npos) << message;
}

TEST(WorldLoad, DuplicateKeysAreErrors) {
  const TempDir dir;
  std::string text = full_json().dump();
  text.replace(text.find("\"speed_mps\":8.0"), 15, "\"speed_mps\":8.0,\"speed_mps\":9.0");
  const std::string path = dir.file("dup.json", text);
  EXPECT_EQ(load_error(path), path + ": /ego/speed_mps: duplicate key");

  text = full_json().dump();
  text.replace(text.find("\"id\":\"car_1\""), 12, "\"id\":\"car_1\",\"id\":\"car_2\"");
  const std::string path2 = dir.file("dup2.json", text);
  EXPECT_EQ(load_error(path2), path2 + ": /obstacles/0/id: duplicate key");
}

TEST(WorldLoad, ErrorsArePrefixedWithTheFileName) {
  json j = full_json();
  j["ego"]["pose"] = {1.0, 2.0};
  const TempDir dir;
  const std::string path = dir.file("x.json", j.dump());
  EXPECT_EQ(load_error(path), path + ": /ego/pose: expected [x, y, yaw] of 3 numbers");
}

TEST(WorldLoad, ValidatesAfterParsing) {
  json j = full_json();
  j["obstacles"][0]["shape"] = {{0.0, 0.0}, {2.0, 2.0}, {2.0, 0.0}, {0.0, 2.0}};  // bow tie
  const TempDir dir;
  const std::string path = dir.file("bowtie.json", j.dump());
  const std::string message = load_error(path);
  EXPECT_EQ(message.rfind(path + ": obstacles[0].shape: ", 0), 0U) << message;

  j = full_json();
  j["area"]["reference"] = {{0.0, 0.0}};
  const std::string path2 = dir.file("ref.json", j.dump());
  EXPECT_EQ(load_error(path2).rfind(path2 + ": area.reference: ", 0), 0U) << load_error(path2);
}

TEST(WorldLoad, SaveToUnwritablePathThrows) {
  EXPECT_THROW(save_snapshot(Snapshot{}, "/nonexistent/dir/out.json"), Error);
}

// ---------------------------------------------------------------------------------------------
// The test snapshots (scripts/make_test_snapshots.py).

std::vector<fs::path> data_files() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(SWARMDRIVE_TEST_DATA)) {
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

Snapshot load_data(const std::string& name) {
  return load_snapshot((fs::path(SWARMDRIVE_TEST_DATA) / name).string());
}

TEST(WorldData, EveryTestSnapshotLoads) {
  const std::vector<fs::path> files = data_files();
  EXPECT_GE(files.size(), 6U);
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.string());
    Snapshot s;
    EXPECT_NO_THROW(s = load_snapshot(f.string()));
    // What was written is what is read back.
    const json again = to_json(s);
    expect_same(s, snapshot_from_json(json::parse(again.dump())));
  }
}

/// The ego footprint at t = 0 overlaps obstacle i.
bool ego_overlaps(const Snapshot& s, const Obstacle& o) {
  const Polygon ego = geometry::footprint_polygon(s.ego.shape, s.ego.pose);
  return geometry::intersects(ego, geometry::to_world(predicted_pose(o, 0.0), o.shape));
}

TEST(WorldData, ScenesAreGeometricallySane) {
  for (const char* name : {"free_road.json", "parked_cars.json", "junction.json",
                           "dense_multilane.json", "blocked_lane.json", "infeasible.json"}) {
    SCOPED_TRACE(name);
    const Snapshot s = load_data(name);
    const Polygon ego = geometry::footprint_polygon(s.ego.shape, s.ego.pose);
    for (const Vec2& corner : ego.vertices) {
      bool inside = false;
      for (const Polygon& ring : s.area.rings) inside ^= geometry::contains(ring, corner);
      EXPECT_TRUE(inside) << "ego corner outside the area";
    }
    int overlapping = 0;
    for (const Obstacle& o : s.obstacles) {
      EXPECT_EQ(o.predicted.size(), o.is_static ? 1U : 26U) << o.id;
      EXPECT_EQ(o.prediction_dt_s, 0.3) << o.id;
      overlapping += ego_overlaps(s, o) ? 1 : 0;
    }
    EXPECT_EQ(overlapping, std::string(name) == "infeasible.json" ? 1 : 0);
  }
}

TEST(WorldData, ScenesHaveTheirCharacteristics) {
  EXPECT_GE(load_data("parked_cars.json").obstacles.size(), 20U);
  EXPECT_GE(load_data("dense_multilane.json").obstacles.size(), 50U);

  const Snapshot junction = load_data("junction.json");
  ASSERT_TRUE(junction.mode.stop_line.has_value());
  // 25 m ahead of the ego's rear axle; the reference starts 10 m behind it.
  EXPECT_DOUBLE_EQ(junction.mode.stop_line->s_m, 35.0);
  // The reference turns right by 90°: it ends heading south.
  const auto& ref = junction.area.reference.points;
  const Vec2 last = ref.back() - ref[ref.size() - 2];
  EXPECT_NEAR(std::atan2(last.y(), last.x()), -0.5 * std::numbers::pi, 1e-9);

  const Snapshot blocked = load_data("blocked_lane.json");
  ASSERT_EQ(blocked.obstacles.size(), 1U);
  EXPECT_TRUE(blocked.obstacles[0].is_static);
  EXPECT_NEAR(blocked.obstacles[0].predicted[0].x, 40.0, 1e-9);
}

}  // namespace
}  // namespace swarmdrive::world
