#include <avln/graph/features/observations.hpp>

namespace avln::graph {

FeatureMatrix Observations::views(std::string_view scan, std::string_view viewpoint) const {
  FeatureMatrix out(kViewCount, static_cast<Eigen::Index>(dim()));
  copy_views(scan, viewpoint, std::span<float>(out.data(), static_cast<std::size_t>(out.size())));
  return out;
}

}  // namespace avln::graph
