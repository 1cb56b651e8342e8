// Checks of a scenario's SUMO inputs before and right after SUMO starts.
#include "swarmdrive/sim/input_checks.hpp"

#include <array>
#include <charconv>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "swarmdrive/common/error.hpp"

namespace swarmdrive::sim {
namespace {

/// Shortest text that parses back to exactly v ("3", "0.05").
std::string format_number(double v) {
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return {buf.data(), r.ptr};
}

std::string read_file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

bool is_gzip(const std::string& bytes) {
  return bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0x1f &&
         static_cast<unsigned char>(bytes[1]) == 0x8b;
}

std::string strip_xml_comments(std::string xml) {
  for (std::size_t open = xml.find("<!--"); open != std::string::npos; open = xml.find("<!--")) {
    const std::size_t close = xml.find("-->", open + 4);
    xml.erase(open, close == std::string::npos ? std::string::npos : close + 3 - open);
  }
  return xml;
}

}  // namespace

void check_net_file(const Scenario& scenario) {
  if (!scenario.sumocfg.empty() || scenario.net.empty()) return;
  std::ifstream in(scenario.net, std::ios::binary);
  std::string head(64 * 1024, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  if (is_gzip(head)) return;  // SUMO reads .net.xml.gz: not checked here
  head = strip_xml_comments(head);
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

void check_ego_in_routes(const Scenario& scenario) {
  if (!scenario.sumocfg.empty()) return;
  std::string files;
  for (const std::string& r : scenario.routes) files += (files.empty() ? "" : ", ") + r;
  for (const std::string& r : scenario.routes) {
    const std::string raw = read_file_text(r);
    if (is_gzip(raw)) return;  // a gzipped route file (SUMO reads them) is not scanned
    const std::string xml = strip_xml_comments(raw);
    static const std::regex element(R"(<(vehicle|trip)\b[^>]*>)");
    for (auto it = std::sregex_iterator(xml.begin(), xml.end(), element);
         it != std::sregex_iterator(); ++it) {
      const std::string tag = it->str();
      std::smatch m;
      static const std::regex id_attr(R"re(\bid\s*=\s*"([^"]*)")re");
      if (!std::regex_search(tag, m, id_attr) || m[1].str() != scenario.ego_id) continue;
      static const std::regex depart_attr(R"re(\bdepart\s*=\s*"([^"]*)")re");
      if (std::regex_search(tag, m, depart_attr)) {
        const std::string text = m[1].str();
        double depart = 0.0;
        const auto res = std::from_chars(text.data(), text.data() + text.size(), depart);
        if (res.ec == std::errc() && res.ptr == text.data() + text.size() &&
            depart >= scenario.duration_s) {
          throw InputError(scenario.file + ": ego.id '" + scenario.ego_id + "' departs at " + text +
                           " s in " + r + ", not before the end of the run (sim.duration = " +
                           format_number(scenario.duration_s) + " s)");
        }
      }
      return;
    }
  }
  throw InputError(scenario.file + ": ego.id '" + scenario.ego_id +
                   "': no <vehicle> or <trip> with this id in the route files (" + files + ")");
}

}  // namespace swarmdrive::sim
