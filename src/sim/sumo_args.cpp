// sim::Scenario::sumo_args: the SUMO command line of a scenario (docs/outputs.md, "SUMO's
// command line").
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "sumocfg.hpp"
#include "swarmdrive/common/error.hpp"
#include "swarmdrive/common/run_files.hpp"
#include "swarmdrive/common/text.hpp"
#include "swarmdrive/sim/scenario.hpp"
#include "swarmdrive/sumo/bridge.hpp"

namespace swarmdrive::sim {
namespace {

namespace fs = std::filesystem;
using detail::kSumoDefaultSeed;
using detail::kSumoDefaultStep_s;
using detail::whole_ms;

using text::format_number;

/// The ego's no-teleport vType file in the run folder.
fs::path no_teleport_file(const std::string& out_dir) {
  return fs::path(out_dir) / run_files::kNoTeleportType;
}

}  // namespace

bool Scenario::sumo_teleports() const {
  constexpr double kSumoDefaultTimeToTeleport_s = 300.0;
  return !sumocfg.empty() &&
         sumocfg_settings.time_to_teleport_s.value_or(kSumoDefaultTimeToTeleport_s) > 0.0;
}

void Scenario::write_sumo_files(const std::string& out_dir) const {
  if (!sumo_teleports()) return;
  const fs::path path = no_teleport_file(out_dir);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << sumo::Bridge::no_teleport_type_xml();
  out.close();
  if (!out) throw SimulationError("cannot write " + path.string());
}

int Scenario::steps_per_plan() const {
  const long long step_ms = whole_ms(step_length_s);
  const long long period_ms = whole_ms(planning_period_s);
  return step_ms > 0 && period_ms >= step_ms ? static_cast<int>(period_ms / step_ms) : 1;
}

std::vector<std::string> Scenario::sumo_args(const std::string& out_dir) const {
  const auto join = [](const std::vector<std::string>& items) {
    std::string out;
    for (const std::string& item : items) out += (out.empty() ? "" : ",") + item;
    return out;
  };
  // The same time for SUMO: equal in its milliseconds.
  const auto same_time = [](double a, double b) { return std::abs(a - b) < 5e-4; };
  const fs::path out(out_dir);
  std::vector<std::string> args;
  if (!sumocfg.empty()) {
    // Only what the co-simulation needs differently from the configuration (docs/outputs.md).
    const SumocfgSettings& c = sumocfg_settings;
    args = {"-c", sumocfg};
    if (!same_time(step_length_s, c.step_length_s.value_or(kSumoDefaultStep_s))) {
      args.insert(args.end(), {"--step-length", format_number(step_length_s)});
    }
    if (seed != c.seed.value_or(kSumoDefaultSeed)) {
      args.insert(args.end(), {"--seed", std::to_string(seed)});
    }
    if (!same_time(begin_s, c.begin_s.value_or(0.0))) {
      args.insert(args.end(), {"--begin", format_number(begin_s)});
    }
    if (!c.end_s || !same_time(end_s(), *c.end_s)) {
      args.insert(args.end(), {"--end", format_number(end_s())});
    }
    if (lateral_resolution_m != c.lateral_resolution_m.value_or(0.0)) {
      args.insert(args.end(), {"--lateral-resolution", format_number(lateral_resolution_m)});
    }
    if (sumo_teleports()) {  // the configuration's own additional files, then the ego's vType
      std::vector<std::string> additional_files = c.additional_files;
      additional_files.push_back(no_teleport_file(out_dir).string());
      args.insert(args.end(), {"--additional-files", join(additional_files)});
    }
  } else {
    args = {"-n", net, "-r", join(routes)};
    if (!additional.empty()) {
      args.insert(args.end(), {"-a", join(additional)});
    }
    args.insert(args.end(),
                {"--step-length", format_number(step_length_s), "--seed", std::to_string(seed),
                 "--begin", format_number(begin_s), "--end", format_number(end_s())});
    if (lateral_resolution_m > 0.0) {
      args.insert(args.end(), {"--lateral-resolution", format_number(lateral_resolution_m)});
    }
    // Our own traffic: no teleports (a .sumocfg keeps its own time-to-teleport).
    args.insert(args.end(), {"--time-to-teleport", "-1"});
  }
  args.insert(args.end(),
              {"--collision.check-junctions", "true", "--collision.action", "warn",
               "--collision.mingap-factor", "0", "--collision-output",
               (out / run_files::kCollisions).string(), "--tripinfo-output",
               (out / run_files::kTripinfo).string(), "--no-step-log", "true",
               "--duration-log.disable", "true", "--log", (out / run_files::kSumoLog).string()});
  return args;
}

}  // namespace swarmdrive::sim
