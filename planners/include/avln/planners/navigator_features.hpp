// The inputs of a navigator's decoder at one viewpoint, built from any graph::Observations: the
// panorama with the angle feature relative to the agent's heading, and one row per candidate.
// Usage: auto in = avln::planners::navigator_features(observations, scan, v, /*agent view*/ 12);
//        in.panorama.rows();  // 36; in.candidate_features.rows() == in.candidates.size() + 1 (STOP)
#pragma once

#include <avln/graph/features/observations.hpp>
#include <avln/graph/panorama.hpp>
#include <avln/graph/scan.hpp>
#include <vector>

namespace avln::planners {

// The inputs of EnvDrop's / Active VLN's decoder at one viewpoint (docs/agent.md 1.3, 1.5).
struct NavigatorFeatures {
  std::vector<graph::Candidate> candidates;
  // 36 x (D + angle size): row i = [view i ; angle_feature(view_heading(i) - base, view_elevation(i))]
  // with base = (agent_view mod 12) * 30 deg: heading relative to the agent, elevation absolute.
  graph::FeatureMatrix panorama;
  // (K + 1) x (D + angle size): row k < K = [view pointId_k ; angle_feature(heading_k, elevation_k)];
  // row K is STOP, all zeros (angle part included).
  graph::FeatureMatrix candidate_features;
};

// Builds the navigator inputs of viewpoint v of `scan` from given candidates (as panorama_candidates
// returns them for the same agent view).
NavigatorFeatures navigator_features(const graph::Observations& observations, const graph::Scan& scan,
                                     graph::VertexId v, int agent_view,
                                     std::vector<graph::Candidate> candidates,
                                     int angle_size = graph::kAngleFeatureSize);
// Same, with the candidates of panorama_candidates(scan, v, agent_view).
NavigatorFeatures navigator_features(const graph::Observations& observations, const graph::Scan& scan,
                                     graph::VertexId v, int agent_view,
                                     int angle_size = graph::kAngleFeatureSize);

}  // namespace avln::planners
