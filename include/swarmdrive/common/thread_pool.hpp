#pragma once
/// A small persistent thread pool with a blocking parallel_for (Ceres' ParallelFor habit: with one
/// thread everything runs inline on the caller). Threads are created once, never per call.
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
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
  /// worker 0; a worker that wakes only after every index was handed out skips the call). Indices
  /// are handed out dynamically (a shared counter, in guided chunks of 1/(2· size()) of what is
  /// left, at least 1), so workers stay busy when some indices cost more than others (e.g. invalid
  /// particles exit early), with few claims per call; which worker runs which index is therefore
  /// not fixed — results must not depend on it (per-index random streams, per-worker scratch only).
  /// Blocks until all are done; never allocates. Workers spin briefly (~0.1–0.3 ms) before
  /// sleeping, and neither side takes a lock while the other spins, so back-to-back calls (one per
  /// PSO iteration) cost a few cache-line transfers, not a wake-up (a futex round trip cost about
  /// as much as one PSO iteration's work). Calls from different threads are serialised; calling
  /// parallel_for from inside fn deadlocks. If fn throws, no further chunks are started and the
  /// first exception is rethrown on the caller once every worker has stopped.
  void parallel_for(std::size_t n, const std::function<void(std::size_t, int)>& fn);

 private:
  void worker_loop(int worker);
  void run_indices(int worker) noexcept;
  /// Spins, then sleeps until the generation differs from `seen` or stop_; returns the new one.
  std::size_t wait_for_job(std::size_t seen);
  /// Joins the call of generation `generation` if it is still open (the caller has not yet
  /// handed out every index); false if it is closed or already over.
  bool join(std::size_t generation);
  /// Closes the current call (no worker joins any more), then spins, then sleeps until every
  /// worker that joined has finished.
  void close_and_wait();
  void shutdown() noexcept;

  /// Size of a cache line (bytes): the contended atomics get one each, so handing out an index
  /// does not invalidate the job description the workers read.
  static constexpr std::size_t kCacheLine = 64;
  /// join_ layout: generation tag (low 32 bits of the call's generation) << 32 | closed bit |
  /// number of workers in the call.
  static constexpr std::uint64_t kClosed = std::uint64_t{1} << 31;
  static constexpr std::uint64_t kActiveMask = kClosed - 1;

  std::vector<std::thread> workers_;
  std::mutex call_mutex_;  ///< serialises parallel_for calls
  std::mutex mutex_;       ///< guards sleeping and waking (the fast paths never lock it)
  std::condition_variable start_cv_;
  std::condition_variable done_cv_;
  // The job, written by the caller before it opens join_ and bumps generation_ (release), read by
  // the workers that joined (acquire).
  const std::function<void(std::size_t, int)>* job_ = nullptr;
  std::size_t job_n_ = 0;
  std::exception_ptr error_;  ///< first exception of the call (under mutex_)
  alignas(kCacheLine) std::atomic<std::size_t> next_{0};        ///< next index to hand out
  alignas(kCacheLine) std::atomic<std::size_t> generation_{0};  ///< bumped for every call
  std::atomic<bool> stop_{false};
  std::atomic<int> sleepers_{0};  ///< workers blocked (or about to block) on start_cv_
  /// Who takes part in the current call (layout above). A worker that wakes late finds the call
  /// closed and skips it, so the caller never waits for a worker that has not started.
  alignas(kCacheLine) std::atomic<std::uint64_t> join_{kClosed};
  std::atomic<bool> abort_{false};           ///< an index threw: start no more
  std::atomic<bool> caller_waiting_{false};  ///< the caller blocks on done_cv_
};

}  // namespace swarmdrive
