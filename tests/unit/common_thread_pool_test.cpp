#include <gtest/gtest.h>

#include <atomic>
#include <functional>
#include <stdexcept>
#include <thread>
#include <vector>

#include "swarmdrive/common/thread_pool.hpp"
#include "thread_sync.hpp"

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

TEST(ThreadPoolTest, AWorkerStuckInOneIndexHoldsBackOnlyItsChunk) {
  // Indices are handed out dynamically in guided chunks: the first claim of 40 indices on two
  // workers is [0, 10) (1/(2·2) of what is left). While the worker that claimed it is stuck in
  // index 0, the other one runs all of [10, 40); static halves would leave [10, 20) stuck too,
  // and the wait below would fail. With one thread everything runs on the caller.
  ThreadPool pool(2);
  constexpr std::size_t kN = 40;
  constexpr std::size_t kFirstChunk = 10;
  std::vector<std::atomic<int>> hits(kN);
  std::vector<int> worker(kN, -1);
  test::Monitor m;
  std::size_t done_outside = 0;  // indices >= kFirstChunk finished (under m)
  bool waited = false;
  const std::function<void(std::size_t, int)> fn = [&](std::size_t i, int w) {
    hits[i].fetch_add(1);
    worker[i] = w;
    if (i == 0) {
      waited = m.wait([&] { return done_outside == kN - kFirstChunk; });
    } else if (i >= kFirstChunk) {
      m.update([&] { ++done_outside; });
    }
  };
  pool.parallel_for(kN, fn);
  EXPECT_TRUE(waited) << "indices outside the stuck chunk did not all run: " << done_outside;
  for (std::size_t i = 0; i < kN; ++i) {
    EXPECT_EQ(hits[i].load(), 1) << i;
    if (i >= kFirstChunk) {
      EXPECT_NE(worker[i], worker[0]) << i;
    }
  }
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
  // Worker 0 is the caller; worker 1 is another thread. Each waits in its first index until the
  // other has started one: both take part in the call (a pool that ran everything on one thread
  // would fail the wait).
  ThreadPool pool(2);
  std::vector<std::thread::id> by_worker(2);
  std::vector<int> ran(2, 0);
  test::Monitor m;
  std::atomic<bool> met{true};
  const std::function<void(std::size_t, int)> fn = [&](std::size_t, int w) {
    const auto k = static_cast<std::size_t>(w);
    bool first = false;
    m.update([&] {
      by_worker[k] = std::this_thread::get_id();
      first = ran[k]++ == 0;
    });
    if (first && !m.wait([&] { return ran[0] > 0 && ran[1] > 0; })) met = false;
  };
  pool.parallel_for(6, fn);
  EXPECT_TRUE(met) << "the workers never ran at the same time";
  ASSERT_GT(ran[0], 0);
  ASSERT_GT(ran[1], 0);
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
