#pragma once
/// The right-of-way rows of a .net.xml's junctions (`<request index foes response>`), keyed by the
/// internal lane each link enters: what SUMO's own driver obeys at a junction. foes_approaching
/// (bridge_api_network.hpp) uses them to drop foes that libsumo's Lane::getInternalFoes lists but
/// the junction's request does not (e.g. the lanes of an internal junction that merely run close).
#include <string>
#include <unordered_map>

#include "swarmdrive/sumo/net_file.hpp"

namespace swarmdrive::sumo::detail {

/// One link's row of its junction's request.
struct LinkRequest {
  std::string junction;  ///< junction id
  int index = -1;        ///< the link's index in the junction's request (0-based)
  /// Bit strings as written in the net: character `size - 1 - k` is link k ('1' = set).
  std::string foes;      ///< links whose paths conflict with this one
  std::string response;  ///< links this one must yield to
};

/// Internal lane id (the `via` of a `<connection>` from a normal edge) → its link's request row.
using JunctionRequests = std::unordered_map<std::string, LinkRequest>;

/// Reads every junction's request of the network `net` (plain or gzipped). Empty for no network:
/// foes_approaching then keeps every internal foe SUMO lists.
JunctionRequests read_junction_requests(const NetFile& net);

/// Bit `k` of a request bit string (false when k is outside it).
bool request_bit(const std::string& bits, int k);

}  // namespace swarmdrive::sumo::detail
