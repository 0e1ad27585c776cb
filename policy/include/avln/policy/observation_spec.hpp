// What a learned model observes, stored in its checkpoint so that every later run rebuilds exactly the
// features it was trained on: the kind of observations and every option of their encoding.
// Usage: auto spec = avln::policy::ObservationSpec::from_data("data/BBox", scans, train_scans, 5);
//        auto obs = avln::policy::build_observations(spec, "data/BBox", scans);  // *obs.features
//        auto again = avln::policy::ObservationSpec::from_json(spec.to_json(), "model.pt");
//
// JSON (one object, no other field; the last two optional, defaults as shown, for older checkpoints):
//   {"kind": "objects", "weight": "area_fraction" | "binary", "normalisation": "none" | "l1" | "l2",
//    "hash_dims": 0, "allow_missing": false, "angle_size": 128, "vocabulary": ["chair", ...],
//    "view_encoding": "bag" | "tied_words", "graph_features": false}
// view_encoding: how a model turns a view's object words into its view vector: "bag", a learned
// weighting of the word columns as they are; "tied_words", the area-weighted sum of the instruction
// encoder's embeddings of the words (docs/agent.md 1.7). graph_features: planners::kGraphFeatureSize
// columns after the angle feature (planners/graph_features.hpp).
#pragma once

#include <avln/graph/features/object_observations.hpp>
#include <avln/graph/panorama.hpp>
#include <avln/planners/observation_features.hpp>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace avln::policy {

enum class ObservationKind { objects };  // REVERIE object annotations (graph::ObjectObservations)
enum class ViewEncoding { bag, tied_words };

struct ObservationSpec {
  ObservationKind kind = ObservationKind::objects;
  graph::ObjectWeight weight = graph::ObjectWeight::area_fraction;
  graph::Normalisation normalisation = graph::Normalisation::l1;
  std::size_t hash_dims = 0;                  // > 0: hashed dimensions instead of the vocabulary
  bool allow_missing = false;                 // a viewpoint without a BBox file gets zeros
  int angle_size = graph::kAngleFeatureSize;  // angle columns after the visual ones
  std::vector<std::string> vocabulary;        // object words = visual dimensions (empty with hash_dims)
  ViewEncoding view_encoding = ViewEncoding::bag;
  bool graph_features = false;

  // Columns of a feature row: visual (object words or hash dimensions), angle, graph features.
  std::size_t visual_size() const { return hash_dims > 0 ? hash_dims : vocabulary.size(); }
  int graph_size() const;
  int feature_size() const { return static_cast<int>(visual_size()) + angle_size + graph_size(); }

  bool operator==(const ObservationSpec&) const = default;
  std::string to_json() const;
  // Throws policy::Error(source, "observations <field>", ...) for a missing, unknown or bad field.
  static ObservationSpec from_json(const std::string& json, const std::string& source);
  // The default encoding with the vocabulary of the BBox files of `vocabulary_scans` (words of at
  // least `min_count` object entries). Throws when no word is frequent enough.
  static ObservationSpec from_data(const std::filesystem::path& bbox, const graph::ScanSet& scans,
                                   const std::vector<std::string>& vocabulary_scans, std::size_t min_count);
  // The graph encoding this spec describes.
  graph::ObjectEncoding encoding() const;
};

// The observations of a spec over the scans of `scans`: the annotations and the navigator's source
// over them (features keeps a pointer to objects: move the struct, do not copy it apart).
struct BuiltObservations {
  std::unique_ptr<graph::ObjectObservations> objects;
  std::unique_ptr<planners::ObservationFeatures> features;
};
BuiltObservations build_observations(const ObservationSpec& spec, const std::filesystem::path& bbox,
                                     const graph::ScanSet& scans);

}  // namespace avln::policy

// Text names: "bag", "tied_words".
template <>
struct avln::EnumNames<avln::policy::ViewEncoding> {
  static constexpr std::array<std::pair<policy::ViewEncoding, std::string_view>, 2> table{
      {{policy::ViewEncoding::bag, "bag"}, {policy::ViewEncoding::tied_words, "tied_words"}}};
};
