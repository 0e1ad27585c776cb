// The speaker as beam search's route scorer (planners::RouteScorer): the mean log-probability per token
// of an episode's instruction given each candidate route, teacher forced in evaluation mode (the released
// code scores with dropout on; docs/agent.md 7.3).
// Usage: avln::policy::SpeakerRouteScorer s(speaker, scans, *speaker_observations.features);
//        avln::planners::rescore(result, s, episode);
#pragma once

#include <avln/graph/scan_set.hpp>
#include <avln/planners/observation_source.hpp>
#include <avln/planners/route_scorer.hpp>
#include <avln/policy/speaker.hpp>

namespace avln::policy {

class SpeakerRouteScorer final : public planners::RouteScorer {
 public:
  // The referenced objects must outlive the scorer; `observations` are the speaker's own.
  SpeakerRouteScorer(Speaker& speaker, const graph::ScanSet& scans,
                     const planners::ObservationSource& observations)
      : speaker_(speaker), scans_(scans), observations_(observations) {}
  SpeakerRouteScorer(Speaker&, const graph::ScanSet&&, const planners::ObservationSource&) = delete;

  // Throws policy::Error naming the episode when its instruction has no word.
  std::vector<double> mean_token_log_probs(const graph::Episode& episode,
                                           std::span<const std::vector<graph::VertexId>> paths) override;

 private:
  Speaker& speaker_;
  const graph::ScanSet& scans_;
  const planners::ObservationSource& observations_;
};

}  // namespace avln::policy
