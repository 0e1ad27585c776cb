// A compact binary cache of the CNN feature TSV, memory-mapped, so that opening it takes a fraction of a
// second and rows are read on demand. Stores float32 or float16 (half the size, error <= 2^-11 relative).
// Usage: using avln::graph::FeatureType;
//        avln::graph::build_feature_cache("ResNet.tsv", "resnet.avlnfeat", 2048, FeatureType::float16);
//        auto cache = avln::graph::FeatureCache::open("resnet.avlnfeat");
//        FeatureMatrix m = cache.views("2t7WUuJeko7", "cc34e917...");  // 36 x 2048
//
// File layout (little-endian), version 1:
//   header, 64 bytes: magic "AVLNFEAT", u32 version, u32 type (0 float32, 1 float16), u64 D, u64 row count,
//                     u64 data offset (4096), u64 index offset, u64 index bytes, u64 FNV-1a-64 of the index;
//   data:  row r = 36 x D values (view-major) at data offset + r * 36 * D * element size;
//   index: per row, in row order: u32 scan length, u32 viewpoint length, the scan id, the viewpoint id.
// Opening checks the magic, the version, that the offsets and sizes lie below 2^40 (no sum of them wraps)
// with the data offset a multiple of 4, that the file size equals index offset + index bytes and that
// the index offset matches the row count (catching truncation), and the index checksum.
#pragma once

#include <avln/graph/enum_names.hpp>
#include <avln/graph/features/observations.hpp>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <unordered_map>

namespace avln::graph {

enum class FeatureType : std::uint32_t { float32 = 0, float16 = 1 };

inline constexpr std::uint32_t kFeatureCacheVersion = 1;

// Streams the TSV into a cache at `cache` (written to a temporary file, then renamed). Throws graph::Error
// naming the TSV and the item (line, viewpoint) on bad input, including a viewpoint listed twice and,
// for float16, a value beyond +-65504. Returns the number of rows. `on_row`, when given, is called with
// the number of rows stored so far after each row.
std::size_t build_feature_cache(const std::filesystem::path& tsv, const std::filesystem::path& cache,
                                std::size_t dim = 2048, FeatureType type = FeatureType::float32,
                                const std::function<void(std::size_t rows)>& on_row = {});

class FeatureCache : public Observations {
 public:
  // Maps the file read-only. Throws graph::Error naming the file for any inconsistency.
  static FeatureCache open(const std::filesystem::path& cache);

  FeatureCache(FeatureCache&& other) noexcept;
  FeatureCache& operator=(FeatureCache&& other) noexcept;
  FeatureCache(const FeatureCache&) = delete;
  FeatureCache& operator=(const FeatureCache&) = delete;
  ~FeatureCache() override;

  std::size_t dim() const override { return dim_; }
  bool has(std::string_view scan, std::string_view viewpoint) const override;
  void copy_views(std::string_view scan, std::string_view viewpoint, std::span<float> out) const override;

  // The mapped 36 x dim() values of a float32 cache, row-major, without a copy (valid as long as the
  // cache); empty for a float16 cache. Throws graph::Error like copy_views when the viewpoint is absent.
  std::span<const float> mapped_views(std::string_view scan, std::string_view viewpoint) const;

  FeatureType type() const noexcept { return type_; }
  std::size_t size() const noexcept { return rows_.size(); }

 private:
  FeatureCache() = default;
  const unsigned char* row_data(std::string_view scan, std::string_view viewpoint) const;

  std::string file_;
  const unsigned char* map_ = nullptr;
  std::size_t map_size_ = 0;
  FeatureType type_ = FeatureType::float32;
  std::size_t dim_ = 0;
  std::size_t data_offset_ = 0;
  std::unordered_map<std::string, std::size_t> rows_;  // feature row key (scan, viewpoint) -> row
};

}  // namespace avln::graph

// Text names: "float32", "float16".
template <>
struct avln::EnumNames<avln::graph::FeatureType> {
  static constexpr std::array<std::pair<graph::FeatureType, std::string_view>, 2> table{
      {{graph::FeatureType::float32, "float32"}, {graph::FeatureType::float16, "float16"}}};
};
