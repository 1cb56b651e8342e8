#include "swarmdrive/sumo/lane_ids.hpp"

namespace swarmdrive::sumo {

std::string junction_of_internal_lane(const std::string& lane_id) {
  if (lane_id.size() < 2 || lane_id.front() != ':') return {};
  const auto lane_sep = lane_id.rfind('_');
  if (lane_sep == std::string::npos || lane_sep == 0) return lane_id.substr(1);
  const auto link_sep = lane_id.rfind('_', lane_sep - 1);
  if (link_sep == std::string::npos || link_sep == 0) return lane_id.substr(1, lane_sep - 1);
  return lane_id.substr(1, link_sep - 1);
}

}  // namespace swarmdrive::sumo
