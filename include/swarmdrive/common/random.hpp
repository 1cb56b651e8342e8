#pragma once
/// Deterministic random streams: one independent stream per (seed, stream id), so results do not
/// depend on how work is spread over threads.
#include <bit>
#include <cstdint>
#include <limits>
#include <random>  // kept for users of std:: distributions with Rng

namespace swarmdrive {

/// SplitMix64 finaliser: decorrelates consecutive seeds before they seed a generator.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27U)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31U);
}

/// xoshiro256++ (Blackman & Vigna): a UniformRandomBitGenerator with 32 bytes of state, ~5x
/// faster than std::mt19937_64 and with no weak low bits, so one draw can feed two uniforms.
class Xoshiro256pp {
 public:
  using result_type = std::uint64_t;

  Xoshiro256pp() : Xoshiro256pp(0) {}
  /// The state is the SplitMix64 sequence started at `seed` (never all zero).
  explicit Xoshiro256pp(std::uint64_t seed) { this->seed(seed); }
  void seed(std::uint64_t seed) {
    for (int i = 0; i < 4; ++i) {
      s_[i] = splitmix64(seed + static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ULL);
    }
  }

  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<result_type>::max(); }

  result_type operator()() {
    const std::uint64_t result = rotl(s_[0] + s_[3], 23) + s_[0];
    const std::uint64_t t = s_[1] << 17U;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  void discard(unsigned long long n) {
    for (; n > 0; --n) {
      (*this)();
    }
  }
  friend bool operator==(const Xoshiro256pp&, const Xoshiro256pp&) = default;

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
};

using Rng = Xoshiro256pp;

/// The stream `stream` of the run seeded with `seed` (e.g. stream = particle index).
inline Rng make_stream(std::uint64_t seed, std::uint64_t stream) {
  return Rng(splitmix64(splitmix64(seed) ^ (stream * 0xD1B54A32D192ED03ULL + 1U)));
}

/// Uniform draw in [0, 1) from 53 random bits (portable, unlike std::uniform_real_distribution).
inline double uniform01(Rng& rng) {
  return static_cast<double>(rng() >> 11U) * 0x1.0p-53;
}

/// Two uniform draws in [0, 1) with 32 random bits each, from one 64-bit draw (high half → *a).
/// Exactly (r >> 32)·2⁻³² and (r mod 2³²)·2⁻³², built from the bits of [1, 2) (no int → double
/// conversion: this runs twice per dimension and particle in the swarm update).
inline void uniform01_pair(Rng& rng, double* a, double* b) {
  constexpr std::uint64_t kOne = 0x3FF0000000000000ULL;  // 1.0
  const std::uint64_t r = rng();
  *a = std::bit_cast<double>(kOne | ((r >> 32U) << 20U)) - 1.0;
  *b = std::bit_cast<double>(kOne | ((r << 32U) >> 12U)) - 1.0;
}

/// Uniform draw in [lo, hi).
inline double uniform(Rng& rng, double lo, double hi) {
  return lo + (hi - lo) * uniform01(rng);
}

}  // namespace swarmdrive
