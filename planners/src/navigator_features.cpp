#include <fmt/format.h>

#include <algorithm>
#include <avln/graph/error.hpp>
#include <avln/planners/navigator_features.hpp>

namespace avln::planners {

using graph::angle_feature;
using graph::Candidate;
using graph::Error;
using graph::FeatureMatrix;
using graph::kViewCount;
using graph::Observations;
using graph::panorama_candidates;
using graph::Scan;
using graph::VertexId;
using graph::view_elevation;
using graph::view_heading;

NavigatorFeatures navigator_features(const Observations& observations, const Scan& scan, VertexId v,
                                     int agent_view, std::vector<Candidate> candidates, int angle_size) {
  const double base_heading = view_heading(agent_view);  // throws for a view outside 0..35
  const auto dim = static_cast<Eigen::Index>(observations.dim());
  const auto angle = static_cast<Eigen::Index>(angle_size);
  const FeatureMatrix views = observations.views(scan.name(), scan.viewpoint_id(v));
  auto put_angle = [&](FeatureMatrix& m, Eigen::Index row, double heading, double elevation) {
    const std::vector<float> a = angle_feature(heading, elevation, angle_size);
    std::copy(a.begin(), a.end(), m.row(row).data() + dim);
  };

  NavigatorFeatures out;
  out.panorama.resize(kViewCount, dim + angle);
  out.panorama.leftCols(dim) = views;
  for (int i = 0; i < kViewCount; ++i)
    put_angle(out.panorama, i, view_heading(i) - base_heading, view_elevation(i));

  const auto count = static_cast<Eigen::Index>(candidates.size());
  out.candidate_features = FeatureMatrix::Zero(count + 1, dim + angle);  // the last row is STOP
  for (Eigen::Index k = 0; k < count; ++k) {
    const Candidate& c = candidates[static_cast<std::size_t>(k)];
    if (c.point_id < 0 || c.point_id >= kViewCount)
      throw Error(scan.name(), fmt::format("viewpoint {} candidate {}", scan.viewpoint_id(v), k),
                  fmt::format("pointId {} outside 0..35", c.point_id));
    out.candidate_features.row(k).head(dim) = views.row(c.point_id);
    put_angle(out.candidate_features, k, c.heading, c.elevation);
  }
  out.candidates = std::move(candidates);
  return out;
}

NavigatorFeatures navigator_features(const Observations& observations, const Scan& scan, VertexId v,
                                     int agent_view, int angle_size) {
  return navigator_features(observations, scan, v, agent_view, panorama_candidates(scan, v, agent_view),
                            angle_size);
}

}  // namespace avln::planners
