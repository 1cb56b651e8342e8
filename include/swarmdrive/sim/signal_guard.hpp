#pragma once
/// sim::SignalGuard: SIGINT/SIGTERM end a run at its next cycle (outcome "interrupted") instead
/// of killing it, so its outputs are flushed and closed.

namespace swarmdrive::sim {

/// Installs SIGINT/SIGTERM handlers for its lifetime and restores the old ones afterwards.
class SignalGuard {
 public:
  SignalGuard();  ///< also clears a signal received before
  ~SignalGuard();
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;
  /// The signal received since the construction (0: none).
  static int received();

 private:
  void (*old_int_)(int) = nullptr;
  void (*old_term_)(int) = nullptr;
};

}  // namespace swarmdrive::sim
