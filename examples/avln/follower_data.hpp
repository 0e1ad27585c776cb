// What `avln train follower` and `avln run` share: the object-annotation observations a follower is
// trained on, described by a JSON spec stored in its checkpoint so that other splits get the same
// feature dimensions.
// Usage: auto obs = avln::cli::FollowerObservations::build(data / "BBox", scans, train_scans, 5);
//        auto again = avln::cli::FollowerObservations::from_spec(data / "BBox", scans, obs.spec, file);
#pragma once

#include <avln/graph/features/object_observations.hpp>
#include <avln/planners/observation_features.hpp>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace avln::cli {

struct FollowerObservations {
  std::unique_ptr<graph::ObjectObservations> objects;
  std::unique_ptr<planners::ObservationFeatures> features;
  std::string spec;  // {"kind": "objects", "weight": ..., "normalisation": ..., "vocabulary": [...]}

  // Object vocabulary from the BBox files of `vocabulary_scans` (words with count >= min_count), then
  // the observations of every scan of `scans` in that vocabulary, area-fraction weights, l1 rows.
  static FollowerObservations build(const std::filesystem::path& bbox, const graph::ScanSet& scans,
                                    const std::vector<std::string>& vocabulary_scans, std::size_t min_count);
  // The observations a checkpoint's spec describes; `source` names the checkpoint in errors.
  static FollowerObservations from_spec(const std::filesystem::path& bbox, const graph::ScanSet& scans,
                                        const std::string& spec, const std::string& source);
};

}  // namespace avln::cli
