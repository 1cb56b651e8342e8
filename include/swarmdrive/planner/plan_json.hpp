#pragma once
/// planner::Plan as JSON, the output of `swarmdrive plan` (fields and units: docs/cli.md).
#include <nlohmann/json_fwd.hpp>

#include "swarmdrive/planner/plan.hpp"

namespace swarmdrive::planner {

/// The plan as a JSON object: status, solver statistics, per-term costs ({name: value}) and the
/// trajectory (poses [x, y, yaw] in m, m, rad; controls [l, κ] in m, 1/m; per-step kinematics).
/// `include_swarms` adds initial_swarm / final_swarm (one array of poses per particle).
/// Non-finite numbers (e.g. the cost of a fallback) are written as null.
nlohmann::json plan_to_json(const planner::Plan& plan, bool include_swarms = false);

}  // namespace swarmdrive::planner
