// Deterministic bounded random integers from std::mt19937_64, identical on every standard library (the
// std distributions are not): the one implementation behind the planners' and the synthetic world's draws.
// Usage: std::mt19937_64 rng(seed); int k = avln::graph::uniform_int(rng, -11, 0);
#pragma once

#include <cstdint>
#include <random>

namespace avln::graph {

// Uniform integer in [0, n) by rejection of the biased top range; throws graph::Error for n == 0.
std::uint64_t uniform_below(std::mt19937_64& rng, std::uint64_t n);
// Uniform integer in [lo, hi]; throws graph::Error for lo > hi.
int uniform_int(std::mt19937_64& rng, int lo, int hi);

}  // namespace avln::graph
