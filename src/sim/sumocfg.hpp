#pragma once
/// Reads the settings of a SUMO configuration (.sumocfg) the co-simulation needs, with pugixml
/// and SUMO's own rules (utils/options/OptionsLoader): an option is any element, in any section,
/// named after the option or one of its synonyms (<net> = <net-file>, <b> = <begin>, ...), with
/// its value in a `value` (or `v`) attribute or as the element's text; comments are ignored; paths
/// are relative to the .sumocfg. Private to src/sim.
#include <algorithm>
#include <cmath>
#include <string>

#include "swarmdrive/sim/scenario.hpp"

namespace swarmdrive::sim::detail {

/// SUMO's defaults for what a .sumocfg may leave out (SUMO 1.15, `sumo --help`).
constexpr double kSumoDefaultStep_s = 1.0;
constexpr long kSumoDefaultSeed = 23423;

/// Whole milliseconds of t (SUMO 1.15 counts time in ms), or -1 if t is not a whole number.
inline long long whole_ms(double t_s) {
  const double ms = t_s * 1000.0;
  const double r = std::round(ms);
  return std::abs(ms - r) <= 1e-6 * std::max(1.0, std::abs(ms)) ? static_cast<long long>(r) : -1;
}

/// The configuration's own settings (docs/scenarios.md, "A .sumocfg"). InputError naming the
/// file and element if it cannot be read, is not well-formed XML or a value is not a number
/// ("x.sumocfg: <end value>: expected a number, got 'soon'").
SumocfgSettings read_sumocfg_settings(const std::string& path);

}  // namespace swarmdrive::sim::detail
