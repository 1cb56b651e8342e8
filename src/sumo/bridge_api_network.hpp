#pragma once
/// The longer members of detail::ApiBridge<Api> (bridge_api.hpp, which includes this file at its
/// end): foes_approaching (junction foes from the lanes' links) and draw_shape.
#include <algorithm>
#include <array>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "bridge_api.hpp"

namespace swarmdrive::sumo::detail {

template <class Api>
typename ApiBridge<Api>::FoeLink ApiBridge<Api>::foe_link(const std::string& incoming,
                                                          const std::string& via) const {
  for (const auto& c : Lane::getLinks(incoming)) {
    if (c.approachedInternal == via) {
      return {Lane::getEdgeID(c.approachedLane), c.state.empty() ? '?' : c.state.front()};
    }
  }
  return {};  // not found: every vehicle on the lane stays a foe
}

template <class Api>
bool ApiBridge<Api>::takes_foe_link(const std::string& vehicle, const FoeLink& link,
                                    double distance_m) const {
  if (link.to_edge.empty()) {
    return true;
  }
  const auto& route = route_of(vehicle, Vehicle::getRouteID(vehicle));
  const auto next = static_cast<std::size_t>(Vehicle::getRouteIndex(vehicle)) + 1;
  if (next >= route.size() || route[next] != link.to_edge) {
    return false;  // it leaves its lane by another link (or its route ends here)
  }
  if (link.state != 'r') {
    return true;
  }
  // Red for the foe: it stops at the line unless it is too close to stop at its comfortable decel.
  const double v = Vehicle::getSpeed(vehicle);
  const double decel = std::max(Vehicle::getDecel(vehicle), 0.1);
  return v * v / (2.0 * decel) > distance_m;
}

template <class Api>
std::vector<std::pair<std::string, double>> ApiBridge<Api>::foes_approaching(
    const std::string& internal_lane, double range_m) const {
  if (internal_lane.empty() || internal_lane.front() != ':') {
    throw InputError("sumo: foes_approaching: '" + internal_lane +
                     "' is not a junction-internal lane (ids start with ':')");
  }
  auto& pred = internal_predecessor_;
  if (pred.empty()) {
    // Static: every lane's links name the internal lane they pass through ("via"); for internal
    // lanes split at an internal junction, the first part's link names the second part.
    guarded("Lane::getIDList/getLinks", "", [&] {
      for (const auto& id : Lane::getIDList()) {
        for (const auto& c : Lane::getLinks(id)) {
          if (!c.approachedInternal.empty()) {
            pred.emplace(c.approachedInternal, id);
          }
        }
      }
    });
  }
  if (!requests_) requests_ = read_junction_requests(net_file_);
  const std::string own_incoming = incoming_of(internal_lane);
  const LinkRequest* own = request_of(internal_lane);
  const auto foes = guarded("Lane::getInternalFoes", internal_lane,
                            [&] { return Lane::getInternalFoes(internal_lane); });
  std::unordered_map<std::string, double> best;
  const auto add = [&](const std::string& id, double d) {
    auto [it, inserted] = best.emplace(id, d);
    if (!inserted) {
      it->second = std::min(it->second, d);
    }
  };
  guarded("Lane::getLastStepVehicleIDs", internal_lane, [&] {
    for (const auto& foe : foes) {
      // Links from the same incoming lane diverge (SUMO still lists them as internal foes): the
      // ego's own lane and the vehicles queued on it are not foes.
      if (incoming_of(foe) == own_incoming) {
        continue;
      }
      // The junction's request decides where the net has a row for both links: a link whose
      // `foes` bit is 0 does not conflict with the ego's, although getInternalFoes lists it when
      // the ego's link is split at an internal junction (that lists every lane near the waiting
      // point, e.g. the oncoming right turn into the next lane of the same edge).
      const LinkRequest* theirs = request_of(foe);
      if (own != nullptr && theirs != nullptr && theirs->junction == own->junction &&
          !request_bit(own->foes, theirs->index)) {
        continue;
      }
      // Walk back from the foe internal lane to its incoming (normal) lane: vehicles on the
      // internal parts are in the junction (distance 0), those on the incoming lane are at
      // lane length - lane position (front bumper to the stop line).
      std::string l = foe;
      std::string via = foe;  // the internal lane the incoming lane's foe link enters
      for (int hops = 0; hops < 8 && !l.empty(); ++hops) {
        if (l.front() == ':') {
          for (const auto& v : Lane::getLastStepVehicleIDs(l)) {
            add(v, 0.0);
          }
          via = l;
          const auto it = pred.find(l);
          l = it == pred.end() ? std::string() : it->second;
          continue;
        }
        const FoeLink link = foe_link(l, via);
        const double len = Lane::getLength(l);
        for (const auto& v : Lane::getLastStepVehicleIDs(l)) {
          const double d = std::max(len - Vehicle::getLanePosition(v), 0.0);
          if (d <= range_m && takes_foe_link(v, link, d)) {
            add(v, d);
          }
        }
        break;
      }
    }
  });
  std::vector<std::pair<std::string, double>> out(best.begin(), best.end());
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a.second != b.second ? a.second < b.second : a.first < b.first;
  });
  return out;
}

template <class Api>
void ApiBridge<Api>::draw_shape(const std::string& id, const std::vector<Vec2>& points,
                                const Rgba& color, bool fill, double line_width_m, int layer) {
  if (points.size() < 2) {
    throw InputError("sumo: draw_shape(" + id + "): needs at least 2 points, got " +
                     std::to_string(points.size()));
  }
  tc::TraCIPositionVector shape;
  shape.value.reserve(points.size());
  for (const auto& p : points) {
    tc::TraCIPosition q;
    q.x = p.x();
    q.y = p.y();
    shape.value.push_back(q);
  }
  const tc::TraCIColor c(color.r, color.g, color.b, color.a);
  const std::array<int, 4> rgba{color.r, color.g, color.b, color.a};
  auto [it, added] = drawn_shapes_.try_emplace(id, rgba);
  guarded("Polygon::add/setShape", id, [&] {
    if (added) {
      Polygon::add(id, shape, c, fill, "swarmdrive", layer, line_width_m);
      return;
    }
    Polygon::setShape(id, shape);
    if (it->second != rgba) {
      Polygon::setColor(id, c);
      it->second = rgba;
    }
  });
}

template <class Api>
void ApiBridge<Api>::protect_from_teleports(const std::string& ego) {
  // SUMO teleports only with time-to-teleport > 0 (its jam rule; the vType opts out of it).
  const double ttt = std::atof(option("time-to-teleport").c_str());
  if (!(ttt > 0.0)) return;
  const auto types = guarded("VehicleType::getIDList", "", [] { return VehicleType::getIDList(); });
  if (std::find(types.begin(), types.end(), kNoTeleportType) == types.end()) return;
  const std::string copy = std::string(kNoTeleportType) + "." + ego;
  guarded("VehicleType::copy/set*, Vehicle::setType", ego, [&] {
    // The ego's own vType, attribute by attribute onto the copy (what TraCI can set: car-following
    // parameters, size, class, emissions, looks); the copy keeps timeToTeleport="-1".
    const std::string own = Vehicle::getTypeID(ego);
    using T = VehicleType;
    T::copy(kNoTeleportType, copy);
    T::setVehicleClass(copy, T::getVehicleClass(own));
    T::setLength(copy, T::getLength(own));
    T::setWidth(copy, T::getWidth(own));
    T::setHeight(copy, T::getHeight(own));
    T::setMinGap(copy, T::getMinGap(own));
    T::setMinGapLat(copy, T::getMinGapLat(own));
    T::setMaxSpeed(copy, T::getMaxSpeed(own));
    T::setMaxSpeedLat(copy, T::getMaxSpeedLat(own));
    T::setLateralAlignment(copy, T::getLateralAlignment(own));
    T::setSpeedFactor(copy, T::getSpeedFactor(own));
    T::setSpeedDeviation(copy, T::getSpeedDeviation(own));
    T::setAccel(copy, T::getAccel(own));
    T::setEmergencyDecel(copy, T::getEmergencyDecel(own));
    T::setDecel(copy, T::getDecel(own));
    T::setApparentDecel(copy, T::getApparentDecel(own));
    T::setTau(copy, T::getTau(own));
    T::setImperfection(copy, T::getImperfection(own));
    T::setActionStepLength(copy, T::getActionStepLength(own));
    T::setEmissionClass(copy, T::getEmissionClass(own));
    T::setShapeClass(copy, T::getShapeClass(own));
    T::setColor(copy, T::getColor(own));
    Vehicle::setType(ego, copy);
    teleport_protected_.emplace(ego, own);
  });
}

}  // namespace swarmdrive::sumo::detail
