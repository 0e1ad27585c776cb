// Test helper: small connectivity documents built in memory (positions, edges, exclusions).
// Usage: auto scan = synthetic_scan({{0, 0, 0}, {1, 2, 0}}, {{0, 1}});
#pragma once

#include <fmt/format.h>

#include <array>
#include <avln/graph/scan.hpp>
#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace avln::test {

inline graph::Scan synthetic_scan(const std::vector<std::array<double, 3>>& positions,
                                  const std::vector<std::pair<int, int>>& edges,
                                  const std::vector<int>& excluded = {}) {
  const std::size_t n = positions.size();
  std::vector<std::vector<bool>> open(n, std::vector<bool>(n, false));
  for (auto [a, b] : edges) open[a][b] = open[b][a] = true;
  std::string json = "[";
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = positions[i];
    bool included = true;
    for (int e : excluded) included = included && e != static_cast<int>(i);
    std::string flags;
    for (std::size_t j = 0; j < n; ++j)
      flags += fmt::format("{}{}", j ? "," : "", open[i][j] ? "true" : "false");
    json += fmt::format(
        "{}{{\"image_id\":\"vp{}\",\"pose\":[1,0,0,{:.17g},0,1,0,{:.17g},0,0,1,{:.17g},0,0,0,1],"
        "\"included\":{},\"height\":1.5,\"unobstructed\":[{}]}}",
        i ? "," : "", i, p[0], p[1], p[2], included ? "true" : "false", flags);
  }
  json += "]";
  return graph::Scan::parse(json, "synthetic", "synthetic.json");
}

// A uniform double in [lo, hi) from 53 random bits.
inline double uniform_real(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// A random connected-ish scan: n viewpoints in a 20 x 20 x 3 m box, each pair joined with probability p.
inline graph::Scan random_scan(std::uint64_t seed, int n, double p) {
  std::mt19937_64 rng(seed);
  std::vector<std::array<double, 3>> positions;
  for (int i = 0; i < n; ++i)
    positions.push_back({uniform_real(rng, -10, 10), uniform_real(rng, -10, 10), uniform_real(rng, 0, 3)});
  std::vector<std::pair<int, int>> edges;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (uniform_real(rng, 0, 1) < p) edges.emplace_back(i, j);
  return synthetic_scan(positions, edges);
}

}  // namespace avln::test
