#include "swarmdrive/sumo/speed_restrictions.hpp"

#include "net_file_document.hpp"

namespace swarmdrive::sumo {

SpeedRestrictions read_speed_restrictions(const NetFile& net_file) {
  SpeedRestrictions out;
  const pugi::xml_node net = net_root(net_file);
  // Edge type → vClass → speed.
  std::unordered_map<std::string, std::unordered_map<std::string, double>> by_type;
  for (const pugi::xml_node type : net.children("type")) {
    for (const pugi::xml_node r : type.children("restriction")) {
      const std::string vclass = r.attribute("vClass").as_string();
      const pugi::xml_attribute speed = r.attribute("speed");
      if (vclass.empty() || speed.empty()) continue;
      by_type[type.attribute("id").as_string()][vclass] = speed.as_double();
    }
  }
  if (by_type.empty()) return out;
  for (const pugi::xml_node edge : net.children("edge")) {
    const auto it = by_type.find(edge.attribute("type").as_string());
    if (it == by_type.end() || std::string(edge.attribute("function").as_string()) == "internal") {
      continue;
    }
    for (const pugi::xml_node lane : edge.children("lane")) {
      out[lane.attribute("id").as_string()] = it->second;
    }
  }
  return out;
}

double restricted_speed(const SpeedRestrictions& restrictions, const std::string& lane_id,
                        const std::string& vclass, double lane_speed_mps) {
  const auto lane = restrictions.find(lane_id);
  if (lane == restrictions.end()) return lane_speed_mps;
  const auto r = lane->second.find(vclass);
  return r == lane->second.end() ? lane_speed_mps : r->second;
}

}  // namespace swarmdrive::sumo
