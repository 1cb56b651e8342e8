#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include "swarmdrive/common/thread_pool.hpp"

namespace swarmdrive {
namespace {

/// Runs one parallel_for and records, per index, how often it ran and on which worker.
struct Coverage {
  std::vector<std::atomic<int>> hits;
  std::vector<int> worker;
  explicit Coverage(std::size_t n) : hits(n), worker(n, -1) {}
  void run(ThreadPool& pool) {
    const std::function<void(std::size_t, int)> fn = [this](std::size_t i, int w) {
      hits[i].fetch_add(1);
      worker[i] = w;
    };
    pool.parallel_for(hits.size(), fn);
  }
};

TEST(ThreadPoolTest, RejectsNoThreads) {
  EXPECT_THROW(ThreadPool(0), std::invalid_argument);
  EXPECT_THROW(ThreadPool(-1), std::invalid_argument);
}

TEST(ThreadPoolTest, CoversEveryIndexExactlyOnce) {
  for (const int threads : {1, 2, 3, 4}) {
    ThreadPool pool(threads);
    EXPECT_EQ(pool.size(), threads);
    for (const std::size_t n : {0, 1, 2, 7, 100}) {
      Coverage c(n);
      c.run(pool);
      for (std::size_t i = 0; i < n; ++i) {
        EXPECT_EQ(c.hits[i].load(), 1) << "threads " << threads << " n " << n << " i " << i;
        EXPECT_GE(c.worker[i], 0);
        EXPECT_LT(c.worker[i], threads);
      }
    }
  }
}

TEST(ThreadPoolTest, UnevenWorkIsShared) {
  // Indices are handed out dynamically: when the first half of the indices is slow, the other
  // worker still takes part of it (static halves would leave it idle), and with one thread
  // everything runs on the caller.
  ThreadPool pool(2);
  Coverage c(40);
  const std::function<void(std::size_t, int)> fn = [&](std::size_t i, int w) {
    if (i < 20) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    c.hits[i].fetch_add(1);
    c.worker[i] = w;
  };
  pool.parallel_for(40, fn);
  int slow_on_1 = 0;
  for (std::size_t i = 0; i < 40; ++i) {
    EXPECT_EQ(c.hits[i].load(), 1);
    slow_on_1 += i < 20 && c.worker[i] == 1 ? 1 : 0;
  }
  EXPECT_GE(slow_on_1, 5) << "worker 1 shared the slow half";
  ThreadPool single(1);
  Coverage d(10);
  d.run(single);
  for (std::size_t i = 0; i < 10; ++i) {
    EXPECT_EQ(d.worker[i], 0);
  }
}

TEST(ThreadPoolTest, RepeatedCallsWork) {
  ThreadPool pool(3);
  std::atomic<long> sum{0};
  const std::function<void(std::size_t, int)> fn = [&](std::size_t i, int) {
    sum.fetch_add(static_cast<long>(i));
  };
  for (int call = 0; call < 2000; ++call) {
    pool.parallel_for(10, fn);
  }
  EXPECT_EQ(sum.load(), 2000L * 45);
}

TEST(ThreadPoolTest, UsesOtherThreads) {
  // Worker 0 is the caller; worker 1 is another thread and gets work when indices take time.
  ThreadPool pool(2);
  std::vector<std::thread::id> by_worker(2);
  std::vector<std::atomic<int>> ran(2);
  const std::function<void(std::size_t, int)> fn = [&](std::size_t, int w) {
    by_worker[static_cast<std::size_t>(w)] = std::this_thread::get_id();
    ran[static_cast<std::size_t>(w)].fetch_add(1);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  };
  pool.parallel_for(6, fn);
  ASSERT_GT(ran[0].load(), 0);
  ASSERT_GT(ran[1].load(), 0);
  EXPECT_EQ(by_worker[0], std::this_thread::get_id());
  EXPECT_NE(by_worker[1], std::this_thread::get_id());
}

TEST(ThreadPoolTest, ConcurrentCallersAreSerialised) {
  // Two threads sharing a pool: worker ids stay exclusive within each call.
  ThreadPool pool(2);
  std::atomic<int> busy[2] = {0, 0};
  std::atomic<bool> overlap{false};
  const std::function<void(std::size_t, int)> fn = [&](std::size_t, int w) {
    if (busy[w].fetch_add(1) != 0) {
      overlap = true;
    }
    std::this_thread::yield();
    busy[w].fetch_sub(1);
  };
  const auto hammer = [&] {
    for (int call = 0; call < 300; ++call) {
      pool.parallel_for(1 + call % 5, fn);
    }
  };
  std::thread other(hammer);
  hammer();
  other.join();
  EXPECT_FALSE(overlap.load());
}

TEST(ThreadPoolTest, RethrowsOnceEveryWorkerStopped) {
  ThreadPool pool(3);
  std::atomic<int> done{0};
  const std::function<void(std::size_t, int)> fn = [&](std::size_t i, int) {
    if (i == 7) {
      throw std::runtime_error("boom");
    }
    done.fetch_add(1);
  };
  EXPECT_THROW(pool.parallel_for(9, fn), std::runtime_error);
  EXPECT_LE(done.load(), 8);  // no index starts after the throw; the others may have run
  Coverage c(9);              // still usable
  c.run(pool);
  for (std::size_t i = 0; i < 9; ++i) {
    EXPECT_EQ(c.hits[i].load(), 1);
  }
}

}  // namespace
}  // namespace swarmdrive
