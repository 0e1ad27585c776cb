// The ObservationSource over any graph::Observations (object annotations, CNN features, ...): the
// panorama with the angle feature relative to the agent's heading and the candidate rows, as
// planners::navigator_features builds them.
// Usage: auto objects = avln::graph::ObjectObservations::load("BBox", scans);
//        avln::planners::ObservationFeatures features(objects);
//        avln::planners::Navigator nav(scans, follower, {}, &features);
//
// Refers to its graph::Observations (which must outlive it; a temporary is refused) and changes
// nothing: fill() may run on several threads when the observations' has()/features are thread-safe.
#pragma once

#include <avln/graph/features/observations.hpp>
#include <avln/planners/observation_source.hpp>

namespace avln::planners {

class ObservationFeatures final : public ObservationSource {
 public:
  // `observations` must outlive this object.
  explicit ObservationFeatures(const graph::Observations& observations,
                               int angle_size = graph::kAngleFeatureSize)
      : observations_(&observations), angle_size_(angle_size) {}
  ObservationFeatures(const graph::Observations&& observations,
                      int angle_size = graph::kAngleFeatureSize) = delete;

  int feature_size() const override { return static_cast<int>(observations_->dim()) + angle_size_; }
  bool has(const graph::Scan& scan, graph::VertexId viewpoint) const override {
    return observations_->has(scan.name(), scan.viewpoint_id(viewpoint));
  }
  void fill(StepObservation& observation) const override;

 private:
  const graph::Observations* observations_;
  int angle_size_;
};

}  // namespace avln::planners
