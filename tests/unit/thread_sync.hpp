#pragma once
/// Synchronisation for tests of concurrent code: threads wait for a state, not for a time. The
/// deadline only turns a broken contract (a wait that would never end) into a failure instead of
/// a hung test; a correct implementation never comes near it, however loaded the machine.
#include <chrono>
#include <condition_variable>
#include <mutex>

namespace swarmdrive::test {

/// A state guarded by a mutex, changed by update() and waited for by wait().
class Monitor {
 public:
  /// Longest wait (s) before wait() gives up.
  static constexpr std::chrono::seconds kDeadline{30};

  /// Runs change() under the lock, then wakes every waiter.
  template <class F>
  void update(F&& change) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      change();
    }
    cv_.notify_all();
  }

  /// Blocks until holds() (checked under the lock) is true; false if kDeadline passed first.
  template <class P>
  bool wait(P&& holds) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, kDeadline, holds);
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
};

}  // namespace swarmdrive::test
