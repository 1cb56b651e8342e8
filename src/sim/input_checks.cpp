// Checks of a scenario's SUMO inputs before SUMO starts.
#include "swarmdrive/sim/input_checks.hpp"

#include <fstream>
#include <pugixml.hpp>
#include <string>
#include <string_view>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/common/text.hpp"
#include "xml_file.hpp"

namespace swarmdrive::sim {

void check_net_file(const Scenario& scenario) {
  if (!scenario.sumocfg.empty() || scenario.net.empty()) return;
  std::ifstream in(scenario.net, std::ios::binary);
  std::string head(64 * 1024, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  if (text::is_gzip(head)) return;  // SUMO reads .net.xml.gz: not checked here
  // The root element, parsed by pugixml from the file's first 64 KiB: a network is megabytes,
  // so the parse usually stops at the cut, but the tree up to there (the root) stays built.
  pugi::xml_document doc;
  (void)doc.load_buffer(head.data(), head.size(), pugi::parse_minimal);
  const pugi::xml_node root = doc.document_element();
  if (!root) {
    throw InputError(scenario.file, "sim.net",
                     scenario.net + ": not a SUMO network (no XML root element)");
  }
  if (std::string_view(root.name()) != "net") {
    throw InputError(
        scenario.file, "sim.net",
        scenario.net + ": not a SUMO network (root element <" + root.name() + ">, expected <net>)");
  }
}

}  // namespace swarmdrive::sim
