/// ThreadPool: the paths around spinning and sleeping workers (guided chunks, late workers that
/// skip a call, wake-ups after the spin has given up).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <thread>
#include <vector>

#include "swarmdrive/common/thread_pool.hpp"

namespace swarmdrive {
namespace {

TEST(ThreadPoolWakeTest, SleepingWorkersAreWokenAndShareTheWork) {
  ThreadPool pool(2);
  std::vector<int> worker(20, -1);
  const std::function<void(std::size_t, int)> slow = [&](std::size_t i, int w) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    worker[i] = w;
  };
  for (int round = 0; round < 3; ++round) {
    // Far longer than the spin (~0.1–0.3 ms): the worker is asleep on its condition variable.
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::fill(worker.begin(), worker.end(), -1);
    pool.parallel_for(worker.size(), slow);
    int on_1 = 0;
    for (const int w : worker) {
      ASSERT_GE(w, 0);
      on_1 += w == 1 ? 1 : 0;
    }
    EXPECT_GE(on_1, 3) << "round " << round << ": the woken worker took part";
  }
}

TEST(ThreadPoolWakeTest, ManyShortCallsCoverEveryIndexOnce) {
  // Back-to-back calls of every size around the chunk boundaries: workers that wake late skip a
  // closed call, the others join; every index runs exactly once per call either way.
  for (const int threads : {2, 3}) {
    ThreadPool pool(threads);
    std::vector<std::atomic<int>> hits(130);
    const std::function<void(std::size_t, int)> count = [&](std::size_t i, int w) {
      ASSERT_LT(w, threads);
      hits[i].fetch_add(1, std::memory_order_relaxed);
    };
    for (std::size_t n = 0; n <= hits.size(); ++n) {
      for (auto& h : hits) {
        h.store(0);
      }
      for (int rep = 0; rep < 5; ++rep) {
        pool.parallel_for(n, count);
      }
      for (std::size_t i = 0; i < hits.size(); ++i) {
        ASSERT_EQ(hits[i].load(), i < n ? 5 : 0) << "threads " << threads << " n " << n;
      }
    }
  }
}

TEST(ThreadPoolWakeTest, GuidedChunksBalanceUnevenIndices) {
  // The last quarter of the indices is slow: the guided chunks (a share of what is left) still
  // let both workers take some of it instead of one worker holding it in one big chunk.
  ThreadPool pool(2);
  std::vector<int> worker(40, -1);
  const std::function<void(std::size_t, int)> fn = [&](std::size_t i, int w) {
    if (i >= 30) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    worker[i] = w;
  };
  pool.parallel_for(worker.size(), fn);
  int slow_on_0 = 0;
  int slow_on_1 = 0;
  for (std::size_t i = 30; i < 40; ++i) {
    slow_on_0 += worker[i] == 0 ? 1 : 0;
    slow_on_1 += worker[i] == 1 ? 1 : 0;
  }
  EXPECT_GE(slow_on_0, 2);
  EXPECT_GE(slow_on_1, 2);
}

}  // namespace
}  // namespace swarmdrive
