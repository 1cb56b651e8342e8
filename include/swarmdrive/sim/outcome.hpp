#pragma once
/// sim::Outcome: how a run ended — set by the co-simulation, named in summary.json ("outcome"),
/// mapped to the exit code of `swarmdrive run` in one place (exit_code). docs/outputs.md.
#include <optional>
#include <string_view>

#include "swarmdrive/common/exit_code.hpp"

namespace swarmdrive::sim {

enum class Outcome {
  kCompleted,        ///< the ego reached its destination, no collision, never left the area
  kCollision,        ///< the safety monitor saw a footprint contact (also a SafetyEvent kind)
  kLeftDrivingArea,  ///< the ego's footprint left the driving area (also a SafetyEvent kind)
  kStuck,            ///< no progress along the route for RunOptions::stuck_after_s
  kGoalNotReached,   ///< the run's end (sim.duration / the configuration's end) came first
  kEgoLost,          ///< SUMO removed the ego before it reached its destination
  kSimulationError,  ///< SUMO failed during the run
  kInterrupted,      ///< SIGINT / SIGTERM
};

/// The summary.json name: "completed", "collision", "left_driving_area", "stuck",
/// "goal_not_reached", "ego_lost", "simulation_error", "interrupted".
std::string_view outcome_name(Outcome outcome);

/// The outcome of a summary.json name; none for an unknown name.
std::optional<Outcome> outcome_from_name(std::string_view name);

/// The exit code of `swarmdrive run` for the outcome: completed 0; collision, left_driving_area
/// 1; ego_lost, simulation_error 3; stuck 4; goal_not_reached 5; interrupted 130.
ExitCode exit_code(Outcome outcome);

}  // namespace swarmdrive::sim
