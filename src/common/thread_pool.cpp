#include "swarmdrive/common/thread_pool.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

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
    stop_ = true;
  }
  start_cv_.notify_all();
  for (auto& t : workers_) {
    t.join();
  }
  workers_.clear();
}

void ThreadPool::run_chunk(int worker) noexcept {
  const auto workers = static_cast<std::size_t>(size());
  const std::size_t chunk = (job_n_ + workers - 1) / workers;
  const std::size_t begin = std::min(job_n_, static_cast<std::size_t>(worker) * chunk);
  const std::size_t end = std::min(job_n_, begin + chunk);
  try {
    for (std::size_t i = begin; i < end; ++i) {
      (*job_)(i, worker);
    }
  } catch (...) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!error_) {
      error_ = std::current_exception();
    }
  }
}

void ThreadPool::worker_loop(int worker) {
  std::size_t seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_cv_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) {
        return;
      }
      seen = generation_;
    }
    run_chunk(worker);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (--pending_ == 0) {
        done_cv_.notify_one();
      }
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
    pending_ = static_cast<int>(workers_.size());
    error_ = nullptr;
    ++generation_;
  }
  start_cv_.notify_all();
  run_chunk(0);
  std::exception_ptr error;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    done_cv_.wait(lock, [&] { return pending_ == 0; });
    job_ = nullptr;
    std::swap(error, error_);
  }
  if (error) {
    std::rethrow_exception(error);
  }
}

}  // namespace swarmdrive
