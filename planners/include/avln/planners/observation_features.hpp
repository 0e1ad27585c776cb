// The ObservationSource over any graph::Observations (object annotations, CNN features, ...): the
// panorama with the angle feature relative to the agent's heading and the candidate rows, as
// planners::navigator_features builds them; with `graph_features`, kGraphFeatureSize more columns after
// the angle feature: the candidate's graph features (graph_features.hpp) in its row, zeros in the
// panorama rows and the STOP row.
// Usage: auto objects = avln::graph::ObjectObservations::load("BBox", scans);
//        avln::planners::ObservationFeatures features(objects);  // or (objects, 128, true)
//        avln::planners::Navigator nav(scans, follower, {}, &features);
//
// Refers to its graph::Observations (which must outlive it; a temporary is refused) and changes
// nothing: fill() may run on several threads when the observations' has()/features are thread-safe.
#pragma once

#include <avln/graph/features/observations.hpp>
#include <avln/planners/graph_features.hpp>
#include <avln/planners/observation_source.hpp>

namespace avln::planners {

class ObservationFeatures final : public ObservationSource {
 public:
  // `observations` must outlive this object.
  explicit ObservationFeatures(const graph::Observations& observations,
                               int angle_size = graph::kAngleFeatureSize, bool graph_features = false)
      : observations_(&observations), angle_size_(angle_size), graph_features_(graph_features) {}
  ObservationFeatures(const graph::Observations&& observations, int angle_size = graph::kAngleFeatureSize,
                      bool graph_features = false) = delete;

  int feature_size() const override {
    return static_cast<int>(observations_->dim()) + angle_size_ + (graph_features_ ? kGraphFeatureSize : 0);
  }
  bool has(const graph::Scan& scan, graph::VertexId viewpoint) const override {
    return observations_->has(scan.name(), scan.viewpoint_id(viewpoint));
  }
  void fill(StepObservation& observation) const override;

 private:
  const graph::Observations* observations_;
  int angle_size_;
  bool graph_features_;
};

}  // namespace avln::planners
