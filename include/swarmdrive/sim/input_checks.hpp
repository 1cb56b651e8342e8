#pragma once
/// Checks of a scenario's SUMO inputs that SUMO itself reports badly (or not at all); each throws
/// InputError naming the scenario file, key and value. (The ego's trip: sim::read_ego_trip.)
#include "swarmdrive/sim/scenario.hpp"

namespace swarmdrive::sim {

/// SUMO loads any XML file as a network and ignores unknown elements (a routes file given as
/// sim.net loads as an empty net, and SUMO then complains about the routes' edges): checks the
/// root element is <net> before SUMO starts, so the message names the net file. A .sumocfg run
/// and a gzipped net are not checked.
void check_net_file(const Scenario& scenario);

}  // namespace swarmdrive::sim
