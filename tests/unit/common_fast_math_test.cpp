// sincos_small against libm: the error bound its comment documents, on many random angles.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "swarmdrive/common/fast_math.hpp"

namespace swarmdrive {
namespace {

TEST(FastMath, SinCosSmallIsWithinTheDocumentedBoundOfLibm) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> wide(-kSinCosSmallRange, kSinCosSmallRange);
  std::uniform_real_distribution<double> tiny(-1e-3, 1e-3);
  double worst_sin = 0.0;
  double worst_cos = 0.0;
  double worst_sinc = 0.0;
  for (int k = 0; k < 200000; ++k) {
    const double x = k % 2 == 0 ? wide(rng) : tiny(rng);
    const SinCos q = sincos_small(x);
    worst_sin = std::max(worst_sin, std::abs(q.sin - std::sin(x)));
    worst_cos = std::max(worst_cos, std::abs(q.cos - std::cos(x)));
    worst_sinc = std::max(worst_sinc, std::abs(q.sinc - std::sin(x) / x));
  }
  EXPECT_LE(worst_sin, 4e-16);
  EXPECT_LE(worst_cos, 4e-16);
  EXPECT_LE(worst_sinc, 4e-16);
  // The truncated series would show errors far above 1e-16 if a coefficient were wrong.
  EXPECT_GT(worst_sin + worst_cos, 0.0);
}

TEST(FastMath, SinCosSmallEdgeCases) {
  const SinCos zero = sincos_small(0.0);
  EXPECT_EQ(zero.sin, 0.0);
  EXPECT_EQ(zero.cos, 1.0);
  EXPECT_EQ(zero.sinc, 1.0);
  // Odd and even symmetry holds exactly.
  for (const double x : {1e-9, 0.1, 0.5, kSinCosSmallRange}) {
    EXPECT_EQ(sincos_small(-x).sin, -sincos_small(x).sin);
    EXPECT_EQ(sincos_small(-x).cos, sincos_small(x).cos);
  }
  // Beyond the polynomial range: libm.
  for (const double x : {0.8, -1.0, 3.0, 100.0}) {
    EXPECT_EQ(sincos_small(x).sin, std::sin(x));
    EXPECT_EQ(sincos_small(x).cos, std::cos(x));
    EXPECT_DOUBLE_EQ(sincos_small(x).sinc, std::sin(x) / x);
  }
  EXPECT_TRUE(std::isnan(sincos_small(std::nan("")).sin));
}

}  // namespace
}  // namespace swarmdrive
