// Checks of a scenario's SUMO inputs before SUMO starts.
#include "swarmdrive/sim/input_checks.hpp"

#include <fstream>
#include <regex>
#include <string>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/common/text.hpp"

namespace swarmdrive::sim {
namespace {

bool is_gzip(const std::string& bytes) {
  return bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0x1f &&
         static_cast<unsigned char>(bytes[1]) == 0x8b;
}

}  // namespace

void check_net_file(const Scenario& scenario) {
  if (!scenario.sumocfg.empty() || scenario.net.empty()) return;
  std::ifstream in(scenario.net, std::ios::binary);
  std::string head(64 * 1024, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  if (is_gzip(head)) return;  // SUMO reads .net.xml.gz: not checked here
  head = text::strip_xml_comments(head);
  std::smatch m;
  static const std::regex root(R"(<([A-Za-z_][\w.:-]*))");
  if (!std::regex_search(head, m, root)) {
    throw InputError(scenario.file + ": sim.net: " + scenario.net +
                     ": not a SUMO network (no XML root element)");
  }
  if (m[1].str() != "net") {
    throw InputError(scenario.file + ": sim.net: " + scenario.net +
                     ": not a SUMO network (root element <" + m[1].str() + ">, expected <net>)");
  }
}

}  // namespace swarmdrive::sim
