// Deterministic random integers from std::mt19937_64, identical on every standard library (the
// std distributions are not).
// Usage: std::mt19937_64 rng(seed); int k = avln::planners::uniform_int(rng, -11, 0);
#pragma once

#include <cstdint>
#include <random>

namespace avln::planners {

// Uniform integer in [0, n) by rejection of the biased top range; n > 0.
std::uint64_t uniform_below(std::mt19937_64& rng, std::uint64_t n);
// Uniform integer in [lo, hi]; lo <= hi.
int uniform_int(std::mt19937_64& rng, int lo, int hi);

}  // namespace avln::planners
