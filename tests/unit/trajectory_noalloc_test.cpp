// The hot-loop functions (rollout, derive_kinematics, pose_at, shift) must not allocate: this
// test binary replaces the global operator new with a counting one.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "swarmdrive/trajectory/rollout.hpp"

namespace {
std::atomic<std::size_t> g_allocations{0};
}  // namespace

// NOLINTBEGIN(cppcoreguidelines-no-malloc, cppcoreguidelines-owning-memory)
void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) {
    return p;
  }
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t /*size*/) noexcept {
  std::free(p);
}
// NOLINTEND(cppcoreguidelines-no-malloc, cppcoreguidelines-owning-memory)

namespace swarmdrive::trajectory {
namespace {

TEST(TrajectoryNoAlloc, HotFunctionsDoNotAllocate) {
  constexpr std::size_t n = 25;
  constexpr double dt = 0.3;
  std::vector<Control> controls(n);
  for (std::size_t i = 0; i < n; ++i) {
    controls[i] = {2.0 + 0.05 * static_cast<double>(i), 0.1 - 0.01 * static_cast<double>(i)};
  }
  std::vector<Pose2> poses(n + 1);
  std::vector<StepKinematics> kin(n);
  std::vector<Control> out(n);
  const Pose2 start{1.0, 2.0, 0.3};
  const Prefix prefix = prefix_from_state(6.0, 0.5, 0.02, dt);

  const std::size_t before = g_allocations.load();
  rollout(start, controls, poses);
  derive_kinematics(prefix, controls, dt, 2.8, kin);
  double sum = 0.0;
  for (double t = -0.1; t < 8.0; t += 0.07) {
    sum += pose_at(start, controls, dt, t).x;
  }
  sum += shift(start, controls, dt, 0.05, out).x;
  sum += shift(start, controls, dt, 9.0, out).y;
  const std::size_t after = g_allocations.load();

  EXPECT_EQ(after, before);
  EXPECT_TRUE(std::isfinite(sum));
  // The counter is live: a vector allocation is seen.
  std::vector<int> v(100);
  EXPECT_GT(g_allocations.load(), after);
  EXPECT_EQ(v.size(), 100U);
}

}  // namespace
}  // namespace swarmdrive::trajectory
