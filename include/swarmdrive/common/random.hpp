#pragma once
/// Deterministic random streams: one independent stream per (seed, stream id), so results do not
/// depend on how work is spread over threads.
#include <cstdint>
#include <random>

namespace swarmdrive {

/// SplitMix64 finaliser: decorrelates consecutive seeds before they seed a Mersenne Twister.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27U)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31U);
}

using Rng = std::mt19937_64;

/// The stream `stream` of the run seeded with `seed` (e.g. stream = particle index).
inline Rng make_stream(std::uint64_t seed, std::uint64_t stream) {
  return Rng(splitmix64(splitmix64(seed) ^ (stream * 0xD1B54A32D192ED03ULL + 1U)));
}

/// Uniform draw in [0, 1) from 53 random bits (portable, unlike std::uniform_real_distribution).
inline double uniform01(Rng& rng) { return static_cast<double>(rng() >> 11U) * 0x1.0p-53; }

/// Uniform draw in [lo, hi).
inline double uniform(Rng& rng, double lo, double hi) { return lo + (hi - lo) * uniform01(rng); }

}  // namespace swarmdrive
