#pragma once
/// A small persistent thread pool with a blocking parallel_for (Ceres' ParallelFor habit: with one
/// thread everything runs inline on the caller). Threads are created once, never per call.
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace swarmdrive {

class ThreadPool {
 public:
  /// `threads` >= 1 workers in total, the calling thread included (threads - 1 are spawned).
  /// Throws std::invalid_argument for threads < 1.
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }

  /// Calls fn(i, worker) exactly once for every i in [0, n), worker in [0, size()) (the caller is
  /// worker 0). Indices are handed out dynamically (a shared counter), so workers stay busy when
  /// some indices cost more than others (e.g. invalid particles exit early); which worker runs
  /// which index is therefore not fixed — results must not depend on it (per-index random
  /// streams, per-worker scratch only). Blocks until all are done; never allocates. Workers spin
  /// briefly before sleeping, so back-to-back calls (one per PSO iteration) do not pay a wake-up
  /// each. Calls from different threads are serialised; calling parallel_for from inside fn
  /// deadlocks. If fn throws, no further indices are started and the first exception is rethrown
  /// on the caller once every worker has stopped.
  void parallel_for(std::size_t n, const std::function<void(std::size_t, int)>& fn);

 private:
  void worker_loop(int worker);
  void run_indices(int worker) noexcept;
  void shutdown() noexcept;

  std::vector<std::thread> workers_;
  std::mutex call_mutex_;  ///< serialises parallel_for calls
  std::mutex mutex_;       ///< guards the job fields below
  std::condition_variable start_cv_;
  std::condition_variable done_cv_;
  const std::function<void(std::size_t, int)>* job_ = nullptr;
  std::size_t job_n_ = 0;
  std::atomic<std::size_t> next_{0};        ///< next index to hand out
  std::atomic<bool> abort_{false};          ///< an index threw: start no more
  std::atomic<std::size_t> generation_{0};  ///< bumped (under mutex_) for every call
  std::atomic<int> pending_{0};             ///< workers still running the current call
  std::atomic<bool> stop_{false};
  std::exception_ptr error_;
};

}  // namespace swarmdrive
