// The synthetic world's hand-written distributions and small geometry helpers.
#include <avln/graph/seeded_random.hpp>
#include <cmath>
#include <numbers>

#include "synthetic_house.hpp"

namespace avln::graph::synth {

std::size_t Random::below(std::size_t n) { return static_cast<std::size_t>(uniform_below(engine_, n)); }

double heading_of(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  double h = std::atan2(to.x() - from.x(), to.y() - from.y());
  if (h < 0) h += 2 * std::numbers::pi;
  return h;
}

}  // namespace avln::graph::synth
