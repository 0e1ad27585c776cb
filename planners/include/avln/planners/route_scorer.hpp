// The speaker side of beam search: how well a route explains an episode's instruction, as the mean
// log-probability per token of the instruction given the route (EnvDrop's speaker score, docs/agent.md
// 7.1). Planners defines the seam; a speaker model (policy/) implements it.
// Usage: class MySpeaker : public avln::planners::RouteScorer { ... };
//        avln::planners::rescore(result, my_speaker, episode);  // fills each candidate's speaker_mean
#pragma once

#include <avln/graph/data/dataset.hpp>
#include <avln/graph/scan.hpp>
#include <span>
#include <vector>

namespace avln::planners {

class RouteScorer {
 public:
  virtual ~RouteScorer() = default;
  // One value per path: the mean over the instruction's tokens of log p(token | route, earlier tokens).
  // The episode gives the scan, the start heading and the instruction; each path is a sequence of
  // neighbouring viewpoints of that scan that starts at the episode's start.
  virtual std::vector<double> mean_token_log_probs(const graph::Episode& episode,
                                                   std::span<const std::vector<graph::VertexId>> paths) = 0;
};

}  // namespace avln::planners
