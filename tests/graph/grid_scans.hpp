// Grids of unit steps full of equal-length shortest paths, for the tie-order tests of the shortest paths.
// Usage: const Scan grid = avln::test::grid_scan(9, 7, avln::test::GridSteps::with_diagonals);
#pragma once

#include <avln/graph/scan.hpp>
#include <cstdlib>
#include <vector>

#include "random_scan.hpp"

namespace avln::test {

// Which cells are neighbours: the 4 along the axes, or the 8 with both diagonals.
enum class GridSteps { axes, with_diagonals };

// A w x h grid; vertex k stands at cell (k * 17) % (w * h), so that index order is not the order in
// which Dijkstra reaches the cells (w * h must be prime to 17). The vertex at (w * h) / 2 is excluded.
inline graph::Scan grid_scan(int w, int h, GridSteps steps) {
  const int n = w * h;
  auto cell = [&](int k) { return (k * 17) % n; };
  std::vector<double> positions;
  for (int k = 0; k < n; ++k) positions.insert(positions.end(), {double(cell(k) % w), double(cell(k) / w), 0.0});
  std::vector<bool> edges(static_cast<std::size_t>(n * n), false);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      const int dx = std::abs(cell(a) % w - cell(b) % w), dy = std::abs(cell(a) / w - cell(b) / w);
      edges[static_cast<std::size_t>(a * n + b)] =
          steps == GridSteps::axes ? dx + dy == 1 : a != b && dx <= 1 && dy <= 1;
    }
  std::vector<bool> excluded(static_cast<std::size_t>(n), false);
  excluded[static_cast<std::size_t>(n / 2)] = true;
  return graph::Scan::parse(connectivity_json(n, positions, edges, excluded), "grid", "grid");
}

}  // namespace avln::test
