#include <avln/planners/error.hpp>
#include <avln/planners/route_ranking.hpp>
#include <cmath>
#include <string>

namespace avln::planners {
namespace {

constexpr int kAlphaSteps = 100;  // alpha = 0, 0.01, ..., 1

void check_alpha(double alpha) {
  if (!(alpha >= 0.0 && alpha <= 1.0))
    throw Error("", "alpha", std::to_string(alpha) + ": must be in [0, 1]");
}

}  // namespace

double combined_score(const BeamCandidate& candidate, double alpha) {
  check_alpha(alpha);
  const double listener = candidate.listener_mean();
  if (alpha == 0.0) return listener;
  if (!candidate.speaker_mean) throw Error("", "alpha", "a candidate has no speaker score (rescore() first)");
  return alpha * *candidate.speaker_mean + (1.0 - alpha) * listener;
}

std::optional<std::size_t> choose(const BeamResult& result, double alpha) {
  check_alpha(alpha);
  std::optional<std::size_t> best;
  double best_score = 0;
  for (std::size_t c = 0; c < result.candidates.size(); ++c) {
    const double score = combined_score(result.candidates[c], alpha);
    if (!best || score > best_score) best = c, best_score = score;
  }
  return best;
}

void rescore(BeamResult& result, RouteScorer& speaker, const graph::Episode& episode) {
  std::vector<std::vector<graph::VertexId>> paths;
  paths.reserve(result.candidates.size());
  for (const auto& c : result.candidates) paths.push_back(c.path);
  const auto scores = speaker.mean_token_log_probs(episode, paths);
  if (scores.size() != paths.size())
    throw Error(episode.scan, "episode " + episode.instr_id,
                "the speaker returned " + std::to_string(scores.size()) + " scores for " +
                    std::to_string(paths.size()) + " routes");
  for (std::size_t c = 0; c < scores.size(); ++c) {
    if (std::isnan(scores[c]))
      throw Error(episode.scan, "episode " + episode.instr_id,
                  "the speaker returned NaN for route " + std::to_string(c));
    result.candidates[c].speaker_mean = scores[c];
  }
}

AlphaChoice sweep_alpha(std::span<const BeamResult> results, std::span<const std::vector<bool>> success) {
  if (success.size() != results.size())
    throw Error("", "alpha sweep",
                std::to_string(success.size()) + " success lists for " + std::to_string(results.size()) +
                    " episodes");
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (success[i].size() != results[i].candidates.size())
      throw Error("", "episode " + results[i].instr_id,
                  std::to_string(success[i].size()) + " success flags for " +
                      std::to_string(results[i].candidates.size()) + " candidates");
    for (const auto& c : results[i].candidates)
      if (!c.speaker_mean)
        throw Error("", "episode " + results[i].instr_id,
                    "a candidate has no speaker score (rescore() first)");
  }
  AlphaChoice best{0.0, -1.0};
  for (int step = 0; step <= kAlphaSteps; ++step) {
    const double alpha = static_cast<double>(step) / kAlphaSteps;
    std::size_t successes = 0;
    for (std::size_t i = 0; i < results.size(); ++i) {
      const auto pick = choose(results[i], alpha);
      if (pick && success[i][*pick]) ++successes;
    }
    const double rate =
        results.empty() ? 0.0 : static_cast<double>(successes) / static_cast<double>(results.size());
    if (rate > best.success_rate) best = {alpha, rate};
  }
  return best;
}

AlphaChoice sweep_alpha(std::span<const BeamResult> results,
                        std::span<const std::vector<double>> end_distances, double success_distance) {
  std::vector<std::vector<bool>> success;
  success.reserve(end_distances.size());
  for (const auto& distances : end_distances) {
    auto& flags = success.emplace_back();
    for (const double d : distances) flags.push_back(d < success_distance);
  }
  return sweep_alpha(results, success);
}

}  // namespace avln::planners
