// JSON (de)serialisation of world::Snapshot. Schema and defaults: docs/snapshot.md.
#include "swarmdrive/world/snapshot_json.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string_view>
#include <vector>

#include "swarmdrive/common/error.hpp"

namespace swarmdrive::world {
namespace {

using nlohmann::json;

constexpr const char* kSchema = "swarmdrive.snapshot/1";

// ----------------------------------------------------------------------------------------------
// Parsing helpers. Paths are JSON pointers ("/obstacles/2/shape"); errors are thrown as
// InputError("<path>: <what was expected>") and prefixed with the source by the public functions.

/// JSON-pointer escaping of one reference token (RFC 6901: '~' → "~0", '/' → "~1").
std::string escape(std::string_view token) {
  std::string out;
  for (const char ch : token) {
    if (ch == '~') {
      out += "~0";
    } else if (ch == '/') {
      out += "~1";
    } else {
      out += ch;
    }
  }
  return out;
}

std::string child(const std::string& path, std::string_view key) {
  return path + "/" + escape(key);
}
std::string child(const std::string& path, std::size_t index) {
  return path + "/" + std::to_string(index);
}

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw InputError((path.empty() ? std::string("/") : path) + ": " + what);
}

[[noreturn]] void fail_type(const std::string& path, const std::string& expected, const json& j) {
  fail(path, "expected " + expected + ", got " + std::string(j.type_name()));
}

double get_number(const json& j, const std::string& path) {
  if (!j.is_number()) fail_type(path, "a number", j);
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(path, "expected a finite number");
  return v;
}

bool get_bool(const json& j, const std::string& path) {
  if (!j.is_boolean()) fail_type(path, "true or false", j);
  return j.get<bool>();
}

std::string get_string(const json& j, const std::string& path) {
  if (!j.is_string()) fail_type(path, "a string", j);
  return j.get<std::string>();
}

/// An array of exactly n finite numbers, described as `what` in errors.
template <std::size_t N>
std::array<double, N> get_tuple(const json& j, const std::string& path, const char* what) {
  if (!j.is_array() || j.size() != N) fail(path, std::string("expected ") + what);
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) {
    if (!j[i].is_number()) fail(path, std::string("expected ") + what);
    out[i] = get_number(j[i], child(path, i));
  }
  return out;
}

constexpr const char* kPoseWhat = "[x, y, yaw] of 3 numbers";
constexpr const char* kPointWhat = "[x, y] of 2 numbers";

Pose2 get_pose(const json& j, const std::string& path) {
  const auto v = get_tuple<3>(j, path, kPoseWhat);
  return {v[0], v[1], v[2]};
}

Vec2 get_point(const json& j, const std::string& path) {
  const auto v = get_tuple<2>(j, path, kPointWhat);
  return {v[0], v[1]};
}

const json& get_array(const json& j, const std::string& path, const std::string& of) {
  if (!j.is_array()) fail_type(path, "an array of " + of, j);
  return j;
}

std::vector<Pose2> get_poses(const json& j, const std::string& path) {
  const json& a = get_array(j, path, kPoseWhat);
  std::vector<Pose2> out;
  out.reserve(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) out.push_back(get_pose(a[i], child(path, i)));
  return out;
}

std::vector<Vec2> get_points(const json& j, const std::string& path) {
  const json& a = get_array(j, path, kPointWhat);
  std::vector<Vec2> out;
  out.reserve(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) out.push_back(get_point(a[i], child(path, i)));
  return out;
}

Polygon get_polygon(const json& j, const std::string& path) {
  return {get_points(j, path)};
}

/// A JSON object with a fixed set of allowed keys: an unknown key is an error (typos must not
/// pass silently), required keys are looked up with need(), optional ones with find().
class Object {
 public:
  Object(const json& j, std::string path, std::initializer_list<std::string_view> keys)
      : j_(j), path_(std::move(path)) {
    if (!j.is_object()) fail_type(path_, "an object", j);
    for (const auto& item : j.items()) {
      if (std::find(keys.begin(), keys.end(), item.key()) == keys.end()) {
        std::string allowed;
        for (const std::string_view k : keys) {
          allowed += (allowed.empty() ? "" : ", ") + std::string(k);
        }
        fail(child(path_, item.key()), "unknown key (allowed: " + allowed + ")");
      }
    }
  }

  const json* find(std::string_view key) const {
    const auto it = j_.find(key);
    return it == j_.end() ? nullptr : &*it;
  }
  const json& need(std::string_view key, const std::string& expected) const {
    const json* v = find(key);
    if (v == nullptr) fail(at(key), "missing required key (expected " + expected + ")");
    return *v;
  }
  std::string at(std::string_view key) const { return child(path_, key); }

  /// Overwrites `target` with the number at `key` if present.
  void number(std::string_view key, double& target) const {
    if (const json* v = find(key)) target = get_number(*v, at(key));
  }

 private:
  const json& j_;
  std::string path_;
};

// ----------------------------------------------------------------------------------------------
// Snapshot parts.

geometry::VehicleShape parse_shape(const json& j, const std::string& path) {
  const Object o(j, path, {"length_m", "width_m", "rear_overhang_m", "wheelbase_m"});
  geometry::VehicleShape s;
  o.number("length_m", s.length_m);
  o.number("width_m", s.width_m);
  o.number("rear_overhang_m", s.rear_overhang_m);
  o.number("wheelbase_m", s.wheelbase_m);
  return s;
}

VehicleLimits parse_limits(const json& j, const std::string& path) {
  const Object o(j, path,
                 {"max_accel_mps2", "max_decel_mps2", "max_jerk_mps3", "max_yaw_rate_radps",
                  "max_steer_rad", "max_steer_rate_radps", "allow_reverse"});
  VehicleLimits l;
  o.number("max_accel_mps2", l.max_accel_mps2);
  o.number("max_decel_mps2", l.max_decel_mps2);
  o.number("max_jerk_mps3", l.max_jerk_mps3);
  o.number("max_yaw_rate_radps", l.max_yaw_rate_radps);
  o.number("max_steer_rad", l.max_steer_rad);
  o.number("max_steer_rate_radps", l.max_steer_rate_radps);
  if (const json* v = o.find("allow_reverse"))
    l.allow_reverse = get_bool(*v, o.at("allow_reverse"));
  return l;
}

EgoState parse_ego(const json& j, const std::string& path) {
  const Object o(j, path,
                 {"pose", "speed_mps", "accel_mps2", "yaw_rate_radps", "past_poses", "past_dt_s",
                  "shape", "limits"});
  EgoState e;
  e.pose = get_pose(o.need("pose", kPoseWhat), o.at("pose"));
  e.speed_mps = get_number(o.need("speed_mps", "a number (m/s)"), o.at("speed_mps"));
  o.number("accel_mps2", e.accel_mps2);
  o.number("yaw_rate_radps", e.yaw_rate_radps);
  if (const json* v = o.find("past_poses")) e.past_poses = get_poses(*v, o.at("past_poses"));
  o.number("past_dt_s", e.past_dt_s);
  if (const json* v = o.find("shape")) e.shape = parse_shape(*v, o.at("shape"));
  if (const json* v = o.find("limits")) e.limits = parse_limits(*v, o.at("limits"));
  return e;
}

Obstacle parse_obstacle(const json& j, const std::string& path) {
  const Object o(
      j, path,
      {"id", "shape", "static", "predicted", "prediction_dt_s", "speed_mps", "reacts_to_ego"});
  Obstacle ob;
  ob.id = get_string(o.need("id", "a string"), o.at("id"));
  ob.shape = get_polygon(o.need("shape", "an array of [x, y] points"), o.at("shape"));
  if (const json* v = o.find("static")) ob.is_static = get_bool(*v, o.at("static"));
  ob.predicted = get_poses(o.need("predicted", "an array of [x, y, yaw]"), o.at("predicted"));
  o.number("prediction_dt_s", ob.prediction_dt_s);
  o.number("speed_mps", ob.speed_mps);
  if (const json* v = o.find("reacts_to_ego"))
    ob.reacts_to_ego = get_bool(*v, o.at("reacts_to_ego"));
  return ob;
}

DrivingArea parse_area(const json& j, const std::string& path) {
  const Object o(j, path, {"rings", "reference"});
  DrivingArea a;
  const std::string rings_path = o.at("rings");
  const json& rings =
      get_array(o.need("rings", "an array of rings"), rings_path, "rings ([x, y] arrays)");
  for (std::size_t i = 0; i < rings.size(); ++i) {
    a.rings.push_back(get_polygon(rings[i], child(rings_path, i)));
  }
  a.reference.points =
      get_points(o.need("reference", "an array of [x, y] points"), o.at("reference"));
  return a;
}

DrivingMode parse_mode(const json& j, const std::string& path) {
  const Object o(j, path, {"desired_speed_mps", "speed_limit_mps", "stop_line", "lateral_bias_m"});
  DrivingMode m;
  o.number("desired_speed_mps", m.desired_speed_mps);
  o.number("speed_limit_mps", m.speed_limit_mps);
  if (const json* v = o.find("stop_line"); v != nullptr && !v->is_null()) {
    const std::string sl_path = o.at("stop_line");
    if (!v->is_object()) fail_type(sl_path, "null or {s_m, reason}", *v);
    const Object sl(*v, sl_path, {"s_m", "reason"});
    StopLine stop;
    stop.s_m = get_number(sl.need("s_m", "a number (m)"), sl.at("s_m"));
    if (const json* r = sl.find("reason")) stop.reason = get_string(*r, sl.at("reason"));
    m.stop_line = stop;
  }
  o.number("lateral_bias_m", m.lateral_bias_m);
  return m;
}

Snapshot parse_snapshot(const json& j) {
  const Object o(j, "", {"schema", "time_s", "ego", "obstacles", "area", "mode"});
  const json& schema = o.need("schema", std::string("\"") + kSchema + "\"");
  if (!schema.is_string() || schema.get<std::string>() != kSchema) {
    // A structured value is named by its type: dump() of a deeply nested one recursed per level.
    const std::string got =
        schema.is_structured() ? std::string(schema.type_name()) : schema.dump();
    fail(o.at("schema"), std::string("expected \"") + kSchema + "\", got " + got);
  }
  Snapshot s;
  o.number("time_s", s.time_s);
  s.ego = parse_ego(o.need("ego", "an object"), o.at("ego"));
  if (const json* v = o.find("obstacles")) {
    const std::string path = o.at("obstacles");
    const json& a = get_array(*v, path, "obstacle objects");
    s.obstacles.reserve(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      s.obstacles.push_back(parse_obstacle(a[i], child(path, i)));
    }
  }
  s.area = parse_area(o.need("area", "an object"), o.at("area"));
  if (const json* v = o.find("mode")) s.mode = parse_mode(*v, o.at("mode"));
  return s;
}

// ----------------------------------------------------------------------------------------------
// Writing.

json pose_json(const Pose2& p) {
  return json::array({p.x, p.y, p.yaw_rad});
}
json point_json(const Vec2& p) {
  return json::array({p.x(), p.y()});
}

json points_json(const std::vector<Vec2>& points) {
  json a = json::array();
  for (const Vec2& p : points) a.push_back(point_json(p));
  return a;
}

json poses_json(const std::vector<Pose2>& poses) {
  json a = json::array();
  for (const Pose2& p : poses) a.push_back(pose_json(p));
  return a;
}

/// Deepest nesting of arrays and objects accepted in a snapshot file.
constexpr std::size_t kMaxDepth = 32;

/// Parses text, rejecting duplicate keys (nlohmann would silently keep the last one) and
/// documents nested deeper than kMaxDepth.
json parse_text(const std::string& text) {
  struct Frame {
    bool object = false;
    std::set<std::string> keys;
    std::string key;
    std::size_t index = 0;
  };
  std::vector<Frame> stack;
  const auto path_of = [&stack] {
    std::string path;
    for (const Frame& f : stack) path = f.object ? child(path, f.key) : child(path, f.index);
    return path;
  };
  const auto element_done = [&stack] {
    if (!stack.empty() && !stack.back().object) ++stack.back().index;
  };
  const json::parser_callback_t callback = [&](int /*depth*/, json::parse_event_t event,
                                               json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        // The schema nests 4 levels; recursion over a deep document (dump() in an error message,
        // copies) overflowed the stack at ~100000 levels (found fuzzing, tests/fuzz).
        if (stack.size() >= kMaxDepth) {
          fail(path_of(), "nested deeper than " + std::to_string(kMaxDepth) + " levels");
        }
        stack.push_back({event == json::parse_event_t::object_start, {}, {}, 0});
        break;
      case json::parse_event_t::key:
        stack.back().key = parsed.get<std::string>();
        if (!stack.back().keys.insert(stack.back().key).second) fail(path_of(), "duplicate key");
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        stack.pop_back();
        element_done();
        break;
      case json::parse_event_t::value:
        element_done();
        break;
    }
    return true;
  };
  // nlohmann's what() = "[json.exception.parse_error.101] parse error at line L, column C: ...";
  // drop the bracketed id and keep the one-line rest.
  const auto strip = [](std::string what) {
    if (const auto pos = what.find("] "); pos != std::string::npos) what.erase(0, pos + 2);
    std::replace(what.begin(), what.end(), '\n', ' ');
    return what;
  };
  try {
    return json::parse(text, callback);
  } catch (const json::parse_error& e) {
    throw InputError("malformed JSON (byte " + std::to_string(e.byte) + "): " + strip(e.what()));
  } catch (const json::exception& e) {  // e.g. out_of_range.406: number overflow ("1e999")
    throw InputError("malformed JSON: " + strip(e.what()));
  }
}

}  // namespace

Snapshot snapshot_from_json(const nlohmann::json& j) {
  try {
    return parse_snapshot(j);
  } catch (const InputError& e) {
    throw InputError(std::string("snapshot: ") + e.what());
  }
}

nlohmann::json to_json(const Snapshot& s) {
  const EgoState& e = s.ego;
  json ego = {
      {"pose", pose_json(e.pose)},
      {"speed_mps", e.speed_mps},
      {"accel_mps2", e.accel_mps2},
      {"yaw_rate_radps", e.yaw_rate_radps},
      {"past_poses", poses_json(e.past_poses)},
      {"past_dt_s", e.past_dt_s},
      {"shape",
       {{"length_m", e.shape.length_m},
        {"width_m", e.shape.width_m},
        {"rear_overhang_m", e.shape.rear_overhang_m},
        {"wheelbase_m", e.shape.wheelbase_m}}},
      {"limits",
       {{"max_accel_mps2", e.limits.max_accel_mps2},
        {"max_decel_mps2", e.limits.max_decel_mps2},
        {"max_jerk_mps3", e.limits.max_jerk_mps3},
        {"max_yaw_rate_radps", e.limits.max_yaw_rate_radps},
        {"max_steer_rad", e.limits.max_steer_rad},
        {"max_steer_rate_radps", e.limits.max_steer_rate_radps},
        {"allow_reverse", e.limits.allow_reverse}}},
  };
  json obstacles = json::array();
  for (const Obstacle& o : s.obstacles) {
    obstacles.push_back({{"id", o.id},
                         {"shape", points_json(o.shape.vertices)},
                         {"static", o.is_static},
                         {"predicted", poses_json(o.predicted)},
                         {"prediction_dt_s", o.prediction_dt_s},
                         {"speed_mps", o.speed_mps}});
    // Written only when it differs from the default: older snapshots and readers stay valid.
    if (!o.reacts_to_ego) obstacles.back()["reacts_to_ego"] = false;
  }
  json rings = json::array();
  for (const Polygon& r : s.area.rings) rings.push_back(points_json(r.vertices));
  json stop_line = nullptr;
  if (s.mode.stop_line) {
    stop_line = {{"s_m", s.mode.stop_line->s_m}, {"reason", s.mode.stop_line->reason}};
  }
  return {
      {"schema", kSchema},
      {"time_s", s.time_s},
      {"ego", std::move(ego)},
      {"obstacles", std::move(obstacles)},
      {"area", {{"rings", std::move(rings)}, {"reference", points_json(s.area.reference.points)}}},
      {"mode",
       {{"desired_speed_mps", s.mode.desired_speed_mps},
        {"speed_limit_mps", s.mode.speed_limit_mps},
        {"stop_line", std::move(stop_line)},
        {"lateral_bias_m", s.mode.lateral_bias_m}}},
  };
}

Snapshot load_snapshot(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file (" + std::strerror(errno) + ")");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError(path + ": cannot read file");
  try {
    Snapshot s = parse_snapshot(parse_text(buffer.str()));
    if (const std::string problem = validate(s); !problem.empty()) throw InputError(problem);
    return s;
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
}

void save_snapshot(const Snapshot& s, const std::string& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw Error(path + ": cannot open file for writing (" + std::strerror(errno) + ")");
  out << to_json(s).dump(2) << '\n';
  out.close();
  if (!out) throw Error(path + ": cannot write file");
}

}  // namespace swarmdrive::world
