#pragma once
/// sumo::NetFile: the SUMO network file of a run (.net.xml, or gzipped .net.xml.gz as SUMO reads
/// it too), parsed once with pugixml and shared by the readers that need more than libsumo gives:
/// read_net_neighbours (network_cache.hpp), read_speed_restrictions (speed_restrictions.hpp) and
/// the junction requests of the bridge (src/sumo/bridge_junction_requests.hpp). The Bridge loads
/// it once when SUMO has started (Bridge::net_file); pugixml stays private to src/sumo.
#include <memory>
#include <string>

namespace swarmdrive::sumo {

class Bridge;

class NetFile {
 public:
  /// The parsed document (pugixml), defined in src/sumo/net_file_document.hpp.
  struct Document;

  /// No network: every reader gives its empty result (the features fall back as documented).
  NetFile() = default;

  /// Reads `path` (gunzipped when it starts with the gzip magic bytes, whatever its name) and
  /// parses it. Throws InputError "PATH: <what was expected>" when it cannot be opened, is not
  /// valid gzip data, is not well-formed XML, or its root element is not <net>.
  static NetFile load(const std::string& path);

  /// The file it was loaded from ("" for no network).
  const std::string& path() const { return path_; }
  bool empty() const { return doc_ == nullptr; }
  /// The parsed tree; nullptr for no network.
  const Document* document() const { return doc_.get(); }

 private:
  std::string path_;
  std::shared_ptr<const Document> doc_;  ///< shared: copies of a NetFile are cheap
};

/// The network of `bridge`'s running SUMO (option net-file), loaded with NetFile::load; no
/// network when SUMO names none.
NetFile load_net_file(const Bridge& bridge);

}  // namespace swarmdrive::sumo
