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
  try {
    while (!abort_.load(std::memory_order_relaxed)) {
      const std::size_t i = next_.fetch_add(1, std::memory_order_relaxed);
      if (i >= job_n_) {
        break;
      }
      (*job_)(i, worker);
    }
  } catch (...) {
    abort_.store(true);
    std::lock_guard<std::mutex> lock(mutex_);
    if (!error_) {
      error_ = std::current_exception();
    }
  }
}

void ThreadPool::worker_loop(int worker) {
  std::size_t seen = 0;
  for (;;) {
    for (int k = 0; k < kSpinRounds && !stop_.load(std::memory_order_acquire) &&
                    generation_.load(std::memory_order_acquire) == seen;
         ++k) {
      cpu_relax();
    }
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_cv_.wait(lock, [&] { return stop_.load() || generation_.load() != seen; });
      if (stop_.load()) {
        return;
      }
      seen = generation_.load();
    }
    run_indices(worker);
    if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
      std::lock_guard<std::mutex> lock(mutex_);
      done_cv_.notify_one();
    }
  }
}

void ThreadPool::parallel_for(std::size_t n, const std::function<void(std::size_t, int)>& fn) {
  std::lock_guard<std::mutex> call_lock(call_mutex_);
  if (workers_.empty() || n <= 1) {
    for (std::size_t i = 0; i < n; ++i) {
      fn(i, 0);
    }
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = &fn;
    job_n_ = n;
    next_.store(0);
    abort_.store(false);
    error_ = nullptr;
    pending_.store(static_cast<int>(workers_.size()));
    generation_.fetch_add(1, std::memory_order_release);
  }
  start_cv_.notify_all();
  run_indices(0);
  for (int k = 0; k < kSpinRounds && pending_.load(std::memory_order_acquire) != 0; ++k) {
    cpu_relax();
  }
  std::exception_ptr error;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    done_cv_.wait(lock, [&] { return pending_.load() == 0; });
    job_ = nullptr;
    std::swap(error, error_);
  }
  if (error) {
    std::rethrow_exception(error);
  }
}

}  // namespace swarmdrive
