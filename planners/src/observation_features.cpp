#include <avln/planners/navigator_features.hpp>
#include <avln/planners/observation_features.hpp>

namespace avln::planners {

void ObservationFeatures::fill(StepObservation& observation) const {
  auto features = navigator_features(*observations_, *observation.scan, observation.viewpoint,
                                     observation.view_index, *observation.candidates, angle_size_);
  if (!graph_features_) {
    observation.panorama = std::move(features.panorama);
    observation.candidate_features = std::move(features.candidate_features);
    return;
  }
  const auto base = features.panorama.cols();
  observation.panorama = graph::FeatureMatrix::Zero(features.panorama.rows(), base + kGraphFeatureSize);
  observation.panorama.leftCols(base) = features.panorama;
  observation.candidate_features =
      graph::FeatureMatrix::Zero(features.candidate_features.rows(), base + kGraphFeatureSize);
  observation.candidate_features.leftCols(base) = features.candidate_features;
  for (std::size_t k = 0; k < observation.candidates->size(); ++k) {
    const auto g = candidate_graph_features(*observation.scan, observation.viewpoint,
                                            (*observation.candidates)[k].viewpoint, observation.visited);
    for (int i = 0; i < kGraphFeatureSize; ++i)
      observation.candidate_features(static_cast<Eigen::Index>(k), base + i) = g[static_cast<std::size_t>(i)];
  }
}

}  // namespace avln::planners
