// Reading SUMO's XML files with pugixml (src/sim/xml_file.hpp).
#include "xml_file.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>
#include <vector>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/common/text.hpp"

namespace swarmdrive::sim::detail {

std::string read_file_bytes(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path + ": is a directory, not a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file (" + std::strerror(errno) + ")");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

void parse_xml(const std::string& path, const std::string& bytes, pugi::xml_document& doc) {
  // parse_default: no comment nodes, entities and end-of-lines normalised as XML says.
  const pugi::xml_parse_result r = doc.load_buffer(bytes.data(), bytes.size(), pugi::parse_default);
  if (r) return;
  const auto offset = static_cast<std::size_t>(std::max<std::ptrdiff_t>(r.offset, 0));
  throw InputError(path + ": not well-formed XML (line " +
                   std::to_string(text::line_of_offset(bytes, offset)) + "): " + r.description());
}

std::optional<double> parse_sumo_time(std::string_view time_text) {
  const std::string_view s = text::trim(time_text);
  if (s.find(':') == std::string_view::npos) return text::parse_number<double>(s);
  // SUMO's string2time: "H:M:S" or "D:H:M:S" (seconds may have a fraction).
  std::vector<std::string_view> parts;
  for (std::size_t begin = 0;;) {
    const std::size_t colon = s.find(':', begin);
    parts.push_back(s.substr(begin, colon == std::string_view::npos ? colon : colon - begin));
    if (colon == std::string_view::npos) break;
    begin = colon + 1;
  }
  if (parts.size() != 3 && parts.size() != 4) return std::nullopt;
  static constexpr double kFactor[] = {86400.0, 3600.0, 60.0, 1.0};
  const std::size_t first = 4 - parts.size();
  double seconds = 0.0;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::optional<double> v = text::parse_number<double>(text::trim(parts[i]));
    if (!v) return std::nullopt;
    seconds += *v * kFactor[first + i];
  }
  return seconds;
}

}  // namespace swarmdrive::sim::detail
