#pragma once
/// Lane choice (SUMO-free): which lane of the ego's current edge its reference line should lie on
/// this cycle. From SUMO's best lanes (how far each lane continues along the route), the lanes'
/// vClass permissions and the traffic next to the ego it picks the target lane and says why:
/// a lane change the route needs (a lane that ends or turns off the route), keeping right, or
/// overtaking a slower leader on the left — the habits of SUMO's LC2013 lane-change model. The
/// planner then finds the trajectory into the target lane (the driving area holds both lanes).
#include <limits>
#include <string>
#include <vector>

namespace swarmdrive::road {

/// Tunables of the lane choice. Distances in m, times in s, speeds in m/s.
struct LaneChoiceOptions {
  /// false: the target lane is always the ego's own lane (what the route tracker did before
  /// lane choice existed; a control for tests, and for scenarios that want no lane changes).
  bool enabled = true;

  // --- Lane changes the route needs (LC2013's strategic changes).
  /// One lane change needs max(change_min_m, speed × change_time_s) of road. Closer than that
  /// (times the changes still needed) to where the lane leaves the route, the change is urgent:
  /// the target lane is set once the target lane has an urgent gap (urgent_* below), else the
  /// ego stays in its lane, whose reference and driving area end where the lane leaves the
  /// route, so it waits there for the gap (as SUMO's drivers do).
  double change_min_m = 30.0;
  double change_time_s = 3.0;
  /// A route change starts once the lane leaves the route within
  /// changes × max(lookahead_min_m, speed × lookahead_time_s) (LC2013 looks 10 s ahead), when
  /// the target lane has a gap (gap_* below).
  double lookahead_min_m = 100.0;
  double lookahead_time_s = 10.0;
  /// Lanes whose route distance is within this of the longest one are equally good (lane
  /// lengths of one edge differ slightly on curves).
  double route_tolerance_m = 10.0;
  /// A change the route does not need (keep right, overtake) goes only to a lane that continues
  /// the route at least this many times farther than a route change would start (-): no lane
  /// change that must be undone soon.
  double discretionary_margin = 2.0;

  // --- Gaps on the target lane (every change but an urgent one waits for one).
  /// Free space to the target lane's leader at least gap_min_m + (ego − leader speed)⁺ ×
  /// gap_time_s, and to its follower gap_min_m + (follower − ego speed)⁺ × gap_time_s +
  /// follower speed × follower_headway_s.
  double gap_min_m = 3.0;
  double gap_time_s = 2.0;
  double follower_headway_s = 0.5;
  /// An urgent change needs less: free space to the leader at least urgent_leader_gap_m +
  /// (ego − leader speed)⁺ × gap_time_s, and to the follower urgent_follower_gap_m + (follower −
  /// ego speed)⁺ × gap_time_s. SUMO registers a collision as soon as the gap between a follower's
  /// front and its leader's rear on one lane (SUMO's 1-D view) is below minGap ×
  /// --collision.mingap-factor; SUMO maps the ego onto the target lane while its rear is still
  /// angled into the old one, a full length back from its front along the lane: length ×
  /// (1 − cos angle) farther back than the footprint's (0.4 m at 24°). 3 m to the follower covers
  /// that and SUMO's default minGap of 2.5 m (its follower needs no emergency braking); 1 m to
  /// the leader covers the front's share.
  double urgent_leader_gap_m = 1.0;
  double urgent_follower_gap_m = 3.0;
  /// No lane change but an urgent one starts while the ego's rear bumper is within this
  /// distance of its edge's start (m; 0: off): SUMO inserts departing vehicles at a lane's
  /// start checking only the vehicles it has on that lane (an ego crossing lanes there is not
  /// seen on the lane it enters), and vehicles turning into the edge from other approaches
  /// come out of the junction there.
  double entry_zone_m = 20.0;

  // --- Keep right and overtaking (LC2013's habits).
  /// Change right when the right lane serves the route, has a gap and is free ahead for this
  /// long: driving at the desired speed the ego would not close in on its leader there sooner.
  double keep_right_free_s = 8.0;
  /// Overtake (change left) a leader slower than the desired speed by more than this, that the
  /// ego would reach within overtake_lookahead_s, when the left lane serves the route, has a gap
  /// and is free ahead for keep_right_free_s. Never overtake on the right.
  double overtake_speed_gain_mps = 2.0;
  double overtake_lookahead_s = 6.0;
  /// A keep-right or overtaking choice is kept this long before another one (no ping-pong);
  /// the route overrides it at once.
  double hold_s = 3.0;

  /// "" if every field is in range, else the first offending field, its value and what is
  /// expected (e.g. "lane_choice.change_time_s = -1: expected >= 0").
  std::string validate() const;
};

constexpr double kNoVehicle = std::numeric_limits<double>::infinity();

/// One lane of the ego's current edge, as the lane choice sees it.
struct LaneOption {
  bool allowed = true;  ///< the ego's vClass may drive on it
  /// How far the ego can drive on from where it is along its route staying in this lane
  /// (SUMO's best-lanes length minus the ego's lane position) (m; <= 0: not at all).
  double route_m = kNoVehicle;
  /// Its nearest vehicle ahead: the gap from the ego's front bumper to that vehicle's rear (m;
  /// < 0: it is alongside the ego), and its speed (m/s). kNoVehicle: none.
  double leader_gap_m = kNoVehicle;
  double leader_speed_mps = kNoVehicle;
  /// Its nearest vehicle behind: the gap from its front to the ego's rear bumper (m) and its
  /// speed (m/s). kNoVehicle gap: none.
  double follower_gap_m = kNoVehicle;
  double follower_speed_mps = 0.0;
};

struct LaneChoiceInput {
  std::vector<LaneOption> lanes;  ///< the lanes of the ego's current edge, rightmost first
  int current = 0;                ///< the ego's lane (index into lanes)
  double speed_mps = 0.0;         ///< the ego's speed
  /// The ego's rear bumper's position on its lane from the edge's start (m; infinity: unknown,
  /// taken as far from the start).
  double rear_pos_m = std::numeric_limits<double>::infinity();
  double desired_speed_mps = 0.0;  ///< what it would drive on a free road
};

enum class LaneReason {
  kStay,       ///< nothing calls for a change
  kRoute,      ///< the current lane leaves the route (ends, turns off): change towards the route
  kKeepRight,  ///< the right lane serves the route and is free
  kOvertake,   ///< a slower leader ahead and a free left lane
};
/// "stay", "route", "keep_right", "overtake".
const char* lane_reason_name(LaneReason reason);

struct LaneDecision {
  int target = 0;  ///< the target lane (index; current, or one to its left or right)
  LaneReason reason = LaneReason::kStay;
};

/// The decision of one cycle (pure). The target is the current lane or one next to it; it is a
/// lane the ego may drive unless no such lane is reachable; when the current lane leaves the
/// route within the urgent distance the target is the neighbour towards the lanes that go on.
LaneDecision choose_lane(const LaneChoiceInput& in, const LaneChoiceOptions& options);

/// Distance (m) one lane change needs at `speed_mps`: max(change_min_m, speed × change_time_s).
double change_distance_m(const LaneChoiceOptions& options, double speed_mps);

/// A vehicle on one of the edge's lanes, in the lane's arc length (m) and speed (m/s).
struct LaneVehicle {
  int lane = 0;  ///< index of its lane on the ego's edge
  double front_s_m = 0.0;
  double length_m = 4.5;
  double speed_mps = 0.0;
};

/// Fills the leader and follower fields of `lanes` (sized to the edge) from the vehicles on the
/// edge, for an ego whose front bumper is at ego_front_s_m and whose length is ego_length_m.
void fill_traffic(std::vector<LaneOption>& lanes, double ego_front_s_m, double ego_length_m,
                  const std::vector<LaneVehicle>& vehicles);

/// choose_lane with memory: a keep-right or overtaking choice is held for hold_s (a route choice
/// overrides it), and no other such choice is made within hold_s of the last change of target.
/// A new edge forgets the held lane (lane indices differ between edges), not the time.
class LaneChooser {
 public:
  /// Throws std::invalid_argument with validate()'s message unless `options` are valid.
  explicit LaneChooser(const LaneChoiceOptions& options = {});

  /// The decision for the ego on `edge` at simulation time `time_s`.
  LaneDecision decide(const std::string& edge, const LaneChoiceInput& in, double time_s);
  const LaneChoiceOptions& options() const { return options_; }

 private:
  LaneChoiceOptions options_;
  std::string edge_;
  LaneDecision last_{};
  double last_change_s_ = -std::numeric_limits<double>::infinity();
};

}  // namespace swarmdrive::road
