#pragma once
// Seeds derived from the run's seed (house rule 7): splitmix64 of a seed and a salt (a trial's
// number, a planning query), so every random choice traces back to the run's seed.

#include <cstdint>

namespace scooter::wire {

inline std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t salt) {
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ull + salt + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace scooter::wire
