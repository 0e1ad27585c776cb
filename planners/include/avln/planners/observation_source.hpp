// Where a navigator gets the features of what an episode sees: per step, the panorama (36 x F) and
// the candidate rows ((K + 1) x F, the STOP row K all zeros), F = feature_size(), for the agent's heading.
// Usage: class MyFeatures : public avln::planners::ObservationSource { ... };
//        avln::planners::Navigator nav(scans, scorer, options, &my_features);
#pragma once

#include <avln/planners/scorer.hpp>

namespace avln::planners {

class ObservationSource {
 public:
  virtual ~ObservationSource() = default;
  // Columns of each row (visual feature + angle feature).
  virtual int feature_size() const = 0;
  // Whether fill() can serve this viewpoint.
  virtual bool has(const graph::Scan& scan, graph::VertexId viewpoint) const = 0;
  // Fills observation.panorama and observation.candidate_features from the other fields (scan,
  // viewpoint, view_index, candidates). Throws avln::Error when the viewpoint has no features.
  virtual void fill(StepObservation& observation) const = 0;
};

}  // namespace avln::planners
