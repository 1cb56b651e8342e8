#include "swarmdrive/common/thread_pool.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <thread>

namespace swarmdrive {

ThreadPool::ThreadPool(int threads) {
  if (threads < 1) {
    throw std::invalid_argument("ThreadPool: threads must be >= 1, got " + std::to_string(threads));
  }
  workers_.reserve(static_cast<std::size_t>(threads - 1));
  try {
    for (int w = 1; w < threads; ++w) {
      workers_.emplace_back([this, w] { worker_loop(w); });
    }
  } catch (...) {
    shutdown();  // join the threads already started, else ~thread would terminate
    throw;
  }
}

ThreadPool::~ThreadPool() {
  shutdown();
}

void ThreadPool::shutdown() noexcept {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_.store(true);
  }
  start_cv_.notify_all();
  for (auto& t : workers_) {
    t.join();
  }
  workers_.clear();
}

namespace {

/// Busy-wait rounds before a thread blocks on its condition variable (~0.1–0.3 ms).
constexpr int kSpinRounds = 4000;

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#else
  std::this_thread::yield();
#endif
}

}  // namespace

void ThreadPool::run_indices(int worker) noexcept {
  // Local copies: the job fields share no cache line with next_, which every claim writes.
  const std::function<void(std::size_t, int)>& job = *job_;
  const std::size_t n = job_n_;
  const std::size_t split = 2 * static_cast<std::size_t>(size());
  try {
    std::size_t begin = next_.load(std::memory_order_relaxed);
    while (begin < n && !abort_.load(std::memory_order_relaxed)) {
      // Guided chunks: a 1/(2·threads) share of what is left (at least 1), so there are few
      // claims per call, workers rarely write neighbouring per-index data at the same time (no
      // false sharing but at chunk ends), and the last chunks are small enough to even out
      // indices of unequal cost.
      const std::size_t chunk = std::max<std::size_t>(1, (n - begin) / split);
      if (!next_.compare_exchange_weak(begin, begin + chunk, std::memory_order_relaxed)) {
        continue;  // begin now holds the current value
      }
      for (std::size_t i = begin; i < begin + chunk; ++i) {
        job(i, worker);
      }
      begin = next_.load(std::memory_order_relaxed);
    }
  } catch (...) {
    abort_.store(true);
    std::lock_guard<std::mutex> lock(mutex_);
    if (!error_) {
      error_ = std::current_exception();
    }
  }
}

std::size_t ThreadPool::wait_for_job(std::size_t seen) {
  for (int k = 0; k < kSpinRounds; ++k) {
    const std::size_t g = generation_.load(std::memory_order_acquire);
    if (g != seen || stop_.load(std::memory_order_relaxed)) {
      return g;
    }
    cpu_relax();
  }
  // Sleep. sleepers_ is raised before the predicate is checked (both seq_cst) and the caller
  // bumps generation_ before it reads sleepers_ (seq_cst): either it sees the sleeper and
  // notifies under the mutex, or the sleeper sees the new generation and does not wait.
  std::unique_lock<std::mutex> lock(mutex_);
  sleepers_.fetch_add(1);
  start_cv_.wait(lock, [&] { return stop_.load() || generation_.load() != seen; });
  sleepers_.fetch_sub(1);
  return generation_.load();
}

bool ThreadPool::join(std::size_t generation) {
  const std::uint64_t tag = static_cast<std::uint32_t>(generation);
  std::uint64_t v = join_.load(std::memory_order_acquire);
  while ((v >> 32) == tag && (v & kClosed) == 0) {
    if (join_.compare_exchange_weak(v, v + 1, std::memory_order_acq_rel)) {
      return true;
    }
  }
  return false;
}

void ThreadPool::worker_loop(int worker) {
  std::size_t seen = 0;
  for (;;) {
    seen = wait_for_job(seen);
    if (stop_.load()) {
      return;
    }
    if (!join(seen)) {
      continue;  // woke too late: the caller has handed out every index without this worker
    }
    run_indices(worker);
    // The caller raises caller_waiting_ before it checks the active count (both seq_cst); the
    // last worker lowers the count before it reads caller_waiting_: one of them sees the other.
    const std::uint64_t before = join_.fetch_sub(1);
    if ((before & kActiveMask) == 1 && caller_waiting_.load()) {
      std::lock_guard<std::mutex> lock(mutex_);
      done_cv_.notify_one();
    }
  }
}

void ThreadPool::close_and_wait() {
  join_.fetch_or(kClosed);
  const auto idle = [this] { return (join_.load() & kActiveMask) == 0; };
  for (int k = 0; k < kSpinRounds; ++k) {
    if (idle()) {
      return;
    }
    cpu_relax();
  }
  std::unique_lock<std::mutex> lock(mutex_);
  caller_waiting_.store(true);
  done_cv_.wait(lock, idle);
  caller_waiting_.store(false);
}

void ThreadPool::parallel_for(std::size_t n, const std::function<void(std::size_t, int)>& fn) {
  std::lock_guard<std::mutex> call_lock(call_mutex_);
  if (workers_.empty() || n <= 1) {
    for (std::size_t i = 0; i < n; ++i) {
      fn(i, 0);
    }
    return;
  }
  job_ = &fn;
  job_n_ = n;
  error_ = nullptr;
  next_.store(0, std::memory_order_relaxed);
  abort_.store(false, std::memory_order_relaxed);
  const std::size_t generation = generation_.load(std::memory_order_relaxed) + 1;
  join_.store(static_cast<std::uint64_t>(static_cast<std::uint32_t>(generation)) << 32,
              std::memory_order_release);  // open, nobody joined yet
  generation_.store(generation);           // seq_cst: publishes the job and orders the next load
  if (sleepers_.load() > 0) {
    std::lock_guard<std::mutex> lock(mutex_);
    start_cv_.notify_all();
  }
  run_indices(0);
  close_and_wait();  // acquire: every joined worker's writes (and error_) are visible
  job_ = nullptr;
  std::exception_ptr error;
  std::swap(error, error_);
  if (error) {
    std::rethrow_exception(error);
  }
}

}  // namespace swarmdrive
