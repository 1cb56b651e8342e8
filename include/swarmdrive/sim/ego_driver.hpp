#pragma once
/// sim::EgoDriver: who drives the ego in a run, behind one interface — swarmdrive's planner (the
/// pose follows each plan and is handed to SUMO) or SUMO's own driver model (the baseline: the
/// pose is read back from SUMO). The co-simulation calls drive() once per planning period and
/// follow() at the other SUMO steps of the period, after_step() and observe() after every step.
#include <memory>
#include <optional>
#include <string>

#include "swarmdrive/planner/options.hpp"
#include "swarmdrive/planner/plan.hpp"
#include "swarmdrive/sim/phase_timer.hpp"
#include "swarmdrive/sumo/bridge.hpp"
#include "swarmdrive/sumo/world_builder.hpp"
#include "swarmdrive/world/snapshot.hpp"

namespace swarmdrive::sim {

/// Who drives the ego (`swarmdrive run --driver`).
enum class Driver {
  kSwarmdrive,  ///< the PSO planner: SUMO's control of the ego is taken over
  kSumo,        ///< the baseline: SUMO's own car-following and lane changing (its vType)
};
/// "swarmdrive" or "sumo" (summary.json "driver").
const char* driver_name(Driver driver);

/// What the ego did in one SUMO step, whoever drove it.
struct StepMotion {
  double speed_mps = 0.0;
  double accel_mps2 = 0.0;
  double jerk_mps3 = 0.0;
  double yaw_rate_radps = 0.0;
  double distance_m = 0.0;  ///< driven during the step
};

class EgoDriver {
 public:
  virtual ~EgoDriver() = default;
  /// The ego's state for the world builder.
  virtual sumo::EgoTrack track() const = 0;
  /// Rear-axle pose and exact footprint at the current step (for cycles.csv and the monitor).
  virtual const geometry::Pose2& pose() const = 0;
  virtual world::Polygon footprint() const = 0;
  virtual const geometry::VehicleShape& shape() const = 0;
  /// Before the SUMO step to `t_next_s`: decides the ego's motion. The planner plans and hands
  /// the pose at t_next_s to SUMO and returns its plan (valid until the next call); SUMO's driver
  /// does nothing and returns null.
  virtual const planner::Plan* drive(const world::Snapshot& snapshot, int cycle,
                                     double t_next_s) = 0;
  /// Before a SUMO step to `t_next_s` without a new plan (the planning period spans several SUMO
  /// steps): the planner hands SUMO the pose at t_next_s along its last plan; `snapshot` is the
  /// one that plan was made from. SUMO's driver does nothing.
  virtual void follow(const world::Snapshot& snapshot, double t_next_s) = 0;
  /// Right after the SUMO step, before SUMO's ego is read.
  virtual void after_step() = 0;
  /// Takes in SUMO's ego after the step (none: SUMO no longer lists it; may be re-read) and
  /// returns what the ego did in the step; none if the driver has no motion for it (SUMO's driver
  /// whose ego is gone).
  virtual std::optional<StepMotion> observe(std::optional<sumo::VehicleInfo>& sumo_ego,
                                            double now_s) = 0;
  /// Whether the snapshot's stop line is this driver's (the planner's maneuver layer).
  virtual bool follows_stop_lines() const = 0;
};

/// What a driver needs besides the bridge and the world builder.
struct EgoDriverSetup {
  Driver driver = Driver::kSwarmdrive;
  std::string ego_id;
  planner::Options planner;     ///< the scenario's planner options
  double step_s = 0.05;         ///< SUMO step (s)
  double depart_s = 0.0;        ///< simulation time of the takeover (s)
  bool sublanes = false;        ///< SUMO runs the sublane model (neighbour-lane visibility)
  std::string out_dir;          ///< the run folder (cycle dumps)
  int snapshot_every = 0;       ///< dump snapshot + swarms every N cycles (0: never)
  bool gui = false;             ///< draw the swarms into sumo-gui
  std::string screenshots_dir;  ///< with gui: screenshots folder ("" = none)
  int screenshot_every = 20;    ///< with gui: cycles between screenshots
};

/// The driver of `setup.driver` for the departed ego (SUMO's control of it is taken over for the
/// planner). `timer` is charged with the plan, record and SUMO phases of drive(); bridge, world
/// and timer must outlive the driver.
std::unique_ptr<EgoDriver> make_ego_driver(const EgoDriverSetup& setup, sumo::Bridge& bridge,
                                           const sumo::WorldBuilder& world, PhaseTimer& timer);

}  // namespace swarmdrive::sim
