// The split of n items into `parts` contiguous blocks in order, sizes differing by at most one, the
// larger blocks first (numpy's array_split): `avln run --shard` and the ranks of data-parallel training.
// Usage: const auto [first, last] = avln::graph::block_of(1, 3, 10);  // [4, 7)
#pragma once

#include <algorithm>
#include <cstddef>
#include <utility>

namespace avln::graph {

// [first, last) of block `part` (0 .. parts - 1, parts >= 1) of n items.
inline std::pair<std::size_t, std::size_t> block_of(std::size_t part, std::size_t parts, std::size_t n) {
  const std::size_t base = n / parts, extra = n % parts;
  const std::size_t first = part * base + std::min(part, extra);
  return {first, first + base + (part < extra ? 1 : 0)};
}

}  // namespace avln::graph
