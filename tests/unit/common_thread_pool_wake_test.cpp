/// ThreadPool: the paths around spinning and sleeping workers (guided chunks, late workers that
/// skip a call, wake-ups after the spin has given up).
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "swarmdrive/common/thread_pool.hpp"
#include "thread_sync.hpp"

namespace swarmdrive {
namespace {

/// True once every thread of this process but the caller is asleep (state 'S' in
/// /proc/self/task/<tid>/stat: blocked, e.g. on a condition variable; a spinning worker is 'R').
/// False if that did not happen within test::Monitor::kDeadline.
bool other_threads_asleep() {
  const std::string self = std::to_string(::gettid());
  const auto all_asleep = [&] {
    for (const auto& task : std::filesystem::directory_iterator("/proc/self/task")) {
      if (task.path().filename() == self) continue;
      std::ifstream in(task.path() / "stat");
      std::string stat;
      std::getline(in, stat);
      const auto paren = stat.rfind(')');  // "tid (comm) S ...": comm may hold spaces
      if (paren == std::string::npos || paren + 2 >= stat.size()) return false;
      if (stat[paren + 2] != 'S') return false;
    }
    return true;
  };
  const auto deadline = std::chrono::steady_clock::now() + test::Monitor::kDeadline;
  while (!all_asleep()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::yield();
  }
  return true;
}

TEST(ThreadPoolWakeTest, SleepingWorkersAreWokenAndShareTheWork) {
  // Each round starts once the worker has given up spinning and sleeps on its condition
  // variable; the call must wake it: both workers wait in their first index until the other has
  // started one (a worker left asleep would fail the wait).
  ThreadPool pool(2);
  for (int round = 0; round < 3; ++round) {
    ASSERT_TRUE(other_threads_asleep()) << "round " << round << ": the worker never slept";
    std::vector<int> ran(2, 0);
    test::Monitor m;
    std::atomic<bool> met{true};
    const std::function<void(std::size_t, int)> fn = [&](std::size_t, int w) {
      bool first = false;
      m.update([&] { first = ran[static_cast<std::size_t>(w)]++ == 0; });
      if (first && !m.wait([&] { return ran[0] > 0 && ran[1] > 0; })) met = false;
    };
    pool.parallel_for(20, fn);
    EXPECT_TRUE(met) << "round " << round << ": the woken worker did not take part";
    EXPECT_GT(ran[1], 0) << "round " << round;
    EXPECT_EQ(ran[0] + ran[1], 20) << "round " << round;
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
  // The chunks shrink with what is left (1/(2·threads) of it, at least 1): of 40 indices on two
  // workers, index 30 is claimed in the chunk [29, 31). While the worker that runs it is stuck
  // there, the other runs the rest of the last quarter, up to index 39; one big chunk for the
  // tail would leave 39 stuck behind 30 and the wait would fail.
  ThreadPool pool(2);
  std::vector<int> worker(40, -1);
  test::Monitor m;
  bool last_done = false;
  bool waited = false;
  const std::function<void(std::size_t, int)> fn = [&](std::size_t i, int w) {
    worker[i] = w;
    if (i == 30) {
      waited = m.wait([&] { return last_done; });
    } else if (i == 39) {
      m.update([&] { last_done = true; });
    }
  };
  pool.parallel_for(worker.size(), fn);
  EXPECT_TRUE(waited) << "index 39 waited behind index 30";
  int slow_on_0 = 0;
  int slow_on_1 = 0;
  for (std::size_t i = 30; i < 40; ++i) {
    slow_on_0 += worker[i] == 0 ? 1 : 0;
    slow_on_1 += worker[i] == 1 ? 1 : 0;
  }
  EXPECT_NE(worker[30], worker[39]);
  EXPECT_GE(slow_on_0, 1);
  EXPECT_GE(slow_on_1, 1);
}

}  // namespace
}  // namespace swarmdrive
