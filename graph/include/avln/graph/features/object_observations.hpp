// Observations from the REVERIE object annotations (one `<scan>_<viewpoint>.json` per viewpoint in a
// BBox folder, docs/conventions.md 7): per view a bag of object words, each weighted by how much of the
// 640x480 view image its 2-D box covers.
// Usage: auto objects = avln::graph::ObjectObservations::load("data/BBox", scans);
//        FeatureMatrix m = objects.views("2t7WUuJeko7", "cc34e917...");  // 36 x vocabulary size
//
// Encoding. An object name is split at '#' into words (empty pieces dropped, other characters kept:
// "kitchen#cabinet" -> "kitchen", "cabinet"). For each view listed in an object's visible_pos, every word
// of its name gains the object's weight in that view: the box area w*h / (640*480) (area_fraction), or 1
// (binary: the entry is then 1 when at least one object with the word is visible, else 0). Each view row
// is then normalised (none, l1: sum of |x| = 1, l2: Euclidean norm 1; an all-zero row stays zero).
// Dimensions: by default the vocabulary = the words of at least `min_count` object entries (an entry is one
// object of one viewpoint file, visible or not) over the loaded files, ordered by descending count, then
// by word; words outside it are dropped. A word repeated within one name counts once. With `hash_dims` = N >
// 0 the vocabulary is not used: word w goes to dimension FNV-1a-64(w) mod N (fixed, independent of the data).
// An explicit `vocabulary` overrides both counting and cut-off (for using a training vocabulary on other
// splits).
#pragma once

#include <avln/graph/enum_names.hpp>
#include <avln/graph/features/observations.hpp>
#include <avln/graph/scan_set.hpp>
#include <cstdint>
#include <filesystem>
#include <string>
#include <unordered_map>
#include <vector>

namespace avln::graph {

enum class ObjectWeight { area_fraction, binary };
enum class Normalisation { none, l1, l2 };

struct ObjectEncoding {
  ObjectWeight weight = ObjectWeight::area_fraction;
  Normalisation normalisation = Normalisation::none;
  std::size_t min_count = 1;                 // vocabulary cut-off (ignored with hash_dims or vocabulary)
  std::size_t hash_dims = 0;                 // 0 = vocabulary dimensions
  std::vector<std::string> vocabulary = {};  // empty = built from the data
  bool allow_missing = false;  // an included viewpoint without a file gets zeros instead of an error
  unsigned threads = 0;        // 0 = hardware concurrency
};

// Size in pixels of the view images the boxes are given in.
inline constexpr int kBoxImageWidth = 640;
inline constexpr int kBoxImageHeight = 480;

class ObjectObservations : public Observations {
 public:
  // Loads `<dir>/<scan>_<viewpoint>.json` for every included viewpoint of every scan of `scans`. Files of
  // other scans are ignored; a file of a loaded scan naming a viewpoint that is not one of its included
  // viewpoints is an error, as is a missing file (unless encoding.allow_missing). Throws graph::Error
  // naming the file and the item (viewpoint, object id, visible_pos / bbox2d index).
  static ObjectObservations load(const std::filesystem::path& dir, const ScanSet& scans,
                                 const ObjectEncoding& encoding = {});

  std::size_t dim() const override { return dim_; }
  bool has(std::string_view scan, std::string_view viewpoint) const override;
  void copy_views(std::string_view scan, std::string_view viewpoint, std::span<float> out) const override;

  // Dimension names: the vocabulary words (empty with hash_dims).
  const std::vector<std::string>& vocabulary() const noexcept { return vocabulary_; }
  // Number of viewpoints loaded, and of those given zeros because their file was missing.
  std::size_t size() const noexcept { return row_offsets_.size() - 1; }
  std::size_t missing() const noexcept { return missing_; }

  // A stored non-zero value (public for the loader's helpers; not part of the interface).
  struct Entry {
    std::uint32_t position;  // view * dim + dimension
    float value;
  };

 private:
  std::size_t row(std::string_view scan, std::string_view viewpoint) const;

  std::filesystem::path dir_;
  std::size_t dim_ = 0;
  std::size_t missing_ = 0;
  std::vector<std::string> vocabulary_;
  std::unordered_map<std::string, std::size_t> rows_;  // feature row key (scan, viewpoint) -> row
  std::vector<std::size_t> row_offsets_{0};  // entries of row r: entries_[offsets[r] .. offsets[r+1])
  std::vector<Entry> entries_;               // sparse: non-zero values only
};

}  // namespace avln::graph

// Text names (checkpoints, CLI): "area_fraction", "binary"; "none", "l1", "l2".
template <>
struct avln::EnumNames<avln::graph::ObjectWeight> {
  static constexpr std::array<std::pair<graph::ObjectWeight, std::string_view>, 2> table{
      {{graph::ObjectWeight::area_fraction, "area_fraction"}, {graph::ObjectWeight::binary, "binary"}}};
};
template <>
struct avln::EnumNames<avln::graph::Normalisation> {
  static constexpr std::array<std::pair<graph::Normalisation, std::string_view>, 3> table{
      {{graph::Normalisation::none, "none"},
       {graph::Normalisation::l1, "l1"},
       {graph::Normalisation::l2, "l2"}}};
};
