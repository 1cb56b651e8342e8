// sim::EgoDriver: the planner and SUMO's own driver model behind one interface.
#include "swarmdrive/sim/ego_driver.hpp"

#include <utility>

#include "swarmdrive/planner/planner.hpp"
#include "swarmdrive/sim/ego_motion.hpp"
#include "swarmdrive/sim/ego_placement.hpp"
#include "swarmdrive/sim/gui_overlay.hpp"
#include "swarmdrive/sim/observed_motion.hpp"
#include "swarmdrive/sim/run_folder.hpp"

namespace swarmdrive::sim {
namespace {

template <class S>
StepMotion motion_of(const S& s) {
  return {s.speed_mps, s.accel_mps2, s.jerk_mps3, s.yaw_rate_radps, s.distance_m};
}

/// --gui: the swarms and the chosen trajectory drawn into sumo-gui (charged to the SUMO phase);
/// the view tracks the ego whoever drives it.
void open_overlay(std::optional<GuiOverlay>& overlay, const EgoDriverSetup& setup,
                  sumo::Bridge& bridge) {
  if (!setup.gui) return;
  GuiOverlayOptions gui_options;
  gui_options.screenshot_dir = setup.screenshots_dir;
  gui_options.screenshot_every = setup.screenshot_every;
  overlay.emplace(bridge, setup.ego_id, gui_options);
}

/// The PSO planner drives: plan, follow the plan to the next step, hand the pose to SUMO.
class PlannerDriver final : public EgoDriver {
 public:
  PlannerDriver(const EgoDriverSetup& setup, sumo::Bridge& bridge, const sumo::WorldBuilder& world,
                PhaseTimer& timer)
      : setup_(setup),
        bridge_(bridge),
        world_(world),
        timer_(timer),
        planner_(setup.planner),
        motion_(bridge.vehicle(setup.ego_id), setup.planner.dt_s, setup.step_s, setup.depart_s),
        neighbour_lanes_(setup.sublanes) {
    bridge_.take_over(setup_.ego_id);
    open_overlay(overlay_, setup_, bridge_);
  }

  sumo::EgoTrack track() const override { return motion_.track(); }
  const geometry::Pose2& pose() const override { return motion_.pose(); }
  world::Polygon footprint() const override { return motion_.footprint(); }
  const geometry::VehicleShape& shape() const override { return motion_.shape(); }
  bool follows_stop_lines() const override { return true; }

  const planner::Plan* drive(const world::Snapshot& snapshot, int cycle, double t_next_s) override {
    timer_.enter(Phase::kPlan);
    const bool dump = setup_.snapshot_every > 0 && cycle % setup_.snapshot_every == 0;
    plan_ = planner_.plan(snapshot, dump || overlay_.has_value());
    if (dump) {
      timer_.enter(Phase::kRecord);
      write_cycle_dump(setup_.out_dir, cycle, snapshot, *plan_);
      timer_.enter(Phase::kPlan);
    }
    move_along_plan(snapshot, t_next_s);
    if (overlay_) overlay_->draw(snapshot, *plan_, cycle);
    return &*plan_;
  }

  void follow(const world::Snapshot& snapshot, double t_next_s) override {
    timer_.enter(Phase::kPlan);
    move_along_plan(snapshot, t_next_s);
  }

  void after_step() override { opposite_lane_.after_step(bridge_, world_, setup_.ego_id); }

  std::optional<StepMotion> observe(std::optional<sumo::VehicleInfo>& sumo_ego,
                                    double /*now_s*/) override {
    if (sumo_ego && neighbour_lanes_.update(bridge_, *sumo_ego, motion_.shape().width_m)) {
      sumo_ego = bridge_.vehicle(setup_.ego_id);  // re-inserted onto the neighbour lane
    }
    return moved_;
  }

 private:
  /// The pose at t_next_s along the current plan, handed to SUMO for its next step.
  void move_along_plan(const world::Snapshot& snapshot, double t_next_s) {
    const EgoMotion::Step next = motion_.advance(*plan_, t_next_s);
    moved_ = motion_of(next);
    // keepRoute 3: the ego stays mapped onto its route's lanes, inside junctions too (2 would
    // re-map it onto crossing lanes and rewrite its route, docs/sumo_bridge.md); 2 only while
    // it passes in the opposite lane, so that oncoming traffic sees it there.
    const geometry::Vec2 centre =
        geometry::to_world(motion_.pose(), geometry::Vec2(motion_.shape().centre_offset_m(), 0.0));
    timer_.enter(Phase::kSumo);
    const OppositeLanePassing::Placement placement =
        opposite_lane_.place(bridge_, world_, snapshot, centre, motion_.shape().width_m);
    bridge_.move_ego(setup_.ego_id, next.front, next.speed_mps, placement.keep_route,
                     placement.edge_hint, placement.lane_hint);
  }

  EgoDriverSetup setup_;
  sumo::Bridge& bridge_;
  const sumo::WorldBuilder& world_;
  PhaseTimer& timer_;
  planner::Planner planner_;
  EgoMotion motion_;
  NeighbourLaneVisibility neighbour_lanes_;
  OppositeLanePassing opposite_lane_;
  std::optional<GuiOverlay> overlay_;
  std::optional<planner::Plan> plan_;
  StepMotion moved_;  ///< what the last drive() did
};

/// SUMO's own driver model drives (the baseline): the ego is observed after every step.
class SumoDriver final : public EgoDriver {
 public:
  SumoDriver(const EgoDriverSetup& setup, sumo::Bridge& bridge)
      : motion_(bridge.vehicle(setup.ego_id), setup.planner.dt_s, setup.step_s, setup.depart_s) {
    open_overlay(overlay_, setup, bridge);
  }

  sumo::EgoTrack track() const override { return motion_.track(); }
  const geometry::Pose2& pose() const override { return motion_.pose(); }
  world::Polygon footprint() const override { return motion_.footprint(); }
  const geometry::VehicleShape& shape() const override { return motion_.shape(); }
  // Stop lines are the planner's maneuver layer: the baseline's column stays empty.
  bool follows_stop_lines() const override { return false; }
  const planner::Plan* drive(const world::Snapshot&, int, double) override { return nullptr; }
  void follow(const world::Snapshot&, double) override {}
  void after_step() override {}

  std::optional<StepMotion> observe(std::optional<sumo::VehicleInfo>& sumo_ego,
                                    double now_s) override {
    if (!sumo_ego) return std::nullopt;
    return motion_of(motion_.observe(*sumo_ego, now_s));
  }

 private:
  ObservedMotion motion_;
  std::optional<GuiOverlay> overlay_;  ///< with --gui: only the view's tracking
};

}  // namespace

const char* driver_name(Driver driver) {
  return driver == Driver::kSumo ? "sumo" : "swarmdrive";
}

std::unique_ptr<EgoDriver> make_ego_driver(const EgoDriverSetup& setup, sumo::Bridge& bridge,
                                           const sumo::WorldBuilder& world, PhaseTimer& timer) {
  if (setup.driver == Driver::kSumo) return std::make_unique<SumoDriver>(setup, bridge);
  return std::make_unique<PlannerDriver>(setup, bridge, world, timer);
}

}  // namespace swarmdrive::sim
