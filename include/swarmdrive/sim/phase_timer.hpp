#pragma once
/// sim::PhaseTimer: splits the wall time of a run into the phases of the co-simulation loop
/// (summary.json "timing_s"). The loop says which phase it enters; the time since the previous
/// switch is charged to the phase it leaves, so the phases always add up to the total.
#include <array>
#include <chrono>
#include <cstddef>

namespace swarmdrive::sim {

enum class Phase : std::size_t {
  kStartup,  ///< before the first cycle: run folder, SUMO start-up, waiting for the ego to depart
  kSumo,     ///< SUMO steps, ego moves, vehicle and subscription reads of the loop
  kWorld,    ///< WorldBuilder::build (with the SUMO queries it makes)
  kPlan,     ///< Planner::plan and following the plan (EgoMotion::advance)
  kSafety,   ///< neighbour footprints and SafetyMonitor::check
  kRecord,   ///< cycles.csv rows, snapshot dumps, summary.json
  kOther,    ///< everything else (goal check, bookkeeping)
};
inline constexpr std::size_t kNumPhases = 7;

/// The phase's key in summary.json "timing_s": "startup", "sumo", "world", "plan", "safety",
/// "record", "other".
inline const char* phase_name(Phase p) {
  constexpr std::array<const char*, kNumPhases> kNames = {"startup", "sumo",   "world", "plan",
                                                          "safety",  "record", "other"};
  return kNames[static_cast<std::size_t>(p)];
}

class PhaseTimer {
 public:
  using Clock = std::chrono::steady_clock;
  /// Starts timing in `first` at `start`.
  explicit PhaseTimer(Phase first = Phase::kStartup, Clock::time_point start = Clock::now())
      : start_(start), last_(start), current_(first) {}

  /// Charges the time since the last switch to the current phase and makes `next` current.
  void enter(Phase next) {
    const Clock::time_point now = Clock::now();
    charge(now);
    current_ = next;
  }
  /// Charges the time up to now to the current phase (which stays current) and returns the
  /// total since the start (s) = the sum of seconds().
  double lap() {
    const Clock::time_point now = Clock::now();
    charge(now);
    return std::chrono::duration<double>(now - start_).count();
  }
  /// Seconds charged to each phase so far, indexed by Phase.
  const std::array<double, kNumPhases>& seconds() const { return seconds_; }
  Phase current() const { return current_; }

 private:
  void charge(Clock::time_point now) {
    seconds_[static_cast<std::size_t>(current_)] +=
        std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }
  Clock::time_point start_;
  Clock::time_point last_;
  Phase current_;
  std::array<double, kNumPhases> seconds_{};
};

}  // namespace swarmdrive::sim
