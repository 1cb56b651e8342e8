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

TEST(ThreadPoolTest, ChunkingIsStaticAndContiguous) {
  // Worker w runs [w·c, (w+1)·c) with c = ceil(n / threads), every time.
  for (const int threads : {1, 2, 3, 4}) {
    ThreadPool pool(threads);
    for (const std::size_t n : {2, 7, 100}) {
      Coverage first(n);
      first.run(pool);
      const std::size_t chunk = (n + threads - 1) / threads;
      for (std::size_t i = 0; i < n; ++i) {
        EXPECT_EQ(first.worker[i], static_cast<int>(i / chunk)) << threads << " " << n << " " << i;
      }
      for (int repeat = 0; repeat < 5; ++repeat) {
        Coverage again(n);
        again.run(pool);
        EXPECT_EQ(again.worker, first.worker);
      }
    }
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
  ThreadPool pool(2);
  std::vector<std::thread::id> ids(2);
  const std::function<void(std::size_t, int)> fn = [&](std::size_t i, int) {
    ids[i] = std::this_thread::get_id();
  };
  pool.parallel_for(2, fn);
  EXPECT_EQ(ids[0], std::this_thread::get_id());
  EXPECT_NE(ids[1], std::this_thread::get_id());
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

TEST(ThreadPoolTest, RethrowsAfterEveryChunkFinished) {
  ThreadPool pool(3);
  std::atomic<int> done{0};
  const std::function<void(std::size_t, int)> fn = [&](std::size_t i, int) {
    if (i == 7) {
      throw std::runtime_error("boom");
    }
    done.fetch_add(1);
  };
  EXPECT_THROW(pool.parallel_for(9, fn), std::runtime_error);
  EXPECT_EQ(done.load(), 7);  // 8 follows 7 in the chunk [6, 9): skipped
  Coverage c(9);              // still usable
  c.run(pool);
  for (std::size_t i = 0; i < 9; ++i) {
    EXPECT_EQ(c.hits[i].load(), 1);
  }
}

}  // namespace
}  // namespace swarmdrive
