/// SwarmEngine::run() must not allocate. This TU replaces the global operator new/delete (and, on
/// glibc without sanitizers, interposes malloc/calloc/realloc, which Eigen uses directly) for the
/// whole test_planner executable; they only count while g_counting is set, otherwise they just
/// forward to the C allocator.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <new>
#include <thread>
#include <vector>

#include "planner_swarm_test_problems.hpp"
#include "swarmdrive/planner/swarm_engine.hpp"

namespace {

std::atomic<bool> g_counting{false};
std::atomic<long> g_new_calls{0};
std::atomic<long> g_malloc_calls{0};

void count(std::atomic<long>& counter) {
  if (g_counting.load(std::memory_order_relaxed)) {
    counter.fetch_add(1, std::memory_order_relaxed);
  }
}

void* counted_new(std::size_t n) {
  count(g_new_calls);
  if (void* p = std::malloc(n == 0 ? 1 : n)) {
    return p;
  }
  throw std::bad_alloc();
}

void* counted_new(std::size_t n, std::align_val_t al) {
  count(g_new_calls);
  const auto a = static_cast<std::size_t>(al);
  const std::size_t size = n == 0 ? a : (n + a - 1) / a * a;  // aligned_alloc: multiple of a
  if (void* p = std::aligned_alloc(a, size)) {
    return p;
  }
  throw std::bad_alloc();
}

}  // namespace

// clang-format off
void* operator new(std::size_t n) { return counted_new(n); }
void* operator new[](std::size_t n) { return counted_new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try { return counted_new(n); } catch (...) { return nullptr; }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  try { return counted_new(n); } catch (...) { return nullptr; }
}
void* operator new(std::size_t n, std::align_val_t a) { return counted_new(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_new(n, a); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  try { return counted_new(n, a); } catch (...) { return nullptr; }
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  try { return counted_new(n, a); } catch (...) { return nullptr; }
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
// clang-format on

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define SWARMDRIVE_SANITIZED 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define SWARMDRIVE_SANITIZED 1
#endif

#if defined(__GLIBC__) && !defined(SWARMDRIVE_SANITIZED)
#define SWARMDRIVE_COUNTS_MALLOC 1
// Interposed for the whole process; glibc's own entry points do the work (free is untouched).
extern "C" {
void* __libc_malloc(std::size_t n);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t n);
void* malloc(std::size_t n) {
  count(g_malloc_calls);
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  count(g_malloc_calls);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  count(g_malloc_calls);
  return __libc_realloc(p, n);
}
}
#endif

namespace swarmdrive::planner {
namespace {

/// Counts the allocations of fn().
template <class Fn>
std::pair<long, long> allocations(Fn&& fn) {
  g_new_calls = 0;
  g_malloc_calls = 0;
  g_counting = true;
  fn();
  g_counting = false;
  return {g_new_calls.load(), g_malloc_calls.load()};
}

TEST(SwarmAllocTest, CounterSeesAllocations) {
  std::vector<double>* v = nullptr;
  const auto [news, mallocs] = allocations([&] { v = new std::vector<double>(100); });
  delete v;
  EXPECT_GE(news, 2);
#ifdef SWARMDRIVE_COUNTS_MALLOC
  Eigen::VectorXd* e = nullptr;
  const auto [news2, mallocs2] = allocations([&] { e = new Eigen::VectorXd(50); });
  delete e;
  EXPECT_GE(mallocs2, 2);  // the new and Eigen's std::malloc
#endif
}

TEST(SwarmAllocTest, RunDoesNotAllocate) {
  const testing::Sphere problem(48);
  for (const int threads : {1, 2, 3}) {
    for (const bool all_checks : {false, true}) {
      PsoOptions o;
      o.max_iterations = 50;
      if (all_checks) {  // exercise every termination test, none of which triggers
        o.time_budget_ms = 1e7;
        o.stagnation_iterations = 10;
        o.stagnation_tolerance = 0.0;
        o.min_diversity = 1e-12;
        o.target_fitness = -1.0;
      }
      ThreadPool pool(threads);
      SwarmEngine engine(problem, o, pool);
      engine.initialise(testing::uniform_positions(problem, 60, 1));
      PsoResult result;
      const auto [news, mallocs] = allocations([&] { result = engine.run(); });
      EXPECT_EQ(news, 0) << threads << " threads";
      EXPECT_EQ(mallocs, 0) << threads << " threads";
      EXPECT_EQ(result.iterations, 50);
      EXPECT_EQ(result.best_position.size(), 48);
    }
  }
}

TEST(SwarmAllocTest, TerminationCheckDoesNotAllocate) {
  Termination t = Termination::target_cost(-1.0) || Termination::iterations(1000) ||
                  Termination::time_budget(86400e3) || Termination::stagnation(50, 1e-9) ||
                  Termination::lost_diversity(1e-12) || Termination::enough_valid(100);
  StopReason last = StopReason::kMaxIterations;
  const auto [news, mallocs] = allocations([&] {
    t.reset();
    t.restart_clock();
    for (int i = 0; i < 500; ++i) {
      Progress p;
      p.iteration = i;
      p.best_cost = 1000.0 - i;
      p.valid = 10;
      p.diversity = 1.0;
      last = t.check(p);
    }
  });
  EXPECT_EQ(news, 0);
  EXPECT_EQ(mallocs, 0);
  EXPECT_EQ(last, StopReason::kNone);  // none of them holds
}

TEST(SwarmAllocTest, IterateDoesNotAllocate) {
  // run()'s fused iteration, on the pool path (guided chunks, spinning and sleeping workers).
  const testing::ConstrainedSphere problem(48);
  for (const int threads : {1, 2, 3}) {
    ThreadPool pool(threads);
    SwarmEngine engine(problem, PsoOptions{}, pool);
    engine.initialise(testing::uniform_positions(problem, 60, 4));
    const auto [news, mallocs] = allocations([&] {
      for (int t = 0; t < 30; ++t) {
        engine.iterate();
        if (t % 10 == 0) {  // let the workers fall asleep: the wake-up path must not allocate
          std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
      }
    });
    EXPECT_EQ(news, 0) << threads << " threads";
    EXPECT_EQ(mallocs, 0) << threads << " threads";
  }
}

TEST(SwarmAllocTest, StepsDoNotAllocate) {
  const testing::ConstrainedSphere problem(12);
  ThreadPool pool(2);
  SwarmEngine engine(problem, PsoOptions{}, pool);
  engine.initialise(testing::uniform_positions(problem, 25, 2));
  const auto [news, mallocs] = allocations([&] {
    for (int t = 0; t < 20; ++t) {
      engine.update_velocities();
      engine.update_positions();
      engine.evaluate();
      engine.update_memory();
      engine.diversity();
    }
  });
  EXPECT_EQ(news, 0);
  EXPECT_EQ(mallocs, 0);
}

}  // namespace
}  // namespace swarmdrive::planner

// The planner's own problem (constraints + nine cost terms over a scene with obstacles, area and
// reference line) evaluated inside the engine: the PSO iteration loop allocates nothing.
#include "planner_test_scenes.hpp"
#include "swarmdrive/planner/evaluator.hpp"
#include "swarmdrive/planner/sampler.hpp"

namespace swarmdrive::planner {
namespace {

TEST(SwarmAllocTest, TrajectoryProblemRunDoesNotAllocate) {
  world::Snapshot s = test::straight_road(-20.0, 300.0, -1.75, 5.25, 8.0, 10.0);
  s.obstacles.push_back(test::parked_car("a", 30.0, 0.0));
  s.obstacles.push_back(test::parked_car("b", 55.0, 3.5));
  s.mode.stop_line = world::StopLine{120.0, "red"};
  const Options options;
  const auto prefix = trajectory::prefix_from_state(8.0, 0.0, 0.0, options.dt_s);
  const Scene scene = build_scene(s, options, s.ego.pose, prefix, {});
  for (const int threads : {1, 2}) {
    const TrajectoryProblem problem(scene, threads);
    const Sampler sampler(scene);
    Eigen::MatrixXd x(problem.dimension(), options.particles);
    Rng rng = make_stream(3, 0);
    std::vector<trajectory::Control> c(static_cast<std::size_t>(scene.controls));
    for (int k = 0; k < options.particles; ++k) {
      sampler.generate(sampler.draw(rng), rng, c);
      problem.to_decision(c,
                          std::span<double>(x.col(k).data(), static_cast<std::size_t>(x.rows())));
    }
    ThreadPool pool(threads);
    SwarmEngine engine(problem, options.pso, pool);
    engine.initialise(x);
    PsoResult result;
    const auto [news, mallocs] = allocations([&] { result = engine.run(); });
    EXPECT_EQ(news, 0) << threads << " threads";
    EXPECT_EQ(mallocs, 0) << threads << " threads";
    EXPECT_TRUE(result.found);
    EXPECT_EQ(result.iterations, options.pso.max_iterations);
  }
}

}  // namespace
}  // namespace swarmdrive::planner
