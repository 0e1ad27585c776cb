// Test helper: small random navigation graphs as connectivity JSON, built into graph::Scan.
// Usage: auto scan = avln::test::random_scan(seed, 10, 0.3);  // 10 viewpoints, edge probability 0.3
#pragma once

#include <fmt/format.h>

#include <avln/graph/scan.hpp>
#include <cstdint>
#include <random>
#include <string>

namespace avln::test {

// n viewpoints "v0".."v<n-1>" at random positions on a 0.1 m grid (no two at the same spot), all
// included, each pair unobstructed with probability p (drawn from the low bits of mt19937_64).
inline graph::Scan random_scan(std::uint64_t seed, std::size_t n, double p) {
  std::mt19937_64 rng(seed);
  auto unit = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  std::vector<bool> edge(n * n, false);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) edge[i * n + j] = edge[j * n + i] = unit() < p;
  std::string json = "[";
  for (std::size_t i = 0; i < n; ++i) {
    const double x = static_cast<double>(rng() % 200) / 10.0 + static_cast<double>(i) * 0.01;
    const double y = static_cast<double>(rng() % 200) / 10.0;
    json += fmt::format(R"({}{{"image_id": "v{}", "included": true, "height": 1.5, )", i ? ", " : "", i);
    json += fmt::format(R"("pose": [1,0,0,{},0,1,0,{},0,0,1,1.5,0,0,0,1], "unobstructed": [)", x, y);
    for (std::size_t j = 0; j < n; ++j)
      json += fmt::format("{}{}", j ? "," : "", edge[i * n + j] ? "true" : "false");
    json += "]}";
  }
  json += "]";
  return graph::Scan::parse(json, fmt::format("random{}", seed), "random scan");
}

}  // namespace avln::test
