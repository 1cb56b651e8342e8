#include "bridge_junction_requests.hpp"

#include <vector>

#include "net_file_document.hpp"

namespace swarmdrive::sumo::detail {

JunctionRequests read_junction_requests(const NetFile& net_file) {
  JunctionRequests out;
  const pugi::xml_node net = net_root(net_file);
  // junction id → request rows by index
  std::unordered_map<std::string, std::unordered_map<int, const pugi::xml_node>> rows;
  for (const pugi::xml_node j : net.children("junction")) {
    if (std::string(j.attribute("type").as_string()) == "internal") continue;
    auto& by_index = rows[j.attribute("id").as_string()];
    for (const pugi::xml_node r : j.children("request")) {
      by_index.emplace(r.attribute("index").as_int(-1), r);
    }
  }
  // A junction's request rows number its links as netconvert does: incoming lanes in the order
  // of its `incLanes`, each lane's connections in file order (for a traffic light this equals
  // the connections' `linkIndex`).
  std::unordered_map<std::string, std::vector<pugi::xml_node>> by_from_lane;
  for (const pugi::xml_node c : net.children("connection")) {
    const std::string from = c.attribute("from").as_string();
    if (from.empty() || from.front() == ':') continue;
    by_from_lane[from + "_" + c.attribute("fromLane").as_string()].push_back(c);
  }
  for (const pugi::xml_node j : net.children("junction")) {
    const std::string id = j.attribute("id").as_string();
    const auto jr = rows.find(id);
    if (jr == rows.end() || jr->second.empty()) continue;
    std::string inc = j.attribute("incLanes").as_string();
    int index = 0;
    std::size_t pos = 0;
    while (pos < inc.size()) {
      std::size_t end = inc.find(' ', pos);
      if (end == std::string::npos) end = inc.size();
      const std::string lane = inc.substr(pos, end - pos);
      pos = end + 1;
      if (lane.empty() || lane.front() == ':') continue;
      const auto cs = by_from_lane.find(lane);
      if (cs == by_from_lane.end()) continue;
      for (const pugi::xml_node c : cs->second) {
        const auto row = jr->second.find(index);
        if (row != jr->second.end() && !c.attribute("via").empty()) {
          out[c.attribute("via").as_string()] = {id, index,
                                                 row->second.attribute("foes").as_string(),
                                                 row->second.attribute("response").as_string()};
        }
        ++index;
      }
    }
  }
  return out;
}

bool request_bit(const std::string& bits, int k) {
  if (k < 0 || k >= static_cast<int>(bits.size())) return false;
  return bits[bits.size() - 1 - static_cast<std::size_t>(k)] == '1';
}

}  // namespace swarmdrive::sumo::detail
