// The synthetic world's hand-written distributions and small geometry helpers.
#include <cmath>
#include <limits>
#include <numbers>

#include "synthetic_house.hpp"

namespace avln::graph::synth {

std::size_t Random::below(std::size_t n) {
  const std::uint64_t range = static_cast<std::uint64_t>(n);
  const std::uint64_t limit =
      std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % range;
  std::uint64_t x = engine_();
  while (x >= limit) x = engine_();
  return static_cast<std::size_t>(x % range);
}

double heading_of(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  double h = std::atan2(to.x() - from.x(), to.y() - from.y());
  if (h < 0) h += 2 * std::numbers::pi;
  return h;
}

}  // namespace avln::graph::synth
