// The linear-interpolated quantile of sorted values, numpy's default (numpy.quantile / percentile).
// Usage: std::sort(v.begin(), v.end()); double median = avln::graph::linear_quantile(v, 0.5);
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>

namespace avln::graph {

// Quantile q (in [0, 1], unchecked) of `sorted` (ascending): with pos = q (n - 1), the value at
// floor(pos) plus the fraction of the step to the next one. 0 for no values.
inline double linear_quantile(std::span<const double> sorted, double q) {
  if (sorted.empty()) return 0.0;
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (sorted[hi] - sorted[lo]) * (pos - static_cast<double>(lo));
}

}  // namespace avln::graph
