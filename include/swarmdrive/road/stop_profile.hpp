#pragma once
/// How a vehicle that has to stop comes to rest (SUMO-free): it brakes uniformly so as to stand
/// at its stop point, or harder when it already brakes harder (SUMO's car following often does,
/// behind a queue). Used by sumo::ObstaclePredictor for vehicles before a red light or behind a
/// standing queue. Units: m, s, m/s, m/s².

namespace swarmdrive::road {

/// Deceleration (m/s², > 0) of a vehicle at speed_mps (≥ 0) that must stand within room_m (m)
/// and now accelerates at accel_mps2: max(v² / (2 room), −accel); +inf if room_m ≤ 0 and it
/// moves, 0 if it stands.
double stop_decel(double speed_mps, double room_m, double accel_mps2);

/// Arc length after t_s (≥ 0) of a vehicle at s0_m, speed_mps (≥ 0), braking at decel_mps2
/// (> 0; +inf: it stands at once) until it stands: s0 + v t − decel t² / 2, then s0 + v² / 2a.
double braking_s(double s0_m, double speed_mps, double decel_mps2, double t_s);

/// Distance (m) a vehicle at speed_mps (≥ 0) that accelerates now at accel_mps2 needs to stand
/// when it keeps that acceleration for reaction_s (≥ 0: the plan already committed to), then
/// lowers it at jerk_mps3 (> 0; +inf: at once) to −decel_mps2 (> 0) and brakes at that until it
/// stands. Braking already harder than decel_mps2 goes on at its own rate.
double stop_distance(double speed_mps, double accel_mps2, double decel_mps2, double jerk_mps3,
                     double reaction_s);

}  // namespace swarmdrive::road
