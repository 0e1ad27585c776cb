// What an agent sees at a viewpoint: per (scan, viewpoint) a 36 x D float matrix, one row per view of
// the simulator's sweep (rows 0-11 look down at -30 deg, 12-23 at the horizon, 24-35 up at +30 deg;
// row i has heading (i mod 12) * 30 deg).
// Usage: FeatureMatrix views = observations.views("2t7WUuJeko7", "cc34e917...");  // 36 x dim()
#pragma once

#include <Eigen/Core>
#include <avln/graph/panorama.hpp>
#include <avln/graph/scan.hpp>
#include <cstddef>
#include <span>
#include <string_view>

namespace avln::graph {

// Row-major, so that row i (view i) is a contiguous run of cols() floats.
using FeatureMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// A source of per-viewpoint view features. The cheap primitive is copy_views(), which writes into a
// caller-owned buffer (so a batch can be filled without allocating); views() allocates a matrix.
class Observations {
 public:
  virtual ~Observations() = default;

  // Feature size D of one view.
  virtual std::size_t dim() const = 0;
  virtual bool has(std::string_view scan, std::string_view viewpoint) const = 0;
  // Writes the 36 x dim() matrix, row-major, into `out` (exactly 36 * dim() floats). Throws
  // graph::Error naming the scan and viewpoint when they are absent or `out` has the wrong size.
  virtual void copy_views(std::string_view scan, std::string_view viewpoint, std::span<float> out) const = 0;

  FeatureMatrix views(std::string_view scan, std::string_view viewpoint) const;
};

}  // namespace avln::graph
