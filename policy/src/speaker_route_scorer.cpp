#include <avln/policy/error.hpp>
#include <avln/policy/speaker_route_scorer.hpp>

#include "training_mode_scope.hpp"

namespace avln::policy {

std::vector<double> SpeakerRouteScorer::mean_token_log_probs(
    const graph::Episode& episode, std::span<const std::vector<graph::VertexId>> paths) {
  const auto tokens = speaker_.encode(episode.instruction);
  if (tokens.size() < 3)
    throw Error("", "instr_id " + episode.instr_id, "the instruction encodes to fewer than 3 tokens");
  std::vector<planners::RouteObservation> routes;
  for (const auto& path : paths)
    routes.push_back(planners::observe_route(scans_, observations_, episode, path));
  const std::vector<std::vector<std::int64_t>> instructions(routes.size(), tokens);
  const detail::TrainingModeScope evaluation(speaker_, false);
  std::vector<double> out;
  for (const auto& terms : speaker_.token_log_probs(routes, instructions)) {
    double sum = 0;
    for (const double t : terms) sum += t;
    out.push_back(terms.empty() ? 0.0 : sum / static_cast<double>(terms.size()));
  }
  return out;
}

}  // namespace avln::policy
