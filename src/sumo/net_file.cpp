// sumo::NetFile: a .net.xml (plain or gzipped) read and parsed once (net_file.hpp).
#include "swarmdrive/sumo/net_file.hpp"

#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string_view>

#include "net_file_document.hpp"
#include "swarmdrive/common/error.hpp"
#include "swarmdrive/common/text.hpp"
#include "swarmdrive/sumo/bridge.hpp"

namespace swarmdrive::sumo {
namespace {

constexpr std::size_t kInflateChunk = 1 << 20;  ///< output grown by this much per inflate (bytes)

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the network file (" + std::strerror(errno) + ")");
  std::ostringstream os;
  os << in.rdbuf();
  if (in.bad()) throw InputError(path + ": cannot read the network file");
  return os.str();
}

/// The inflated bytes of gzip data (every member of a concatenated file, as gzip does).
std::string gunzip(const std::string& path, const std::string& in) {
  z_stream zs{};
  if (inflateInit2(&zs, 15 + 16) != Z_OK) throw InputError(path + ": zlib: cannot initialise");
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  zs.avail_in = static_cast<uInt>(in.size());
  std::string out;
  int rc = Z_OK;
  while (true) {
    const std::size_t done = out.size();
    out.resize(done + kInflateChunk);
    zs.next_out = reinterpret_cast<Bytef*>(out.data() + done);
    zs.avail_out = static_cast<uInt>(kInflateChunk);
    rc = inflate(&zs, Z_NO_FLUSH);
    out.resize(done + (kInflateChunk - zs.avail_out));
    if (rc == Z_STREAM_END && zs.avail_in > 0) {
      rc = inflateReset(&zs);  // the next member of a concatenated gzip file
      if (rc == Z_OK) continue;
    }
    if (rc == Z_STREAM_END) break;
    if (rc == Z_OK) continue;
    if (rc == Z_BUF_ERROR && zs.avail_in == 0) {
      inflateEnd(&zs);
      throw InputError(path + ": truncated gzip data (expected a complete gzipped SUMO network)");
    }
    const std::string why = zs.msg != nullptr ? zs.msg : "error " + std::to_string(rc);
    inflateEnd(&zs);
    throw InputError(path + ": not valid gzip data (zlib: " + why +
                     "; expected a gzipped SUMO network)");
  }
  inflateEnd(&zs);
  return out;
}

}  // namespace

NetFile NetFile::load(const std::string& path) {
  std::string bytes = read_bytes(path);
  if (text::is_gzip(bytes)) bytes = gunzip(path, bytes);
  auto doc = std::make_shared<Document>();
  // parse_default, as SUMO's own XML: no comments, entities and end-of-lines normalised.
  const pugi::xml_parse_result r =
      doc->xml.load_buffer(bytes.data(), bytes.size(), pugi::parse_default);
  if (!r) {
    const auto offset = static_cast<std::size_t>(std::max<std::ptrdiff_t>(r.offset, 0));
    throw InputError(path + ": not well-formed XML (line " +
                     std::to_string(text::line_of_offset(bytes, offset)) + "): " + r.description() +
                     " (expected a SUMO network)");
  }
  const pugi::xml_node root = doc->xml.document_element();
  if (std::string_view(root.name()) != "net") {
    throw InputError(path + ": not a SUMO network (root element <" + root.name() +
                     ">, expected <net>)");
  }
  NetFile out;
  out.path_ = path;
  out.doc_ = std::move(doc);
  return out;
}

NetFile load_net_file(const Bridge& bridge) {
  std::string path;
  try {
    path = bridge.option("net-file");
  } catch (const Error&) {
    path.clear();  // SUMO names no network file: no network
  }
  return path.empty() ? NetFile{} : NetFile::load(path);
}

}  // namespace swarmdrive::sumo
