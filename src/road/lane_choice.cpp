#include "swarmdrive/road/lane_choice.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace swarmdrive::road {
namespace {

/// The first violated range check as "lane_choice.<field> = <value>: expected >= <min>".
void require_at_least(std::string& error, const char* key, double value, double min) {
  if (!error.empty() || (std::isfinite(value) && value >= min)) return;
  std::ostringstream os;
  os << "lane_choice." << key << " = " << value << ": expected >= " << min;
  error = os.str();
}

/// What choose_lane needs to know about the edge, computed once per decision.
class EdgeView {
 public:
  EdgeView(const LaneChoiceInput& in, const LaneChoiceOptions& o)
      : in_(in), o_(o), n_(static_cast<int>(in.lanes.size())) {
    c_ = std::clamp(in.current, 0, n_ - 1);
    // The lanes the ego can reach without crossing a lane it may not drive.
    lo_ = c_;
    while (lo_ > 0 && lane(lo_ - 1).allowed) --lo_;
    hi_ = c_;
    while (hi_ + 1 < n_ && lane(hi_ + 1).allowed) ++hi_;
    for (int i = lo_; i <= hi_; ++i) {
      if (lane(i).allowed) best_m_ = std::max(best_m_, lane(i).route_m);
    }
    v_want_ = std::max(in.desired_speed_mps, in.speed_mps);
  }

  int current() const { return c_; }
  bool any_allowed() const { return best_m_ > -kNoVehicle; }
  bool reachable(int i) const { return i >= lo_ && i <= hi_ && lane(i).allowed; }
  const LaneOption& lane(int i) const { return in_.lanes[static_cast<std::size_t>(i)]; }

  /// A lane as good as the best one for the route.
  bool best(int i) const {
    return reachable(i) && lane(i).route_m >= best_m_ - o_.route_tolerance_m;
  }

  /// The best lane nearest to i (the right one of two as near).
  int nearest_best(int i) const {
    for (int d = 0; d < n_; ++d) {
      if (best(i - d)) return i - d;
      if (best(i + d)) return i + d;
    }
    return i;
  }
  int changes(int i) const { return std::abs(nearest_best(i) - i); }

  /// Lane i lets the ego go on along the route for now: it is a best lane, or the changes to one
  /// can wait longer than factor × the route look-ahead.
  bool serves(int i, double factor) const {
    if (!reachable(i)) return false;
    if (best(i)) return true;
    const double look = std::max(o_.lookahead_min_m, in_.speed_mps * o_.lookahead_time_s);
    return lane(i).route_m > factor * changes(i) * look;
  }

  /// The current lane leaves the route within the distance its lane changes need.
  bool urgent() const {
    return !lane(c_).allowed ||
           lane(c_).route_m <= changes(c_) * change_distance_m(o_, in_.speed_mps);
  }

  /// Time (s) until the ego, at the speed it wants, closes to gap_min_m behind lane i's leader.
  double time_to_leader(int i) const {
    const LaneOption& l = lane(i);
    if (l.leader_gap_m <= o_.gap_min_m) return 0.0;
    if (l.leader_speed_mps >= v_want_) return kNoVehicle;
    return (l.leader_gap_m - o_.gap_min_m) / (v_want_ - l.leader_speed_mps);
  }
  bool free_ahead(int i) const { return time_to_leader(i) >= o_.keep_right_free_s; }

  /// The ego fits between lane i's leader and follower.
  bool gap(int i) const {
    const LaneOption& l = lane(i);
    const double v = in_.speed_mps;
    const double lead_need = o_.gap_min_m + std::max(0.0, v - l.leader_speed_mps) * o_.gap_time_s;
    const double follow_need = o_.gap_min_m +
                               std::max(0.0, l.follower_speed_mps - v) * o_.gap_time_s +
                               std::max(0.0, l.follower_speed_mps) * o_.follower_headway_s;
    return l.leader_gap_m >= lead_need && l.follower_gap_m >= follow_need;
  }

  /// Room on lane i for an urgent change: SUMO's follower keeps its minGap, the ego its own.
  bool urgent_gap(int i) const {
    const LaneOption& l = lane(i);
    const double v = in_.speed_mps;
    const double lead_need =
        o_.urgent_leader_gap_m + std::max(0.0, v - l.leader_speed_mps) * o_.gap_time_s;
    const double follow_need =
        o_.urgent_follower_gap_m + std::max(0.0, l.follower_speed_mps - v) * o_.gap_time_s;
    return l.leader_gap_m >= lead_need && l.follower_gap_m >= follow_need;
  }

  /// The ego's rear is still in the edge's first metres (see entry_zone_m).
  bool in_entry_zone() const { return in_.rear_pos_m < o_.entry_zone_m; }

  /// The current lane's leader is slower than wanted and soon reached.
  bool slow_leader() const {
    const LaneOption& l = lane(c_);
    return l.leader_speed_mps < in_.desired_speed_mps - o_.overtake_speed_gain_mps &&
           time_to_leader(c_) <= o_.overtake_lookahead_s;
  }

 private:
  const LaneChoiceInput& in_;
  const LaneChoiceOptions& o_;
  int n_ = 0;
  int c_ = 0;
  int lo_ = 0;
  int hi_ = 0;
  double best_m_ = -kNoVehicle;
  double v_want_ = 0.0;
};

bool discretionary(LaneReason r) {
  return r == LaneReason::kKeepRight || r == LaneReason::kOvertake;
}

}  // namespace

std::string LaneChoiceOptions::validate() const {
  std::string e;
  require_at_least(e, "change_min_m", change_min_m, 0.0);
  require_at_least(e, "change_time_s", change_time_s, 0.0);
  require_at_least(e, "lookahead_min_m", lookahead_min_m, 1e-3);
  require_at_least(e, "lookahead_time_s", lookahead_time_s, 0.0);
  require_at_least(e, "route_tolerance_m", route_tolerance_m, 0.0);
  require_at_least(e, "discretionary_margin", discretionary_margin, 1.0);
  require_at_least(e, "gap_min_m", gap_min_m, 0.0);
  require_at_least(e, "gap_time_s", gap_time_s, 0.0);
  require_at_least(e, "follower_headway_s", follower_headway_s, 0.0);
  require_at_least(e, "urgent_leader_gap_m", urgent_leader_gap_m, 0.0);
  require_at_least(e, "urgent_follower_gap_m", urgent_follower_gap_m, 0.0);
  require_at_least(e, "entry_zone_m", entry_zone_m, 0.0);
  require_at_least(e, "keep_right_free_s", keep_right_free_s, 0.0);
  require_at_least(e, "overtake_speed_gain_mps", overtake_speed_gain_mps, 0.0);
  require_at_least(e, "overtake_lookahead_s", overtake_lookahead_s, 0.0);
  require_at_least(e, "hold_s", hold_s, 0.0);
  return e;
}

const char* lane_reason_name(LaneReason reason) {
  switch (reason) {
    case LaneReason::kRoute:
      return "route";
    case LaneReason::kKeepRight:
      return "keep_right";
    case LaneReason::kOvertake:
      return "overtake";
    case LaneReason::kStay:
      break;
  }
  return "stay";
}

double change_distance_m(const LaneChoiceOptions& options, double speed_mps) {
  return std::max(options.change_min_m, std::max(0.0, speed_mps) * options.change_time_s);
}

LaneDecision choose_lane(const LaneChoiceInput& in, const LaneChoiceOptions& options) {
  if (in.lanes.empty()) return {in.current, LaneReason::kStay};
  const EdgeView e(in, options);
  const int c = e.current();
  if (!options.enabled || !e.any_allowed()) return {c, LaneReason::kStay};

  // The route first: towards the nearest lane that goes on, when a gap allows or it is urgent.
  if (!e.serves(c, 1.0)) {
    const int b = e.nearest_best(c);
    const int t = c + (b > c ? 1 : -1);
    // A lane the ego may not drive is left at once; an urgent change waits (at the lane's end
    // if need be) for a gap that SUMO's 1-D lane view accepts too.
    if (!e.lane(c).allowed) return {t, LaneReason::kRoute};
    if (e.urgent() ? e.urgent_gap(t) : (e.gap(t) && !e.in_entry_zone())) {
      return {t, LaneReason::kRoute};
    }
    return {c, LaneReason::kStay};  // waiting for a gap
  }
  if (e.in_entry_zone()) return {c, LaneReason::kStay};
  // Keep right unless that would pass a slower leader on the right.
  const bool slow = e.slow_leader();
  const double margin = options.discretionary_margin;
  const int r = c - 1;
  if (!slow && e.serves(r, margin) && e.free_ahead(r) && e.gap(r)) {
    return {r, LaneReason::kKeepRight};
  }
  const int l = c + 1;
  if (slow && e.serves(l, margin) && e.free_ahead(l) && e.gap(l)) {
    return {l, LaneReason::kOvertake};
  }
  return {c, LaneReason::kStay};
}

void fill_traffic(std::vector<LaneOption>& lanes, double ego_front_s_m, double ego_length_m,
                  const std::vector<LaneVehicle>& vehicles) {
  for (LaneOption& l : lanes) {
    l.leader_gap_m = kNoVehicle;
    l.leader_speed_mps = kNoVehicle;
    l.follower_gap_m = kNoVehicle;
    l.follower_speed_mps = 0.0;
  }
  const double ego_rear = ego_front_s_m - ego_length_m;
  for (const LaneVehicle& v : vehicles) {
    if (v.lane < 0 || v.lane >= static_cast<int>(lanes.size())) continue;
    LaneOption& l = lanes[static_cast<std::size_t>(v.lane)];
    const double ahead = (v.front_s_m - v.length_m) - ego_front_s_m;
    const double behind = ego_rear - v.front_s_m;
    if (ahead < 0.0 && behind >= 0.0) {
      if (behind < l.follower_gap_m) {
        l.follower_gap_m = behind;
        l.follower_speed_mps = v.speed_mps;
      }
    } else if (ahead < l.leader_gap_m) {  // ahead, or alongside (ahead < 0)
      l.leader_gap_m = ahead;
      l.leader_speed_mps = v.speed_mps;
    }
  }
}

LaneChooser::LaneChooser(const LaneChoiceOptions& options) : options_(options) {
  const std::string e = options_.validate();
  if (!e.empty()) throw std::invalid_argument("road::LaneChoiceOptions: " + e);
}

LaneDecision LaneChooser::decide(const std::string& edge, const LaneChoiceInput& in,
                                 double time_s) {
  if (edge != edge_) {
    edge_ = edge;
    last_ = {in.current, LaneReason::kStay};
  }
  LaneDecision d = choose_lane(in, options_);
  const int n = static_cast<int>(in.lanes.size());
  const int c = std::clamp(in.current, 0, std::max(0, n - 1));
  if (d.reason != LaneReason::kRoute && time_s - last_change_s_ < options_.hold_s) {
    // Hold the last keep-right / overtaking choice while it is still next to the ego.
    const int t = last_.target;
    const bool holdable = discretionary(last_.reason) && t >= 0 && t < n && std::abs(t - c) <= 1 &&
                          in.lanes[static_cast<std::size_t>(t)].allowed;
    if (holdable) {
      d = last_;
    } else if (discretionary(d.reason)) {
      d = {c, LaneReason::kStay};
    }
  }
  if (d.target != last_.target) last_change_s_ = time_s;
  last_ = d;
  return d;
}

}  // namespace swarmdrive::road
