#pragma once
/// planner::Options as Boost.Program_options keys "planner.<name>" (docs/cli.md lists them all).
/// One description serves the command line (--planner.particles 30) and config files
/// ([planner] section, particles = 30), e.g. the scenario .ini files.
#include <boost/program_options.hpp>
#include <iosfwd>
#include <string>
#include <vector>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/planner/options.hpp"
#include "swarmdrive/sumo/world_options.hpp"

namespace swarmdrive::sim {

/// One planner (or world) key: its name ("planner.particles"), default as text and one-line
/// description.
struct OptionInfo {
  std::string key;
  std::string default_text;
  std::string description;
};

/// Every planner key with the defaults of `defaults`, in registration order.
std::vector<OptionInfo> planner_option_table(const planner::Options& defaults = {});

/// Registers every field of planner::Options under "planner.<name>", with target's current
/// values as defaults. boost::program_options::notify() writes the parsed values into `target`
/// (which must outlive it) and throws swarmdrive::InputError naming the key and value if one is
/// not a number of the field's type ("planner.particles: expected an integer, got 'many'").
/// Call target.validate() afterwards.
void add_planner_options(boost::program_options::options_description& desc,
                         planner::Options& target);

/// options.validate(), with a horizon too long for Options::frozen_controls() rejected first.
/// Throws InputError whose key() is this binding's key ("planner.iterations" for
/// pso.max_iterations, "planner.w_v" for pso.w_v) and whose source() is empty (the caller knows
/// the file: InputError::with_source).
void validate_options(const planner::Options& options);

/// Every world key ("world.<field>", the sumo::WorldOptions a user may set) with the defaults of
/// `defaults`, in registration order (docs/scenarios.md lists them).
std::vector<OptionInfo> world_option_table(const sumo::WorldOptions& defaults = {});

/// Registers the user-settable fields of sumo::WorldOptions under "world.<field>" (the field's
/// own name, e.g. world.area_quantum_m, world.lane_choice.enabled), as add_planner_options does:
/// notify() writes them into `target` and throws InputError naming key and value for a value of
/// the wrong type. Call validate_world_options afterwards.
void add_world_options(boost::program_options::options_description& desc,
                       sumo::WorldOptions& target);

/// WorldOptions::validate() as an InputError whose key() is the world key at fault and whose
/// message says what was expected ("world.area_quantum_m: expected > 0, got 0"); source() empty.
void validate_world_options(const sumo::WorldOptions& options);

/// Parses one option value of type T (int, std::uint64_t or double; doubles must be finite unless
/// allow_infinite). Throws InputError "<key>: expected an integer, got '<text>'".
template <class T>
T parse_option_value(const std::string& key, const std::string& text, bool allow_infinite = false);
/// A comma-separated list (items trimmed, empty ones dropped).
template <>
std::vector<std::string> parse_option_value<std::vector<std::string>>(const std::string& key,
                                                                      const std::string& text,
                                                                      bool);
/// bool: true/1/yes/on or false/0/no/off ("<key>: expected true or false, got '<text>'").
template <>
bool parse_option_value<bool>(const std::string& key, const std::string& text, bool);

/// Reads the planner keys of an INI-style config file into a copy of `base` and validates it.
/// Keys outside "planner." are an error unless `other_sections_allowed` (then they are ignored,
/// so a scenario .ini can be read for its [planner] section alone); an unknown "planner." key is
/// always an error. Throws InputError "<source>: <key>: <what was expected>".
planner::Options parse_planner_config(std::istream& in, const std::string& source,
                                      const planner::Options& base = {},
                                      bool other_sections_allowed = false);

/// parse_planner_config on a file; a missing file is an InputError naming it.
planner::Options load_planner_config(const std::string& path, const planner::Options& base = {},
                                     bool other_sections_allowed = false);

/// A one-line InputError for a Boost.Program_options error: "<source>: <option>: <what>"
/// (source may be empty, e.g. for the command line).
InputError to_input_error(const boost::program_options::error& e, const std::string& source);

}  // namespace swarmdrive::sim
