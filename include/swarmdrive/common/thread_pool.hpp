#pragma once
/// A small persistent thread pool with a blocking parallel_for (Ceres' ParallelFor habit: with one
/// thread everything runs inline on the caller). Threads are created once, never per call.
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

  /// Calls fn(i, worker) for every i in [0, n), worker in [0, size()). Static contiguous chunks of
  /// ceil(n / size()) indices, worker w taking the w-th chunk (the caller is worker 0), so which
  /// worker runs which index depends only on n and size(). Blocks until all are done; never
  /// allocates. Calls from different threads are serialised (worker ids stay distinct within a
  /// call); calling parallel_for from inside fn deadlocks. If fn throws, the first exception is
  /// rethrown on the caller once every chunk has finished.
  void parallel_for(std::size_t n, const std::function<void(std::size_t, int)>& fn);

 private:
  void worker_loop(int worker);
  void run_chunk(int worker) noexcept;
  void shutdown() noexcept;

  std::vector<std::thread> workers_;
  std::mutex call_mutex_;  ///< serialises parallel_for calls
  std::mutex mutex_;       ///< guards the job fields below
  std::condition_variable start_cv_;
  std::condition_variable done_cv_;
  const std::function<void(std::size_t, int)>* job_ = nullptr;
  std::size_t job_n_ = 0;
  std::size_t generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace swarmdrive
