// strength.hpp — a randomised fracture threshold: each wall point's threshold (the maximum-principal stress
// or the critical plastic strain of the fracture criterion) is its nominal value times a factor drawn
// uniformly from [1 − s, 1 + s] (methods.md §5 (iii): "a slightly randomised threshold, to avoid
// lattice-biased crack paths").
//
// Why a hash, not a generator stream: the factor of point k is a pure function of (seed, k), so it needs no
// state in a checkpoint, does not depend on the thread count or the order points are visited in, and a
// restarted run sees the same strengths. The hash is SplitMix64's finaliser (Steele, Lea & Flood 2014,
// OOPSLA "Fast splittable pseudorandom number generators"), whose output passes BigCrush for consecutive
// inputs; its top 53 bits make the uniform double.
#pragma once
#include <cstdint>

namespace detfrac::fracture {

// SplitMix64 finaliser of the golden-ratio-spaced sequence: a bijection of 64-bit integers.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Uniform on [0, 1) from (seed, key): the key is mixed first, so seeds s and s + 1 do not give shifted copies
// of one sequence.
constexpr double uniform01(std::uint64_t seed, std::uint64_t key) {
  const std::uint64_t h = splitmix64(splitmix64(key) ^ splitmix64(seed ^ 0xD1B54A32D192ED03ull));
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

// The threshold factor of point `key`: exactly 1 for scatter 0 (a run without scatter is unchanged to the
// last bit), else uniform on [1 − scatter, 1 + scatter).
constexpr double strength_factor(std::uint64_t seed, std::uint64_t key, double scatter) {
  return scatter == 0 ? 1.0 : 1.0 + scatter * (2.0 * uniform01(seed, key) - 1.0);
}

}  // namespace detfrac::fracture
