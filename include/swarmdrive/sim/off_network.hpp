#pragma once
/// sim::OffNetworkWatch: notices when SUMO no longer maps the ego onto any lane. An ego placed by
/// moveToXY further than about half a lane width plus half its width from every lane it may be
/// mapped to is "off the network": SUMO keeps it listed, with an empty lane id, and its traffic no
/// longer sees it (docs/sumo_bridge.md). The run goes on; the cycles are counted and the first one
/// is reported once on stderr.
#include <iosfwd>
#include <string>

namespace swarmdrive::sim {

class OffNetworkWatch {
 public:
  /// `warnings`: where the one warning goes (std::cerr in a run).
  explicit OffNetworkWatch(std::ostream& warnings) : warnings_(&warnings) {}

  /// After a SUMO step at `time_s`: `lane_id` is the lane SUMO has the ego on ("" = none).
  /// Returns true if the ego is off the network in this step.
  bool update(const std::string& ego_id, const std::string& lane_id, double time_s);

  int cycles() const { return cycles_; }  ///< steps with the ego off the network
  /// Simulation time of the first such step (s; < 0: none yet).
  double first_time_s() const { return first_time_s_; }

 private:
  std::ostream* warnings_;
  int cycles_ = 0;
  double first_time_s_ = -1.0;
};

}  // namespace swarmdrive::sim
