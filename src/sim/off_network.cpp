// sim::OffNetworkWatch (include/swarmdrive/sim/off_network.hpp).
#include "swarmdrive/sim/off_network.hpp"

#include <iomanip>
#include <ostream>

namespace swarmdrive::sim {

bool OffNetworkWatch::update(const std::string& ego_id, const std::string& lane_id, double time_s) {
  if (!lane_id.empty()) return false;
  if (cycles_ == 0) {
    first_time_s_ = time_s;
    *warnings_ << "swarmdrive: warning: t = " << std::fixed << std::setprecision(2) << time_s
               << " s: SUMO maps ego '" << ego_id
               << "' onto no lane (off the network: SUMO traffic does not see it); counted as "
                  "off_network_cycles in summary.json, reported once"
               << std::defaultfloat << std::endl;
  }
  ++cycles_;
  return true;
}

}  // namespace swarmdrive::sim
