#include "swarmdrive/road/maneuver.hpp"

#include <algorithm>
#include <cmath>

#include "swarmdrive/road/stop_profile.hpp"

namespace swarmdrive::road {
namespace {

bool is_red(char s) {
  return s == 'r' || s == 'u';
}
bool is_stop_sign(char s) {
  return s == 's' || s == 'w';
}
/// Minor links: yield to foes (permissive green, minor, traffic light off/blinking, zipper).
bool is_yield(char s) {
  return s == 'g' || s == 'm' || s == 'o' || s == '=';
}

}  // namespace

std::optional<world::StopLine> ManeuverLayer::stop_line(const std::vector<LinkAhead>& links,
                                                        const ManeuverEgo& ego,
                                                        const FoeCheck& foe_approaching) {
  std::vector<const LinkAhead*> order;
  order.reserve(links.size());
  for (const LinkAhead& l : links) order.push_back(&l);
  std::stable_sort(order.begin(), order.end(), [](const LinkAhead* a, const LinkAhead* b) {
    return a->stop_s_m < b->stop_s_m;
  });

  // Braking distance at the ego's limit (m): a yield link this close that the ego goes through
  // is committed to (no stopping in the junction mouth when a foe appears late).
  const double v = std::max(ego.speed_mps, 0.0);
  const double braking_m = v * v / (2.0 * std::max(ego.max_decel_mps2, 1e-3)) + 1.0;

  std::optional<world::StopLine> result;
  for (const LinkAhead* link : order) {
    const double gap_m = link->stop_s_m - ego.front_s_m;  // front bumper to the line
    if (gap_m < -options_.passed_tolerance_m) continue;   // already across
    if (!link->junction.empty()) stop_signs_[link->junction].last_seen_s = ego.time_s;
    auto commit = committed_.find(link->key);
    if (commit != committed_.end()) commit->second.last_seen_s = ego.time_s;
    if (result) continue;  // only refresh the memory of the links beyond the active stop

    const char s = link->state;
    if (is_red(s) || s == 'y') {
      // The dilemma zone: a yellow too close to stop for is driven through (and stays so at red
      // while the ego still cannot stop); a stop line the ego cannot keep would only leave it
      // braking into the junction.
      const bool can_stop = gap_m >= stop_distance(v, ego.accel_mps2, ego.max_decel_mps2,
                                                   ego.max_jerk_mps3, options_.reaction_s);
      const bool committed = commit != committed_.end();
      if (!can_stop && (committed || s == 'y')) {
        committed_[link->key].last_seen_s = ego.time_s;
        continue;
      }
      result = world::StopLine{link->stop_s_m, s == 'y' ? "yellow" : "red"};
    } else if (is_stop_sign(s) && !stop_sign_completed(link->junction)) {
      StopSign& sign = stop_signs_[link->junction];
      const bool at_rest = v < options_.rest_speed_mps && gap_m <= options_.near_line_m;
      if (!at_rest) {
        sign.rest_since_s = -1.0;
      } else if (sign.rest_since_s < 0.0) {
        sign.rest_since_s = ego.time_s;
      }
      const bool rested = at_rest && ego.time_s - sign.rest_since_s >= options_.stop_rest_s - 1e-9;
      if (rested && !foe_approaching(*link)) {
        sign.completed = true;  // go; from now on the link is a yield link
        committed_[link->key].last_seen_s = ego.time_s;
      } else {
        result = world::StopLine{link->stop_s_m, "stop_sign"};
      }
    } else if (is_yield(s) || is_stop_sign(s)) {
      if (committed_.count(link->key) != 0) continue;
      if (foe_approaching(*link)) {
        result = world::StopLine{link->stop_s_m, "yield"};
      } else if (gap_m <= braking_m) {
        committed_[link->key].last_seen_s = ego.time_s;
      }
    }
  }
  forget_old(ego.time_s);
  return result;
}

bool ManeuverLayer::stop_sign_completed(const std::string& junction) const {
  const auto it = stop_signs_.find(junction);
  return it != stop_signs_.end() && it->second.completed;
}

void ManeuverLayer::forget_old(double time_s) {
  std::erase_if(stop_signs_,
                [&](const auto& kv) { return time_s - kv.second.last_seen_s > options_.memory_s; });
  std::erase_if(committed_,
                [&](const auto& kv) { return time_s - kv.second.last_seen_s > options_.memory_s; });
}

double speed_limit_ahead(double current_limit_mps, const std::vector<LimitAhead>& ahead,
                         double decel_mps2) {
  double limit = current_limit_mps;
  for (const LimitAhead& a : ahead) {
    if (!(a.limit_mps < limit)) continue;
    const double d = std::max(a.distance_m, 0.0);
    limit = std::min(limit, std::sqrt(a.limit_mps * a.limit_mps + 2.0 * decel_mps2 * d));
  }
  return limit;
}

}  // namespace swarmdrive::road
