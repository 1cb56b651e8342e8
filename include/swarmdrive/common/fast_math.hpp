#pragma once
/// Branch-light sin/cos for the small angles of the PSO hot loop (a step's half turn κl/2),
/// where the libm call was the largest single cost of a trajectory rollout.
#include <cmath>
#include <numbers>

namespace swarmdrive {

struct SinCos {
  double sin = 0.0;
  double cos = 1.0;
  double sinc = 1.0;  ///< sin(x)/x (1 at x = 0), without a division in the polynomial range
};

/// |x| up to which sincos_small uses its polynomials (rad); beyond it falls back to libm.
inline constexpr double kSinCosSmallRange = std::numbers::pi / 4.0;

/// sin x and cos x. For |x| <= π/4: Taylor polynomials to x¹⁵ and x¹⁶ (Horner in x²); the
/// truncation error is below x¹⁷/17! <= 4.6e-17 and 2e-18, so with rounding both are within
/// 4e-16 (absolute, about 2 ulp of values near 1) of the exact values — tested against std::sin
/// and std::cos (common_fast_math_test); sinc = 1 + x²·P(x²) is within 4e-16 of sin(x)/x.
/// Larger |x| (and NaN) use std::sin / std::cos.
inline SinCos sincos_small(double x) {
  if (!(x <= kSinCosSmallRange && x >= -kSinCosSmallRange)) {
    const double s = std::sin(x);
    return {s, std::cos(x), s / x};
  }
  const double x2 = x * x;
  // sin x = x·(1 − x²/3! + x⁴/5! − … − x¹⁴/15!)
  double s = -1.0 / 1307674368000.0;  // −1/15!
  s = s * x2 + 1.0 / 6227020800.0;    // 1/13!
  s = s * x2 - 1.0 / 39916800.0;      // −1/11!
  s = s * x2 + 1.0 / 362880.0;        // 1/9!
  s = s * x2 - 1.0 / 5040.0;          // −1/7!
  s = s * x2 + 1.0 / 120.0;           // 1/5!
  s = s * x2 - 1.0 / 6.0;             // −1/3!
  // cos x = 1 − x²/2! + x⁴/4! − … + x¹⁶/16!
  double c = 1.0 / 20922789888000.0;  // 1/16!
  c = c * x2 - 1.0 / 87178291200.0;   // −1/14!
  c = c * x2 + 1.0 / 479001600.0;     // 1/12!
  c = c * x2 - 1.0 / 3628800.0;       // −1/10!
  c = c * x2 + 1.0 / 40320.0;         // 1/8!
  c = c * x2 - 1.0 / 720.0;           // −1/6!
  c = c * x2 + 1.0 / 24.0;            // 1/4!
  c = c * x2 - 0.5;                   // −1/2!
  const double tail = x2 * s;         // sinc − 1
  return {x + x * tail, 1.0 + x2 * c, 1.0 + tail};
}

}  // namespace swarmdrive
