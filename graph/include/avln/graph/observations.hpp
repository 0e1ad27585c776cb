// What an agent sees at a viewpoint: per (scan, viewpoint) a 36 x D float matrix, one row per view of
// the simulator's sweep (rows 0-11 look down at -30 deg, 12-23 at the horizon, 24-35 up at +30 deg;
// row i has heading (i mod 12) * 30 deg), and the inputs a navigator builds from it.
// Usage: FeatureMatrix views = observations.views("2t7WUuJeko7", "cc34e917...");  // 36 x dim()
//        auto in = navigator_features(observations, scan, v, /*agent view*/ 12);  // panorama + candidates
#pragma once

#include <Eigen/Core>
#include <avln/graph/panorama.hpp>
#include <avln/graph/scan.hpp>
#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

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

// The inputs of EnvDrop's / Active VLN's decoder at one viewpoint (active-vln-reference 1.3, 1.5).
struct NavigatorFeatures {
  std::vector<Candidate> candidates;
  // 36 x (D + angle size): row i = [view i ; angle_feature(view_heading(i) - base, view_elevation(i))]
  // with base = (agent_view mod 12) * 30 deg: heading relative to the agent, elevation absolute.
  FeatureMatrix panorama;
  // (K + 1) x (D + angle size): row k < K = [view pointId_k ; angle_feature(heading_k, elevation_k)];
  // row K is STOP, all zeros (angle part included).
  FeatureMatrix candidate_features;
};

// Builds the navigator inputs of viewpoint v of `scan` from given candidates (as panorama_candidates
// returns them for the same agent view).
NavigatorFeatures navigator_features(const Observations& observations, const Scan& scan, VertexId v,
                                     int agent_view, std::vector<Candidate> candidates,
                                     int angle_size = kAngleFeatureSize);
// Same, with the candidates of panorama_candidates(scan, v, agent_view).
NavigatorFeatures navigator_features(const Observations& observations, const Scan& scan, VertexId v,
                                     int agent_view, int angle_size = kAngleFeatureSize);

}  // namespace avln::graph
