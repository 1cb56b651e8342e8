#pragma once
/// Checks of a scenario's SUMO inputs that SUMO itself reports badly (or not at all); each throws
/// InputError naming the scenario file, key and value.
#include "swarmdrive/sim/scenario.hpp"

namespace swarmdrive::sim {

/// SUMO loads any XML file as a network and ignores unknown elements (a routes file given as
/// sim.net loads as an empty net, and SUMO then complains about the routes' edges): checks the
/// root element is <net> before SUMO starts, so the message names the net file. A .sumocfg run
/// and a gzipped net are not checked.
void check_net_file(const Scenario& scenario);

/// For a .ini scenario: the ego must be a <vehicle> or <trip> of the route files and depart
/// before the end of the run (checked once SUMO accepted the files, so XML errors come first).
/// Gzipped route files are not scanned.
void check_ego_in_routes(const Scenario& scenario);

}  // namespace swarmdrive::sim
