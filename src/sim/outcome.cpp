// sim::Outcome: names (summary.json) and exit codes (docs/cli.md), in one table.
#include "swarmdrive/sim/outcome.hpp"

#include <array>

namespace swarmdrive::sim {
namespace {

struct OutcomeRow {
  Outcome outcome;
  std::string_view name;
  ExitCode exit;
};

constexpr std::array<OutcomeRow, 8> kOutcomes = {{
    {Outcome::kCompleted, "completed", ExitCode::kOk},
    {Outcome::kCollision, "collision", ExitCode::kViolation},
    {Outcome::kLeftDrivingArea, "left_driving_area", ExitCode::kViolation},
    {Outcome::kStuck, "stuck", ExitCode::kStuck},
    {Outcome::kGoalNotReached, "goal_not_reached", ExitCode::kGoalNotReached},
    {Outcome::kEgoLost, "ego_lost", ExitCode::kFailure},
    {Outcome::kSimulationError, "simulation_error", ExitCode::kFailure},
    {Outcome::kInterrupted, "interrupted", ExitCode::kInterrupted},
}};

const OutcomeRow& row_of(Outcome outcome) {
  for (const OutcomeRow& r : kOutcomes) {
    if (r.outcome == outcome) return r;
  }
  return kOutcomes.back();  // unreachable: every enumerator has a row (tested)
}

}  // namespace

std::string_view outcome_name(Outcome outcome) {
  return row_of(outcome).name;
}

std::optional<Outcome> outcome_from_name(std::string_view name) {
  for (const OutcomeRow& r : kOutcomes) {
    if (r.name == name) return r.outcome;
  }
  return std::nullopt;
}

ExitCode exit_code(Outcome outcome) {
  return row_of(outcome).exit;
}

}  // namespace swarmdrive::sim
