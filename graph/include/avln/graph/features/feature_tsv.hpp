// The standard precomputed CNN feature TSV (Matterport3D `precompute_img_features.py`, read by EnvDrop /
// Active VLN): one line per viewpoint, tab-separated `scanId viewpointId image_w image_h vfov features`,
// features = base64 of 36 x D float32 little-endian (D = 2048 for ResNet-152), views in sweep order.
// Usage: avln::graph::read_feature_tsv("ResNet-152-imagenet.tsv", 2048, [&](const FeatureRow& row) { ... });
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <string_view>

namespace avln::graph {

// One parsed line; the views point into the reader's buffers and are valid during the callback only.
struct FeatureRow {
  std::size_t line = 0;  // 1-based
  std::string_view scan;
  std::string_view viewpoint;
  int image_w = 0;
  int image_h = 0;
  double vfov = 0;
  std::span<const float> features;  // 36 * D values, row-major (view, dimension)
};

// Streams the file (one line in memory at a time), calling `on_row` for each line in order. Lines may
// end in "\n" or "\r\n" (Python's csv writer); the last one may lack it. Throws graph::Error naming the
// file and the item ("line N", with the viewpoint when known) for: a wrong field count, a non-numeric
// image_w / image_h / vfov, base64 that is short or corrupt, a decoded size other than 36 x dim floats,
// a non-finite value, a truncated last line. Duplicates are the caller's business (see feature_cache.hpp).
void read_feature_tsv(const std::filesystem::path& path, std::size_t dim,
                      const std::function<void(const FeatureRow&)>& on_row);

// One line of that format, "\r\n"-terminated as Python's csv.DictWriter writes it.
std::string format_feature_row(std::string_view scan, std::string_view viewpoint,
                               std::span<const float> features, int image_w = 640, int image_h = 480,
                               double vfov = 60);

}  // namespace avln::graph
