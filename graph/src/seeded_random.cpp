#include <fmt/format.h>

#include <avln/graph/error.hpp>
#include <avln/graph/seeded_random.hpp>
#include <limits>

namespace avln::graph {

std::uint64_t uniform_below(std::mt19937_64& rng, std::uint64_t n) {
  if (n == 0) throw Error("", "uniform_below", "empty range");
  const std::uint64_t max = std::numeric_limits<std::uint64_t>::max();
  const std::uint64_t limit = max - (max % n + 1) % n;  // largest value keeping every residue equally likely
  std::uint64_t x = rng();
  while (x > limit) x = rng();
  return x % n;
}

int uniform_int(std::mt19937_64& rng, int lo, int hi) {
  if (lo > hi) throw Error("", "uniform_int", fmt::format("empty range [{}, {}]", lo, hi));
  const auto span = static_cast<std::uint64_t>(static_cast<std::int64_t>(hi) - lo) + 1;
  return static_cast<int>(lo + static_cast<std::int64_t>(uniform_below(rng, span)));
}

}  // namespace avln::graph
