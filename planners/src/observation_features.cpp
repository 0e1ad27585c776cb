#include <avln/planners/navigator_features.hpp>
#include <avln/planners/observation_features.hpp>

namespace avln::planners {

void ObservationFeatures::fill(StepObservation& observation) const {
  auto features = navigator_features(*observations_, *observation.scan, observation.viewpoint,
                                     observation.view_index, *observation.candidates, angle_size_);
  observation.panorama = std::move(features.panorama);
  observation.candidate_features = std::move(features.candidate_features);
}

}  // namespace avln::planners
