#pragma once
/// sumo::NetFile::Document: the pugixml tree of a .net.xml (include/swarmdrive/sumo/net_file.hpp),
/// private to src/sumo so that pugixml stays out of the public headers.
#include <pugixml.hpp>

#include "swarmdrive/sumo/net_file.hpp"

namespace swarmdrive::sumo {

struct NetFile::Document {
  pugi::xml_document xml;
};

/// The <net> element of `net`; an empty node (no children) for no network.
inline pugi::xml_node net_root(const NetFile& net) {
  return net.empty() ? pugi::xml_node() : net.document()->xml.child("net");
}

}  // namespace swarmdrive::sumo
